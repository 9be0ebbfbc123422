"""The whole-body controller on a HyQ stance in the 50 deg groove (no simulator)."""

from types import SimpleNamespace

import numpy as np
import pytest

from steepwalk.control.config import WbcConfig
from steepwalk.control.wbc import WholeBodyController
from steepwalk.estimation.state_estimator import StateEstimator
from steepwalk.robot.leg_kinematics import LegKinematics, nominal_stance
from steepwalk.robot.model import HyqModel
from steepwalk.terrain import TerrainGeometry
from tests.control.reference_wbc import ReferenceWbc

GROOVE = TerrainGeometry.from_degrees("groove", 50)


def _setup(cfg=None):
    model = HyqModel()
    kin = LegKinematics(model.model)

    def com_b(q):
        qq = model.neutral()
        qq[7:] = q
        model.update(qq, with_jacobians=False)
        return model.com_in_world()

    st = nominal_stance(
        kin,
        GROOVE,
        foot_x_offset_m=0.0,
        stance_width_m=0.33,
        height_m=0.6,
        foot_penetration_m=0.002,
        com_in_base=com_b,
    )
    est_ = StateEstimator(HyqModel(), st.p_base_in_world, st.q_joints_rad, st.R_base_to_world, 30)
    normals = GROOVE.normals_at(st.p_feet_in_world)
    est = est_.update(
        0.0,
        st.q_joints_rad,
        np.zeros(12),
        np.zeros(12),
        np.eye(3),
        np.zeros(3),
        np.ones(4, dtype=bool),
        normals,
    )
    ref = SimpleNamespace(
        com_in_world=est.com_in_world.copy(),
        com_vel_in_world=np.zeros(3),
        com_acc_in_world=np.zeros(3),
        R_base_to_world_des=np.eye(3),
        omega_des_in_world=np.zeros(3),
        stance=np.ones(4, dtype=bool),
        f_max_n=np.full(4, 8500.0),
        normals_in_world=normals,
        q_joints_des=st.q_joints_rad,
        qd_joints_des=np.zeros(12),
    )
    cfg = cfg or WbcConfig()
    wbc = WholeBodyController(cfg, model.mass_kg, np.full(12, 150.0))
    return wbc, est, ref, model


def _ratios(f, n):
    fn = np.einsum("ij,ij->i", f, n)
    ft = np.linalg.norm(f - fn[:, None] * n, axis=1)
    return ft / fn, fn


def test_forces_balance_gravity_inside_the_cones():
    """On target, the QP's forces carry m g with no moment about the CoM, inside mu = 0.5."""
    wbc, est, ref, model = _setup(WbcConfig(friction_facets=8))
    wbc.update(est, ref)
    f = wbc.f_des_in_world
    np.testing.assert_allclose(f.sum(0), [0, 0, model.mass_kg * 9.81], atol=1.0)
    moment = np.cross(est.p_contacts_in_world - est.com_in_world, f).sum(0)
    np.testing.assert_allclose(moment, 0.0, atol=1.0)
    ratio, fn = _ratios(f, ref.normals_in_world)
    assert np.all(ratio <= 0.5 + 1e-6) and np.all(fn >= 10.0 - 1e-6)


def test_assumed_friction_per_foot_bounds_that_foot_only():
    """assume_friction: a foot told mu 0.2 gets |f_t|/f_n <= 0.2, the others <= 0.5; None undoes."""
    wbc, est, ref, model = _setup(WbcConfig(friction_facets=8))
    wbc.update(est, ref)
    before = wbc.f_des_in_world.copy()
    mu = np.array([0.2, 0.5, 0.5, 0.5])
    wbc.assume_friction(mu)
    wbc.update(est, ref)
    ratio, _ = _ratios(wbc.f_des_in_world, ref.normals_in_world)
    assert ratio[0] <= 0.2 + 1e-6 and np.all(ratio[1:] <= 0.5 + 1e-6)
    np.testing.assert_allclose(wbc.f_des_in_world.sum(0), [0, 0, model.mass_kg * 9.81], atol=1.0)
    wbc.assume_friction(None)
    wbc.update(est, ref)
    np.testing.assert_allclose(wbc.f_des_in_world, before, atol=1e-6)


def test_an_unloaded_leg_gets_no_force_and_swing_gains():
    """A leg out of stance gets zero force; its PD uses K_sw, D_sw (Table 1)."""
    wbc, est, ref, _ = _setup()
    ref.stance[3] = False
    q_des = ref.q_joints_des.copy()
    q_des[9:12] += 0.01
    ref.q_joints_des = q_des
    wbc.update(est, ref)
    np.testing.assert_allclose(wbc.f_des_in_world[3], 0.0)
    np.testing.assert_allclose(wbc.tau_pd_nm[9:12], 300.0 * 0.01)
    np.testing.assert_allclose(wbc.tau_pd_nm[:9], 0.0)


def test_vertical_normals_is_baseline_two():
    """Told theta = 0, the QP treats every normal as vertical (wrong in the groove)."""
    wbc, est, ref, _ = _setup()
    wbc.vertical_normals = True
    wbc.update(est, ref)
    ratio, _ = _ratios(wbc.f_des_in_world, np.tile([0.0, 0.0, 1.0], (4, 1)))
    assert np.all(ratio <= 0.5 / np.sqrt(2) + 1e-6)


def test_rate_below_1khz_holds_the_feedforward():
    """At 100 Hz the QP runs every 10th cycle; the feedforward torque is held in between."""
    wbc, est, ref, _ = _setup(WbcConfig(rate_hz=100.0))
    wbc.update(est, ref)
    tau0 = wbc.tau_ff_nm.copy()
    ref.com_in_world = ref.com_in_world + np.array([0.01, 0, 0])
    for _ in range(9):
        wbc.update(est, ref)
        np.testing.assert_array_equal(wbc.tau_ff_nm, tau0)
    wbc.update(est, ref)
    assert not np.array_equal(wbc.tau_ff_nm, tau0)
    assert wbc.qp.n_solves == 2


def test_a_leg_being_loaded_is_soft():
    """A stance leg's PD gains scale with its f_max up to pd_load_ramp_n (here 100/200 N)."""
    wbc, est, ref, _ = _setup(WbcConfig(pd_load_ramp_n=200.0))
    ref.f_max_n[1] = 100.0
    q_des = ref.q_joints_des.copy()
    q_des[3:6] += 0.01
    ref.q_joints_des = q_des
    wbc.update(est, ref)
    np.testing.assert_allclose(wbc.tau_pd_nm[3:6], 0.5 * 300.0 * 0.01)


def test_a_loading_foot_is_kept_near_its_normal():
    """The transition penalty lowers |f_t|/f_n of a foot whose f_max is being ramped."""
    ratios = []
    for k in (0.0, 100.0):
        wbc, est, ref, _ = _setup(WbcConfig(transition_tangential_weight=k))
        ref.f_max_n[2] = 80.0
        wbc.update(est, ref)
        r, _ = _ratios(wbc.f_des_in_world, ref.normals_in_world)
        ratios.append(r[2])
    assert ratios[1] < 0.5 * ratios[0]


def test_compiled_joint_gains_match_the_numpy_formula():
    """Per-joint gains: stance kp, kd times min(1, f_max / ramp), swing K_sw, D_sw (random)."""
    from steepwalk.control.wbc import _joint_gains_kernel

    rng = np.random.default_rng(4)
    kp, kd = np.empty(12), np.empty(12)
    for ramp in (0.0, 500.0):
        for _ in range(50):
            stance = rng.random(4) < 0.6
            f_max = rng.uniform(0.0, 1000.0, 4)
            _joint_gains_kernel(stance, f_max, ramp, 300.0, 6.0, 250.0, 5.0, kp, kd)
            stance3 = np.repeat(stance, 3)
            scale3 = np.repeat(np.minimum(1.0, f_max / ramp) if ramp > 0 else np.ones(4), 3)
            np.testing.assert_array_equal(kp, np.where(stance3, 300.0 * scale3, 250.0))
            np.testing.assert_array_equal(kd, np.where(stance3, 6.0 * scale3, 5.0))


def _random_stance_data(rng, c_legs):
    """Random contacts, normals, Jacobians, bounds and CoM state for the kernels' tests."""
    n = rng.normal(size=(4, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    return SimpleNamespace(
        com=rng.normal(size=3),
        p=rng.normal(size=(4, 3)),
        normals=n,
        J=rng.normal(size=(4, 3, 3)) * 0.4,
        f_max=rng.uniform(0.0, 900.0, 4),
        idx=np.sort(rng.choice(4, c_legs, replace=False)),
    )


def test_stance_kernel_matches_the_numpy_formulas():
    """Gathered p, normals, J, f_max; W = blockdiag(J W_tau J^T) + eps I; the wrench of eq. (5)."""
    from steepwalk.control.centroidal_pd import CentroidalPD
    from steepwalk.control.wbc import StanceData, _stance_kernel

    rng = np.random.default_rng(7)
    w_tau = np.array([[5e-3, 50e-3, 2e-3]])
    eps = 1e-9
    for c in (0, 1, 2, 3, 4):
        data = StanceData(c)
        for skip_w in (False, True):
            d = _random_stance_data(rng, c)
            v = [rng.normal(size=3) for _ in range(6)]
            gains = [rng.uniform(1, 100, 3) for _ in range(4)]
            pd, ref_pd = CentroidalPD(80.0, *gains), CentroidalPD(80.0, *gains)
            args = (d.com, v[0], np.eye(3), v[1], v[2], v[3], v[4], np.eye(3), v[5])
            data.W_torque[...] = 7.0
            ok = _stance_kernel(
                *args, pd.gains, pd.out, d.idx, d.p, d.normals, d.J, d.f_max,
                np.zeros((0, 3)) if skip_w else w_tau, eps, data.buffer,
            )  # fmt: skip
            assert ok
            np.testing.assert_array_equal(pd.wrench, ref_pd.update(*args))
            np.testing.assert_array_equal(data.p_feet_rel_com, d.p[d.idx] - d.com)
            np.testing.assert_array_equal(data.normals, d.normals[d.idx])
            np.testing.assert_array_equal(data.J_legs, d.J[d.idx])
            np.testing.assert_array_equal(data.f_max_n, d.f_max[d.idx])
            W = np.zeros((3 * c, 3 * c))
            for i, Ji in enumerate(d.J[d.idx]):
                W[3 * i : 3 * i + 3, 3 * i : 3 * i + 3] = Ji @ np.diag(w_tau[0]) @ Ji.T
            W += eps * np.eye(3 * c)
            if skip_w:  # another regulariser: W untouched
                np.testing.assert_array_equal(data.W_torque, 7.0)
            else:
                np.testing.assert_allclose(data.W_torque, W, rtol=1e-12, atol=1e-15)
    assert not _stance_kernel(*args, pd.gains, pd.out, d.idx, d.p, d.normals, d.J, d.f_max,
                              -w_tau, eps, data.buffer)  # fmt: skip


def test_post_qp_kernel_matches_the_numpy_formula():
    """f_des is the stance forces scattered (zero elsewhere); tau_ff = -J^T f + g (eq. 11)."""
    from steepwalk.control.wbc import _post_qp_kernel

    rng = np.random.default_rng(8)
    for c in (0, 1, 2, 3, 4):
        for g in (None, rng.normal(size=12)):
            d = _random_stance_data(rng, c)
            forces = rng.normal(size=(c, 3)) * 100.0
            f_des, tau = rng.normal(size=(4, 3)), np.empty(12)
            _post_qp_kernel(d.idx, forces, d.J, g, f_des, tau)
            f_ref = np.zeros((4, 3))
            f_ref[d.idx] = forces
            np.testing.assert_array_equal(f_des, f_ref)
            tau_ref = -np.einsum("lji,lj->li", d.J, f_ref).reshape(-1)
            np.testing.assert_allclose(tau, tau_ref + (0.0 if g is None else g), atol=1e-12)


def test_joint_torque_kernel_matches_the_numpy_formula():
    """Eq. (12): tau = Kp (q_d - q) + Kd (qd_d - qd) with the load-scaled stance gains."""
    from steepwalk.control.wbc import _joint_torque_kernel

    rng = np.random.default_rng(9)
    kp, kd, tau = np.empty(12), np.empty(12), np.empty(12)
    for _ in range(50):
        stance = rng.random(4) < 0.6
        f_max = rng.uniform(0.0, 1000.0, 4)
        q, qd, q_des, qd_des = (rng.normal(size=12) for _ in range(4))
        _joint_torque_kernel(stance, f_max, 500.0, 300.0, 6.0, 250.0, 5.0, kp, kd, q, qd, q_des,
                             qd_des, tau)  # fmt: skip
        stance3 = np.repeat(stance, 3)
        scale3 = np.repeat(np.minimum(1.0, f_max / 500.0), 3)
        kp_ref = np.where(stance3, 300.0 * scale3, 250.0)
        kd_ref = np.where(stance3, 6.0 * scale3, 5.0)
        np.testing.assert_allclose(tau, kp_ref * (q_des - q) + kd_ref * (qd_des - qd), atol=1e-12)


@pytest.mark.parametrize(
    "overrides",
    [
        {},
        {"regulariser": "force"},
        {"regulariser": "tangential"},
        {"transition_tangential_weight": 100.0},
        {"regulariser": "force", "transition_tangential_weight": 100.0},
        {"torque_limit_rows": True},
        {"friction_facets": 4, "friction_pyramid": "circumscribed"},
        {"solver": "quadprog"},
        {"vertical_normals": True},
    ],
)
def test_controller_equals_the_numpy_reference_to_the_bit(overrides):
    """The compiled QP cycle gives the plain NumPy cycle's forces and torques exactly."""
    overrides = dict(overrides)
    vertical = overrides.pop("vertical_normals", False)
    wbc, est, ref, model = _setup(WbcConfig(**overrides))
    wbc.vertical_normals = vertical
    reference = ReferenceWbc(wbc.cfg, model.mass_kg, wbc.tau_max, vertical_normals=vertical)
    rng = np.random.default_rng(3)
    for k in range(8):
        ref.stance = np.array([True, k % 4 != 1, True, k % 3 != 2])
        ref.f_max_n = np.full(4, 8500.0) - 1000.0 * k
        ref.com_in_world = est.com_in_world + 0.01 * rng.normal(size=3)
        tau = wbc.update(est, ref).copy()
        f_ref, tau_ff_ref, res_ref = reference.forces_and_torques(est, ref)
        np.testing.assert_array_equal(wbc.f_des_in_world, f_ref)
        np.testing.assert_array_equal(wbc.tau_ff_nm, tau_ff_ref)
        np.testing.assert_array_equal(tau, wbc.tau_cmd_nm)
        assert wbc.last_result.status == res_ref.status
    assert wbc.qp.n_fallback == 0


def test_gravity_torque_rows_bound_the_whole_feedforward():
    """torque_limit_rows_gravity: |tau_ff| = |g - J^T f| (eq. 11) stays within limit - margin."""
    wbc, est, ref, model = _setup(WbcConfig(friction_facets=8))
    wbc.update(est, ref)
    peak = np.abs(wbc.tau_ff_nm).max()
    cfg = WbcConfig(friction_facets=8, torque_limit_rows=True, torque_limit_rows_gravity=True)
    limit = 0.9 * peak + cfg.torque_limit_margin_nm
    tight = WholeBodyController(cfg, model.mass_kg, np.full(12, limit))
    tight.update(est, ref)
    assert tight.last_result.status != "fallback"
    assert np.abs(tight.tau_ff_nm).max() <= 0.9 * peak + 1e-5
    assert np.abs(tight.tau_ff_nm).max() >= 0.9 * peak - 1e-5  # a row binds


def test_stance_from_contact_loads_only_feet_that_touched():
    """With stance_from_contact a planned foot not in contact gets no force until it touches."""
    wbc, est, ref, model = _setup(WbcConfig(stance_from_contact=True))
    contact = np.ones(4, dtype=bool)
    contact[2] = False  # LH stopped in the air: planned in stance, no contact detected
    est.contact = contact
    wbc.update(est, ref)
    np.testing.assert_allclose(wbc.f_des_in_world[2], 0.0)
    assert wbc.f_des_in_world[[0, 1, 3], 2].sum() == pytest.approx(model.mass_kg * 9.81, rel=0.02)
    # It touches: loaded from then on, even while its detected contact drops again.
    est.contact = np.ones(4, dtype=bool)
    wbc.update(est, ref)
    assert wbc.f_des_in_world[2, 2] > 10.0
    est.contact = contact
    wbc.update(est, ref)
    assert wbc.f_des_in_world[2, 2] > 10.0
    # Lifted by the planner: out of the QP, and not back until it touches again.
    ref.stance = np.array([True, True, False, True])
    wbc.update(est, ref)
    ref.stance = np.ones(4, dtype=bool)
    wbc.update(est, ref)
    np.testing.assert_allclose(wbc.f_des_in_world[2], 0.0)


def test_stance_from_contact_off_follows_the_planner_alone():
    """Off (the default), a planned foot is loaded whatever its detected contact."""
    wbc, est, ref, _ = _setup()
    est.contact = np.array([True, True, False, True])
    wbc.update(est, ref)
    assert wbc.f_des_in_world[2, 2] > 10.0

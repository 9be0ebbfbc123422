"""Tests of the analytic leg kinematics against Pinocchio, for HyQ and every other robot."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from steepwalk.robot.description import ROBOT_NAMES, robot_description
from steepwalk.robot.leg_kinematics import (
    LegKinematics,
    UnreachableFootTargetError,
    nominal_stance,
    pitch_rotation,
)
from steepwalk.robot.legs import FOOT_RADIUS_M, LEG_INDEX, LEGS, N_JOINTS
from steepwalk.robot.model import HyqModel
from steepwalk.terrain import TerrainGeometry


@pytest.fixture(scope="module")
def hyq() -> HyqModel:
    return HyqModel()


@pytest.fixture(scope="module")
def kin(hyq: HyqModel) -> LegKinematics:
    return LegKinematics(hyq.model)


def _random_q(kin: LegKinematics, rng: np.random.Generator) -> np.ndarray:
    return rng.uniform(kin.q_lower_rad, kin.q_upper_rad)


def _pin_feet_in_base(hyq: HyqModel, q_joints: np.ndarray) -> np.ndarray:
    q = hyq.configuration(np.zeros(3), np.eye(3), q_joints)
    hyq.update(q, with_jacobians=True)
    return hyq.foot_positions_in_world()


def test_forward_matches_pinocchio(hyq, kin):
    """FK equals Pinocchio's foot-frame positions (base at identity) at random angles."""
    rng = np.random.default_rng(0)
    for _ in range(50):
        q = rng.uniform(-np.pi, np.pi, N_JOINTS)
        np.testing.assert_allclose(kin.forward(q), _pin_feet_in_base(hyq, q), atol=1e-9)


def test_forward_writes_out(kin):
    """``forward(.., out=)`` writes into and returns the given array."""
    out = np.zeros((4, 3))
    res = kin.forward(np.zeros(N_JOINTS), out=out)
    assert res is out and np.all(out[:, 2] < -0.7)


def test_jacobian_matches_finite_differences(kin):
    """The analytic foot Jacobian equals central finite differences of FK."""
    rng = np.random.default_rng(1)
    eps = 1e-6
    for _ in range(20):
        q = rng.uniform(-np.pi, np.pi, N_JOINTS)
        J = kin.foot_jacobians(q)
        for leg in range(4):
            for k in range(3):
                dq = np.zeros(N_JOINTS)
                dq[3 * leg + k] = eps
                fd = (kin.forward(q + dq)[leg] - kin.forward(q - dq)[leg]) / (2 * eps)
                np.testing.assert_allclose(J[leg, :, k], fd, atol=1e-7)


def test_jacobian_matches_pinocchio(hyq, kin):
    """The foot Jacobian equals Pinocchio's joint columns (base fixed at identity)."""
    rng = np.random.default_rng(2)
    for _ in range(10):
        q = _random_q(kin, rng)
        _pin_feet_in_base(hyq, q)
        J = kin.foot_jacobians(q)
        for leg in range(4):
            J_pin = hyq.foot_jacobian_in_world(leg)[:, 6 + 3 * leg : 9 + 3 * leg]
            np.testing.assert_allclose(J[leg], J_pin, atol=1e-9)


def test_min_singular_value_vanishes_when_stretched(kin):
    """The foot Jacobian's lowest singular value is ~0 with a straight knee."""
    sv = kin.min_singular_values(np.zeros(N_JOINTS))
    assert np.all(sv < 1e-9)
    bent = kin.min_singular_values(np.array([-0.2, 0.695, -1.399, -0.2, -0.695, 1.399] * 2))
    assert np.all(bent > 0.1)


def test_joint_velocities_invert_jacobian(kin):
    """joint_velocities() returns qd with J qd equal to the asked foot velocities."""
    q = np.array([-0.2, 0.695, -1.399, -0.2, -0.695, 1.399] * 2)
    v = np.random.default_rng(4).normal(size=(4, 3))
    qd = kin.joint_velocities(q, v, min_singular_value=0.0)
    np.testing.assert_allclose(kin.foot_velocities(q, qd), v, atol=1e-9)


def test_nominal_stance_on_the_walls(hyq, kin):
    """The nominal stance puts each foot at its resting penetration and CoM at height_m."""
    terrain = TerrainGeometry.from_degrees("groove", 50.0)

    def com_in_base(qj):
        hyq.update(hyq.configuration(np.zeros(3), np.eye(3), qj), with_jacobians=False)
        return hyq.com_in_world()

    st = nominal_stance(
        kin,
        terrain,
        foot_x_offset_m=0.0,
        stance_width_m=0.33,
        height_m=0.6,
        foot_penetration_m=0.002,
        com_in_base=com_in_base,
    )
    for i in range(4):
        d = terrain.signed_distance(st.p_feet_in_world[i])
        assert d == pytest.approx(FOOT_RADIUS_M - 0.002, abs=1e-12)
    np.testing.assert_allclose(np.abs(st.p_feet_in_world[:, :2]), [[0.3735, 0.33]] * 4, atol=1e-12)
    assert st.com_in_world[2] - st.p_feet_in_world[:, 2].mean() == pytest.approx(0.6, abs=1e-9)
    feet = kin.forward(st.q_joints_rad) + st.p_base_in_world
    np.testing.assert_allclose(feet, st.p_feet_in_world, atol=1e-9)
    hyq.update(hyq.configuration(st.p_base_in_world, st.R_base_to_world, st.q_joints_rad), False)
    np.testing.assert_allclose(hyq.com_in_world(), st.com_in_world, atol=1e-9)
    # Near the stance measured on the walls (notes: HAA -0.2, |KFE| 1.4 rad with the trunk
    # 0.60 m above the feet; here the CoM, 4.6 cm below the base origin, is 0.60 m above).
    assert np.all(np.abs(st.q_joints_rad[0::3] + 0.2) < 0.1)
    assert np.all(np.abs(np.abs(st.q_joints_rad[2::3]) - 1.4) < 0.3)


def test_nominal_stance_with_a_pitched_trunk(hyq, kin):
    """A trunk pitched 20 deg nose up on a 20 deg slope: feet on the slope, CoM at height_m."""
    terrain = TerrainGeometry.from_degrees("slope", 20.0)

    def com_in_base(qj):
        hyq.update(hyq.configuration(np.zeros(3), np.eye(3), qj), with_jacobians=False)
        return hyq.com_in_world()

    pitch = np.deg2rad(20.0)
    st = nominal_stance(
        kin,
        terrain,
        foot_x_offset_m=0.0,
        stance_width_m=0.33,
        height_m=0.6,
        foot_penetration_m=0.002,
        com_in_base=com_in_base,
        trunk_pitch_rad=pitch,
    )
    R = st.R_base_to_world
    np.testing.assert_allclose(R, pitch_rotation(pitch), atol=1e-15)
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    # Nose up: the trunk's forward axis rises.
    assert R[2, 0] == pytest.approx(np.sin(pitch), abs=1e-12)
    for i in range(4):
        d = terrain.signed_distance(st.p_feet_in_world[i])
        assert d == pytest.approx(FOOT_RADIUS_M - 0.002, abs=1e-12)
    feet = kin.forward(st.q_joints_rad) @ R.T + st.p_base_in_world
    np.testing.assert_allclose(feet, st.p_feet_in_world, atol=1e-9)
    hyq.update(hyq.configuration(st.p_base_in_world, R, st.q_joints_rad), False)
    np.testing.assert_allclose(hyq.com_in_world(), st.com_in_world, atol=1e-9)
    # height_m is measured (vertically) from the plane of the foot centres, which on the slope
    # is the surface raised by (radius - penetration) along its normal, at the CoM's x.
    x, _, z = st.com_in_world
    plane_z = x * np.tan(terrain.theta_rad) + (FOOT_RADIUS_M - 0.002) / np.cos(terrain.theta_rad)
    assert z - plane_z == pytest.approx(0.6, abs=1e-9)


def test_rejects_a_leg_that_is_not_haa_hfe_kfe():
    """A leg whose HFE axis is tilted off perpendicular to its HAA axis is rejected."""
    model = HyqModel().model
    jid = model.getJointId("lf_hfe_joint")
    M = model.jointPlacements[jid]
    model.jointPlacements[jid] = pin.SE3(M.rotation @ pin.exp3(np.array([0.3, 0.0, 0.0])),
                                         M.translation)  # fmt: skip
    with pytest.raises(ValueError, match="not perpendicular to the HAA axis"):
        LegKinematics(model)


# -- inverse kinematics ---------------------------------------------------------------------
def test_ik_inverts_fk_on_branch(kin):
    """IK(FK(q)) == q for q on HyQ's branch inside the joint limits."""
    rng = np.random.default_rng(3)
    n_checked = 0
    while n_checked < 200:
        q = _random_q(kin, rng)
        # Stay away from the straight knee (the two branches meet there).
        if np.any(np.abs(q[2::3]) < 0.05):
            continue
        res = kin.inverse(kin.forward(q))
        assert res.ok
        np.testing.assert_allclose(res.q_joints_rad, q, atol=1e-9)
        n_checked += 1


def test_ik_branch_signs(kin):
    """Front legs get KFE < 0 and hind legs KFE > 0."""
    q = np.array([-0.2, 0.695, -1.399, -0.2, -0.695, 1.399] * 2)
    res = kin.inverse(kin.forward(q))
    for leg in LEGS:
        kfe = res.q_joints_rad[3 * LEG_INDEX[leg] + 2]
        assert (kfe < 0) if leg.endswith("F") else (kfe > 0)


def test_ik_unreachable_flagged_and_strict_raises(kin):
    """A target beyond the stretched leg is flagged, points at the target, and strict raises."""
    p = kin.forward(np.array([-0.2, 0.695, -1.399, -0.2, -0.695, 1.399] * 2))
    p[0] = kin.hip_in_base[0] + np.array([0.0, 0.0, -2.0])
    res = kin.inverse(p)
    assert not res.reachable[0] and res.reachable[1:].all() and not res.ok
    p_got = kin.forward(res.q_joints_rad)[0]
    direction = (p_got - kin.hip_in_base[0]) / np.linalg.norm(p_got - kin.hip_in_base[0])
    assert direction[2] < -0.99
    with pytest.raises(UnreachableFootTargetError, match="LF"):
        kin.inverse(p, strict=True)


def test_ik_too_close_to_haa_axis_flagged(kin):
    """A target nearer the HAA axis than the leg's lateral offset allows is flagged."""
    p = kin.forward(np.zeros(N_JOINTS))
    p[2] = kin.hip_in_base[2]
    assert not kin.inverse(p).reachable[2]


# -- the per-leg and out= entry points, on many random configurations ------------------------
def _qs(kin: LegKinematics, n: int = 200) -> np.ndarray:
    rng = np.random.default_rng(7)
    return rng.uniform(kin.q_lower_rad, kin.q_upper_rad, size=(n, 12))


def test_forward_and_jacobians_match_pinocchio_everywhere(hyq, kin):
    """FK and foot Jacobians, whole-robot, per leg and with out=, equal Pinocchio's."""
    out_p, out_j = np.empty((4, 3)), np.empty((4, 3, 3))
    for q in _qs(kin):
        p_pin = _pin_feet_in_base(hyq, q)
        J_pin = np.stack(
            [hyq.foot_jacobian_in_world(i)[:, 6 + 3 * i : 9 + 3 * i] for i in range(4)]
        )
        np.testing.assert_allclose(kin.forward(q), p_pin, atol=1e-9)
        np.testing.assert_allclose(kin.foot_jacobians(q), J_pin, atol=1e-9)
        assert kin.forward(q, out=out_p) is out_p
        assert kin.foot_jacobians(q, out=out_j) is out_j
        np.testing.assert_allclose(out_j, J_pin, atol=1e-9)
        for i in range(4):
            np.testing.assert_allclose(kin.leg_jacobian(i, *q[3 * i : 3 * i + 3]),
                                       J_pin[i].reshape(-1), atol=1e-9)  # fmt: skip
            np.testing.assert_allclose(kin.leg_forward(i, *q[3 * i : 3 * i + 3]),
                                       p_pin[i], atol=1e-9)  # fmt: skip


@pytest.mark.parametrize("damping", [1e-6, 1e-3, 0.05])
def test_joint_velocities_are_the_damped_least_squares_solution(kin, damping):
    """qd = J^T (J J^T + lambda^2 I)^-1 v per leg, against np.linalg.solve, to 1e-9."""
    rng = np.random.default_rng(3)
    out = np.empty(12)
    for q in _qs(kin):
        v = rng.normal(scale=0.2, size=(4, 3))
        J = kin.foot_jacobians(q)
        JJt = np.einsum("lij,lkj->lik", J, J) + damping**2 * np.eye(3)
        x = np.linalg.solve(JJt, v[:, :, None])[:, :, 0]
        ref = np.einsum("lji,lj->li", J, x).reshape(-1)
        np.testing.assert_allclose(kin.joint_velocities(q, v, damping), ref, atol=1e-9)
        assert kin.joint_velocities(q, v, damping, out=out) is out
        np.testing.assert_allclose(out, ref, atol=1e-9)


def test_inverse_flags_are_what_they_say(kin):
    """IK's flags on random targets in and out of reach mean what they say.

    ``reachable`` iff FK(IK(p)) = p, ``within_limits`` iff the angles are inside the URDF
    limits, and the per-leg IK gives the same answer.
    """
    rng = np.random.default_rng(5)
    lo, hi = kin.q_lower_rad - 1e-9, kin.q_upper_rad + 1e-9
    seen = {True: 0, False: 0}
    for q in _qs(kin):
        p = kin.forward(q)
        for target in (p, p + rng.normal(scale=0.3, size=(4, 3))):
            res = kin.inverse(target)
            got = kin.forward(res.q_joints_rad)
            inside = ((res.q_joints_rad >= lo) & (res.q_joints_rad <= hi)).reshape(4, 3).all(1)
            np.testing.assert_array_equal(res.within_limits, inside)
            for i in range(4):
                hit = np.linalg.norm(got[i] - target[i]) < 1e-9
                assert res.reachable[i] == hit, (q, target[i])
                seen[bool(hit)] += 1
                leg = kin.leg_inverse(i, *target[i])
                np.testing.assert_allclose(leg[:3], res.q_joints_rad[3 * i : 3 * i + 3], atol=1e-12)
                assert leg[3:] == (res.reachable[i], res.within_limits[i])
    assert seen[True] > 100 and seen[False] > 100  # both cases were exercised


def test_min_singular_value_matches_svd(kin):
    """The closed-form lowest singular value equals the SVD's, also near singularities."""
    qs = _qs(kin)
    qs[:20, 2::3] = 1e-4 * np.sign(qs[:20, 2::3])  # nearly stretched knees
    for q in qs:
        ref = np.linalg.svd(kin.foot_jacobians(q), compute_uv=False)[:, -1]
        np.testing.assert_allclose(kin.min_singular_values(q), ref, rtol=0, atol=1e-9)
        for i in range(4):
            got = kin.leg_min_singular_value(i, *q[3 * i : 3 * i + 3])
            assert got == pytest.approx(ref[i], abs=1e-9)


# -- every robot of example-robot-data -------------------------------------------------------
@pytest.fixture(scope="module", params=ROBOT_NAMES)
def robot(request):
    """(HyqModel, LegKinematics) of one robot."""
    model = HyqModel(description=robot_description(request.param))
    return model, LegKinematics(model.model, model.description)


def test_every_robot_fk_and_jacobians_are_pinocchios(robot):
    """FK and foot Jacobians equal Pinocchio's, and the Jacobian central differences of FK."""
    model, kin = robot
    rng = np.random.default_rng(11)
    eps = 1e-6
    for _ in range(25):
        q = rng.uniform(np.maximum(kin.q_lower_rad, -np.pi), np.minimum(kin.q_upper_rad, np.pi))
        p_pin = _pin_feet_in_base(model, q)
        J_pin = np.stack(
            [model.foot_jacobian_in_world(i)[:, 6 + 3 * i : 9 + 3 * i] for i in range(4)]
        )
        np.testing.assert_allclose(kin.forward(q), p_pin, atol=1e-9)
        J = kin.foot_jacobians(q)
        np.testing.assert_allclose(J, J_pin, atol=1e-9)
        for k in range(12):
            dq = np.zeros(12)
            dq[k] = eps
            fd = (kin.forward(q + dq) - kin.forward(q - dq))[k // 3] / (2 * eps)
            np.testing.assert_allclose(J[k // 3, :, k % 3], fd, atol=1e-7)


def _standing_q(kin, rng):
    """Random joint angles inside the limits with every foot below its hip, on the IK's branch.

    The branch: the knee's relative angle ``q_KFE + phi3 - phi2`` has the sign ``knee_sign``
    (and is away from the straight knee), and the foot is below the hip (within 45 deg of
    straight down in the x-z plane).
    """
    lo, hi = np.maximum(kin.q_lower_rad, -np.pi), np.minimum(kin.q_upper_rad, np.pi)
    dphi = kin._phi3 - kin._phi2
    q = np.zeros(12)
    for i in range(4):  # leg by leg: unlimited joints (ANYmal) make joint samples rare hits
        legs = slice(3 * i, 3 * i + 3)
        while True:
            q[legs] = rng.uniform(lo[legs], hi[legs])
            rel = (q[3 * i + 2] + dphi[i] + np.pi) % (2 * np.pi) - np.pi
            r = np.array(kin.leg_forward(i, *q[legs])) - kin.hip_in_base[i]
            if rel * kin.knee_sign[i] > 0.05 and -r[2] > max(0.3 * kin._r_max[i], abs(r[0])):
                break
    return q


def test_every_robot_ik_round_trips(robot):
    """IK(FK(q)) == q for joint angles inside the limits on the IK's branch, feet below hips."""
    _, kin = robot
    rng = np.random.default_rng(12)
    for _ in range(100):
        q = _standing_q(kin, rng)
        res = kin.inverse(kin.forward(q))
        assert res.ok
        np.testing.assert_allclose(res.q_joints_rad, q, atol=1e-9)


def test_every_robot_knees_point_as_described(robot):
    """Each knee is ahead of the line HFE-foot (base x-z plane) iff it points forward."""
    model, kin = robot
    d = model.description
    rng = np.random.default_rng(13)
    for _ in range(20):
        q = _standing_q(kin, rng)
        model.update(model.configuration(np.zeros(3), np.eye(3), q))
        feet = model.foot_positions_in_world()
        for i, leg in enumerate(LEGS):
            hfe, kfe = (
                model.data.oMi[model.model.getJointId(d.urdf_joint_names[3 * i + k])].translation
                for k in (1, 2)
            )
            v, w = feet[i] - hfe, kfe - hfe
            assert (v[0] * w[2] - v[2] * w[0] > 0) == d.knee_points_forward(leg), leg


def test_every_robot_flags_unreachable_targets(robot):
    """A target beyond the stretched leg is flagged unreachable, and strict raises."""
    _, kin = robot
    p = kin.forward(_standing_q(kin, np.random.default_rng(14)))
    p[1] = kin.hip_in_base[1] - [0.0, 0.0, 2.0 * kin._r_max[1]]
    res = kin.inverse(p)
    assert not res.reachable[1] and res.reachable[[0, 2, 3]].all()
    with pytest.raises(UnreachableFootTargetError, match="LH"):
        kin.inverse(p, strict=True)


def test_knee_branch_is_the_kfe_ranges_sign_where_the_range_has_one(robot):
    """Where a KFE range excludes 0 (HyQ, Unitree), the knee's branch is that range's sign.

    (HyQ's IK used the range's sign before knee directions were described: unchanged.)
    """
    _, kin = robot
    lo, hi = kin.q_lower_rad[2::3], kin.q_upper_rad[2::3]
    one_signed = (lo > 0) | (hi < 0)
    np.testing.assert_array_equal(kin.knee_sign[one_signed], np.sign(lo + hi)[one_signed])
    if kin.description.name in ("hyq", "go2", "go1", "a1", "b1"):
        assert one_signed.all()

"""The state estimator: contact Jacobians, odometry at rest, CoM, compiled update vs NumPy."""

import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from steepwalk.estimation import contact, foot_force, leg_odometry, state_estimator
from steepwalk.estimation.state_estimator import StateEstimator
from steepwalk.robot import leg_chain
from steepwalk.robot.legs import FOOT_RADIUS_M
from steepwalk.robot.model import HyqModel

Q0 = np.array([-0.2, 0.7, -1.2, -0.2, -0.7, 1.2, -0.2, 0.7, -1.2, -0.2, -0.7, 1.2])
NORMALS = np.array([[0, -0.766, 0.643], [0, -0.766, 0.643], [0, 0.766, 0.643], [0, 0.766, 0.643]])


def _estimate(q, R=np.eye(3)):  # noqa: B008 - read only
    est_ = StateEstimator(HyqModel(), np.array([0, 0, 1.0]), q, R, 30.0)
    n = NORMALS / np.linalg.norm(NORMALS, axis=1, keepdims=True)
    s = est_.update(0.0, q, np.zeros(12), np.zeros(12), R, np.zeros(3), np.ones(4, dtype=bool), n)
    return s, n


def test_contact_jacobian_matches_finite_differences():
    """J_legs moves the shank's material point at the contact point, checked by differences."""
    model = HyqModel()
    s, n = _estimate(Q0)
    eps = 1e-7
    q = model.neutral()
    q[7:] = Q0
    model.update(q)
    for i, fid in enumerate(model.foot_frame_ids):
        M0 = model.data.oMf[fid].copy()
        d_local = M0.rotation.T @ (-FOOT_RADIUS_M * n[i])  # contact point in the foot frame
        for j in range(3):
            dq = np.zeros(12)
            dq[3 * i + j] = eps
            q2 = q.copy()
            q2[7:] += dq
            model.update(q2, with_jacobians=False)
            M = model.data.oMf[fid]
            p2 = M.translation + M.rotation @ d_local
            p0 = M0.translation + M0.rotation @ d_local
            fd = (p2 - p0) / eps
            np.testing.assert_allclose(s.J_legs_in_world[i][:, j], fd, atol=1e-5)
        model.update(q, with_jacobians=False)


def test_contact_points_are_one_radius_below_the_centres():
    """p_contact = p_centre - r n, along the believed normals."""
    s, n = _estimate(Q0)
    np.testing.assert_allclose(s.p_contacts_in_world, s.p_feet_in_world - FOOT_RADIUS_M * n)


def test_com_is_placed_by_the_base_pose():
    """The estimated CoM is the base position plus the model's CoM rotated into the world."""
    R = pin.exp3(np.array([0.0, 0.0, 0.3]))
    s, _ = _estimate(Q0, R)
    np.testing.assert_allclose(s.com_in_world, s.p_base_in_world + R @ s.com_in_base)
    np.testing.assert_allclose(s.p_base_in_world, [0, 0, 1.0], atol=1e-12)


class _ReferenceEstimator:
    """The estimator as plain NumPy and Pinocchio calls (frame Jacobians, RNEA gravity).

    Independent of the compiled formulas: foot forces by LAPACK, contacts and leg odometry as
    NumPy expressions of their module docstrings.
    """

    def __init__(self, model, p_base0, q0, R0, threshold, compliance=0.0, rolling=False):
        self.model = model
        self.compliance, self.rolling, self.t_prev = compliance, rolling, None
        self.q = model.neutral()
        self.q[:3] = 0.0
        p_feet = self._kinematics(q0, np.array(model.model.gravity.linear))[0]
        self.p_base = np.array(p_base0, dtype=float)
        self.v_base = np.zeros(3)
        self.anchors = self.p_base + p_feet @ R0.T
        self.threshold = threshold

    def _kinematics(self, q_joints, gravity_in_base):
        m, d = self.model.model, self.model.data
        self.q[7:] = q_joints
        m.gravity.linear = gravity_in_base
        pin.computeJointJacobians(m, d, self.q)
        pin.updateFramePlacements(m, d)
        com = pin.centerOfMass(m, d, self.q, False).copy()
        p, Jv, Jw = np.empty((4, 3)), np.empty((4, 3, 3)), np.empty((4, 3, 3))
        for i, fid in enumerate(self.model.foot_frame_ids):
            p[i] = d.oMf[fid].translation
            J = pin.getFrameJacobian(m, d, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            Jv[i], Jw[i] = J[:3, 6 + 3 * i : 9 + 3 * i], J[3:, 6 + 3 * i : 9 + 3 * i]
        J_com = pin.jacobianCenterOfMass(m, d, self.q, False)[:, 6:].copy()
        g = pin.computeGeneralizedGravity(m, d, self.q)[6:].copy()
        m.gravity.linear = np.array([0.0, 0.0, -9.81])
        return p, Jv, Jw, com, J_com, g

    def update(self, t, q, qd, tau, R, omega_b, planned, normals):
        dt, self.t_prev = (0.0 if self.t_prev is None else t - self.t_prev), t
        omega_w = R @ omega_b
        p_b, Jv, Jw, com_b, J_com, g = self._kinematics(q, R.T @ np.array([0.0, 0.0, -9.81]))
        d = -FOOT_RADIUS_M * normals @ R
        Jc = Jv - np.cross(d[:, :, None], Jw, axis=1)  # [d]x J_w, column by column
        J_world = R @ Jc
        v_feet_b = np.einsum("lij,lj->li", Jc, qd.reshape(4, 3))
        f = np.linalg.solve(np.swapaxes(J_world, 1, 2), -(tau - g).reshape(4, 3, 1))[..., 0]
        contact = np.einsum("ij,ij->i", f, normals) > self.threshold
        stance = planned & contact
        if not stance.any():
            stance = planned.copy()
        pw = p_b @ R.T
        # The leg odometry module's contact model: the sink c f_n n, the rolling of the spheres.
        sink = self.compliance * np.maximum(np.einsum("ij,ij->i", f, normals), 0)[:, None] * normals
        omega_feet = omega_w + np.einsum(
            "ij,lj->li", R, np.einsum("lij,lj->li", Jw, qd.reshape(4, 3))
        )
        if self.rolling:
            self.anchors[stance] += dt * np.cross(omega_feet, FOOT_RADIUS_M * normals)[stance]
        if stance.any():
            self.p_base = (self.anchors[stance] - pw[stance] - sink[stance]).mean(axis=0)
            self.v_base = -(v_feet_b @ R.T + np.cross(omega_w, pw))[stance].mean(axis=0)
        self.anchors[~stance] = self.p_base + pw[~stance] + sink[~stance]
        p_base, v_base = self.p_base.copy(), self.v_base.copy()
        p_feet_w = pw + p_base
        com_rel = R @ com_b
        return {
            "omega_base_in_world": omega_w,
            "p_feet_in_base": p_b,
            "J_legs_in_world": J_world,
            "g_joints_nm": g,
            "f_feet_in_world": f,
            "contact": contact,
            "stance": stance,
            "p_base_in_world": p_base,
            "v_base_in_world": v_base,
            "p_feet_in_world": p_feet_w,
            "p_contacts_in_world": p_feet_w - FOOT_RADIUS_M * normals,
            "com_in_base": com_b,
            "com_in_world": p_base + com_rel,
            "com_vel_in_world": v_base + np.cross(omega_w, com_rel) + R @ (J_com @ qd),
        }


@pytest.mark.parametrize(
    ("compliance", "rolling"), [(0.0, False), (1e-5, False), (0.0, True), (1e-5, True)]
)
def test_compiled_update_matches_the_numpy_reference(compliance, rolling):
    """Every estimated field equals the NumPy/Pinocchio formulas over a random sequence (1e-9).

    With and without the odometry's foot compliance and rolling.
    """
    rng = np.random.default_rng(3)
    model = HyqModel(extra_trunk_mass_kg=4.0, com_offset_in_base_m=(0.03, -0.01, 0.0))
    R0 = pin.exp3(rng.normal(0, 0.2, 3))
    p0 = np.array([0.1, 0.0, 0.6])
    est = StateEstimator(model, p0, Q0, R0, 30.0, compliance, rolling)
    ref = _ReferenceEstimator(
        HyqModel(4.0, (0.03, -0.01, 0.0)), p0, Q0, R0, 30.0, compliance, rolling
    )
    n_contact_changes = 0
    for k in range(200):
        q = Q0 + rng.normal(0, 0.2, 12)
        qd = rng.normal(0, 1.0, 12)
        # Torques around the standing load, some feet unloaded: contacts come and go.
        tau = rng.normal(0, 40, 12)
        R = pin.exp3(rng.normal(0, 0.3, 3))
        omega = rng.normal(0, 0.5, 3)
        planned = rng.random(4) < 0.8
        normals = NORMALS + rng.normal(0, 0.2, (4, 3))
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        s = est.update(1e-3 * k, q, qd, tau, R, omega, planned, normals)
        expect = ref.update(1e-3 * k, q, qd, tau, R, omega, planned, normals)
        for name, value in expect.items():
            got = getattr(s, name)
            if value.dtype == bool:
                np.testing.assert_array_equal(got, value, err_msg=name)
            else:
                scale = max(1.0, float(np.abs(value).max()))
                np.testing.assert_allclose(got, value, rtol=0, atol=1e-9 * scale, err_msg=name)
        np.testing.assert_allclose(est.odometry.anchors_in_world, ref.anchors,
                                   rtol=0, atol=1e-9)  # fmt: skip
        np.testing.assert_array_equal(s.q_joints_rad, q)
        np.testing.assert_array_equal(s.R_base_to_world, R)
        n_contact_changes += int(np.any(s.contact != planned))
    assert n_contact_changes > 20  # the threshold and the stance fallback were exercised


def test_kernel_cache_is_not_older_than_its_compiled_callees():
    """The kernel's numba cache postdates the callees' sources (else: `make clean-cache`)."""
    _estimate(Q0)  # compiles the kernel, or loads it from the cache
    tag = f"py{sys.version_info.major}{sys.version_info.minor}"
    cache = Path(state_estimator.__file__).parent / "__pycache__"
    index = list(cache.glob(f"state_estimator._estimate_kernel-*.{tag}.nbi"))
    if not index:
        pytest.skip("no numba cache next to the sources (NUMBA_CACHE_DIR?)")
    callees = {Path(m.__file__): Path(m.__file__).stat().st_mtime
               for m in (foot_force, contact, leg_odometry, leg_chain)}  # fmt: skip
    cached = max(p.stat().st_mtime for p in index)
    newer = [str(p) for p, t in callees.items() if t > cached]
    assert not newer, f"{newer} changed after the estimator kernel was cached: make clean-cache"

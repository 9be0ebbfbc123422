"""The state estimator: contact-point Jacobians, leg odometry at rest, CoM placement."""

import numpy as np
import pinocchio as pin

from steepwalk.estimation.state_estimator import StateEstimator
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

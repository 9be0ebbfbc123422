"""Leg odometry recovers the base motion when the stance feet do not move."""

import numpy as np
import pinocchio as pin

from steepwalk.estimation.leg_odometry import LegOdometry


def test_base_pose_and_velocity_from_fixed_feet():
    """Moving the base over fixed feet: odometry returns the true base position and velocity."""
    rng = np.random.default_rng(0)
    feet_w = rng.normal(size=(4, 3))
    p0, R0 = np.zeros(3), np.eye(3)
    odo = LegOdometry(p0, R0, feet_w - p0)
    v_true, w_true = np.array([0.1, -0.05, 0.02]), np.array([0.0, 0.1, 0.2])
    dt = 1e-3
    p, R = p0.copy(), R0.copy()
    for _ in range(200):
        p = p + v_true * dt
        R = pin.exp3(w_true * dt) @ R
        p_b = (feet_w - p) @ R  # R^T (a - p), per row
        # Relative foot velocity in the base frame for fixed feet: R^T(-v - w x (a - p)).
        v_b = (-(v_true + np.cross(w_true, feet_w - p))) @ R
        odo.update(R, w_true, p_b, v_b, np.ones(4, dtype=bool))
    np.testing.assert_allclose(odo.p_base_in_world, p, atol=1e-12)
    np.testing.assert_allclose(odo.v_base_in_world, v_true, atol=1e-12)


def test_swing_foot_anchor_follows_and_lands_where_the_foot_is():
    """A foot out of stance drags its anchor with it, so its touchdown point is its position."""
    feet_b = np.array([[0.4, 0.3, -0.6], [-0.4, 0.3, -0.6], [0.4, -0.3, -0.6], [-0.4, -0.3, -0.6]])
    odo = LegOdometry(np.zeros(3), np.eye(3), feet_b)
    stance = np.array([True, True, True, False])
    moved = feet_b.copy()
    moved[3] += [0.1, 0.0, 0.05]
    odo.update(np.eye(3), np.zeros(3), moved, np.zeros((4, 3)), stance)
    np.testing.assert_allclose(odo.anchors_in_world[3], moved[3])
    np.testing.assert_allclose(odo.p_base_in_world, 0.0, atol=1e-12)

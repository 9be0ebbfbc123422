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


def _reference_step(anchors, p_base, v_base, R, omega_w, p_b, v_b, stance):
    """Leg odometry as plain NumPy: the mean over the stance feet, then the free anchors."""
    pw = p_b @ R.T
    if stance.any():
        p_base = (anchors[stance] - pw[stance]).mean(axis=0)
        v_base = -(v_b @ R.T + np.cross(omega_w, pw))[stance].mean(axis=0)
    anchors = anchors.copy()
    anchors[~stance] = p_base + pw[~stance]
    return anchors, p_base, v_base


def test_compiled_update_equals_the_numpy_formulas():
    """Over random motion and stance sets (none included) the update is the NumPy mean (1e-12)."""
    rng = np.random.default_rng(4)
    feet_b = rng.normal(size=(4, 3))
    odo = LegOdometry(np.array([0.1, 0.2, 0.6]), np.eye(3), feet_b)
    anchors, p, v = odo.anchors_in_world.copy(), odo.p_base_in_world.copy(), np.zeros(3)
    for k in range(100):
        R, w = pin.exp3(rng.normal(0, 0.3, 3)), rng.normal(size=3)
        p_b, v_b = feet_b + 0.05 * rng.normal(size=(4, 3)), rng.normal(size=(4, 3))
        stance = rng.random(4) < 0.6 if k % 10 else np.zeros(4, dtype=bool)
        odo.update(R, w, p_b, v_b, stance)
        anchors, p, v = _reference_step(anchors, p, v, R, w, p_b, v_b, stance)
        np.testing.assert_allclose(odo.p_base_in_world, p, rtol=0, atol=1e-12)
        np.testing.assert_allclose(odo.v_base_in_world, v, rtol=0, atol=1e-12)
        np.testing.assert_allclose(odo.anchors_in_world, anchors, rtol=0, atol=1e-12)

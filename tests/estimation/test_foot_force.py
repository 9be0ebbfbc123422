"""Foot forces estimated from joint torques invert the torque map."""

import numpy as np

from steepwalk.control.torque_map import feedforward_torques
from steepwalk.estimation.foot_force import estimate_foot_forces


def _estimate(J, tau, g):
    f = np.empty((J.shape[0], 3))
    estimate_foot_forces(J, tau, g, f)
    return f


def test_estimate_inverts_the_torque_map():
    """f = -J^-T (tau - g) recovers the forces that produced tau = g - J^T f."""
    rng = np.random.default_rng(3)
    J = rng.normal(size=(4, 3, 3)) + 2 * np.eye(3)
    f = rng.normal(size=(4, 3)) * 200
    g = rng.normal(size=12)
    tau = feedforward_torques(J, f, g)
    np.testing.assert_allclose(_estimate(J, tau, g), f)


def test_elimination_equals_lapack_solve_when_pivoting_is_needed():
    """The compiled elimination equals NumPy's LAPACK solve of J^T f = -(tau - g) (1e-12)."""
    rng = np.random.default_rng(7)
    for _ in range(50):
        J = rng.normal(size=(4, 3, 3))
        J[:, 0, 0] = 1e-3 * rng.normal(size=4)  # small leading pivots: rows must be swapped
        tau, g = rng.normal(size=12) * 50, rng.normal(size=12) * 10
        ref = np.linalg.solve(np.swapaxes(J, 1, 2), -(tau - g).reshape(4, 3, 1))[..., 0]
        scale = max(1.0, float(np.abs(ref).max()))
        np.testing.assert_allclose(_estimate(J, tau, g), ref, rtol=0, atol=1e-12 * scale)


def test_zero_gravity_torques_neglect_the_legs_weight():
    """With g = 0 the estimate is the paper's f = -J^-T tau."""
    rng = np.random.default_rng(1)
    J = rng.normal(size=(4, 3, 3)) + 2 * np.eye(3)
    tau = rng.normal(size=12)
    expect = np.stack([np.linalg.solve(J[i].T, -tau[3 * i : 3 * i + 3]) for i in range(4)])
    np.testing.assert_allclose(_estimate(J, tau, np.zeros(12)), expect, rtol=1e-12, atol=1e-12)

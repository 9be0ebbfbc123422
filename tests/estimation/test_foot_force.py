"""Foot forces estimated from joint torques invert the torque map."""

import numpy as np

from steepwalk.control.torque_map import feedforward_torques
from steepwalk.estimation.foot_force import estimate_foot_forces


def test_estimate_inverts_the_torque_map():
    """f = -J^-T (tau - g) recovers the forces that produced tau = g - J^T f."""
    rng = np.random.default_rng(3)
    J = rng.normal(size=(4, 3, 3)) + 2 * np.eye(3)
    f = rng.normal(size=(4, 3)) * 200
    g = rng.normal(size=12)
    tau = feedforward_torques(J, f, g)
    np.testing.assert_allclose(estimate_foot_forces(J, tau.reshape(4, 3), g.reshape(4, 3)), f)

"""Baselines of section 4.2.4: eq. (15) balances gravity in the constraints' null space."""

import numpy as np

from steepwalk.control.baselines import gravity_compensation_torques
from steepwalk.robot.model import HyqModel


def test_gravity_compensation_balances_the_projected_dynamics():
    """Eq. (15) is the least-squares solution of N_c S^T tau = N_c g, with a tiny residual."""
    model = HyqModel()
    q = model.neutral()
    q[2] = 0.65
    q[7:] = [-0.2, 0.7, -1.4, -0.2, -0.7, 1.4, -0.2, 0.7, -1.4, -0.2, -0.7, 1.4]
    model.update(q)
    J_c = np.concatenate([model.foot_jacobian_in_world(i) for i in range(4)])
    g = model.gravity_torques(q)
    tau = gravity_compensation_torques(J_c, g)
    N_c = np.eye(18) - np.linalg.pinv(J_c) @ J_c
    ST = np.zeros((18, 12))
    ST[6:] = np.eye(12)
    A = N_c @ ST
    residual = A @ tau - N_c @ g
    np.testing.assert_allclose(A.T @ residual, 0.0, atol=1e-8)  # normal equations
    assert np.linalg.norm(residual) < 1e-3 * np.linalg.norm(g)

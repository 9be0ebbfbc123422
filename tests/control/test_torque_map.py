"""Torque mapping eq. (11), the joint PD of eq. (12) and the actuators' saturation."""

import numpy as np

from steepwalk.control.torque_map import TorqueSaturation, feedforward_torques, joint_pd
from steepwalk.robot.model import HyqModel


def test_feedforward_torques_produce_the_force_in_static_equilibrium():
    """tau = g - J^T f balances the joint rows of the statics: tau + J^T f = g."""
    model = HyqModel()
    q = model.neutral()
    q[7:] = [-0.2, 0.7, -1.4, -0.2, -0.7, 1.4, -0.2, 0.7, -1.4, -0.2, -0.7, 1.4]
    model.update(q)
    J = np.stack([model.foot_jacobian_in_world(i)[:, 6 + 3 * i : 9 + 3 * i] for i in range(4)])
    rng = np.random.default_rng(0)
    f = rng.normal(size=(4, 3)) * 100
    g = model.gravity_torques(q)[6:]
    tau = feedforward_torques(J, f, g)
    Jfull = np.concatenate([model.foot_jacobian_in_world(i) for i in range(4)])
    np.testing.assert_allclose(tau + (Jfull.T @ f.ravel())[6:], g, atol=1e-9)
    # Without the gravity term it is the paper's eq. (11) exactly.
    np.testing.assert_allclose(feedforward_torques(J, f), -(Jfull.T @ f.ravel())[6:], atol=1e-9)


def test_joint_pd():
    """PD = Kp (q_d - q) + Kd (qd_d - qd)."""
    out = joint_pd(np.ones(12), np.zeros(12), 2 * np.ones(12), np.ones(12), 300.0, 6.0)
    np.testing.assert_allclose(out, 306.0)


def test_saturation_clips_and_counts():
    """Torques beyond the limit are clipped and the cycle is counted; no limits, no change."""
    sat = TorqueSaturation(np.full(12, 150.0))
    tau = np.zeros(12)
    tau[3] = 200.0
    sat.apply(tau)
    sat.apply(np.zeros(12))
    assert tau[3] == 150.0 and sat.fraction == 0.5 and sat.saturated_per_joint[3] == 1
    free = TorqueSaturation(None)
    big = np.full(12, 1e4)
    assert free.apply(big)[0] == 1e4 and free.fraction == 0.0

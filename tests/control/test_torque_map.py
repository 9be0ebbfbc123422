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
    free = TorqueSaturation(None, n_joints=12)
    big = np.full(12, 1e4)
    assert free.apply(big)[0] == 1e4 and free.fraction == 0.0


def test_compiled_maps_match_the_numpy_formulas():
    """Feedforward, PD and saturation kernels equal their NumPy formulas on random inputs."""
    rng = np.random.default_rng(7)
    limit = np.full(12, 150.0)
    sat = TorqueSaturation(limit)
    per_joint = np.zeros(12, dtype=np.int64)
    for _ in range(50):
        J, f, g = rng.normal(size=(4, 3, 3)), rng.normal(0, 300, (4, 3)), rng.normal(0, 20, 12)
        expect = -np.einsum("lji,lj->li", J, f).reshape(-1)
        np.testing.assert_allclose(feedforward_torques(J, f), expect, rtol=0, atol=1e-12)
        np.testing.assert_allclose(feedforward_torques(J, f, g), expect + g, rtol=0, atol=1e-12)
        q, qd, q_d, qd_d, kp, kd = rng.normal(size=(6, 12))
        pd = (q_d - q) * kp + kd * (qd_d - qd)
        np.testing.assert_allclose(joint_pd(q, qd, q_d, qd_d, kp, kd), pd, rtol=0, atol=1e-14)
        tau = rng.normal(0, 120, 12)
        hit = np.abs(tau) > limit
        per_joint += hit
        clipped = np.clip(tau, -limit, limit)
        np.testing.assert_array_equal(sat.apply(tau), clipped)
        np.testing.assert_array_equal(sat.last_saturated, hit)
    np.testing.assert_array_equal(sat.saturated_per_joint, per_joint)

"""The attitude filter: it converges to the truth, recovers a gyro bias, and low-passes noise."""

import numpy as np
import pinocchio as pin

from steepwalk.estimation.attitude import AttitudeFilter

G = 9.81
DT = 0.001


def _acc(R):
    """Specific force at rest, base axes."""
    return R.T @ np.array([0.0, 0.0, G])


def _angle(A, B):
    return float(np.linalg.norm(pin.log3(A.T @ B)))


def test_a_wrong_start_converges_to_the_truth():
    """Started 10 deg off (no bias estimate), a resting robot's comes within 1e-4 rad in 10 s."""
    R_true = pin.exp3(np.array([0.3, -0.2, 0.4]))
    f = AttitudeFilter(R_true @ pin.exp3(np.array([0.17, 0.0, 0.0])), 1.0, 1.0, 0.0, G)
    for _ in range(10000):
        f.update(np.zeros(3), _acc(R_true), R_true, DT)
    assert _angle(f.R_base_to_world, R_true) < 1e-4


def test_gravity_alone_fixes_roll_and_pitch_not_yaw():
    """With k_R = 0 the up direction converges to the accelerometer's; the yaw error stays."""
    R_true = np.eye(3)
    f = AttitudeFilter(pin.exp3(np.array([0.1, -0.1, 0.2])), 0.0, 2.0, 0.0, G)
    for _ in range(10000):
        f.update(np.zeros(3), _acc(R_true), R_true, DT)
    np.testing.assert_allclose(f.R_base_to_world[2], [0, 0, 1], atol=1e-6)
    assert _angle(f.R_base_to_world, R_true) > 0.1


def test_a_constant_gyro_bias_is_recovered():
    """A resting robot whose gyro reads a constant bias: the bias estimate converges to it."""
    bias = np.array([0.01, -0.02, 0.005])
    R_true = pin.exp3(np.array([0.0, 0.5, 0.0]))
    f = AttitudeFilter(R_true, 1.0, 1.0, 1.0, G)  # critically damped: s^2 + 2 s + 1
    for _ in range(15000):
        f.update(bias, _acc(R_true), R_true, DT)
    np.testing.assert_allclose(f.gyro_bias_rad_s, bias, atol=2e-4)
    np.testing.assert_allclose(f.omega_base_in_base_rad_s, 0.0, atol=2e-4)
    assert _angle(f.R_base_to_world, R_true) < 1e-3


def test_orientation_noise_is_low_passed():
    """White orientation noise of 0.5 deg comes out at least 10 times smaller."""
    rng = np.random.default_rng(0)
    sigma = 0.0087
    R_true = np.eye(3)
    f = AttitudeFilter(R_true, 1.0, 1.0, 0.1, G)
    errs = []
    for k in range(5000):
        R_m = R_true @ pin.exp3(rng.normal(0, sigma, 3))
        f.update(rng.normal(0, 0.01, 3), _acc(R_true), R_m, DT)
        if k > 2000:
            errs.append(_angle(f.R_base_to_world, R_true))
    assert np.sqrt(np.mean(np.square(errs))) < sigma * np.sqrt(3) / 10


def test_a_rotating_robot_is_tracked_by_the_gyro():
    """A constant rate about z, with references that agree: the estimate follows the truth."""
    w = np.array([0.0, 0.0, 0.5])
    f = AttitudeFilter(np.eye(3), 1.0, 1.0, 0.1, G)
    for k in range(1, 2001):
        R_true = pin.exp3(w * k * DT)
        f.update(w, _acc(R_true), R_true, DT)
    assert _angle(f.R_base_to_world, R_true) < 1e-6

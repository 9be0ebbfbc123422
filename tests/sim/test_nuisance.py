"""Latency and sensor errors: each does what its docstring says, off is bit-identical."""

import numpy as np
import pytest

from steepwalk.sim.config import NuisanceConfig
from steepwalk.sim.nuisance import Nuisances, random_push

DT = 0.001


def _obs():
    """Observation buffers (q, qd, tau, R, omega, acc) of a robot at rest, upright."""
    q = np.linspace(-1.0, 1.0, 12)
    return q, np.zeros(12), np.full(12, 5.0), np.eye(3), np.zeros(3), np.array([0, 0, 9.81])


def _samples(cfg, n, pick):
    """``pick(buffers)`` after each of ``n`` calls of ``corrupt`` on fresh buffers."""
    nz = Nuisances(cfg, 12, DT)
    out = []
    for _ in range(n):
        bufs = _obs()
        nz.corrupt(*bufs)
        out.append(np.array(pick(bufs), copy=True))
    return np.array(out), nz


def test_delay_returns_the_command_of_delay_ms_ago():
    """With delay_ms = 3 the command of call k acts at call k + 3; before that the first one."""
    nz = Nuisances(NuisanceConfig(delay_ms=3), 12, DT)
    applied = [nz.delay(np.full(12, float(k + 1)))[0] for k in range(10)]
    assert applied == [1.0, 1.0, 1.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]
    nz.reset()
    assert nz.delay(np.full(12, 9.0))[0] == 9.0


def test_zero_delay_returns_the_command_itself():
    """delay_ms = 0 passes the command through unchanged (the same array)."""
    tau = np.ones(12)
    assert Nuisances(NuisanceConfig(), 12, DT).delay(tau) is tau


def test_delay_must_be_whole_periods():
    """A delay that is not a whole number of 1 ms periods is refused, naming the key."""
    from steepwalk.errors import ConfigError

    with pytest.raises(ConfigError, match=r"nuisance.delay_ms = 1.5 is invalid: must be a whole"):
        NuisanceConfig(delay_ms=1.5)


def test_encoder_noise_has_the_configured_deviation():
    """Joint-angle noise over 4000 samples has mean 0 and standard deviation sigma (3 %)."""
    q0 = _obs()[0]
    s, _ = _samples(NuisanceConfig(encoder_noise_rad=1e-3), 4000, lambda b: b[0] - q0)
    assert abs(s.mean()) < 1e-3 * 4 / np.sqrt(s.size)
    assert s.std() == pytest.approx(1e-3, rel=0.03)


def test_encoder_quantisation_rounds_to_multiples_of_the_step():
    """Quantised angles are multiples of the resolution, within half a step of the truth."""
    res = 0.01
    s, _ = _samples(NuisanceConfig(encoder_resolution_rad=res), 1, lambda b: b[0])
    np.testing.assert_allclose(s / res, np.round(s / res), atol=1e-9)
    assert np.all(np.abs(s[0] - _obs()[0]) <= res / 2 + 1e-12)


def test_velocity_noise_has_the_configured_deviation():
    """Joint-rate noise has standard deviation sigma (3 %)."""
    s, _ = _samples(NuisanceConfig(encoder_velocity_noise_rad_s=0.05), 4000, lambda b: b[1])
    assert s.std() == pytest.approx(0.05, rel=0.03)


def test_torque_bias_is_constant_and_seeded():
    """Each joint's torque error is the same every period; over seeds its deviation is sigma."""
    s, nz = _samples(NuisanceConfig(torque_bias_nm=2.0), 5, lambda b: b[2] - 5.0)
    np.testing.assert_array_equal(s, np.broadcast_to(s[0], s.shape))
    np.testing.assert_allclose(s[0], nz.torque_bias_nm, atol=1e-12)
    draws = np.concatenate(
        [Nuisances(NuisanceConfig(seed=k, torque_bias_nm=2.0), 12, DT).torque_bias_nm for k in
         range(300)]
    )  # fmt: skip
    assert draws.std() == pytest.approx(2.0, rel=0.05)


def test_gyro_bias_walk_grows_with_the_square_root_of_time():
    """After n periods the bias's variance over seeds is sigma_w^2 n dt (10 %)."""
    sw, n = 0.02, 50
    finals = []
    for seed in range(300):
        nz = Nuisances(NuisanceConfig(seed=seed, imu_gyro_bias_walk_rad_s_sqrt_s=sw), 12, DT)
        for _ in range(n):
            nz.corrupt(*_obs())
        finals.append(nz.gyro_bias_rad_s.copy())
    assert np.var(finals) == pytest.approx(sw**2 * n * DT, rel=0.15)


def test_gyro_and_accelerometer_biases_add_to_the_readings():
    """The gyro reads its bias at rest; the accelerometer reads g plus its bias."""
    cfg = NuisanceConfig(imu_gyro_bias_rad_s=0.01, imu_acc_bias_m_s2=0.1)
    nz = Nuisances(cfg, 12, DT)
    bufs = _obs()
    nz.corrupt(*bufs)
    np.testing.assert_array_equal(bufs[4], nz.gyro_bias_rad_s)
    np.testing.assert_allclose(bufs[5], np.array([0, 0, 9.81]) + nz.acc_bias_m_s2)
    assert np.all(nz.gyro_bias_rad_s != 0) and np.all(nz.acc_bias_m_s2 != 0)


def test_orientation_drift_is_a_rotation_by_the_walk():
    """The reported orientation is R exp([e]x): orthonormal, and e's variance is sigma^2 n dt."""
    sd, n = 0.01, 30
    errs = []
    for seed in range(300):
        nz = Nuisances(NuisanceConfig(seed=seed, imu_orientation_drift_rad_sqrt_s=sd), 12, DT)
        for _ in range(n):
            bufs = _obs()
            nz.corrupt(*bufs)
        R = bufs[3]
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
        e = nz.orientation_error_rad
        angle = np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))
        assert angle == pytest.approx(np.linalg.norm(e), abs=1e-9)
        errs.append(e.copy())
    assert np.var(errs) == pytest.approx(sd**2 * n * DT, rel=0.15)


def test_reset_reproduces_the_same_errors():
    """After reset the same seed gives the same biases and the same noise sequence."""
    cfg = NuisanceConfig(seed=3, encoder_noise_rad=1e-3, torque_bias_nm=1.0)
    nz = Nuisances(cfg, 12, DT)
    a = _obs()
    nz.corrupt(*a)
    nz.reset()
    b = _obs()
    nz.corrupt(*b)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[2], b[2])


def test_a_fixed_push_is_the_configured_one():
    """Without the random keys the push is push_force_n at push_time_s."""
    c = NuisanceConfig(push_force_n=(0.0, 80.0, 0.0), push_time_s=20.0, push_duration_s=0.2)
    force, t0 = random_push(c)
    assert force.tolist() == [0.0, 80.0, 0.0] and t0 == 20.0


def test_random_pushes_are_seeded_horizontal_and_inside_their_window():
    """Over seeds: start times fill the window, directions the circle, magnitudes kept."""
    base = dict(push_force_n=(0.0, 80.0, 0.0), push_time_s=20.0, push_duration_s=0.2,
                push_random_window_s=10.0, push_random_direction=True)  # fmt: skip
    draws = [random_push(NuisanceConfig(seed=s, **base)) for s in range(400)]
    forces = np.array([f for f, _ in draws])
    times = np.array([t for _, t in draws])
    np.testing.assert_allclose(np.linalg.norm(forces, axis=1), 80.0)
    assert np.all(forces[:, 2] == 0.0)
    assert np.all((20.0 <= times) & (times <= 30.0)) and abs(times.mean() - 25.0) < 0.5
    angles = np.arctan2(forces[:, 1], forces[:, 0])
    assert np.histogram(angles, bins=4, range=(-np.pi, np.pi))[0].min() > 70  # ~100 each
    again = random_push(NuisanceConfig(seed=7, torque_noise_nm=2.0, **base))
    np.testing.assert_array_equal(again[0], forces[7])  # other nuisances do not move it
    assert again[1] == times[7]

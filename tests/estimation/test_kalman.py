"""The linear Kalman filter: its update is the Joseph form, and it converges on a static state."""

import numpy as np
import pytest

from steepwalk.estimation.kalman import LinearKalmanFilter


def _random_spd(rng, n):
    A = rng.normal(size=(n, n))
    return A @ A.T + n * np.eye(n)


def test_update_is_the_joseph_form_and_the_optimal_short_form():
    """x and P after an update equal the textbook equations; Joseph and (I - KH)P agree."""
    rng = np.random.default_rng(0)
    n, m = 5, 3
    x0, P0 = rng.normal(size=n), _random_spd(rng, n)
    H, R, z = rng.normal(size=(m, n)), _random_spd(rng, m), rng.normal(size=m)
    kf = LinearKalmanFilter(x0, P0)
    K = kf.update(H, z, R)
    K_ref = P0 @ H.T @ np.linalg.inv(H @ P0 @ H.T + R)
    np.testing.assert_allclose(K, K_ref, rtol=1e-10)
    np.testing.assert_allclose(kf.x, x0 + K_ref @ (z - H @ x0), rtol=1e-10)
    A = np.eye(n) - K_ref @ H
    np.testing.assert_allclose(kf.P, A @ P0 @ A.T + K_ref @ R @ K_ref.T, rtol=1e-10)
    np.testing.assert_allclose(kf.P, A @ P0, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(kf.P, kf.P.T, atol=0)


def test_predict_propagates_mean_and_covariance():
    """predict gives F x + u and F P F^T + Q."""
    rng = np.random.default_rng(1)
    x0, P0 = rng.normal(size=4), _random_spd(rng, 4)
    F, Q, u = rng.normal(size=(4, 4)), _random_spd(rng, 4), rng.normal(size=4)
    kf = LinearKalmanFilter(x0, P0)
    kf.predict(F, Q, u)
    np.testing.assert_allclose(kf.x, F @ x0 + u)
    np.testing.assert_allclose(kf.P, F @ P0 @ F.T + Q)


def test_static_state_converges_with_the_information_rate():
    """Measuring a constant n times gives the mean, with variance sigma^2 / n (prior flat)."""
    rng = np.random.default_rng(2)
    truth, sigma, n = np.array([1.0, -2.0]), 0.1, 2000
    kf = LinearKalmanFilter(np.zeros(2), np.eye(2) * 1e6)
    H, R = np.eye(2), np.eye(2) * sigma**2
    zs = truth + sigma * rng.normal(size=(n, 2))
    for z in zs:
        kf.predict(np.eye(2), np.zeros((2, 2)))
        kf.update(H, z, R)
    np.testing.assert_allclose(kf.x, zs.mean(axis=0), atol=1e-6)
    np.testing.assert_allclose(np.diag(kf.P), sigma**2 / n, rtol=1e-3)
    assert np.all(np.abs(kf.x - truth) < 4 * sigma / np.sqrt(n))


def test_bad_shapes_are_refused():
    """A covariance of the wrong shape or a non-finite state is a ValueError with its reason."""
    with pytest.raises(ValueError, match="shape"):
        LinearKalmanFilter(np.zeros(3), np.eye(2))
    with pytest.raises(ValueError, match="finite"):
        LinearKalmanFilter(np.array([np.nan]), np.eye(1))

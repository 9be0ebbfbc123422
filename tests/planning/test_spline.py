"""Tests of the quintic spline (steepwalk.planning.spline)."""

from __future__ import annotations

import numpy as np
import pytest

from steepwalk.planning.spline import QuinticSpline, min_jerk


def test_boundary_conditions_exact():
    """Position, velocity and acceleration match the six boundary values."""
    rng = np.random.default_rng(0)
    for _ in range(20):
        T = rng.uniform(0.1, 5.0)
        b = rng.normal(size=(6, 3))
        s = QuinticSpline(T, *b)
        for t, (x, v, a) in ((0.0, b[[0, 2, 4]]), (T, b[[1, 3, 5]])):
            p_t, v_t, a_t = s.evaluate(t)
            np.testing.assert_allclose(p_t, x, atol=1e-10)
            np.testing.assert_allclose(v_t, v, atol=1e-10)
            np.testing.assert_allclose(a_t, a, atol=1e-9)


def test_derivatives_consistent():
    """Velocity and acceleration are the finite-difference derivatives of position."""
    s = QuinticSpline(2.0, 0.3, -1.0, 0.5, 0.2, -1.0, 2.0)
    eps = 1e-6
    for t in np.linspace(0.1, 1.9, 7):
        assert s.velocity(t) == pytest.approx((s.position(t + eps) - s.position(t - eps)) / 2 / eps)
        fd = (s.velocity(t + eps) - s.velocity(t - eps)) / 2 / eps
        assert s.acceleration(t) == pytest.approx(fd, rel=1e-6)


def test_min_jerk_shape():
    """Minimum jerk: midpoint is the average, peak speed 1.875 x mean, at the middle."""
    x0, x1, T = np.array([0.0, 1.0]), np.array([2.0, -1.0]), 4.0
    s = min_jerk(T, x0, x1)
    np.testing.assert_allclose(s.position(T / 2), (x0 + x1) / 2, atol=1e-12)
    np.testing.assert_allclose(s.velocity(T / 2), 1.875 * (x1 - x0) / T, atol=1e-12)
    ts = np.linspace(0, T, 401)
    speeds = [np.linalg.norm(s.velocity(t)) for t in ts]
    assert max(speeds) == pytest.approx(1.875 * np.linalg.norm(x1 - x0) / T)
    np.testing.assert_allclose(s.acceleration(T / 2), 0.0, atol=1e-12)


def test_clamped_outside_interval():
    """Before 0 and after T the spline holds its end states."""
    s = QuinticSpline(1.0, 0.0, 1.0, 0.0, 0.5)
    assert s.evaluate(-1.0) == s.evaluate(0.0)
    assert s.evaluate(3.0) == s.evaluate(1.0)


def test_scalar_in_scalar_out():
    """Scalar boundary values give float results; vectors give arrays."""
    assert isinstance(min_jerk(1.0, 0.0, 1.0).position(0.5), float)
    assert min_jerk(1.0, [0.0, 0.0], [1.0, 1.0]).position(0.5).shape == (2,)


def test_rejects_bad_duration_with_message():
    """A non-positive duration is rejected with a message naming the valid range."""
    with pytest.raises(ValueError, match="must be a finite number > 0"):
        QuinticSpline(0.0, 0.0, 1.0)

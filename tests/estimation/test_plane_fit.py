"""The local plane fit with a prior normal (the terrain beliefs' fit)."""

import math

import numpy as np
import pytest

from steepwalk.estimation.plane_fit import fit_plane


def _plane_points(normal, n, rng, spread=0.3, offset=0.1):
    """``n`` random points of the plane ``normal . p = offset``."""
    normal = np.asarray(normal, float) / np.linalg.norm(normal)
    a = np.cross(normal, [1.0, 0.0, 0.0])
    a /= np.linalg.norm(a)
    b = np.cross(normal, a)
    uv = rng.uniform(-spread, spread, (n, 2))
    return offset * normal + uv[:, :1] * a + uv[:, 1:] * b, normal


def _angle_deg(n1, n2):
    return math.degrees(math.acos(min(1.0, abs(float(n1 @ n2)))))


def test_noise_free_points_give_the_normal_exactly():
    """Without a prior weight, three or more noise-free points give the plane's normal to 1e-9."""
    rng = np.random.default_rng(0)
    for _ in range(20):
        true_n = rng.normal(size=3)
        true_n[2] = abs(true_n[2]) + 0.2
        pts, true_n = _plane_points(true_n, 3 + rng.integers(0, 10), rng)
        prior = true_n + rng.normal(0, 0.2, 3)  # within about 30 deg of the truth
        fit = fit_plane(pts, prior, 0.0)
        assert np.allclose(fit.normal, true_n, atol=1e-9)
        assert fit.normal @ prior > 0  # on the prior's side
        assert fit.normal @ fit.point == pytest.approx(0.1, abs=1e-12)


def test_prior_decides_what_collinear_points_leave_open():
    """Collinear points keep the prior's tilt about their line and take the rest from the points."""
    theta = math.radians(50.0)
    true_n = np.array([0.0, -math.sin(theta), math.cos(theta)])
    prior = np.array([0.0, -math.sin(theta + 0.3), math.cos(theta + 0.3)])  # tilted about x
    line = np.array([[x, 0.45, 0.45 * math.tan(theta)] for x in (0.0, 0.15, 0.3, 0.45)])
    fit = fit_plane(line, prior, 1e-4)
    assert fit.conditioning == pytest.approx(0.0, abs=1e-6)
    assert np.allclose(fit.normal, prior, atol=1e-9)  # the line says nothing about this tilt
    # Points at two heights on the wall (the exploration): the fit follows them.
    up = 0.08 * np.array([0.0, math.cos(theta), math.sin(theta)])
    spread = np.vstack([line, line[::2] + up])
    fit = fit_plane(spread, prior, 1e-4)
    assert fit.conditioning > 0.1
    assert _angle_deg(fit.normal, true_n) < 0.1 * _angle_deg(prior, true_n)


def test_noise_degrades_the_normal_gracefully():
    """With noise sigma the mean error grows about linearly in sigma, near sigma / spread."""
    rng = np.random.default_rng(1)
    true_n = np.array([0.0, -0.766, 0.643])
    errors = []
    for sigma in (0.0005, 0.002, 0.008):
        e = []
        for _ in range(200):
            pts, n = _plane_points(true_n, 12, rng, spread=0.2)
            pts = pts + rng.normal(0, sigma, pts.shape)
            e.append(_angle_deg(fit_plane(pts, n, 1e-4).normal, n))
        errors.append(np.mean(e))
    assert errors[0] < errors[1] < errors[2]
    for sigma, err in zip((0.0005, 0.002, 0.008), errors, strict=True):
        # 12 points spread uniformly over +-0.2 m (RMS 0.115 m): about sigma / (0.115 sqrt 12)
        assert err < 3.0 * math.degrees(sigma / (0.115 * math.sqrt(12)))


def test_needs_a_point():
    """No point of positive weight is an error, not a silent prior."""
    with pytest.raises(ValueError, match="at least one point"):
        fit_plane(np.zeros((0, 3)), [0, 0, 1], 1e-4)

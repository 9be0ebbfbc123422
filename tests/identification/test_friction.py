"""Friction estimation: cone ratio, slip detection, mu just before the slip."""

import numpy as np
import pytest

from steepwalk.identification.friction import (
    detect_slip,
    friction_from_forces,
    tangential_ratio,
)


def _push_until_slip(mu, fn, rate_n_per_sample, n_samples, normal=(0.0, 0.0, 1.0)):
    """Synthetic push: tangential forces grow until the lightest foot hits the cone, then slide.

    Returns forces (T, 4, 3), foot positions (T, 4, 3), the true first slip sample and foot.
    """
    n = np.asarray(normal, dtype=float)
    n /= np.linalg.norm(n)
    t1 = np.cross(n, [1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.cross(n, [0.0, 1.0, 0.0])
    t1 /= np.linalg.norm(t1)
    fn = np.asarray(fn, dtype=float)
    s = rate_n_per_sample * np.arange(n_samples)
    ft = np.minimum(s[:, None], mu * fn[None, :])  # Coulomb: saturates on the cone
    f = fn[None, :, None] * n + ft[..., None] * t1
    sliding = s[:, None] > mu * fn[None, :]
    v = np.where(sliding, 1e-3, 0.0)  # 1 mm per sample once sliding
    p = np.cumsum(v, axis=0)[..., None] * t1
    first = np.argwhere(sliding)[0]
    return f, p, int(first[0]), int(first[1])


def test_ratio_on_a_tilted_normal():
    """|f_t|/f_n is computed in the frame of the given normal, not of world z."""
    n = np.array([0.0, -np.sin(0.87), np.cos(0.87)])
    t = np.array([1.0, 0.0, 0.0])
    f = (200.0 * n + 60.0 * t)[None, None, :]
    np.testing.assert_allclose(tangential_ratio(f, n), [[0.3]])


def test_no_normal_force_is_infinite_ratio():
    """A foot in the air (or pulling) has an infinite ratio, never a small one."""
    f = np.array([[[1.0, 0.0, 0.0], [0.0, 0.0, -5.0]]])
    assert np.isinf(tangential_ratio(f, [0, 0, 1.0])).all()


def test_mu_is_recovered_just_before_the_slip():
    """On a synthetic push the estimate equals the true mu, found at the true slip."""
    for mu in (0.4, 0.6, 1.0):
        f, p, k, foot = _push_until_slip(mu, [250, 180, 260, 200], 0.5, 800)
        ev = detect_slip(p, threshold_m=0.002)
        assert ev is not None and ev.foot == foot == 1  # the lightest foot slips first
        assert k <= ev.index <= k + 3
        est = friction_from_forces(f, [0, 0, 1.0], ev.index, ev.foot)
        assert est == pytest.approx(mu, rel=1e-9)


def test_mu_on_a_wall_and_with_noise():
    """On a 50 deg wall with 2 N force noise the estimate stays within 0.02 of mu."""
    rng = np.random.default_rng(0)
    n = (0.0, -np.sin(0.87), np.cos(0.87))
    f, p, _, _ = _push_until_slip(0.7, [250, 180, 260, 200], 0.5, 800, normal=n)
    f = f + rng.normal(0.0, 2.0, f.shape)
    ev = detect_slip(p)
    assert abs(friction_from_forces(f, n, ev.index) - 0.7) < 0.02


def test_common_drift_is_not_a_slip():
    """All feet drifting together (an odometry drift) is not a slip; one foot moving is."""
    T = 100
    p = np.zeros((T, 4, 3))
    p[:, :, 0] = np.linspace(0.0, 0.05, T)[:, None]
    assert detect_slip(p) is None
    p[60:, 2, 1] += 0.003
    ev = detect_slip(p)
    assert (ev.index, ev.foot) == (60, 2)


def test_slip_at_the_first_sample_is_refused():
    """There is no 'just before' a slip at sample 0: the error says what is needed."""
    with pytest.raises(ValueError, match="before the slip"):
        friction_from_forces(np.ones((3, 4, 3)), [0, 0, 1.0], 0)

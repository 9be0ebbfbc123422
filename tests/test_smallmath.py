"""The closed-form helpers agree with NumPy."""

import numpy as np

from steepwalk.smallmath import congruence, cross


def test_cross_matches_numpy_with_broadcasting():
    """cross(a, b) equals np.cross for vectors and batches."""
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=3), rng.normal(size=(5, 3))
    np.testing.assert_allclose(cross(a, b), np.cross(a, b), atol=1e-14)
    np.testing.assert_allclose(cross(b, a), np.cross(b, a), atol=1e-14)
    np.testing.assert_allclose(cross(a, a[::-1]), np.cross(a, a[::-1]), atol=1e-14)


def test_congruence_matches_numpy():
    """congruence(R, M) equals R @ M @ R.T (into out or a new array)."""
    rng = np.random.default_rng(1)
    for _ in range(20):
        R, M = rng.normal(size=(3, 3)), rng.normal(size=(3, 3))
        np.testing.assert_allclose(congruence(R, M), R @ M @ R.T, rtol=0, atol=1e-13)
        out = np.empty((3, 3))
        assert congruence(R, M, out) is out

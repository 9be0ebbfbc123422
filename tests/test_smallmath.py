"""The closed-form helpers agree with NumPy."""

import numpy as np

from steepwalk.smallmath import cross, solve3


def test_cross_matches_numpy_with_broadcasting():
    """cross(a, b) equals np.cross for vectors and batches."""
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=3), rng.normal(size=(5, 3))
    np.testing.assert_allclose(cross(a, b), np.cross(a, b), atol=1e-14)
    np.testing.assert_allclose(cross(b, a), np.cross(b, a), atol=1e-14)
    np.testing.assert_allclose(cross(a, a[::-1]), np.cross(a, a[::-1]), atol=1e-14)


def test_solve3_matches_numpy():
    """solve3 solves a batch of 3x3 systems like np.linalg.solve."""
    rng = np.random.default_rng(1)
    M = rng.normal(size=(4, 3, 3)) + 3 * np.eye(3)
    y = rng.normal(size=(4, 3))
    np.testing.assert_allclose(solve3(M, y), np.linalg.solve(M, y[..., None])[..., 0], atol=1e-12)

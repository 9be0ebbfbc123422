"""The closed-form helpers agree with NumPy."""

import numpy as np

from steepwalk.smallmath import cross


def test_cross_matches_numpy_with_broadcasting():
    """cross(a, b) equals np.cross for vectors and batches."""
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=3), rng.normal(size=(5, 3))
    np.testing.assert_allclose(cross(a, b), np.cross(a, b), atol=1e-14)
    np.testing.assert_allclose(cross(b, a), np.cross(b, a), atol=1e-14)
    np.testing.assert_allclose(cross(a, a[::-1]), np.cross(a, a[::-1]), atol=1e-14)

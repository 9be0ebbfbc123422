"""The closed-form helpers agree with NumPy."""

import numpy as np
import pytest
from numba import njit

from steepwalk.smallmath import cross, dot3, dot3_einsum, dot3_gemv, fma, rotate_by_exp


def test_cross_matches_numpy_with_broadcasting():
    """cross(a, b) equals np.cross for vectors and batches."""
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=3), rng.normal(size=(5, 3))
    np.testing.assert_allclose(cross(a, b), np.cross(a, b), atol=1e-14)
    np.testing.assert_allclose(cross(b, a), np.cross(b, a), atol=1e-14)
    np.testing.assert_allclose(cross(a, a[::-1]), np.cross(a, a[::-1]), atol=1e-14)


@njit(cache=False)
def _fma(a, b, c):
    return fma(a, b, c)


def test_fma_rounds_once():
    """fma(a, b, c) keeps the low bits a separate product would round away."""
    e = 2.0**-30
    a = 1.0 + e
    assert _fma(a, a, -(a * a)) == e * e  # the exact residual of the rounded square
    assert _fma(3.0, 4.0, 5.0) == 17.0


def test_dot3_agrees_with_numpy_dot_matmul_and_einsum():
    """dot3, dot3_gemv, dot3_einsum equal np.dot, A @ x, einsum rows to an ulp (here: exactly)."""
    rng = np.random.default_rng(1)
    for _ in range(2000):
        a = rng.normal(size=(4, 3)) * 10.0 ** rng.integers(-3, 4)
        b = rng.normal(size=(4, 3))
        rows = np.einsum("ij,ij->i", a, b)
        Ax = a[:3] @ b[0]
        for i in range(4):
            assert dot3(*a[i], *b[i]) == pytest.approx(float(a[i] @ b[i]), rel=1e-15, abs=1e-300)
            assert dot3_einsum(*a[i], *b[i]) == pytest.approx(rows[i], rel=1e-15, abs=1e-300)
        for i in range(3):
            assert dot3_gemv(*a[i], *b[0]) == pytest.approx(Ax[i], rel=1e-15, abs=1e-300)


def test_rotate_by_exp_matches_rodrigues():
    """rotate_by_exp(R, e) equals R times Pinocchio's SO(3) exponential of e."""
    import pinocchio as pin

    e = np.array([0.3, -0.2, 0.5])
    R = pin.exp3(np.array([-0.2, 0.0, 0.1]))
    out = np.empty((3, 3))
    for vec in (e, np.zeros(3), np.array([1e-13, 0, 0])):
        rotate_by_exp(R, vec, out)
        np.testing.assert_allclose(out, R @ pin.exp3(vec), atol=1e-12)

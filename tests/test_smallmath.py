"""The closed-form helpers agree with NumPy."""

import numpy as np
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


def test_dot3_variants_are_within_the_dot_products_error_bound():
    """dot3, dot3_gemv, dot3_einsum: within 3 eps sum|a_i b_i| of the exact a . b, as NumPy is.

    Each is a rounding order of NumPy's (``np.dot`` and ``@`` with fused multiply-adds, a row of
    a matrix product, ``einsum``'s rows); which one NumPy takes depends on the machine's kernels
    (on some hosts ``np.dot`` is not fused), so the test holds each to the forward error bound
    of a 3-term dot product against the exact value (rational arithmetic), with cancellation
    (operands over 7 decades), not to bit equality with this machine's NumPy.
    """
    from fractions import Fraction

    rng = np.random.default_rng(1)
    eps = np.finfo(float).eps
    for _ in range(2000):
        a = rng.normal(size=(4, 3)) * 10.0 ** rng.integers(-3, 4)
        b = rng.normal(size=(4, 3))
        rows = np.einsum("ij,ij->i", a, b)
        for i in range(4):
            exact = float(sum(Fraction(x) * Fraction(y) for x, y in zip(a[i], b[i], strict=True)))
            bound = 3.0 * eps * float(np.abs(a[i] * b[i]).sum()) + 1e-300
            for value in (
                dot3(*a[i], *b[i]),
                dot3_gemv(*a[i], *b[i]),
                dot3_einsum(*a[i], *b[i]),
                float(a[i] @ b[i]),
                float(rows[i]),
            ):
                assert abs(value - exact) <= bound


def test_rotate_by_exp_matches_rodrigues():
    """rotate_by_exp(R, e) equals R times Pinocchio's SO(3) exponential of e."""
    import pinocchio as pin

    e = np.array([0.3, -0.2, 0.5])
    R = pin.exp3(np.array([-0.2, 0.0, 0.1]))
    out = np.empty((3, 3))
    for vec in (e, np.zeros(3), np.array([1e-13, 0, 0])):
        rotate_by_exp(R, vec, out)
        np.testing.assert_allclose(out, R @ pin.exp3(vec), atol=1e-12)

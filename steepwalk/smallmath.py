"""Small dense linear algebra for the control loop, without NumPy's per-call overhead.

``np.cross`` on 3-vectors spends most of its time in argument handling (about 37 us per call
here, against 13 us for this closed form); the loop calls it several times per 1 ms cycle. (A
closed-form batched 3x3 solve was tried too and lost to ``np.linalg.solve``, 54 vs 13 us.)
Each function is tested against its NumPy counterpart.

For compiled kernels (numba), :func:`fma`, :func:`dot3`, :func:`dot3_gemv` and
:func:`dot3_einsum` are the 3-vector dot products of the bookkeeping kernels (the backend's
sensors and ground truth, the run metrics), rounded as the NumPy calls they replaced round them
here, so that a run's summary and log stayed bit-identical when they moved into kernels:
``np.dot``, a vector times a matrix and a matrix times a transposed one (OpenBLAS, on this
machine's AVX-512 kernels) accumulate fused multiply-adds in index order; a C-ordered matrix
times a vector (OpenBLAS's ``gemv_n``) starts from the middle product; ``np.einsum``'s row sum
adds the first and last products before the middle one. On another CPU NumPy may round
differently (on the host of 2026-12-24 ``np.dot`` rounded a cancelling sum 4e-14 apart from
this order); each formula is tested within the 3-term dot product's forward error bound of
the exact value, as NumPy's result is.
"""

from __future__ import annotations

import math

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic


def cross(a: np.ndarray, b: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """Cross product ``a x b`` of 3-vectors, broadcasting over leading axes (like np.cross)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    if out is None:
        sa, sb = a.shape, b.shape
        if sa == sb or len(sb) == 1:
            shape = sa
        elif len(sa) == 1:
            shape = sb
        else:
            shape = np.broadcast_shapes(sa, sb)
        out = np.empty(shape)
    out[..., 0] = a1 * b2 - a2 * b1
    out[..., 1] = a2 * b0 - a0 * b2
    out[..., 2] = a0 * b1 - a1 * b0
    return out


@intrinsic
def fma(typingctx, a, b, c):
    """``a * b + c`` rounded once (LLVM's ``llvm.fma.f64``; one instruction with FMA3).

    Only callable from compiled (numba) code; the arguments are float64.
    """
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        f64 = ir.DoubleType()
        fn = builder.module.declare_intrinsic("llvm.fma", [f64], ir.FunctionType(f64, [f64] * 3))
        return builder.call(fn, args)

    return sig, codegen


@njit(cache=True)
def dot3(a0: float, a1: float, a2: float, b0: float, b1: float, b2: float) -> float:
    """``a . b`` of 3-vectors as ``np.dot`` and ``@`` round it: fused multiply-adds in order."""
    return fma(a2, b2, fma(a1, b1, fma(a0, b0, 0.0)))


@njit(cache=True)
def dot3_gemv(a0: float, a1: float, a2: float, b0: float, b1: float, b2: float) -> float:
    """``a . b`` as one row of ``A @ b`` rounds it, ``A`` a C-ordered (3, 3) matrix."""
    return fma(a2, b2, fma(a0, b0, a1 * b1))


@njit(cache=True)
def dot3_einsum(a0: float, a1: float, a2: float, b0: float, b1: float, b2: float) -> float:
    """``a . b`` of 3-vectors as ``np.einsum("ij,ij->i", ...)`` rounds one row of it."""
    return (a0 * b0 + a2 * b2) + a1 * b1


@njit(cache=True)
def rotate_by_exp(R: np.ndarray, e: np.ndarray, out: np.ndarray) -> None:
    """``out = R exp([e]x)`` (Rodrigues' formula), for a rotation vector ``e`` (3,), rad."""
    th = math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
    if th < 1e-12:
        a, b = 1.0, 0.5
    else:
        a, b = math.sin(th) / th, (1.0 - math.cos(th)) / (th * th)
    x, y, z = e[0], e[1], e[2]
    # exp = I + a K + b K^2, K = [e]x
    E00, E01, E02 = 1.0 - b * (y * y + z * z), -a * z + b * x * y, a * y + b * x * z
    E10, E11, E12 = a * z + b * x * y, 1.0 - b * (x * x + z * z), -a * x + b * y * z
    E20, E21, E22 = -a * y + b * x * z, a * x + b * y * z, 1.0 - b * (x * x + y * y)
    for r in range(3):
        r0, r1, r2 = R[r, 0], R[r, 1], R[r, 2]
        out[r, 0] = r0 * E00 + r1 * E10 + r2 * E20
        out[r, 1] = r0 * E01 + r1 * E11 + r2 * E21
        out[r, 2] = r0 * E02 + r1 * E12 + r2 * E22

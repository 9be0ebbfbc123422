"""Small dense linear algebra for the control loop, without NumPy's per-call overhead.

``np.cross`` and ``np.linalg.solve`` on 3-vectors and 3x3 matrices spend most of their time in
argument handling (tens of microseconds per call in a 1 kHz loop); these closed forms do the
same arithmetic directly. Each function is tested against its NumPy counterpart.
"""

from __future__ import annotations

import numpy as np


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


def solve3(M: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Solve ``M x = y`` for a batch of 3x3 systems: M (n, 3, 3), y (n, 3) -> x (n, 3).

    Cramer's rule through the adjugate; singular systems give inf/nan, as a caller of a
    near-singular Jacobian must expect.
    """
    c0 = cross(M[:, :, 1], M[:, :, 2])
    c1 = cross(M[:, :, 2], M[:, :, 0])
    c2 = cross(M[:, :, 0], M[:, :, 1])
    det = np.einsum("ij,ij->i", M[:, :, 0], c0)
    x = np.empty_like(y, dtype=float)
    x[:, 0] = np.einsum("ij,ij->i", c0, y)
    x[:, 1] = np.einsum("ij,ij->i", c1, y)
    x[:, 2] = np.einsum("ij,ij->i", c2, y)
    x /= det[:, None]
    return x

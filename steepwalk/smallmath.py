"""Small dense linear algebra for the control loop, without NumPy's per-call overhead.

``np.cross`` on 3-vectors spends most of its time in argument handling (about 37 us per call
here, against 13 us for this closed form); the loop calls it several times per 1 ms cycle. (A
closed-form batched 3x3 solve was tried too and lost to ``np.linalg.solve``, 54 vs 13 us.)
Each function is tested against its NumPy counterpart.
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

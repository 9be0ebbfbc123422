"""The friction pyramid of eq. (10): the one place in steepwalk where it is built.

Per contact ``i`` with unit normal ``n`` (world frame, pointing out of the terrain, into the robot)
and friction coefficient ``mu``, the ground reaction force ``f`` (world frame, N, force of the
ground on the robot) must satisfy the five rows of eq. (10)::

    (-mu n + t1) . f <= 0        i.e.  f.t1 <=  mu f.n
    (-mu n + t2) . f <= 0        i.e.  f.t2 <=  mu f.n
    ( mu n + t2) . f >= 0        i.e.  f.t2 >= -mu f.n
    ( mu n + t1) . f >= 0        i.e.  f.t1 >= -mu f.n
    f_min <= n . f <= f_max

so ``|f.t1| <= mu f_n`` and ``|f.t2| <= mu f_n``: a square pyramid whose faces are the four planes
``|f.t_k| = mu f_n``. A force on a face (and on the axis of the other tangent) has
``|f_t| / f_n = mu``: the faces touch the cone of half-angle ``atan(mu)``, the pyramid is inscribed
in it; its edges (``|f.t1| = |f.t2| = mu f_n``) have ``|f_t| / f_n = sqrt(2) mu`` and stick out of
the cone. (READING.md calls this "inscribed"; strictly the pyramid circumscribes the cone, which
touches each face: a controller that wants a cone-safe pyramid passes ``mu / sqrt(2)``.)

The tangents must be unit vectors orthonormal with ``n``: un-normalised tangents silently change
``mu``. They are chosen deterministically so that the same normal always gives the same pyramid:
``t1`` is world x projected on the contact plane and normalised (world y where ``n`` is parallel to
x), ``t2 = n x t1``, so ``[t1 t2 n]`` is a right-handed rotation matrix (the ``T_i`` of eq. 18).

Everything is vectorised over contacts; the ``out=`` forms write into preallocated buffers so the
controller's QP can rebuild its constraints every cycle without allocating.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ROWS_PER_CONTACT = 5
"""Rows of eq. (10) per contact: four pyramid faces and the normal-force bounds."""

_PARALLEL_TOL = 1e-6
"""Below this norm of x projected on the contact plane, n is taken to be parallel to x."""


@dataclass(frozen=True)
class PyramidConstraint:
    """Two-sided linear constraint ``lower <= C f <= upper`` of eq. (9)-(10).

    Attributes:
        C: (5c, 3c) block-diagonal constraint matrix, rows of eq. (10) per contact.
        lower: (5c,) lower bounds, N (``-inf`` where there is none).
        upper: (5c,) upper bounds, N (``+inf`` where there is none).
    """

    C: np.ndarray
    lower: np.ndarray
    upper: np.ndarray


def contact_tangents(
    normals: np.ndarray, out_t1: np.ndarray | None = None, out_t2: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Unit tangents of each contact plane, orthonormal with its normal.

    Args:
        normals: (c, 3) unit contact normals, world frame.
        out_t1: optional (c, 3) buffer for ``t1``.
        out_t2: optional (c, 3) buffer for ``t2``.

    Returns:
        ``(t1, t2)``, each (c, 3), world frame: ``t1`` is world x projected on the contact plane
        and normalised (world y projected, where ``n`` is parallel to x); ``t2 = n x t1``.
    """
    n = np.asarray(normals, dtype=float)
    t1 = np.empty_like(n) if out_t1 is None else out_t1
    t2 = np.empty_like(n) if out_t2 is None else out_t2
    # t1 = e_x - (n . e_x) n, written without temporaries of e_x.
    np.multiply(n, -n[:, 0:1], out=t1)
    t1[:, 0] += 1.0
    norm = np.sqrt(np.einsum("ij,ij->i", t1, t1))
    parallel = norm < _PARALLEL_TOL
    if parallel.any():
        # n is (anti)parallel to x: use e_y - (n . e_y) n instead.
        np_ = n[parallel]
        alt = -np_ * np_[:, 1:2]
        alt[:, 1] += 1.0
        t1[parallel] = alt
        norm[parallel] = np.sqrt(np.einsum("ij,ij->i", alt, alt))
    t1 /= norm[:, None]
    cross_rows(n, t1, out=t2)
    return t1, t2


def cross_rows(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> np.ndarray:
    """Row-wise cross product ``a x b`` of two (c, 3) arrays into ``out`` (no temporaries of c x 3).

    ``np.cross`` allocates and is slow on small arrays; this writes the three components.
    """
    a0, a1, a2 = a[:, 0], a[:, 1], a[:, 2]
    b0, b1, b2 = b[:, 0], b[:, 1], b[:, 2]
    np.multiply(a1, b2, out=out[:, 0])
    out[:, 0] -= a2 * b1
    np.multiply(a2, b0, out=out[:, 1])
    out[:, 1] -= a0 * b2
    np.multiply(a0, b1, out=out[:, 2])
    out[:, 2] -= a1 * b0
    return out


def pyramid_rows(
    normals: np.ndarray,
    mu: np.ndarray | float,
    t1: np.ndarray | None = None,
    t2: np.ndarray | None = None,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """The five rows of eq. (10) for every contact.

    Args:
        normals: (c, 3) unit contact normals, world frame.
        mu: friction coefficients, scalar or (c,), > 0.
        t1: optional (c, 3) first tangents; default from :func:`contact_tangents`.
        t2: optional (c, 3) second tangents; default from :func:`contact_tangents`.
        out: optional (c, 5, 3) buffer (may be a strided view into a larger matrix).

    Returns:
        (c, 5, 3) rows, world frame, in the order ``-mu n + t1``, ``-mu n + t2``, ``mu n + t2``,
        ``mu n + t1``, ``n``; see :func:`pyramid_bounds` for the matching bounds.
    """
    n = np.asarray(normals, dtype=float)
    if t1 is None or t2 is None:
        t1, t2 = contact_tangents(n)
    rows = np.empty((n.shape[0], ROWS_PER_CONTACT, 3)) if out is None else out
    mu_n = n * np.reshape(mu, (-1, 1))
    np.subtract(t1, mu_n, out=rows[:, 0])
    np.subtract(t2, mu_n, out=rows[:, 1])
    np.add(t2, mu_n, out=rows[:, 2])
    np.add(t1, mu_n, out=rows[:, 3])
    rows[:, 4] = n
    return rows


def pyramid_bounds(
    f_min: np.ndarray | float,
    f_max: np.ndarray | float,
    c: int,
    out_lower: np.ndarray | None = None,
    out_upper: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds of the rows of :func:`pyramid_rows`, eq. (10).

    Args:
        f_min: lower bound on each normal force, N, scalar or (c,).
        f_max: upper bound on each normal force, N, scalar or (c,).
        c: number of contacts.
        out_lower: optional (5c,) buffer for the lower bounds.
        out_upper: optional (5c,) buffer for the upper bounds.

    Returns:
        ``(lower, upper)``, each (5c,), N: ``(-inf, 0]`` for the first two rows, ``[0, inf)`` for
        the next two, ``[f_min, f_max]`` for the normal row of each contact.
    """
    lower = np.empty(ROWS_PER_CONTACT * c) if out_lower is None else out_lower
    upper = np.empty(ROWS_PER_CONTACT * c) if out_upper is None else out_upper
    lo = lower.reshape(c, ROWS_PER_CONTACT)
    up = upper.reshape(c, ROWS_PER_CONTACT)
    lo[:, :2] = -np.inf
    lo[:, 2:4] = 0.0
    lo[:, 4] = f_min
    up[:, :2] = 0.0
    up[:, 2:4] = np.inf
    up[:, 4] = f_max
    return lower, upper


def block_diagonal_view(matrix: np.ndarray, c: int, rows: int, cols: int) -> np.ndarray:
    """Writable (c, rows, cols) view of the diagonal blocks of a (c rows, c cols) matrix.

    Writing into the view writes the blocks of ``matrix`` in place (no copy), which is how the
    QP writes per-contact rows straight into its constraint matrix.
    """
    if matrix.shape != (c * rows, c * cols) or not matrix.flags.c_contiguous:
        raise ValueError(
            f"matrix must be C-contiguous of shape {(c * rows, c * cols)}, got {matrix.shape}"
        )
    s_row, s_col = matrix.strides
    return np.lib.stride_tricks.as_strided(
        matrix,
        shape=(c, rows, cols),
        strides=(rows * s_row + cols * s_col, s_row, s_col),
        writeable=True,
    )


def friction_pyramid(
    normals: np.ndarray,
    mu: np.ndarray | float,
    f_min: np.ndarray | float,
    f_max: np.ndarray | float,
) -> PyramidConstraint:
    """Block-diagonal constraint ``lower <= C f <= upper`` of eq. (9)-(10) for c contacts.

    Args:
        normals: (c, 3) unit contact normals, world frame.
        mu: friction coefficients, scalar or (c,), > 0.
        f_min: lower bounds on the normal forces, N, scalar or (c,).
        f_max: upper bounds on the normal forces, N, scalar or (c,).

    Returns:
        The :class:`PyramidConstraint` on the stacked forces ``f = (f_1, ..., f_c)`` (3c,), world
        frame, N.
    """
    n = np.asarray(normals, dtype=float)
    c = n.shape[0]
    C = np.zeros((ROWS_PER_CONTACT * c, 3 * c))
    pyramid_rows(n, mu, out=block_diagonal_view(C, c, ROWS_PER_CONTACT, 3))
    lower, upper = pyramid_bounds(f_min, f_max, c)
    return PyramidConstraint(C=C, lower=lower, upper=upper)


def pyramid_violation(
    forces: np.ndarray,
    normals: np.ndarray,
    mu: np.ndarray | float,
    f_min: np.ndarray | float,
    f_max: np.ndarray | float,
) -> np.ndarray:
    """Largest violation of eq. (10) per contact, N (0 or less means inside).

    Args:
        forces: (c, 3) forces, world frame, N.
        normals: (c, 3) unit normals, world frame.
        mu: scalar or (c,).
        f_min: lower normal-force bounds, N, scalar or (c,).
        f_max: upper normal-force bounds, N, scalar or (c,).

    Returns:
        (c,) maximum over the five rows of ``row . f - upper`` and ``lower - row . f``.
    """
    f = np.asarray(forces, dtype=float)
    c = f.shape[0]
    rows = pyramid_rows(normals, mu)
    lower, upper = pyramid_bounds(f_min, f_max, c)
    values = np.einsum("ikj,ij->ik", rows, f)
    lo = lower.reshape(c, ROWS_PER_CONTACT)
    up = upper.reshape(c, ROWS_PER_CONTACT)
    with np.errstate(invalid="ignore"):
        viol = np.maximum(values - up, lo - values)
    return viol.max(axis=1)


__all__ = [
    "ROWS_PER_CONTACT",
    "PyramidConstraint",
    "block_diagonal_view",
    "contact_tangents",
    "cross_rows",
    "friction_pyramid",
    "pyramid_bounds",
    "pyramid_rows",
    "pyramid_violation",
]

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
``|f_t| / f_n = mu``: the faces touch the cone of half-angle ``atan(mu)`` (the pyramid
circumscribes the cone); its edges (``|f.t1| = |f.t2| = mu f_n``) have ``|f_t| / f_n = sqrt(2) mu``
and stick out of the cone.

Finer pyramids (``facets=N``, ``N >= 3``): the unit tangent directions
``d_k = cos(phi_k) t1 + sin(phi_k) t2``, ``phi_k = 2 pi k / N``, give the ``N`` face rows
``(d_k - mu_face n) . f <= 0`` (i.e. ``d_k . f <= mu_face n . f``) followed by the normal row
``f_min <= n . f <= f_max``, ``N + 1`` rows per contact. ``N = 4`` is eq. (10) verbatim (the
same five rows in the same order: the faces ``k = 3, 2`` are written as eq. (10)'s
``(mu n + t2) . f >= 0`` and ``(mu n + t1) . f >= 0``). What each choice guarantees, with
``f_n = n . f``:

* ``inscribed=False`` (default, the paper's convention): ``mu_face = mu``, the faces touch the cone.
  Every force inside the cone is allowed, but the edges allow
  ``|f_t| / f_n = mu / cos(pi / N)`` (``sqrt(2) mu`` for eq. 10, ``1.082 mu`` for N = 8,
  ``1.020 mu`` for N = 16).
* ``inscribed=True``: ``mu_face = mu cos(pi / N)``, the edges lie on the cone, so every allowed
  force has ``|f_t| <= mu f_n``; forces with ``|f_t| <= mu cos(pi / N) f_n`` in any direction are
  allowed (``mu / sqrt 2`` for N = 4, ``0.924 mu`` for N = 8, ``0.981 mu`` for N = 16).

The tangents must be unit vectors orthonormal with ``n``: un-normalised tangents silently change
``mu``. They are chosen deterministically so that the same normal always gives the same pyramid:
``t1`` is world x projected on the contact plane and normalised (world y where ``n`` is parallel to
x), ``t2 = n x t1``, so ``[t1 t2 n]`` is a right-handed rotation matrix (the ``T_i`` of eq. 18).

Everything is vectorised over contacts; the ``out=`` forms write into preallocated buffers so the
controller's QP can rebuild its constraints every cycle without allocating.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

ROWS_PER_CONTACT = 5
"""Rows of eq. (10) per contact: four pyramid faces and the normal-force bounds (``facets=4``)."""

DEFAULT_FACETS = 4
"""Faces of eq. (10)'s square pyramid."""

_PARALLEL_TOL = 1e-6
"""Below this norm of x projected on the contact plane, n is taken to be parallel to x."""


def check_facets(facets: object) -> int:
    """``facets`` as an int, or ValueError: it must be an integer >= 3 (``bool`` is not one)."""
    if isinstance(facets, bool) or not isinstance(facets, int | np.integer) or facets < 3:
        raise ValueError(f"facets must be an integer >= 3 (4 is eq. 10's pyramid), got {facets!r}")
    return int(facets)


def rows_per_contact(facets: int = DEFAULT_FACETS) -> int:
    """Rows per contact of an ``facets``-faced pyramid: the faces and the normal-force row."""
    return check_facets(facets) + 1


def face_mu(mu: Any, facets: int = DEFAULT_FACETS, inscribed: bool = False) -> Any:
    """The ``mu_face`` of the face rows: ``mu``, or ``mu cos(pi / N)`` when ``inscribed``.

    Inscribed with ``N = 4`` is computed as ``mu / sqrt(2)``. Scalars stay scalars.
    """
    if not inscribed:
        return mu
    if not isinstance(mu, float | int):
        mu = np.asarray(mu, dtype=float)
    return mu / math.sqrt(2.0) if facets == 4 else mu * math.cos(math.pi / facets)


@lru_cache(maxsize=64)
def facet_directions(facets: int) -> tuple[np.ndarray, np.ndarray]:
    """``(cos phi_k, sin phi_k)``, ``phi_k = 2 pi k / N``, (N,) each, read-only (cached per N).

    Exact 0 and +-1 at the multiples of pi / 2, so ``d_0 = t1`` exactly.
    """
    k = np.arange(facets)
    cos, sin = np.cos(2 * np.pi * k / facets), np.sin(2 * np.pi * k / facets)
    quarter = (4 * k) % facets == 0  # phi_k a multiple of pi / 2
    q = (4 * k[quarter]) // facets
    cos[quarter] = np.array([1.0, 0.0, -1.0, 0.0])[q]
    sin[quarter] = np.array([0.0, 1.0, 0.0, -1.0])[q]
    cos.flags.writeable = sin.flags.writeable = False
    return cos, sin


@dataclass(frozen=True)
class PyramidConstraint:
    """Two-sided linear constraint ``lower <= C f <= upper`` of eq. (9)-(10).

    With ``r = facets + 1`` rows per contact (5 for eq. 10):

    Attributes:
        C: (r c, 3c) block-diagonal constraint matrix, the pyramid rows per contact.
        lower: (r c,) lower bounds, N (``-inf`` where there is none).
        upper: (r c,) upper bounds, N (``+inf`` where there is none).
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
    *,
    facets: int = DEFAULT_FACETS,
    inscribed: bool = False,
) -> np.ndarray:
    """The pyramid rows (eq. 10 for ``facets=4``) for every contact.

    Args:
        normals: (c, 3) unit contact normals, world frame.
        mu: friction coefficients, scalar or (c,), > 0.
        t1: optional (c, 3) first tangents; default from :func:`contact_tangents`.
        t2: optional (c, 3) second tangents; default from :func:`contact_tangents`.
        out: optional (c, facets + 1, 3) buffer (may be a strided view into a larger matrix).
        facets: number of faces ``N >= 3``; 4 is eq. (10).
        inscribed: faces at ``mu cos(pi / N)`` (edges on the cone: ``|f_t| <= mu f_n``) instead
            of ``mu`` (faces on the cone, the paper's convention); see the module docstring.

    Returns:
        (c, N + 1, 3) rows, world frame. For ``N = 4``: ``-mu n + t1``, ``-mu n + t2``,
        ``mu n + t2``, ``mu n + t1``, ``n`` (eq. 10, ``mu`` replaced by ``mu_face``); otherwise
        ``d_k - mu_face n`` for ``k = 0 .. N - 1``, then ``n``. See :func:`pyramid_bounds` for the
        matching bounds.
    """
    facets = check_facets(facets)
    n = np.asarray(normals, dtype=float)
    if t1 is None or t2 is None:
        t1, t2 = contact_tangents(n)
    rows = np.empty((n.shape[0], facets + 1, 3)) if out is None else out
    mu_n = n * np.reshape(face_mu(mu, facets, inscribed), (-1, 1))
    if facets == 4:
        np.subtract(t1, mu_n, out=rows[:, 0])
        np.subtract(t2, mu_n, out=rows[:, 1])
        np.add(t2, mu_n, out=rows[:, 2])
        np.add(t1, mu_n, out=rows[:, 3])
    else:
        cos, sin = facet_directions(facets)
        faces = rows[:, :facets]
        np.multiply(t1[:, None, :], cos[None, :, None], out=faces)
        faces += t2[:, None, :] * sin[None, :, None]
        faces -= mu_n[:, None, :]
    rows[:, facets] = n
    return rows


def pyramid_bounds(
    f_min: np.ndarray | float,
    f_max: np.ndarray | float,
    c: int,
    out_lower: np.ndarray | None = None,
    out_upper: np.ndarray | None = None,
    *,
    facets: int = DEFAULT_FACETS,
) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds of the rows of :func:`pyramid_rows` (eq. 10 for ``facets=4``).

    Args:
        f_min: lower bound on each normal force, N, scalar or (c,).
        f_max: upper bound on each normal force, N, scalar or (c,).
        c: number of contacts.
        out_lower: optional ((facets + 1) c,) buffer for the lower bounds.
        out_upper: optional ((facets + 1) c,) buffer for the upper bounds.
        facets: number of faces ``N >= 3``; 4 is eq. (10).

    Returns:
        ``(lower, upper)``, each ((N + 1) c,), N. For ``N = 4`` (eq. 10): ``(-inf, 0]`` for the
        first two rows, ``[0, inf)`` for the next two; otherwise ``(-inf, 0]`` for the N faces;
        then ``[f_min, f_max]`` for the normal row of each contact.
    """
    r = rows_per_contact(facets)
    lower = np.empty(r * c) if out_lower is None else out_lower
    upper = np.empty(r * c) if out_upper is None else out_upper
    lo = lower.reshape(c, r)
    up = upper.reshape(c, r)
    if facets == 4:
        lo[:, :2] = -np.inf
        lo[:, 2:4] = 0.0
        up[:, :2] = 0.0
        up[:, 2:4] = np.inf
    else:
        lo[:, :facets] = -np.inf
        up[:, :facets] = 0.0
    lo[:, facets] = f_min
    up[:, facets] = f_max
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
    *,
    facets: int = DEFAULT_FACETS,
    inscribed: bool = False,
) -> PyramidConstraint:
    """Block-diagonal constraint ``lower <= C f <= upper`` of eq. (9)-(10) for c contacts.

    Args:
        normals: (c, 3) unit contact normals, world frame.
        mu: friction coefficients, scalar or (c,), > 0.
        f_min: lower bounds on the normal forces, N, scalar or (c,).
        f_max: upper bounds on the normal forces, N, scalar or (c,).
        facets: number of faces ``N >= 3``; 4 is eq. (10).
        inscribed: edges (rather than faces) on the cone, see :func:`pyramid_rows`.

    Returns:
        The :class:`PyramidConstraint` on the stacked forces ``f = (f_1, ..., f_c)`` (3c,), world
        frame, N.
    """
    r = rows_per_contact(facets)
    n = np.asarray(normals, dtype=float)
    c = n.shape[0]
    C = np.zeros((r * c, 3 * c))
    pyramid_rows(n, mu, out=block_diagonal_view(C, c, r, 3), facets=facets, inscribed=inscribed)
    lower, upper = pyramid_bounds(f_min, f_max, c, facets=facets)
    return PyramidConstraint(C=C, lower=lower, upper=upper)


def pyramid_violation(
    forces: np.ndarray,
    normals: np.ndarray,
    mu: np.ndarray | float,
    f_min: np.ndarray | float,
    f_max: np.ndarray | float,
    *,
    facets: int = DEFAULT_FACETS,
    inscribed: bool = False,
) -> np.ndarray:
    """Largest violation of the pyramid (eq. 10 for ``facets=4``) per contact, N (<= 0: inside).

    Args:
        forces: (c, 3) forces, world frame, N.
        normals: (c, 3) unit normals, world frame.
        mu: scalar or (c,).
        f_min: lower normal-force bounds, N, scalar or (c,).
        f_max: upper normal-force bounds, N, scalar or (c,).
        facets: number of faces ``N >= 3``; 4 is eq. (10).
        inscribed: edges (rather than faces) on the cone, see :func:`pyramid_rows`.

    Returns:
        (c,) maximum over the rows of ``row . f - upper`` and ``lower - row . f``.
    """
    r = rows_per_contact(facets)
    f = np.asarray(forces, dtype=float)
    c = f.shape[0]
    rows = pyramid_rows(normals, mu, facets=facets, inscribed=inscribed)
    lower, upper = pyramid_bounds(f_min, f_max, c, facets=facets)
    values = np.einsum("ikj,ij->ik", rows, f)
    lo = lower.reshape(c, r)
    up = upper.reshape(c, r)
    with np.errstate(invalid="ignore"):
        viol = np.maximum(values - up, lo - values)
    return viol.max(axis=1)


__all__ = [
    "DEFAULT_FACETS",
    "ROWS_PER_CONTACT",
    "PyramidConstraint",
    "block_diagonal_view",
    "check_facets",
    "contact_tangents",
    "cross_rows",
    "face_mu",
    "facet_directions",
    "friction_pyramid",
    "pyramid_bounds",
    "pyramid_rows",
    "pyramid_violation",
    "rows_per_contact",
]

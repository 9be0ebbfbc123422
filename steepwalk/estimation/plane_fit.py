"""A local plane through measured surface points, with a prior normal (the terrain beliefs' fit).

The fit is total least squares with the prior as a penalty on the normal's tilt away from it.
With ``c`` the weighted centroid of the points ``p_k`` (weights ``w_k``) and
``S = sum_k w_k (p_k - c)(p_k - c)^T`` their scatter (m^2), the normal minimises

    n^T (S + w0 (I - n0 n0^T)) n,    |n| = 1,

where ``n^T (I - n0 n0^T) n = sin^2`` of the angle between ``n`` and the prior ``n0``, and the
prior weight ``w0`` is in the scatter's unit (m^2): it is the eigenvector of the smallest
eigenvalue. Without a prior (``w0 = 0``) points on one plane give its normal exactly (``S n =
0``); with a prior, a direction in which the points spread by much more than ``sqrt(w0)``
follows the points, one in which they spread less keeps the prior's tilt. Points on a line
(a wall walked at constant height) leave the rotation about that line to the prior.

The fit's conditioning is ``sqrt(lambda_2 / lambda_3)`` of ``S``'s eigenvalues
``lambda_1 <= lambda_2 <= lambda_3``: the points' spread across their main direction over the
spread along it, 0 for collinear points, 1 for points spread evenly in the plane; with
``lambda_1`` (the spread off the plane: the noise) it bounds how well the normal is
determined: the tilt about the main direction is uncertain by about
``sqrt(lambda_1 / lambda_2)`` rad.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

_TIE_BREAK_M2 = 1e-14  # the prior's weight when none is asked for: below any measurable spread


@dataclass(frozen=True)
class PlaneFit:
    """One local plane fit.

    Attributes:
        normal: unit normal (3,), on the prior's side (``normal . n0 > 0``), world frame.
        point: the points' weighted centroid (3,), m, world frame: the plane passes through it.
        conditioning: ``sqrt(lambda_2 / lambda_3)`` of the points' scatter (0 collinear or
            fewer than three points, 1 evenly spread).
        spread_m: ``sqrt(lambda_2 / sum w)``, the points' RMS spread across their main
            direction in the plane, m.
        n_points: number of points fitted.
    """

    normal: np.ndarray
    point: np.ndarray
    conditioning: float
    spread_m: float
    n_points: int


def fit_plane(
    points_in_world: np.ndarray,
    prior_normal: np.ndarray,
    prior_weight_m2: float,
    weights: np.ndarray | None = None,
) -> PlaneFit:
    """The plane through ``points_in_world`` (n, 3), m, pulled toward ``prior_normal``.

    Args:
        points_in_world: measured surface points (n >= 1), m, world frame (any points on a
            plane parallel to the surface, e.g. foot centres, give the same normal).
        prior_normal: the prior's unit normal (3,), world frame.
        prior_weight_m2: ``w0`` of the module docstring, m^2 (>= 0).
        weights: per-point weights (n,), >= 0 (None: all 1).

    Returns:
        The :class:`PlaneFit`; with one point, or with ``w0 > 0`` and no spread at all, the
        prior's normal through the centroid.
    """
    p = np.asarray(points_in_world, dtype=float).reshape(-1, 3)
    n0 = np.asarray(prior_normal, dtype=float)
    n0 = n0 / np.linalg.norm(n0)
    w = np.ones(len(p)) if weights is None else np.asarray(weights, dtype=float)
    total = float(w.sum())
    if len(p) == 0 or not total > 0:
        raise ValueError("fit_plane needs at least one point of positive weight")
    c = (w[:, None] * p).sum(axis=0) / total
    d = p - c
    S = (w[:, None] * d).T @ d
    ev = np.linalg.eigvalsh(S)
    conditioning = float(np.sqrt(max(ev[1], 0.0) / ev[2])) if ev[2] > 1e-18 else 0.0
    spread = float(np.sqrt(max(ev[1], 0.0) / total))
    # A vanishing prior still decides what the points leave open (fewer than three points).
    M = S + max(prior_weight_m2, _TIE_BREAK_M2) * (np.eye(3) - np.outer(n0, n0))
    normal = np.linalg.eigh(M)[1][:, 0]
    if normal @ n0 < 0:
        normal = -normal
    normal = normal / np.linalg.norm(normal)
    return PlaneFit(normal, c, conditioning, spread, len(p))


__all__ = ["PlaneFit", "fit_plane"]

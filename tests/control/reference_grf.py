"""A from-scratch build of the GRF QP's data, straight from eqs. (7)-(10), to check the package's.

:func:`reference_build` has the signature of :data:`steepwalk.control.grf_qp.GrfBuild`: a test
passes it to ``GrfQp(build=reference_build)`` to solve every cycle with data built from the
definitions (every matrix from scratch, every array uploaded), next to the incremental compiled
build of :class:`~steepwalk.control.grf_workspace.GrfWorkspace` that production uses.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from steepwalk.control.friction import friction_pyramid
from steepwalk.control.grf_workspace import GrfWorkspace, WrenchWeights


def skew(v: np.ndarray) -> np.ndarray:
    """``[v x]`` (3, 3): ``skew(v) @ u == np.cross(v, u)``."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def wrench_map(p: np.ndarray) -> np.ndarray:
    """``A`` of eq. (7), (6, 3c): ``[I ... I; [p_1 x] ... [p_c x]]`` for feet ``p`` (c, 3), m."""
    return np.vstack([np.hstack([np.eye(3)] * len(p)), np.hstack([skew(q) for q in p])])


def objective(
    weights: WrenchWeights, p: np.ndarray, b: np.ndarray, W: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(A, H, g)`` of eq. (8): ``H = A^T S A + alpha W`` (W = I default), ``g = -A^T S b``."""
    A = wrench_map(p)
    S = np.diag(weights.s_diag) if weights.s_diag is not None else weights.S
    W = np.eye(A.shape[1]) if W is None else W
    return A, A.T @ S @ A + weights.alpha * W, -(A.T @ S @ b)


def reference_build(
    ws: GrfWorkspace,
    weights: WrenchWeights,
    p: np.ndarray,
    normals: np.ndarray,
    b: np.ndarray,
    mu: Any,
    f_min: Any,
    f_max: Any,
    W: np.ndarray | None,
    J_legs: np.ndarray | None,
    tau_max: Any,
) -> None:
    """Write every array of ``ws``'s problem from the definitions, and mark all of it as new.

    The pyramid comes from :func:`~steepwalk.control.friction.friction_pyramid` with the normal
    bounds ``[min(f_min, f_max), f_max]``; the torque rows are ``-J_i^T`` with bounds
    ``+-tau_max``.
    """
    A, H, g = objective(weights, p, b, W)
    ws.A[...] = A
    ws.H[...] = H
    ws.g[...] = g
    pyramid = friction_pyramid(
        normals, mu, np.minimum(f_min, f_max), f_max, facets=ws.facets, inscribed=ws.inscribed
    )
    m_pyr = pyramid.C.shape[0]
    ws.C[:m_pyr] = pyramid.C
    ws.lower[:m_pyr] = pyramid.lower
    ws.upper[:m_pyr] = pyramid.upper
    if ws.torque_rows:
        c = ws.c
        tau = np.broadcast_to(np.asarray(tau_max, dtype=float), (c, 3)).reshape(-1)
        for i in range(c):
            ws.C[m_pyr + 3 * i : m_pyr + 3 * i + 3, 3 * i : 3 * i + 3] = -J_legs[i].T
        ws.lower[m_pyr:] = -tau
        ws.upper[m_pyr:] = tau
    ws.problem.C_revision += 1
    ws.problem.H_revision += 1
    ws.problem.bounds_revision += 1

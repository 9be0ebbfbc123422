"""Weight matrices W of the regulariser ``alpha f^T W f`` of eq. (8), each (3c, 3c).

* :func:`force_norm_weight`: ``W = I``, small forces (section 2.3);
* :func:`joint_torque_weight`: ``W = J_c S^T W_tau S J_c^T`` of section 5.3, per leg: with the
  stance-leg torques ``tau_i = -J_i^T f_i`` (eq. 11, leg gravity neglected),
  ``sum_i tau_i^T W_tau tau_i = f^T blockdiag(J_i W_tau J_i^T) f``, so this W minimises the
  W_tau-weighted squared stance-leg joint torques;
* :func:`tangential_weight`: eq. (18), ``blockdiag(T_i diag(Kt1, Kt2, 1) T_i^T)`` with
  ``T_i = [t1 t2 n]`` from :mod:`steepwalk.control.friction`: penalises the tangential force
  components in each contact frame (forces nearer the cone axis, more slip margin).

Forces are world-frame N; ``J_legs[i]`` (3, 3) maps leg i's joint rates (HAA, HFE, KFE, rad/s)
to its foot velocity in world axes (m/s).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from steepwalk.control.friction import contact_tangents

DEFAULT_W_TAU = np.array([5e-3, 50e-3, 2e-3])
"""W_tau diagonal per leg (HAA, HFE, KFE), Table 1, 1/Nm^2."""

TORQUE_WEIGHT_EPS = 1e-9
"""Multiple of the identity added to the torque weight so that it stays positive definite when a
leg Jacobian is singular (a stretched knee): negligible next to ``J W_tau J^T`` ~ 1e-4..1e-2."""


def _block_diag(blocks: np.ndarray, eps: float = 0.0) -> np.ndarray:
    """(3c, 3c) block-diagonal matrix of the (c, 3, 3) ``blocks``, plus ``eps`` on its diagonal."""
    c = blocks.shape[0]
    W = np.zeros((3 * c, 3 * c))
    i = np.arange(c)
    W.reshape(c, 3, c, 3)[i, :, i, :] = blocks  # one fancy-indexed copy, no Python loop
    if eps:
        W.reshape(-1)[:: 3 * c + 1] += eps
    return W


@njit(cache=True)
def _torque_weight_kernel(J: np.ndarray, w: np.ndarray, eps: float, W: np.ndarray) -> bool:
    """``W = blockdiag(J_i diag(w_i) J_i^T) + eps I`` into a zeroed ``W``; False if a w <= 0.

    ``w`` is (1, 3) (the same diagonal for every leg) or (c, 3).
    """
    for i in range(w.shape[0]):
        for k in range(3):
            if not w[i, k] > 0:
                return False
    per_leg = w.shape[0] > 1
    for i in range(J.shape[0]):
        wi = w[i] if per_leg else w[0]
        o = 3 * i
        for r in range(3):
            for c in range(3):
                W[o + r, o + c] = (
                    J[i, r, 0] * wi[0] * J[i, c, 0]
                    + J[i, r, 1] * wi[1] * J[i, c, 1]
                    + J[i, r, 2] * wi[2] * J[i, c, 2]
                )
    if eps:
        for k in range(W.shape[0]):
            W[k, k] += eps
    return True


def force_norm_weight(c: int) -> np.ndarray:
    """``W = I`` (3c, 3c): the force-norm regulariser."""
    if c < 1:
        raise ValueError(f"c must be >= 1 contact, got {c}")
    return np.eye(3 * c)


def joint_torque_weight(
    J_legs: np.ndarray,
    w_tau: np.ndarray | tuple[float, float, float] = tuple(DEFAULT_W_TAU),
    eps: float = TORQUE_WEIGHT_EPS,
) -> np.ndarray:
    """Section 5.3: ``W = blockdiag(J_i W_tau J_i^T) + eps I`` (3c, 3c).

    Args:
        J_legs: (c, 3, 3) stance-leg Jacobians, joint rates to foot velocity in world axes.
        w_tau: W_tau diagonal per leg (HAA, HFE, KFE), > 0, 1/Nm^2 (Table 1: 5, 50, 2 e-3), or a
            (c, 3) array of per-leg diagonals.
        eps: multiple of the identity added for positive definiteness (see
            :data:`TORQUE_WEIGHT_EPS`).

    Returns:
        (3c, 3c) symmetric positive-definite W with ``f^T W f = sum_i tau_i^T W_tau tau_i +
        eps |f|^2``, ``tau_i = -J_i^T f_i``.
    """
    J = np.asarray(J_legs, dtype=float)
    if J.ndim != 3 or J.shape[1:] != (3, 3) or J.shape[0] < 1:
        raise ValueError(f"J_legs must have shape (c, 3, 3), got {J.shape}")
    w = np.asarray(w_tau, dtype=float)
    if w.shape != (3,) and w.shape != (J.shape[0], 3):
        raise ValueError(f"w_tau must have shape (3,) or ({J.shape[0]}, 3), got {w.shape}")
    c = J.shape[0]
    W = np.zeros((3 * c, 3 * c))
    if not _torque_weight_kernel(J, w.reshape(-1, 3), float(eps), W):
        raise ValueError(f"w_tau must be > 0 for every joint, got {w_tau}")
    return W


def tangential_weight(normals: np.ndarray, kt1: float = 10.0, kt2: float = 10.0) -> np.ndarray:
    """Eq. (18): ``W = blockdiag(T_i diag(Kt1, Kt2, 1) T_i^T)`` (3c, 3c).

    Args:
        normals: (c, 3) unit contact normals, world frame.
        kt1: weight of the force along t1 (> 0).
        kt2: weight of the force along t2 (> 0).

    Returns:
        (3c, 3c) SPD W with ``f_i^T W_i f_i = Kt1 (f.t1)^2 + Kt2 (f.t2)^2 + (f.n)^2``.
    """
    n = np.asarray(normals, dtype=float)
    if n.ndim != 2 or n.shape[1] != 3 or n.shape[0] < 1:
        raise ValueError(f"normals must have shape (c, 3), got {n.shape}")
    if not (kt1 > 0 and kt2 > 0):
        raise ValueError(f"kt1 and kt2 must be > 0, got {kt1}, {kt2}")
    t1, t2 = contact_tangents(n)
    T = np.stack([t1, t2, n], axis=2)  # columns t1, t2, n
    blocks = np.matmul(T * np.array([kt1, kt2, 1.0]), T.transpose(0, 2, 1))
    return _block_diag(blocks)


__all__ = [
    "DEFAULT_W_TAU",
    "TORQUE_WEIGHT_EPS",
    "force_norm_weight",
    "joint_torque_weight",
    "tangential_weight",
]

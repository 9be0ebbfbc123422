"""Foot forces estimated from measured joint torques (no force sensors, as on HyQ).

Quasi-statically, the joint rows of the floating-base dynamics ``M vdot + h = S^T tau + J_c^T f``
read ``g_leg(q) = tau_leg + J_leg^T f`` for a leg whose foot feels the ground force ``f``
(world frame, force of the ground on the robot), ``J_leg`` being that leg's 3x3 block of the foot
Jacobian (joint rates to foot velocity, world axes) and ``g_leg`` the joint part of the
generalised gravity vector. Hence

    f = -J_leg^{-T} (tau_leg - g_leg),

the paper's ``f ~ -J^{-T} tau_leg`` (section 2.4, eq. 11 inverted) with the leg's own weight
removed, which matters here: a HyQ leg of the URDF weighs 6.4 kg, and holding it in the air
would otherwise read as tens of newtons of "contact force".

The formula is compiled (numba) and called by the state estimator's kernel; see
:mod:`steepwalk.estimation.state_estimator` for the cache caveat of compiled callees.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, error_model="numpy", inline="always")
def estimate_foot_forces(
    J_legs_in_world: np.ndarray,
    tau_joints_nm: np.ndarray,
    g_joints_nm: np.ndarray,
    f_feet_in_world: np.ndarray,
) -> None:
    """Ground reaction force on each foot from its leg's joint torques, written in place.

    Solves ``J_leg^T f = -(tau_leg - g_leg)`` per leg by Gaussian elimination with partial
    pivoting (a 3x3 system; no LAPACK call).

    Args:
        J_legs_in_world: (n, 3, 3) leg Jacobians, joint rates to foot velocity, world axes.
        tau_joints_nm: (3 n,) measured joint torques, leg after leg, Nm.
        g_joints_nm: (3 n,) gravity torques (joint part of g(q)), Nm; zeros neglect the legs'
            weight as the paper does.
        f_feet_in_world: (n, 3) output: the force of the ground on each foot, N, world frame.
            Near a kinematic singularity the estimate is ill-conditioned; it serves contact
            detection only.
    """
    M = np.empty((3, 3))
    rhs = np.empty(3)
    for i in range(J_legs_in_world.shape[0]):
        for r in range(3):
            rhs[r] = -(tau_joints_nm[3 * i + r] - g_joints_nm[3 * i + r])
            for c in range(3):
                M[r, c] = J_legs_in_world[i, c, r]
        for col in range(3):
            piv = col
            for r in range(col + 1, 3):
                if abs(M[r, col]) > abs(M[piv, col]):
                    piv = r
            if piv != col:
                for c in range(3):
                    M[col, c], M[piv, c] = M[piv, c], M[col, c]
                rhs[col], rhs[piv] = rhs[piv], rhs[col]
            for r in range(col + 1, 3):
                factor = M[r, col] / M[col, col]
                for c in range(col, 3):
                    M[r, c] -= factor * M[col, c]
                rhs[r] -= factor * rhs[col]
        f2 = rhs[2] / M[2, 2]
        f1 = (rhs[1] - M[1, 2] * f2) / M[1, 1]
        f0 = (rhs[0] - M[0, 1] * f1 - M[0, 2] * f2) / M[0, 0]
        f_feet_in_world[i, 0], f_feet_in_world[i, 1], f_feet_in_world[i, 2] = f0, f1, f2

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
"""

from __future__ import annotations

import numpy as np


def estimate_foot_forces(
    J_legs_in_world: np.ndarray,
    tau_legs_nm: np.ndarray,
    g_legs_nm: np.ndarray | None = None,
) -> np.ndarray:
    """Ground reaction force on each foot from its leg's joint torques.

    Args:
        J_legs_in_world: (n, 3, 3) leg Jacobians, joint rates to foot velocity, world axes.
        tau_legs_nm: (n, 3) measured joint torques of each leg, Nm.
        g_legs_nm: (n, 3) gravity torques of each leg (joint part of g(q)), Nm, or None to
            neglect the leg's weight as the paper does.

    Returns:
        (n, 3) estimated force of the ground on each foot, N, world frame. Near a kinematic
        singularity the estimate is ill-conditioned; callers use it only for contact detection.
    """
    tau = np.asarray(tau_legs_nm, dtype=float)
    if g_legs_nm is not None:
        tau = tau - g_legs_nm
    # J^T f = -tau  <=>  f = solve(J^T, -tau), batched over legs.
    JT = np.swapaxes(J_legs_in_world, -1, -2)
    return np.linalg.solve(JT, -tau[..., None])[..., 0]

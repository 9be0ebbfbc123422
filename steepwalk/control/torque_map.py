"""From ground reaction forces to joint torques, eqs. (11)-(12), and the robot's saturation.

Eq. (11), ``tau_ff = -S J_c^T f``, is the quasi-static map that neglects the legs' own weight.
The joint rows of the floating-base statics are ``g_leg(q) = tau_leg + J_leg^T f_leg``, so the
exact quasi-static torque is ``tau_leg = g_leg - J_leg^T f_leg``; with ``leg_gravity`` on (the
default) the map adds ``g_leg``, so the PD need not carry the legs (they weigh 6.4 kg each in
the URDF model). Eq. (12) adds a joint PD: low gains on stance legs, K_sw / D_sw on the swing leg.
"""

from __future__ import annotations

import numpy as np

from steepwalk.robot.legs import N_LEGS


def feedforward_torques(
    J_legs_in_world: np.ndarray,
    f_feet_in_world: np.ndarray,
    g_joints_nm: np.ndarray | None = None,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Eq. (11): ``tau_leg = -J_leg^T f_leg (+ g_leg)`` for every leg.

    Args:
        J_legs_in_world: (4, 3, 3) leg Jacobians, joint rates to foot velocity, world axes.
        f_feet_in_world: (4, 3) desired ground force on each foot, N (zero for swing feet).
        g_joints_nm: (12,) gravity torques of the legs, or None for the paper's eq. (11).
        out: optional (12,) output buffer.

    Returns:
        (12,) joint torques, Nm.
    """
    if out is None:
        out = np.empty(3 * N_LEGS)
    np.einsum("lji,lj->li", J_legs_in_world, f_feet_in_world, out=out.reshape(N_LEGS, 3))
    np.negative(out, out=out)
    if g_joints_nm is not None:
        out += g_joints_nm
    return out


def joint_pd(
    q_rad: np.ndarray,
    qd_rad_s: np.ndarray,
    q_des_rad: np.ndarray,
    qd_des_rad_s: np.ndarray,
    kp_nm_rad: np.ndarray,
    kd_nms_rad: np.ndarray,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Joint PD of eq. (12): ``Kp (q_d - q) + Kd (qd_d - qd)`` (12,), Nm."""
    if out is None:
        out = np.empty_like(q_rad)
    np.subtract(q_des_rad, q_rad, out=out)
    out *= kp_nm_rad
    out += kd_nms_rad * (qd_des_rad_s - qd_rad_s)
    return out


class TorqueSaturation:
    """Clip commanded torques to the joint limits as the actuators would, and count it.

    Args:
        limit_nm: (12,) symmetric torque limits, Nm, or None for no limits.
    """

    def __init__(self, limit_nm: np.ndarray | None) -> None:
        self.limit_nm = None if limit_nm is None else np.asarray(limit_nm, dtype=float)
        self.n_cycles = 0
        self.n_saturated_cycles = 0
        self.saturated_per_joint = np.zeros(3 * N_LEGS, dtype=np.int64)
        self.last_saturated = np.zeros(3 * N_LEGS, dtype=bool)

    def apply(self, tau_nm: np.ndarray) -> np.ndarray:
        """Clip ``tau_nm`` in place and return it."""
        self.n_cycles += 1
        if self.limit_nm is None:
            return tau_nm
        np.greater(np.abs(tau_nm), self.limit_nm, out=self.last_saturated)
        if self.last_saturated.any():
            self.n_saturated_cycles += 1
            self.saturated_per_joint += self.last_saturated
            np.clip(tau_nm, -self.limit_nm, self.limit_nm, out=tau_nm)
        return tau_nm

    @property
    def fraction(self) -> float:
        """Fraction of control cycles in which at least one joint saturated."""
        return self.n_saturated_cycles / self.n_cycles if self.n_cycles else 0.0

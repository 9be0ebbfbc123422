"""From ground reaction forces to joint torques, eqs. (11)-(12), and the robot's saturation.

Eq. (11), ``tau_ff = -S J_c^T f``, is the quasi-static map that neglects the legs' own weight.
The joint rows of the floating-base statics are ``g_leg(q) = tau_leg + J_leg^T f_leg``, so the
exact quasi-static torque is ``tau_leg = g_leg - J_leg^T f_leg``; with ``leg_gravity`` on (the
default) the map adds ``g_leg``, so the PD need not carry the legs (they weigh 6.4 kg each in
the URDF model). Eq. (12) adds a joint PD: low gains on stance legs, K_sw / D_sw on the swing leg.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _feedforward_kernel(J: np.ndarray, f: np.ndarray, g, out: np.ndarray) -> None:
    """``out[l] = -J_l^T f_l (+ g_l)``, legs of 3 joints; ``g`` is None or (12,)."""
    for leg in range(J.shape[0]):
        for i in range(3):
            k = 3 * leg + i
            out[k] = -(
                J[leg, 0, i] * f[leg, 0] + J[leg, 1, i] * f[leg, 1] + J[leg, 2, i] * f[leg, 2]
            )
            if g is not None:
                out[k] += g[k]


@njit(cache=True)
def _joint_pd_kernel(q, qd, q_des, qd_des, kp, kd, out) -> None:
    """Eq. (12) element by element (gains as arrays)."""
    for k in range(out.shape[0]):
        out[k] = (q_des[k] - q[k]) * kp[k] + kd[k] * (qd_des[k] - qd[k])


@njit(cache=True)
def _saturate_kernel(tau, limit, saturated, per_joint) -> bool:
    """Flag ``|tau| > limit`` per joint, count the flags, clip if any; True if any."""
    hit = False
    for k in range(tau.shape[0]):
        saturated[k] = abs(tau[k]) > limit[k]
        hit = hit or saturated[k]
    if hit:
        for k in range(tau.shape[0]):
            per_joint[k] += saturated[k]
            tau[k] = min(max(tau[k], -limit[k]), limit[k])
    return hit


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
        out = np.empty(3 * len(J_legs_in_world))
    _feedforward_kernel(J_legs_in_world, f_feet_in_world, g_joints_nm, out)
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
        out = np.empty_like(q_rad, dtype=float)
    n = out.shape[0]
    kp, kd = kp_nm_rad, kd_nms_rad
    if not (type(kp) is np.ndarray and kp.ndim == 1):  # scalar gains (the baselines)
        kp = np.full(n, float(kp))
    if not (type(kd) is np.ndarray and kd.ndim == 1):
        kd = np.full(n, float(kd))
    _joint_pd_kernel(q_rad, qd_rad_s, q_des_rad, qd_des_rad_s, kp, kd, out)
    return out


class TorqueSaturation:
    """Clip commanded torques to the joint limits as the actuators would, and count it.

    Args:
        limit_nm: (n_joints,) symmetric torque limits, Nm, or None for no limits.
        n_joints: number of joints, needed without limits (else the length of ``limit_nm``).
    """

    def __init__(self, limit_nm: np.ndarray | None, n_joints: int | None = None) -> None:
        self.limit_nm = None if limit_nm is None else np.asarray(limit_nm, dtype=float)
        if self.limit_nm is not None:
            n_joints = len(self.limit_nm)
        if n_joints is None:
            raise ValueError("TorqueSaturation(None, n_joints): give n_joints without limits")
        self.n_cycles = 0
        self.n_saturated_cycles = 0
        self.saturated_per_joint = np.zeros(n_joints, dtype=np.int64)
        self.last_saturated = np.zeros(n_joints, dtype=bool)

    def apply(self, tau_nm: np.ndarray) -> np.ndarray:
        """Clip ``tau_nm`` in place and return it."""
        if self.limit_nm is None:
            self.count(False)
            return tau_nm
        self.count(
            _saturate_kernel(tau_nm, self.limit_nm, self.last_saturated, self.saturated_per_joint)
        )
        return tau_nm

    def count(self, saturated: bool) -> None:
        """Count one control cycle, saturated or not (for a caller that clipped in its kernel).

        A compiled caller clips with :func:`_saturate_kernel` on :attr:`limit_nm`,
        :attr:`last_saturated` and :attr:`saturated_per_joint` and reports the outcome here.
        """
        self.n_cycles += 1
        if saturated:
            self.n_saturated_cycles += 1

    @property
    def fraction(self) -> float:
        """Fraction of control cycles in which at least one joint saturated."""
        return self.n_saturated_cycles / self.n_cycles if self.n_cycles else 0.0

"""Centroidal PD laws of the CoM position and the trunk orientation, eqs. (5)-(6).

Table 1 gives the gains in N/m, Ns/m, Nm/rad and Nms/rad: they map errors to the desired
*wrench* directly, i.e. eq. (5) reads ``m xdd_des = Kp_com e_x + Kd_com e_v`` and eq. (6)
``I_G wd_des = Kp_base e_R + Kd_base e_w``. With the paper's gravity convention fixed
(READING.md), the wrench the ground forces must produce about the CoM, the ``b`` of eq. (7), is

    b = [ m (xdd_d + g0) + Kp_com (x_d - x) + Kd_com (xd_d - xd) ]
        [ I_G wd_d + Kp_base e(R_d R^T) + Kd_base (w_d - w)       ],   g0 = (0, 0, 9.81),

where ``xdd_d`` and ``wd_d`` are the planned feedforward accelerations (zero in the paper's
eq. 5; the minimum-jerk splines make them small) and ``e(.)`` is the SO(3) log map: the rotation
vector of the orientation error, world axes.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from steepwalk.physics import GRAVITY_M_S2


@njit(cache=True, error_model="numpy")
def _so3_log_kernel(R: np.ndarray, out: np.ndarray) -> None:
    """:func:`so3_log` into ``out`` (compiled; called inside :func:`_wrench_kernel` too)."""
    cos_t = min(1.0, max(-1.0, (R[0, 0] + R[1, 1] + R[2, 2] - 1.0) * 0.5))
    theta = math.acos(cos_t)
    wx, wy, wz = R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]
    if theta < 1e-6:
        out[0], out[1], out[2] = 0.5 * wx, 0.5 * wy, 0.5 * wz
    elif math.pi - theta < 1e-4:
        # R ~ 2 a a^T - I: take the axis from the largest diagonal entry (the first on ties).
        k = 0
        for i in range(1, 3):
            if R[i, i] > R[k, k]:
                k = i
        scale = math.sqrt(2.0 * (1.0 + R[k, k]))
        for i in range(3):
            out[i] = (R[i, k] + (1.0 if i == k else 0.0)) / scale
        sign = 1.0 if out[0] * wx + out[1] * wy + out[2] * wz >= 0 else -1.0
        for i in range(3):
            out[i] = theta * out[i] * sign
    else:
        k = theta / (2.0 * math.sin(theta))
        out[0], out[1], out[2] = k * wx, k * wy, k * wz


def so3_log(R: np.ndarray) -> np.ndarray:
    """Rotation vector ``theta * axis`` (3,) of a rotation matrix (the ``e(.)`` of eq. 6).

    Accurate for all angles in [0, pi): near zero it uses the first-order expansion, near pi
    the symmetric part of ``R``.
    """
    out = np.empty(3)
    _so3_log_kernel(np.asarray(R, dtype=float), out)
    return out


@njit(cache=True, error_model="numpy")
def _wrench_kernel(
    com, com_vel, R, omega, com_des, com_vel_des, com_acc_des, R_des, omega_des,
    mass, kp_com, kd_com, kp_base, kd_base, wrench, com_error, orientation_error,
):  # fmt: skip
    """The wrench ``b`` of the module docstring, written into ``wrench`` (and the errors)."""
    E = np.empty((3, 3))  # R_des R^T
    for r in range(3):
        for c in range(3):
            E[r, c] = R_des[r, 0] * R[c, 0] + R_des[r, 1] * R[c, 1] + R_des[r, 2] * R[c, 2]
    _so3_log_kernel(E, orientation_error)
    for r in range(3):
        com_error[r] = com_des[r] - com[r]
        wrench[r] = (
            mass * com_acc_des[r]
            + kp_com[r] * com_error[r]
            + kd_com[r] * (com_vel_des[r] - com_vel[r])
        )
        wrench[3 + r] = kp_base[r] * orientation_error[r] + kd_base[r] * (omega_des[r] - omega[r])
    wrench[2] += mass * GRAVITY_M_S2


class CentroidalPD:
    """The desired CoM wrench of eqs. (5)-(6) (gains as in Table 1, see the module docstring).

    Args:
        mass_kg: total mass of the controller's model, kg.
        kp_com_n_m, kd_com_ns_m: CoM gains (3,), N/m and Ns/m.
        kp_base_nm_rad, kd_base_nms_rad: attitude gains (3,), Nm/rad and Nms/rad.
    """

    def __init__(
        self,
        mass_kg: float,
        kp_com_n_m: np.ndarray,
        kd_com_ns_m: np.ndarray,
        kp_base_nm_rad: np.ndarray,
        kd_base_nms_rad: np.ndarray,
    ) -> None:
        if mass_kg <= 0:
            raise ValueError(f"mass_kg={mass_kg}: must be > 0")
        self.mass_kg = float(mass_kg)
        self.kp_com = np.asarray(kp_com_n_m, dtype=float)
        self.kd_com = np.asarray(kd_com_ns_m, dtype=float)
        self.kp_base = np.asarray(kp_base_nm_rad, dtype=float)
        self.kd_base = np.asarray(kd_base_nms_rad, dtype=float)
        self.wrench = np.zeros(6)
        self.com_error_m = np.zeros(3)
        self.orientation_error_rad = np.zeros(3)

    def update(
        self,
        com_in_world: np.ndarray,
        com_vel_in_world: np.ndarray,
        R_base_to_world: np.ndarray,
        omega_base_in_world: np.ndarray,
        com_des_in_world: np.ndarray,
        com_vel_des_in_world: np.ndarray,
        com_acc_des_in_world: np.ndarray,
        R_des_base_to_world: np.ndarray,
        omega_des_in_world: np.ndarray,
    ) -> np.ndarray:
        """Compute the desired wrench ``b`` (6,): force (N) then moment about the CoM (Nm), world.

        Returns:
            A view of the internal wrench buffer, valid until the next call.
        """
        _wrench_kernel(
            com_in_world, com_vel_in_world, R_base_to_world, omega_base_in_world,
            com_des_in_world, com_vel_des_in_world, com_acc_des_in_world, R_des_base_to_world,
            omega_des_in_world, self.mass_kg, self.kp_com, self.kd_com, self.kp_base,
            self.kd_base, self.wrench, self.com_error_m, self.orientation_error_rad,
        )  # fmt: skip
        return self.wrench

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
    """:func:`so3_log` into ``out`` (compiled; called inside :func:`wrench_kernel` too)."""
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


GAINS_LAYOUT = ("mass_kg", 1), ("kp_com", 3), ("kd_com", 3), ("kp_base", 3), ("kd_base", 3)
"""The packed gains of :attr:`CentroidalPD.gains` (13,): mass, kg, then the four (3,) gains."""

OUT_LAYOUT = ("wrench", 6), ("com_error_m", 3), ("orientation_error_rad", 3)
"""The packed outputs of :attr:`CentroidalPD.out` (12,): the wrench ``b`` (N, then Nm), the CoM
error ``x_d - x`` (m) and the orientation error ``e(R_d R^T)`` (rad), world frame."""


@njit(cache=True, error_model="numpy")
def wrench_kernel(
    com, com_vel, R, omega, com_des, com_vel_des, com_acc_des, R_des, omega_des, gains, out
):  # fmt: skip
    """The wrench ``b`` of the module docstring, compiled, written into ``out`` (12,).

    Args:
        com: estimated CoM (3,), m, world frame.
        com_vel: estimated CoM velocity (3,), m/s, world frame.
        R: estimated trunk orientation, base to world (3, 3).
        omega: estimated trunk angular velocity (3,), rad/s, world axes.
        com_des: desired CoM (3,), m, world frame.
        com_vel_des: desired CoM velocity (3,), m/s, world frame.
        com_acc_des: desired CoM acceleration (3,), m/s^2, world frame.
        R_des: desired trunk orientation, base to world (3, 3).
        omega_des: desired trunk angular velocity (3,), rad/s, world axes.
        gains: (13,) packed as :data:`GAINS_LAYOUT`.
        out: (12,) packed as :data:`OUT_LAYOUT`, written.
    """
    mass = gains[0]
    kp_com, kd_com, kp_base, kd_base = gains[1:4], gains[4:7], gains[7:10], gains[10:13]
    wrench, com_error, orientation_error = out[0:6], out[6:9], out[9:12]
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

    Attributes:
        gains: (13,) the mass and the gains packed as :data:`GAINS_LAYOUT` (the compiled
            :func:`wrench_kernel`'s argument); ``kp_com``, ``kd_com``, ``kp_base`` and
            ``kd_base`` are views of it.
        out: (12,) the outputs packed as :data:`OUT_LAYOUT`; ``wrench``, ``com_error_m`` and
            ``orientation_error_rad`` are views of it.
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
        self.gains = np.empty(13)
        self.gains[0] = self.mass_kg
        self.kp_com, self.kd_com = self.gains[1:4], self.gains[4:7]
        self.kp_base, self.kd_base = self.gains[7:10], self.gains[10:13]
        self.kp_com[:] = np.asarray(kp_com_n_m, dtype=float)
        self.kd_com[:] = np.asarray(kd_com_ns_m, dtype=float)
        self.kp_base[:] = np.asarray(kp_base_nm_rad, dtype=float)
        self.kd_base[:] = np.asarray(kd_base_nms_rad, dtype=float)
        self.out = np.zeros(12)
        self.wrench = self.out[0:6]
        self.com_error_m = self.out[6:9]
        self.orientation_error_rad = self.out[9:12]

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
        wrench_kernel(
            com_in_world, com_vel_in_world, R_base_to_world, omega_base_in_world,
            com_des_in_world, com_vel_des_in_world, com_acc_des_in_world, R_des_base_to_world,
            omega_des_in_world, self.gains, self.out,
        )  # fmt: skip
        return self.wrench

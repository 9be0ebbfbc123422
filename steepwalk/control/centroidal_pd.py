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

GRAVITY_M_S2 = 9.81


def so3_log(R: np.ndarray) -> np.ndarray:
    """Rotation vector ``theta * axis`` (3,) of a rotation matrix (the ``e(.)`` of eq. 6).

    Accurate for all angles in [0, pi): near zero it uses the first-order expansion, near pi
    the symmetric part of ``R``. Scalar arithmetic: it runs every control cycle.
    """
    r = R.tolist()
    cos_t = min(1.0, max(-1.0, (r[0][0] + r[1][1] + r[2][2] - 1.0) * 0.5))
    theta = math.acos(cos_t)
    wx, wy, wz = r[2][1] - r[1][2], r[0][2] - r[2][0], r[1][0] - r[0][1]
    if theta < 1e-6:
        return np.array([0.5 * wx, 0.5 * wy, 0.5 * wz])
    if math.pi - theta < 1e-4:
        # R ~ 2 a a^T - I: take the axis from the largest diagonal entry.
        k = max(range(3), key=lambda i: r[i][i])
        a = np.array([r[0][k], r[1][k], r[2][k]])
        a[k] += 1.0
        a /= math.sqrt(2.0 * (1.0 + r[k][k]))
        return theta * a * (1.0 if a[0] * wx + a[1] * wy + a[2] * wz >= 0 else -1.0)
    k = theta / (2.0 * math.sin(theta))
    return np.array([k * wx, k * wy, k * wz])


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
        I_com_in_world: np.ndarray,
    ) -> np.ndarray:
        """Compute the desired wrench ``b`` (6,): force (N) then moment about the CoM (Nm), world.

        Returns:
            A view of the internal wrench buffer, valid until the next call.
        """
        np.subtract(com_des_in_world, com_in_world, out=self.com_error_m)
        self.orientation_error_rad[:] = so3_log(R_des_base_to_world @ R_base_to_world.T)
        w = self.wrench
        w[:3] = (
            self.mass_kg * com_acc_des_in_world
            + self.kp_com * self.com_error_m
            + self.kd_com * (com_vel_des_in_world - com_vel_in_world)
        )
        w[2] += self.mass_kg * GRAVITY_M_S2
        w[3:] = self.kp_base * self.orientation_error_rad + self.kd_base * (
            omega_des_in_world - omega_base_in_world
        )
        return w

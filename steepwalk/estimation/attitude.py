"""Attitude from the IMU: a Mahony-type complementary filter on SO(3) with a gyro-bias estimate.

The gyro ``omega_m`` (base axes) is integrated, corrected toward two references (Mahony, Hamel
and Pflimlin, "Nonlinear complementary filters on the special orthogonal group", 2008):

* the IMU's own orientation output ``R_m``: ``e_R = vee(P_a(R^T R_m))`` (``P_a(M) = (M -
  M^T) / 2``), the small rotation from the estimate to it, base axes;
* gravity: the accelerometer's specific force ``a_m`` points up at rest, ``v_m = a_m / |a_m|``,
  the estimate's up is ``v = R^T e_z``, and ``e_a = v_m x v`` (used only while
  ``| |a_m| - g | < 1 m/s^2``: not during an impact or a push);

    R <- R exp([omega_m - b]x dt)                      (predict with the gyro),
    e = k_R e_R + k_a e_a,    R <- R exp([e]x dt),      (correct, errors at the new R)
    b <- b - k_I e / (k_R + k_a) dt.

At rest with a constant gyro bias ``b_true`` the fixed point is ``e = 0``, ``b = b_true``. The
orientation noise of ``R_m`` is low-passed with time constant about ``1 / (k_R + k_a)``; a drift
of ``R_m`` in roll and pitch is pulled back by gravity in proportion ``k_a / (k_R + k_a)``; yaw
has only ``R_m``. The estimate's angular velocity is ``omega_m - b`` (the gyro, bias removed).
"""

from __future__ import annotations

import math

import numpy as np

from steepwalk.smallmath import rotate_by_exp


class AttitudeFilter:
    """Orientation and gyro bias from gyro, accelerometer and the IMU's orientation.

    Args:
        R0_base_to_world: initial orientation (3, 3).
        k_attitude_hz: ``k_R``, 1/s.
        k_gravity_hz: ``k_a``, 1/s.
        k_bias: ``k_I``, 1/s^2.
        g_m_s2: gravity's magnitude, m/s^2.

    Attributes:
        R_base_to_world: the estimate (3, 3).
        gyro_bias_rad_s: the bias estimate (3,), base axes, rad/s.
        omega_base_in_base_rad_s: the last bias-corrected rate (3,), base axes, rad/s.
    """

    def __init__(
        self,
        R0_base_to_world: np.ndarray,
        k_attitude_hz: float,
        k_gravity_hz: float,
        k_bias: float,
        g_m_s2: float = 9.81,
    ) -> None:
        self.R_base_to_world = np.array(R0_base_to_world, dtype=float)
        self.gyro_bias_rad_s = np.zeros(3)
        self.omega_base_in_base_rad_s = np.zeros(3)
        self.k_R, self.k_a, self.k_I, self.g = k_attitude_hz, k_gravity_hz, k_bias, g_m_s2
        self._w = np.zeros(3)
        self._out = np.zeros((3, 3))

    @staticmethod
    def attitude_error(R: np.ndarray, R_m: np.ndarray) -> np.ndarray:
        """``e_R = vee(P_a(R^T R_m))`` (3,), base axes."""
        M = R.T @ R_m
        return 0.5 * np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]])

    def gravity_error(self, R: np.ndarray, acc_m: np.ndarray) -> np.ndarray:
        """``e_a = v_m x R^T e_z`` (3,), or zeros when ``|a_m|`` is not near ``g``."""
        norm = math.sqrt(float(acc_m @ acc_m))
        if abs(norm - self.g) >= 1.0:
            return np.zeros(3)
        v, up = acc_m / norm, R[2, :]  # R^T e_z is R's third row
        return np.array(
            [v[1] * up[2] - v[2] * up[1], v[2] * up[0] - v[0] * up[2], v[0] * up[1] - v[1] * up[0]]
        )

    def update(
        self, omega_m: np.ndarray, acc_m: np.ndarray, R_m: np.ndarray, dt_s: float
    ) -> np.ndarray:
        """Advance by ``dt_s`` with one IMU sample; return the orientation estimate."""
        R = self.R_base_to_world
        # Predict with the gyro, then correct toward this sample's references.
        np.subtract(omega_m, self.gyro_bias_rad_s, out=self.omega_base_in_base_rad_s)
        if dt_s <= 0:
            return R
        np.multiply(self.omega_base_in_base_rad_s, dt_s, out=self._w)
        rotate_by_exp(R, self._w, self._out)
        R[:] = self._out
        e = np.zeros(3)
        if self.k_R > 0:
            e += self.k_R * self.attitude_error(R, R_m)
        if self.k_a > 0:
            e += self.k_a * self.gravity_error(R, acc_m)
        if self.k_I > 0:  # the bias sees the gains' weighted mean of the two errors
            self.gyro_bias_rad_s -= self.k_I * e / max(self.k_R + self.k_a, 1e-12) * dt_s
        np.multiply(e, dt_s, out=self._w)
        rotate_by_exp(R, self._w, self._out)
        R[:] = self._out
        return R


__all__ = ["AttitudeFilter"]

"""What a real robot's sensors and actuators add: latency, encoder, IMU and torque-sensor errors.

:class:`Nuisances` is the backend's one place for the ``[nuisance]`` keys listed in
:data:`~steepwalk.sim.config.SENSOR_NUISANCE_KEYS` (the older keys, white torque and IMU
noise and pushes, stay in :class:`~steepwalk.sim.mujoco_backend.MujocoBackend` as they were, so
their runs are unchanged). Each nuisance is off at 0; with all of them off the backend does not
build this class at all, so a run without them is bit-identical to one before it existed.

Every period the backend hands its observation buffers to :meth:`Nuisances.corrupt`, which
changes them in place, in this order:

* joint angles: ``q + N(0, encoder_noise_rad^2)``, then quantised to multiples of
  ``encoder_resolution_rad``;
* joint rates: ``qd + N(0, encoder_velocity_noise_rad_s^2)``;
* joint torques: ``tau + b_tau`` (``b_tau ~ N(0, torque_bias_nm^2)`` per joint, drawn at reset);
* gyro: ``omega + b_g`` with ``b_g(0) ~ N(0, imu_gyro_bias_rad_s^2)`` per axis and
  ``b_g(t + dt) = b_g(t) + N(0, imu_gyro_bias_walk_rad_s_sqrt_s^2 dt)`` (a random walk);
* accelerometer: ``acc + b_a`` (``b_a ~ N(0, imu_acc_bias_m_s2^2)`` per axis, at reset);
* orientation: ``R exp([e]x)`` with ``e(t + dt) = e(t) + N(0, imu_orientation_drift^2 dt)``:
  the IMU's own attitude output drifts away from the truth, in base axes;

and before each step the backend passes the commanded torques through :meth:`Nuisances.delay`,
which returns the command of ``delay_ms`` periods ago (a ring buffer). The generator is seeded
by ``nuisance.seed`` on a stream of its own (the older noises keep theirs), re-seeded at every
reset; nothing is allocated per period.
"""

from __future__ import annotations

import math

import numpy as np

from steepwalk.sim.config import NuisanceConfig
from steepwalk.smallmath import rotate_by_exp

STREAM = 0x5E4E
"""Second entropy word of this class's generator: ``default_rng([seed, STREAM])``."""


class Nuisances:
    """Latency and sensor errors of :data:`~steepwalk.sim.config.SENSOR_NUISANCE_KEYS`.

    Args:
        config: the ``[nuisance]`` section.
        n_joints: joints of the robot (12 on HyQ).
        control_period_s: duration of one period, s (the random walks' ``dt``).

    Attributes:
        gyro_bias_rad_s: the gyro's current bias (3,), rad/s, base axes.
        acc_bias_m_s2: the accelerometer's bias (3,), m/s^2, base axes.
        torque_bias_nm: the torque sensors' biases (n_joints,), Nm.
        orientation_error_rad: the IMU orientation's current error, rotation vector (3,), base
            axes, rad.
    """

    def __init__(self, config: NuisanceConfig, n_joints: int, control_period_s: float) -> None:
        self.config = config
        self.n_joints = n_joints
        self.dt_s = float(control_period_s)
        self.delay_steps = config.delay_steps
        self.gyro_bias_rad_s = np.zeros(3)
        self.acc_bias_m_s2 = np.zeros(3)
        self.torque_bias_nm = np.zeros(n_joints)
        self.orientation_error_rad = np.zeros(3)
        self._n_j = np.zeros(n_joints)
        self._n_3 = np.zeros(3)
        self._R = np.zeros((3, 3))
        self._ring = np.zeros((self.delay_steps + 1, n_joints))
        self._head = 0
        self._primed = False
        self.reset()

    def reset(self) -> None:
        """Re-seed, draw the constant biases, zero the random walks, empty the delay line."""
        c = self.config
        self._rng = np.random.default_rng([c.seed, STREAM])
        rng = self._rng
        self.gyro_bias_rad_s[:] = rng.standard_normal(3) * c.imu_gyro_bias_rad_s
        self.acc_bias_m_s2[:] = rng.standard_normal(3) * c.imu_acc_bias_m_s2
        self.torque_bias_nm[:] = rng.standard_normal(self.n_joints) * c.torque_bias_nm
        self.orientation_error_rad[:] = 0.0
        self._ring[:] = 0.0
        self._head = 0
        self._primed = False

    def _gauss(self, out: np.ndarray, sigma: float) -> np.ndarray:
        self._rng.standard_normal(out=out)
        out *= sigma
        return out

    def corrupt(
        self,
        q_joints_rad: np.ndarray,
        qd_joints_rad_s: np.ndarray,
        tau_joints_nm: np.ndarray,
        R_base_to_world: np.ndarray,
        omega_base_in_base_rad_s: np.ndarray,
        acc_base_in_base_m_s2: np.ndarray,
    ) -> None:
        """Add this period's errors to the observation buffers, in place (order: module doc)."""
        c = self.config
        if c.encoder_noise_rad > 0:
            q_joints_rad += self._gauss(self._n_j, c.encoder_noise_rad)
        if c.encoder_resolution_rad > 0:
            res = c.encoder_resolution_rad
            np.divide(q_joints_rad, res, out=q_joints_rad)
            np.round(q_joints_rad, out=q_joints_rad)
            q_joints_rad *= res
        if c.encoder_velocity_noise_rad_s > 0:
            qd_joints_rad_s += self._gauss(self._n_j, c.encoder_velocity_noise_rad_s)
        if c.torque_bias_nm > 0:
            tau_joints_nm += self.torque_bias_nm
        if c.imu_gyro_bias_walk_rad_s_sqrt_s > 0:
            sigma = c.imu_gyro_bias_walk_rad_s_sqrt_s * math.sqrt(self.dt_s)
            self.gyro_bias_rad_s += self._gauss(self._n_3, sigma)
        if c.imu_gyro_bias_rad_s > 0 or c.imu_gyro_bias_walk_rad_s_sqrt_s > 0:
            omega_base_in_base_rad_s += self.gyro_bias_rad_s
        if c.imu_acc_bias_m_s2 > 0:
            acc_base_in_base_m_s2 += self.acc_bias_m_s2
        if c.imu_orientation_drift_rad_sqrt_s > 0:
            sigma = c.imu_orientation_drift_rad_sqrt_s * math.sqrt(self.dt_s)
            self.orientation_error_rad += self._gauss(self._n_3, sigma)
            rotate_by_exp(R_base_to_world, self.orientation_error_rad, self._R)
            R_base_to_world[:] = self._R

    def delay(self, tau_joints_nm: np.ndarray) -> np.ndarray:
        """The command to apply now: the one given ``delay_ms`` periods ago.

        Until that many commands have been given, the first one is returned (a robot holds its
        first command rather than dropping to zero torque).

        Args:
            tau_joints_nm: the command of this period (n_joints,), Nm.

        Returns:
            A view of the ring buffer (n_joints,), valid until the next call.
        """
        if self.delay_steps == 0:
            return tau_joints_nm
        ring = self._ring
        if not self._primed:
            ring[:] = tau_joints_nm
            self._primed = True
        ring[self._head] = tau_joints_nm
        self._head = (self._head + 1) % ring.shape[0]
        return ring[self._head]  # the oldest entry: written delay_steps calls ago


PUSH_STREAM = 0x9054
"""Second entropy word of the random push's generator: ``default_rng([seed, PUSH_STREAM])``."""


def random_push(config: NuisanceConfig) -> tuple[np.ndarray, float]:
    """The push of one run: its force (3,), N, world, and its start time, s.

    Without ``push_random_window_s`` and ``push_random_direction`` it is ``push_force_n`` at
    ``push_time_s``, as configured. With them, the start is uniform in ``[push_time_s,
    push_time_s + push_random_window_s]`` and the direction uniform in the horizontal plane with
    the magnitude of ``push_force_n``: two draws of a generator seeded by ``[seed,
    PUSH_STREAM]``, so a seed gives one push whatever the other nuisances are.
    """
    force = np.array(config.push_force_n, dtype=float)
    t0 = float(config.push_time_s)
    if config.push_random_window_s <= 0.0 and not config.push_random_direction:
        return force, t0
    rng = np.random.default_rng([config.seed, PUSH_STREAM])
    u_time, u_angle = rng.random(2)
    t0 += u_time * config.push_random_window_s
    if config.push_random_direction:
        angle = 2.0 * np.pi * u_angle
        force = float(np.linalg.norm(force)) * np.array([np.cos(angle), np.sin(angle), 0.0])
    return force, t0


__all__ = ["PUSH_STREAM", "STREAM", "Nuisances", "random_push"]

"""Settings of the simulated world: MuJoCo's (``[sim]``) and the disturbances (``[nuisance]``)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from steepwalk.validation import check_choice, check_range, fail


@dataclass(frozen=True)
class SimConfig:
    """MuJoCo settings. See docs/contacts.md for why these contact settings.

    Attributes:
        timestep_s: physics step, s (<= 1 ms; the torque loop runs at 1 kHz).
        cone: ``elliptic`` or ``pyramidal`` friction cones.
        impratio: ratio of frictional to normal constraint impedance (about 100 removes most
            creep).
        noslip_iterations: MuJoCo's no-slip post-solver iterations (removes the residual creep).
        integrator: MuJoCo integrator (``Euler``, ``implicitfast``, ``RK4``).
        foot_penetration_m: initial penetration of the feet into the terrain, m (the resting
            penetration under load; starting there avoids a start-up slide).
    """

    timestep_s: float = 0.001
    cone: str = "elliptic"
    impratio: float = 100.0
    noslip_iterations: int = 10
    integrator: str = "Euler"
    foot_penetration_m: float = 0.002

    def __post_init__(self) -> None:
        check_range("sim.timestep_s", self.timestep_s, 1e-5, 1e-3)
        check_choice("sim.cone", self.cone, ("elliptic", "pyramidal"))
        check_range("sim.impratio", self.impratio, 1.0, 1e4)
        check_range("sim.noslip_iterations", self.noslip_iterations, 0, 1000)
        check_choice("sim.integrator", self.integrator, ("Euler", "implicitfast", "RK4"))
        check_range("sim.foot_penetration_m", self.foot_penetration_m, 0.0, 0.01)


@dataclass(frozen=True)
class NuisanceConfig:
    """Randomisable disturbances for robustness studies; all off by default.

    Attributes:
        seed: seed of the noise generators.
        torque_noise_nm: standard deviation of the joint-torque measurement noise, Nm.
        imu_orientation_noise_rad: standard deviation of the IMU orientation noise, rad.
        imu_gyro_noise_rad_s: standard deviation of the gyro noise, rad/s.
        trunk_mass_error_kg: error of the trunk mass the controller believes in, kg.
        push_force_n: push on the trunk (world frame, N), applied from ``push_time_s`` for
            ``push_duration_s``.
        push_time_s, push_duration_s: when and how long, s.
        push_random_window_s: with > 0, a random push: its start is drawn at every reset,
            uniform in ``[push_time_s, push_time_s + push_random_window_s]``, seeded by ``seed``
            (a stream of its own: the other noises keep theirs).
        push_random_direction: draw the push's direction at every reset, uniform in the
            horizontal plane (the magnitude is ``|push_force_n|``; its vertical part is
            dropped), seeded as the start time.
        delay_ms: control latency, ms, a whole number of 1 ms control periods: the torques a
            controller commands act this much later (:class:`~steepwalk.sim.nuisance.Nuisances`
            holds them in a ring buffer; until the first command has aged, the first command
            acts).
        encoder_noise_rad: standard deviation of white noise on each measured joint angle, rad.
        encoder_resolution_rad: quantisation step of the measured joint angles, rad (0: none;
            HyQ's 16-bit absolute encoders: about 1e-4).
        encoder_velocity_noise_rad_s: standard deviation of white noise on each measured joint
            rate, rad/s.
        imu_gyro_bias_rad_s: standard deviation of the gyro's constant bias, rad/s: one draw
            per axis at reset.
        imu_gyro_bias_walk_rad_s_sqrt_s: random walk of the gyro bias, rad/s/sqrt(s): the bias
            changes by N(0, this^2 dt) every period dt.
        imu_acc_bias_m_s2: standard deviation of the accelerometer's constant bias, m/s^2, one
            draw per axis at reset.
        imu_orientation_drift_rad_sqrt_s: random walk of the IMU's orientation output, rad /
            sqrt(s): the reported orientation is the true one rotated (base axes) by a rotation
            vector that changes by N(0, this^2 dt) per axis every period.
        torque_bias_nm: standard deviation of each torque sensor's constant bias, Nm, one draw
            per joint at reset.
        model_mass_error_rel: relative error of each link mass in the controller's model:
            every body's mass (trunk and the 12 leg links) is multiplied by 1 + U(-e, e),
            seeded by ``seed`` (the simulated robot is unchanged).
        model_com_error_rel: relative error of each link's CoM: every coordinate of each body's
            CoM lever (in its joint frame) is multiplied by 1 + U(-e, e).
        model_inertia_error_rel: relative error of each link's rotational inertia: each body's
            inertia matrix is scaled by 1 + U(-e, e) (a scale keeps it physical).
        model_leg_length_error_rel: relative error of the leg segments: each leg's thigh (HFE
            to KFE) and shank (KFE to foot) lengths are scaled by 1 + U(-e, e).
    """

    seed: int = 0
    torque_noise_nm: float = 0.0
    imu_orientation_noise_rad: float = 0.0
    imu_gyro_noise_rad_s: float = 0.0
    trunk_mass_error_kg: float = 0.0
    push_force_n: tuple[float, float, float] = (0.0, 0.0, 0.0)
    push_time_s: float = 0.0
    push_duration_s: float = 0.0
    push_random_window_s: float = 0.0
    push_random_direction: bool = False
    delay_ms: float = 0.0
    encoder_noise_rad: float = 0.0
    encoder_resolution_rad: float = 0.0
    encoder_velocity_noise_rad_s: float = 0.0
    imu_gyro_bias_rad_s: float = 0.0
    imu_gyro_bias_walk_rad_s_sqrt_s: float = 0.0
    imu_acc_bias_m_s2: float = 0.0
    imu_orientation_drift_rad_sqrt_s: float = 0.0
    torque_bias_nm: float = 0.0
    model_mass_error_rel: float = 0.0
    model_com_error_rel: float = 0.0
    model_inertia_error_rel: float = 0.0
    model_leg_length_error_rel: float = 0.0

    def __post_init__(self) -> None:
        p = "nuisance."
        check_range(p + "seed", self.seed, 0, 2**32 - 1)
        check_range(p + "torque_noise_nm", self.torque_noise_nm, 0.0, 100.0)
        check_range(p + "imu_orientation_noise_rad", self.imu_orientation_noise_rad, 0.0, 1.0)
        check_range(p + "imu_gyro_noise_rad_s", self.imu_gyro_noise_rad_s, 0.0, 10.0)
        check_range(p + "trunk_mass_error_kg", self.trunk_mass_error_kg, -30.0, 30.0)
        if len(self.push_force_n) != 3 or not all(math.isfinite(v) for v in self.push_force_n):
            fail(p + "push_force_n", self.push_force_n, "must be 3 finite numbers (N)")
        check_range(p + "push_time_s", self.push_time_s, 0.0, 1e5)
        check_range(p + "push_duration_s", self.push_duration_s, 0.0, 1e5)
        check_range(p + "push_random_window_s", self.push_random_window_s, 0.0, 1e5)
        if not isinstance(self.push_random_direction, bool):
            fail(p + "push_random_direction", self.push_random_direction, "must be true or false")
        check_range(p + "delay_ms", self.delay_ms, 0.0, 100.0)
        if not float(self.delay_ms).is_integer():
            fail(p + "delay_ms", self.delay_ms, "must be a whole number of 1 ms control periods")
        check_range(p + "encoder_noise_rad", self.encoder_noise_rad, 0.0, 0.1)
        check_range(p + "encoder_resolution_rad", self.encoder_resolution_rad, 0.0, 0.1)
        check_range(p + "encoder_velocity_noise_rad_s", self.encoder_velocity_noise_rad_s, 0, 10)
        check_range(p + "imu_gyro_bias_rad_s", self.imu_gyro_bias_rad_s, 0.0, 1.0)
        check_range(
            p + "imu_gyro_bias_walk_rad_s_sqrt_s", self.imu_gyro_bias_walk_rad_s_sqrt_s, 0.0, 1.0
        )
        check_range(p + "imu_acc_bias_m_s2", self.imu_acc_bias_m_s2, 0.0, 5.0)
        check_range(
            p + "imu_orientation_drift_rad_sqrt_s", self.imu_orientation_drift_rad_sqrt_s, 0, 1
        )
        check_range(p + "torque_bias_nm", self.torque_bias_nm, 0.0, 100.0)
        for key in (
            "model_mass_error_rel",
            "model_com_error_rel",
            "model_inertia_error_rel",
            "model_leg_length_error_rel",
        ):
            check_range(p + key, getattr(self, key), 0.0, 0.5)

    @property
    def delay_steps(self) -> int:
        """:attr:`delay_ms` in control periods of 1 ms."""
        return int(round(self.delay_ms))

    @property
    def sensor_nuisances_on(self) -> bool:
        """True when a nuisance of :class:`~steepwalk.sim.nuisance.Nuisances` is on."""
        return any(getattr(self, k) > 0 for k in SENSOR_NUISANCE_KEYS)

    @property
    def model_errors_on(self) -> bool:
        """True when the controller's model differs from the simulated robot's by a key here."""
        return any(getattr(self, k) > 0 for k in MODEL_ERROR_KEYS)


SENSOR_NUISANCE_KEYS: tuple[str, ...] = (
    "delay_ms",
    "encoder_noise_rad",
    "encoder_resolution_rad",
    "encoder_velocity_noise_rad_s",
    "imu_gyro_bias_rad_s",
    "imu_gyro_bias_walk_rad_s_sqrt_s",
    "imu_acc_bias_m_s2",
    "imu_orientation_drift_rad_sqrt_s",
    "torque_bias_nm",
)
"""The ``[nuisance]`` keys that :class:`~steepwalk.sim.nuisance.Nuisances` implements."""

MODEL_ERROR_KEYS: tuple[str, ...] = (
    "model_mass_error_rel",
    "model_com_error_rel",
    "model_inertia_error_rel",
    "model_leg_length_error_rel",
)
"""The ``[nuisance]`` keys of the controller model's relative errors."""


__all__ = ["MODEL_ERROR_KEYS", "SENSOR_NUISANCE_KEYS", "NuisanceConfig", "SimConfig"]

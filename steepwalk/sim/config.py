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
    """

    seed: int = 0
    torque_noise_nm: float = 0.0
    imu_orientation_noise_rad: float = 0.0
    imu_gyro_noise_rad_s: float = 0.0
    trunk_mass_error_kg: float = 0.0
    push_force_n: tuple[float, float, float] = (0.0, 0.0, 0.0)
    push_time_s: float = 0.0
    push_duration_s: float = 0.0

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


__all__ = ["NuisanceConfig", "SimConfig"]

"""Scenario configuration: frozen dataclasses whose defaults are the paper's Table 1.

A scenario is a TOML file under ``configs/`` with one table per section (``[terrain]``,
``[robot]``, ``[sim]``, ``[controller]``, ``[gait]``, ``[task]``, ``[nuisance]``). Any value
can be overridden on the command line with ``--set section.key=value``. Every value is validated
before anything runs; a bad one raises :class:`ConfigError`, which names the key, the value and
what would be valid.

The keys ``terrain.kind``, ``terrain.theta_deg``, ``terrain.mu``, ``terrain.length_m``,
``controller.mu``, ``controller.rate_hz``, ``controller.slope_error_deg``,
``controller.normal_error_deg``,
``controller.com_offset_x_m``, ``controller.com_offset_y_m``, ``robot.torque_limits`` and
``gait.*`` are a public contract (sweeps and checks use them): add keys, rename none.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
import typing
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

from steepwalk.robot.legs import LEGS

CONFIG_DIR = Path(__file__).resolve().parents[2] / "configs"


class ConfigError(ValueError):
    """An invalid scenario file or value; the message names the key, the value, the valid range."""


def _fail(key: str, value: Any, valid: str) -> typing.NoReturn:
    raise ConfigError(f"{key} = {value!r} is invalid: {valid}")


def _check_range(
    key: str,
    value: float,
    lo: float | None = None,
    hi: float | None = None,
    *,
    lo_open=False,
    hi_open=False,
) -> None:
    ok = math.isfinite(value)
    if lo is not None:
        ok = ok and (value > lo if lo_open else value >= lo)
    if hi is not None:
        ok = ok and (value < hi if hi_open else value <= hi)
    if not ok:
        lo_s = "-inf" if lo is None else f"{lo:g}"
        hi_s = "inf" if hi is None else f"{hi:g}"
        br = ("(" if lo_open or lo is None else "[") + f"{lo_s}, {hi_s}"
        br += ")" if hi_open or hi is None else "]"
        _fail(key, value, f"must be a finite number in {br}")


def _check_choice(key: str, value: str, choices: tuple[str, ...]) -> None:
    if value not in choices:
        _fail(key, value, f"must be one of {', '.join(repr(c) for c in choices)}")


def _check_positive_vector(key: str, value: tuple[float, ...], n: int, allow_zero=False) -> None:
    if len(value) != n:
        _fail(key, value, f"must have {n} entries")
    for v in value:
        if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
            _fail(key, value, "entries must be finite and " + (">= 0" if allow_zero else "> 0"))


@dataclass(frozen=True)
class TerrainConfig:
    """The true terrain, as the simulator builds it.

    Attributes:
        kind: ``flat``, ``slope`` (a single incline rising along world +x) or ``groove`` (the
            paper's horizontal V-shaped groove along world x, two walls inclined ``theta_deg``).
        theta_deg: inclination of the slope or of each groove wall, deg, in [0, 90).
        mu: the true friction coefficient the simulator uses (the paper estimated 1.0).
        length_m: length of the terrain along x, m (a 2.5 m walk plus margins).
    """

    kind: str = "groove"
    theta_deg: float = 50.0
    mu: float = 1.0
    length_m: float = 4.0

    def __post_init__(self) -> None:
        _check_choice("terrain.kind", self.kind, ("flat", "slope", "groove"))
        _check_range("terrain.theta_deg", self.theta_deg, 0.0, 90.0, hi_open=True)
        _check_range("terrain.mu", self.mu, 0.0, None, lo_open=True)
        _check_range("terrain.length_m", self.length_m, 0.5, 100.0)


@dataclass(frozen=True)
class RobotConfig:
    """The simulated robot (the "real" HyQ, from the URDF).

    Attributes:
        torque_limits: ``on`` saturates every joint at ``torque_limit_nm`` (the URDF's 150 Nm),
            ``off`` removes the limits (the paper's simulated 60 deg experiment).
        torque_limit_nm: joint torque limit when limits are on, Nm.
    """

    torque_limits: str = "on"
    torque_limit_nm: float = 150.0

    def __post_init__(self) -> None:
        _check_choice("robot.torque_limits", self.torque_limits, ("on", "off"))
        _check_range("robot.torque_limit_nm", self.torque_limit_nm, 0.0, None, lo_open=True)

    @property
    def limits_on(self) -> bool:
        """True when joint torques saturate."""
        return self.torque_limits == "on"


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
        _check_range("sim.timestep_s", self.timestep_s, 1e-5, 1e-3)
        _check_choice("sim.cone", self.cone, ("elliptic", "pyramidal"))
        _check_range("sim.impratio", self.impratio, 1.0, 1e4)
        _check_range("sim.noslip_iterations", self.noslip_iterations, 0, 1000)
        _check_choice("sim.integrator", self.integrator, ("Euler", "implicitfast", "RK4"))
        _check_range("sim.foot_penetration_m", self.foot_penetration_m, 0.0, 0.01)


@dataclass(frozen=True)
class ControllerConfig:
    """The whole-body controller (paper section 2, Table 1).

    Attributes:
        kind: ``wbc`` (the paper's controller), ``joint_pd`` (baseline 1: high-gain joint PD),
            ``wbc_flat`` (baseline 2: the WBC told theta = 0), ``pd_gravity`` (baseline 3:
            low-gain PD plus floating-base gravity compensation, eq. 15).
        mu: friction coefficient the controller assumes (Table 1: 0.5).
        rate_hz: rate of the whole-body controller, Hz (1 kHz default; 133 Hz as on HyQ).
        slope_error_deg: error added to the terrain inclination the controller is told, deg.
        normal_error_deg: error added to the inclination of the contact normals only (the
            friction cones of the QP and the estimator's normals), deg; the planner's
            footholds and swing stay on the told terrain. Isolates the paper's argument
            that a conservative mu absorbs normal-direction errors (section 4.2.1).
        com_offset_x_m, com_offset_y_m: error of the CoM the controller believes in, base frame,
            m (the paper's CAD error was 2.7 cm in xy).
        kp_com_n_m: Kp_com diagonal, N/m, eq. (5).
        kd_com_ns_m: Kd_com diagonal, Ns/m, eq. (5).
        kp_base_nm_rad: Kp_base diagonal, Nm/rad, eq. (6).
        kd_base_nms_rad: Kd_base diagonal, Nms/rad, eq. (6).
        wrench_weights: diagonal of S, eq. (8).
        alpha: weight of the regulariser, eq. (8).
        regulariser: ``force`` (W = I), ``torque`` (section 5.3), ``tangential`` (eq. 18).
        w_tau: W_tau diagonal per leg (HAA, HFE, KFE), section 5.3.
        tangential_weights: (Kt1, Kt2) of eq. (18).
        transition_tangential_weight: eq. (18)'s tangential penalty added to the regulariser of
            a foot being loaded or unloaded (f_max below f_max_n) only, 1/N^2 (times alpha: 100
            makes it comparable with the wrench error); 0 turns it off.
        torque_limit_rows: add hard joint-torque limits to the QP (beyond the paper, which could
            not afford them in real time: 9.82 ms). Off by default, as in the paper: with them
            the groove50 walk no longer saturates (it does in 4.5 % of its cycles without), but
            the forces jump by up to 80 Nm of joint torque at the ends of unload and load, where
            the rows and the vanishing f_max meet in a weakly regularised QP
            (docs/results.md).
        torque_limit_margin_nm: headroom left for the joint PD under the QP's torque rows:
            the rows bound the feedforward torques by the limit minus this, Nm.
        f_min_n: lower bound on each stance foot's normal force, N.
        f_max_n: nominal upper bound on each normal force, N (the paper: 10 m g).
        solver: QP solver, ``daqp`` or ``quadprog``.
        kp_stance_nm_rad, kd_stance_nms_rad: joint PD gains of stance legs, eq. (12). Table 1
            does not give them (the paper says "low"); with 30 / 2 the trunk rolled over in the
            first three-leg phase in the groove (docs/results.md), 300 / 6 holds it.
        kp_swing_nm_rad, kd_swing_nms_rad: joint PD gains of the swing leg (Table 1 K_sw, D_sw).
        pd_load_ramp_n: a stance leg's PD gains scale with its f_max up to this bound, N: a leg
            being loaded or unloaded is soft (0 turns the scaling off).
        kp_joint_pd_nm_rad, kd_joint_pd_nms_rad: gains of baseline 1 (K = 500, D = 6).
        kp_pd_gravity_nm_rad, kd_pd_gravity_nms_rad: gains of baseline 3 (K = 150, D = 3).
        contact_threshold_n: normal force (estimated from joint torques) above which a foot is
            taken to be in contact, N.
        foot_compliance_mm_per_kn: how far a foot sinks into the ground per kN of normal load,
            as the leg odometry believes it, mm/kN (0: rigid feet, the paper's odometry). The
            simulated feet sink 10 mm/kN (`steepwalk identify-foot RUN_DIR`: 9.93 on flat
            ground, 10.00 in the groove); rigid anchors drift up by about half the sink per
            step (docs/results.md, "Odometry drift").
        foot_rolling: the leg odometry moves each stance anchor with its foot sphere's rolling
            (``omega_shank x r n``); off holds the foot centre fixed, as the paper's odometry.
        friction_pyramid: ``inscribed`` (default) puts the pyramid's edges on the cone of
            ``mu`` (faces at ``mu / sqrt 2``), so every allowed force has ``|f_t| <= mu f_n``;
            ``circumscribed`` uses eq. (10) with ``mu`` itself, whose faces touch the cone and
            whose edges allow ``sqrt(2) mu`` (see docs/results.md for what that does). With
            ``friction_facets = N``: edges on the cone (faces at ``mu cos(pi / N)``), or faces on
            it (edges at ``mu / cos(pi / N)``).
        friction_facets: faces N of each friction pyramid, 3 to 64; 4 is eq. (10)'s square
            pyramid, 8 (default) or 16 approximate the cone within 8 % or 2 %: inscribed, the
            square loses 29 % of mu and made the three-leg stances infeasible, circumscribed it
            let the measured |f_t|/f_n reach 0.72 at mu = 0.5 (docs/results.md).
        leg_gravity: add the legs' own gravity torques to eq. (11) (exact quasi-statics);
            off is the paper's eq. (11) verbatim.
    """

    kind: str = "wbc"
    mu: float = 0.5
    rate_hz: float = 1000.0
    slope_error_deg: float = 0.0
    normal_error_deg: float = 0.0
    com_offset_x_m: float = 0.0
    com_offset_y_m: float = 0.0
    kp_com_n_m: tuple[float, float, float] = (1000.0, 1000.0, 500.0)
    kd_com_ns_m: tuple[float, float, float] = (200.0, 200.0, 0.0)
    kp_base_nm_rad: tuple[float, float, float] = (1000.0, 1000.0, 1000.0)
    kd_base_nms_rad: tuple[float, float, float] = (200.0, 200.0, 200.0)
    wrench_weights: tuple[float, float, float, float, float, float] = (5, 5, 10, 10, 10, 10)
    alpha: float = 0.01
    regulariser: str = "torque"
    w_tau: tuple[float, float, float] = (5e-3, 50e-3, 2e-3)
    tangential_weights: tuple[float, float] = (10.0, 10.0)
    transition_tangential_weight: float = 0.0
    torque_limit_rows: bool = False
    torque_limit_margin_nm: float = 15.0
    f_min_n: float = 10.0
    f_max_n: float = 8500.0
    solver: str = "daqp"
    kp_stance_nm_rad: float = 300.0
    kd_stance_nms_rad: float = 6.0
    kp_swing_nm_rad: float = 300.0
    kd_swing_nms_rad: float = 6.0
    pd_load_ramp_n: float = 500.0
    kp_joint_pd_nm_rad: float = 500.0
    kd_joint_pd_nms_rad: float = 6.0
    kp_pd_gravity_nm_rad: float = 150.0
    kd_pd_gravity_nms_rad: float = 3.0
    contact_threshold_n: float = 30.0
    foot_compliance_mm_per_kn: float = 0.0
    foot_rolling: bool = False
    friction_pyramid: str = "inscribed"
    friction_facets: int = 8
    leg_gravity: bool = True

    def __post_init__(self) -> None:
        p = "controller."
        _check_choice(p + "friction_pyramid", self.friction_pyramid, ("inscribed", "circumscribed"))
        nf = self.friction_facets
        if isinstance(nf, bool) or not isinstance(nf, int) or not 3 <= nf <= 64:
            _fail(p + "friction_facets", nf, "must be an integer in [3, 64]")
        _check_choice(p + "kind", self.kind, ("wbc", "joint_pd", "wbc_flat", "pd_gravity"))
        _check_range(p + "mu", self.mu, 0.0, None, lo_open=True)
        _check_range(p + "rate_hz", self.rate_hz, 10.0, 1000.0)
        _check_range(p + "slope_error_deg", self.slope_error_deg, -45.0, 45.0)
        _check_range(p + "normal_error_deg", self.normal_error_deg, -45.0, 45.0)
        _check_range(p + "com_offset_x_m", self.com_offset_x_m, -0.2, 0.2)
        _check_range(p + "com_offset_y_m", self.com_offset_y_m, -0.2, 0.2)
        _check_positive_vector(p + "kp_com_n_m", self.kp_com_n_m, 3, allow_zero=True)
        _check_positive_vector(p + "kd_com_ns_m", self.kd_com_ns_m, 3, allow_zero=True)
        _check_positive_vector(p + "kp_base_nm_rad", self.kp_base_nm_rad, 3, allow_zero=True)
        _check_positive_vector(p + "kd_base_nms_rad", self.kd_base_nms_rad, 3, allow_zero=True)
        _check_positive_vector(p + "wrench_weights", self.wrench_weights, 6)
        _check_range(p + "alpha", self.alpha, 0.0, None, lo_open=True)
        _check_choice(p + "regulariser", self.regulariser, ("force", "torque", "tangential"))
        _check_positive_vector(p + "w_tau", self.w_tau, 3)
        _check_positive_vector(p + "tangential_weights", self.tangential_weights, 2)
        _check_range(p + "transition_tangential_weight", self.transition_tangential_weight, 0, 1e6)
        _check_range(p + "torque_limit_margin_nm", self.torque_limit_margin_nm, 0.0, 1e3)
        _check_range(p + "f_min_n", self.f_min_n, 0.0, None)
        _check_range(p + "f_max_n", self.f_max_n, 0.0, None, lo_open=True)
        if self.f_min_n > self.f_max_n:
            _fail(
                p + "f_min_n", self.f_min_n, f"must not exceed controller.f_max_n = {self.f_max_n}"
            )
        _check_choice(p + "solver", self.solver, ("daqp", "quadprog"))
        for name in (
            "kp_stance_nm_rad",
            "kd_stance_nms_rad",
            "kp_swing_nm_rad",
            "kd_swing_nms_rad",
            "kp_joint_pd_nm_rad",
            "kd_joint_pd_nms_rad",
            "kp_pd_gravity_nm_rad",
            "kd_pd_gravity_nms_rad",
        ):
            _check_range(p + name, getattr(self, name), 0.0, 1e5)
        _check_range(p + "contact_threshold_n", self.contact_threshold_n, 0.0, 1e4)
        _check_range(p + "foot_compliance_mm_per_kn", self.foot_compliance_mm_per_kn, 0.0, 100.0)
        _check_range(p + "pd_load_ramp_n", self.pd_load_ramp_n, 0.0, 1e5)


@dataclass(frozen=True)
class GaitConfig:
    """The static walk (paper section 3, Table 1).

    Attributes:
        sequence: order of the swing legs (Table 1: RH, RF, LH, LF).
        t_move_com_s: duration of the move-CoM phase, s (t_mcom).
        t_load_s: duration of each of the unload and load phases, s (t_load = t_unload).
        t_swing_s: duration of the swing, s (t_sw).
        step_length_offset_m: foothold offset forward of the hip, m (stepLoff).
        step_height_m: swing clearance normal to the terrain, m (stepH).
        stability_margin_m: distance d of the CoM target from the midpoint of the support
            triangle's largest edge, m (Fig. 5).
        height_m: desired height of the CoM above the feet, m (h_d).
        foot_x_offset_m: initial x offset of the feet (Appendix A): front feet forward and hind
            feet backward of the hips by this much at the start, m.
        stance_width_m: lateral distance of each foot from the trunk's mid-plane at start, m
            (kept through the walk). Not in Table 1; 0.45 puts the feet higher on the groove's
            walls, where the hips' and knees' torques are lower (docs/results.md).
        trunk_pitch_deg: desired trunk pitch, deg, nose up positive (0: level, the paper's
            groove). On an incline walked uphill a trunk parallel to the slope keeps the hind
            legs off full extension (slope20).
        foothold_hip_projection: how a foothold's anchor, the hip, is brought onto the terrain
            face: ``normal`` (along the face normal, the paper's reading; the default, the
            groove's behaviour) or ``vertical`` (along gravity, where static balance keeps the
            feet: use it on inclines walked up or down, slope20; see
            :mod:`steepwalk.planning.swing`). The same footholds on the groove.
        foothold_plane: the surface a foothold is placed on: ``terrain`` (the believed face,
            the default) or ``lift_off`` (parallel to it through the lift-off foot as
            estimated: footholds immune to the leg odometry's drift normal to the terrain,
            which on a slope grows with the distance walked; slope20).
        search_speed_m_s: speed of the searching motion along the terrain normal, m/s.
        min_singular_value: lowest singular value of the foot Jacobian below which the leg
            stops (the searching motion's singularity guard).
        swing_touchdown_fraction: fraction of the swing spent in the pre-touchdown approach.
        n_cycles: gait cycles to walk (0: until the distance goal or the time limit).
    """

    sequence: tuple[str, ...] = ("RH", "RF", "LH", "LF")
    t_move_com_s: float = 4.0
    t_load_s: float = 2.5
    t_swing_s: float = 2.0
    step_length_offset_m: float = 0.11
    step_height_m: float = 0.1
    stability_margin_m: float = 0.09
    height_m: float = 0.6
    foot_x_offset_m: float = 0.0
    stance_width_m: float = 0.33
    trunk_pitch_deg: float = 0.0
    foothold_hip_projection: str = "normal"
    foothold_plane: str = "terrain"
    search_speed_m_s: float = 0.05
    min_singular_value: float = 0.05
    swing_touchdown_fraction: float = 0.3
    n_cycles: int = 0

    def __post_init__(self) -> None:
        p = "gait."
        if len(self.sequence) == 0:
            _fail(p + "sequence", self.sequence, f"must list legs among {', '.join(LEGS)}")
        for leg in self.sequence:
            if leg not in LEGS:
                _fail(p + "sequence", self.sequence, f"unknown leg {leg!r}; legs are {LEGS}")
        _check_range(p + "t_move_com_s", self.t_move_com_s, 0.0, 100.0, lo_open=True)
        _check_range(p + "t_load_s", self.t_load_s, 0.0, 100.0, lo_open=True)
        _check_range(p + "t_swing_s", self.t_swing_s, 0.0, 100.0, lo_open=True)
        _check_range(p + "step_length_offset_m", self.step_length_offset_m, -0.3, 0.3)
        _check_range(p + "step_height_m", self.step_height_m, 0.0, 0.3)
        _check_range(p + "stability_margin_m", self.stability_margin_m, 0.0, 0.5)
        _check_range(p + "height_m", self.height_m, 0.3, 0.8)
        _check_range(p + "foot_x_offset_m", self.foot_x_offset_m, -0.2, 0.2)
        _check_range(p + "stance_width_m", self.stance_width_m, 0.15, 0.5)
        _check_range(p + "trunk_pitch_deg", self.trunk_pitch_deg, -30.0, 30.0)
        _check_choice(
            p + "foothold_hip_projection", self.foothold_hip_projection, ("normal", "vertical")
        )
        _check_choice(p + "foothold_plane", self.foothold_plane, ("terrain", "lift_off"))
        _check_range(p + "search_speed_m_s", self.search_speed_m_s, 0.0, 1.0, lo_open=True)
        _check_range(p + "min_singular_value", self.min_singular_value, 0.0, 1.0)
        _check_range(p + "swing_touchdown_fraction", self.swing_touchdown_fraction, 0.05, 0.95)
        _check_range(p + "n_cycles", self.n_cycles, 0, 10_000)


@dataclass(frozen=True)
class TaskConfig:
    """What the run does and when it ends.

    Attributes:
        kind: ``stand`` (hold the nominal stance), ``shift`` (stand, then move the CoM into
            each support triangle of the gait and back), ``walk`` (the static walk).
        duration_s: simulated time limit, s (outcome ``timeout`` if a walk is not done by then).
        stand_s: standing time before the shifts or the walk begin, s.
        distance_goal_m: forward travel at which a walk is ``completed``, m.
    """

    kind: str = "walk"
    duration_s: float = 400.0
    stand_s: float = 1.0
    distance_goal_m: float = 2.5

    def __post_init__(self) -> None:
        _check_choice("task.kind", self.kind, ("stand", "shift", "walk"))
        _check_range("task.duration_s", self.duration_s, 0.0, 1e5, lo_open=True)
        _check_range("task.stand_s", self.stand_s, 0.0, 1e5)
        _check_range("task.distance_goal_m", self.distance_goal_m, 0.0, 100.0)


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
        _check_range(p + "seed", self.seed, 0, 2**32 - 1)
        _check_range(p + "torque_noise_nm", self.torque_noise_nm, 0.0, 100.0)
        _check_range(p + "imu_orientation_noise_rad", self.imu_orientation_noise_rad, 0.0, 1.0)
        _check_range(p + "imu_gyro_noise_rad_s", self.imu_gyro_noise_rad_s, 0.0, 10.0)
        _check_range(p + "trunk_mass_error_kg", self.trunk_mass_error_kg, -30.0, 30.0)
        if len(self.push_force_n) != 3 or not all(math.isfinite(v) for v in self.push_force_n):
            _fail(p + "push_force_n", self.push_force_n, "must be 3 finite numbers (N)")
        _check_range(p + "push_time_s", self.push_time_s, 0.0, 1e5)
        _check_range(p + "push_duration_s", self.push_duration_s, 0.0, 1e5)


@dataclass(frozen=True)
class Scenario:
    """A whole scenario: its name and one config per section."""

    name: str = "custom"
    description: str = ""
    terrain: TerrainConfig = field(default_factory=TerrainConfig)
    robot: RobotConfig = field(default_factory=RobotConfig)
    sim: SimConfig = field(default_factory=SimConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    gait: GaitConfig = field(default_factory=GaitConfig)
    task: TaskConfig = field(default_factory=TaskConfig)
    nuisance: NuisanceConfig = field(default_factory=NuisanceConfig)

    def to_dict(self) -> dict[str, Any]:
        """Plain nested dict of every value (for summaries and logs)."""
        return dataclasses.asdict(self)


SECTIONS: dict[str, type] = {
    "terrain": TerrainConfig,
    "robot": RobotConfig,
    "sim": SimConfig,
    "controller": ControllerConfig,
    "gait": GaitConfig,
    "task": TaskConfig,
    "nuisance": NuisanceConfig,
}


# -- parsing ------------------------------------------------------------------------------------
def _field_types(cls: type) -> dict[str, Any]:
    hints = typing.get_type_hints(cls)
    return {f.name: hints[f.name] for f in fields(cls)}


def _coerce(key: str, value: Any, typ: Any) -> Any:
    """Convert a TOML value or a command-line string to the field's type, or raise."""
    origin = typing.get_origin(typ)
    if origin is tuple:
        args = typing.get_args(typ)
        if isinstance(value, str):
            text = value.strip().strip("[]()")
            value = [v.strip() for v in text.split(",") if v.strip()] if text else []
        if not isinstance(value, list | tuple):
            _fail(key, value, "must be a list, e.g. [1, 2, 3] or 1,2,3 on the command line")
        elem = args[0]
        return tuple(_coerce(key, v, elem) for v in value)
    if typ is bool:
        if isinstance(value, bool):
            return value
        if isinstance(value, str) and value.lower() in ("true", "on", "yes", "1"):
            return True
        if isinstance(value, str) and value.lower() in ("false", "off", "no", "0"):
            return False
        _fail(key, value, "must be true or false")
    if typ is int:
        if isinstance(value, bool):
            _fail(key, value, "must be an integer")
        try:
            as_float = float(value)
        except (TypeError, ValueError):
            _fail(key, value, "must be an integer")
        if not as_float.is_integer():
            _fail(key, value, "must be an integer")
        return int(as_float)
    if typ is float:
        if isinstance(value, bool):
            _fail(key, value, "must be a number")
        try:
            return float(value)
        except (TypeError, ValueError):
            _fail(key, value, "must be a number")
    if typ is str:
        if not isinstance(value, str):
            _fail(key, value, "must be a string")
        return value
    raise TypeError(f"unsupported config type {typ} for {key}")  # pragma: no cover


def _valid_keys(section: str) -> str:
    return ", ".join(f.name for f in fields(SECTIONS[section]))


def _build_section(section: str, values: dict[str, Any]) -> Any:
    cls = SECTIONS[section]
    types_ = _field_types(cls)
    kwargs = {}
    for key, value in values.items():
        if key not in types_:
            raise ConfigError(
                f"unknown key {section}.{key}; valid keys of [{section}] are {_valid_keys(section)}"
            )
        kwargs[key] = _coerce(f"{section}.{key}", value, types_[key])
    return cls(**kwargs)


def parse_override(text: str) -> tuple[str, str, str]:
    """Split ``section.key=value`` into its three parts, or raise ConfigError."""
    if "=" not in text:
        raise ConfigError(f"override {text!r} is not of the form section.key=value")
    path, value = text.split("=", 1)
    parts = path.strip().split(".")
    if len(parts) != 2 or not all(parts):
        raise ConfigError(
            f"override {text!r}: the key must be section.key with a section among "
            f"{', '.join(SECTIONS)}"
        )
    section, key = parts
    if section not in SECTIONS:
        raise ConfigError(
            f"override {text!r}: unknown section {section!r}; valid sections are "
            f"{', '.join(SECTIONS)}"
        )
    return section, key, value.strip()


def scenario_from_dict(data: dict[str, Any], name: str = "custom") -> Scenario:
    """Build and validate a scenario from a nested dict (the shape of a scenario TOML file)."""
    data = dict(data)
    name = str(data.pop("name", name))
    description = str(data.pop("description", ""))
    sections = {}
    for section, values in data.items():
        if section not in SECTIONS:
            raise ConfigError(
                f"unknown section [{section}]; valid sections are {', '.join(SECTIONS)}"
            )
        if not isinstance(values, dict):
            raise ConfigError(f"[{section}] must be a table of key = value pairs")
        sections[section] = _build_section(section, values)
    return Scenario(name=name, description=description, **sections)


def apply_overrides(scenario: Scenario, overrides: list[str] | tuple[str, ...]) -> Scenario:
    """Return ``scenario`` with ``section.key=value`` overrides applied and validated."""
    grouped: dict[str, dict[str, str]] = {}
    for text in overrides:
        section, key, value = parse_override(text)
        grouped.setdefault(section, {})[key] = value
    updates = {}
    for section, values in grouped.items():
        current = getattr(scenario, section)
        types_ = _field_types(type(current))
        kwargs = {}
        for key, value in values.items():
            if key not in types_:
                raise ConfigError(
                    f"unknown key {section}.{key}; valid keys of [{section}] are "
                    f"{_valid_keys(section)}"
                )
            kwargs[key] = _coerce(f"{section}.{key}", value, types_[key])
        updates[section] = replace(current, **kwargs)
    return replace(scenario, **updates)


def available_scenarios() -> dict[str, Path]:
    """Scenario names under ``configs/`` and their files."""
    return {p.stem: p for p in sorted(CONFIG_DIR.glob("*.toml"))}


def load_scenario(name_or_path: str, overrides: list[str] | tuple[str, ...] = ()) -> Scenario:
    """Load a scenario by name (``configs/<name>.toml``) or path, then apply overrides.

    Raises:
        ConfigError: unknown scenario, malformed TOML, or any invalid key or value.
    """
    path = Path(name_or_path)
    if not (path.suffix == ".toml" and path.is_file()):
        scenarios = available_scenarios()
        if name_or_path not in scenarios:
            raise ConfigError(
                f"unknown scenario {name_or_path!r}; available: {', '.join(scenarios)} "
                "(or give the path of a .toml file)"
            )
        path = scenarios[name_or_path]
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: malformed TOML: {exc}") from exc
    scenario = scenario_from_dict(data, name=path.stem)
    return apply_overrides(scenario, overrides)


__all__ = [
    "ConfigError",
    "ControllerConfig",
    "GaitConfig",
    "NuisanceConfig",
    "RobotConfig",
    "Scenario",
    "SimConfig",
    "TaskConfig",
    "TerrainConfig",
    "apply_overrides",
    "available_scenarios",
    "load_scenario",
    "parse_override",
    "scenario_from_dict",
]

"""Scenario loading: TOML files, ``--set`` overrides and validation, composing the layers' configs.

A scenario is a TOML file under ``configs/`` with one table per section (``[terrain]``,
``[robot]``, ``[sim]``, ``[controller]``, ``[gait]``, ``[task]``, ``[nuisance]``). Any value
can be overridden on the command line with ``--set section.key=value``. Every value is validated
before anything runs; a bad one raises :class:`ConfigError`, which names the key, the value and
what would be valid.

Each section's class lives beside the code that reads it and validates its own keys:
:class:`~steepwalk.terrain.TerrainConfig` (shared), :class:`~steepwalk.robot.config.RobotConfig`,
:class:`~steepwalk.sim.config.SimConfig` and :class:`~steepwalk.sim.config.NuisanceConfig`,
:class:`~steepwalk.planning.config.GaitConfig`; :class:`TaskConfig` is this layer's own. The
``[controller]`` section is flat in the files but mixes five concerns; :class:`ControllerConfig`
keeps its keys flat (and in their order) and hands each layer its own part:
:class:`~steepwalk.control.config.WbcConfig` and
:class:`~steepwalk.control.config.BaselineGains` (as a
:class:`~steepwalk.control.config.ControlConfig` with ``kind``),
:class:`~steepwalk.estimation.config.EstimatorConfig`,
:class:`~steepwalk.estimation.config.TerrainBeliefConfig` and
:class:`~steepwalk.experiments.beliefs.BeliefErrors`. This module re-exports every section class.

The keys ``terrain.kind``, ``terrain.theta_deg``, ``terrain.mu``, ``terrain.length_m``,
``terrain.theta_end_deg``, ``terrain.divergence_deg``, ``terrain.turn_deg``,
``terrain.turn_radius_m``, ``terrain.roughness_m``, ``terrain.roughness_wavelength_m``,
``terrain.seed``,
``controller.mu``, ``controller.rate_hz``, ``controller.slope_error_deg``,
``controller.normal_error_deg``,
``controller.com_offset_x_m``, ``controller.com_offset_y_m``, ``controller.terrain_model``,
``controller.map_resolution_m``, ``controller.map_noise_m``, ``robot.torque_limits`` and
``gait.*`` are a public contract (sweeps and checks use them): add keys, rename none.
"""

from __future__ import annotations

import dataclasses
import functools
import tomllib
import types
import typing
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

from steepwalk.control.config import BaselineGains, ControlConfig, WbcConfig
from steepwalk.errors import ConfigError
from steepwalk.estimation.config import EstimatorConfig, TerrainBeliefConfig
from steepwalk.estimation.slip import SlipConfig
from steepwalk.experiments.beliefs import BeliefErrors
from steepwalk.planning.config import GaitConfig
from steepwalk.robot.config import RobotConfig
from steepwalk.shaped_terrain import is_shaped
from steepwalk.sim.config import NuisanceConfig, SimConfig
from steepwalk.terrain import TerrainConfig
from steepwalk.validation import check_choice, check_range, fail

CONFIG_DIR = Path(__file__).resolve().parents[2] / "configs"


@dataclass(frozen=True)
class ControllerConfig:
    """The ``[controller]`` section: its keys flat and in the files' order, split by concern.

    Every key is a field of exactly one part, which owns its default, its documentation and
    its validation (the field list here is the section's public key order, as
    ``summary.json``'s ``config.controller`` and the "valid keys" message show it):

    * :attr:`control` (``kind``, with :attr:`wbc` and :attr:`baselines`): which controller runs;
    * :attr:`wbc`: :class:`~steepwalk.control.config.WbcConfig`, the whole-body controller's
      gains and QP;
    * :attr:`baselines`: :class:`~steepwalk.control.config.BaselineGains`, the baselines' gains;
    * :attr:`estimation`: :class:`~steepwalk.estimation.config.EstimatorConfig` (the key
      ``estimator`` is its field: which estimator runs);
    * :attr:`beliefs`: :class:`~steepwalk.experiments.beliefs.BeliefErrors`, the slope, normal
      and CoM errors of what the controller is told;
    * :attr:`terrain_belief`: :class:`~steepwalk.estimation.config.TerrainBeliefConfig`, where
      the controller's terrain comes from (``terrain_model``: given, map or touch);
    * :attr:`slip`: :class:`~steepwalk.estimation.slip.SlipConfig`, slip detection, the online
      friction estimate and ``slip_recovery``.
    """

    kind: str = ControlConfig.kind
    mu: float = WbcConfig.mu
    rate_hz: float = WbcConfig.rate_hz
    slope_error_deg: float = BeliefErrors.slope_error_deg
    normal_error_deg: float = BeliefErrors.normal_error_deg
    com_offset_x_m: float = BeliefErrors.com_offset_x_m
    com_offset_y_m: float = BeliefErrors.com_offset_y_m
    kp_com_n_m: tuple[float, float, float] = WbcConfig.kp_com_n_m
    kd_com_ns_m: tuple[float, float, float] = WbcConfig.kd_com_ns_m
    kp_base_nm_rad: tuple[float, float, float] = WbcConfig.kp_base_nm_rad
    kd_base_nms_rad: tuple[float, float, float] = WbcConfig.kd_base_nms_rad
    wrench_weights: tuple[float, float, float, float, float, float] = WbcConfig.wrench_weights
    alpha: float = WbcConfig.alpha
    regulariser: str = WbcConfig.regulariser
    w_tau: tuple[float, float, float] = WbcConfig.w_tau
    tangential_weights: tuple[float, float] = WbcConfig.tangential_weights
    transition_tangential_weight: float = WbcConfig.transition_tangential_weight
    torque_limit_rows: bool = WbcConfig.torque_limit_rows
    torque_limit_rows_gravity: bool = WbcConfig.torque_limit_rows_gravity
    torque_limit_margin_nm: float = WbcConfig.torque_limit_margin_nm
    f_min_n: float = WbcConfig.f_min_n
    f_max_n: float = WbcConfig.f_max_n
    f_max_reading: str = WbcConfig.f_max_reading
    solver: str = WbcConfig.solver
    kp_stance_nm_rad: float = WbcConfig.kp_stance_nm_rad
    kd_stance_nms_rad: float = WbcConfig.kd_stance_nms_rad
    kp_swing_nm_rad: float = WbcConfig.kp_swing_nm_rad
    kd_swing_nms_rad: float = WbcConfig.kd_swing_nms_rad
    pd_load_ramp_n: float = WbcConfig.pd_load_ramp_n
    kp_joint_pd_nm_rad: float = BaselineGains.kp_joint_pd_nm_rad
    kd_joint_pd_nms_rad: float = BaselineGains.kd_joint_pd_nms_rad
    kp_pd_gravity_nm_rad: float = BaselineGains.kp_pd_gravity_nm_rad
    kd_pd_gravity_nms_rad: float = BaselineGains.kd_pd_gravity_nms_rad
    contact_threshold_n: float = EstimatorConfig.contact_threshold_n
    foot_compliance_mm_per_kn: float = EstimatorConfig.foot_compliance_mm_per_kn
    foot_rolling: bool = EstimatorConfig.foot_rolling
    friction_pyramid: str = WbcConfig.friction_pyramid
    friction_facets: int = WbcConfig.friction_facets
    leg_gravity: bool = WbcConfig.leg_gravity
    estimator: str = EstimatorConfig.estimator
    contact_hysteresis_n: float = EstimatorConfig.contact_hysteresis_n
    fused_attitude_gain_hz: float = EstimatorConfig.fused_attitude_gain_hz
    fused_gravity_gain_hz: float = EstimatorConfig.fused_gravity_gain_hz
    fused_gyro_bias_gain: float = EstimatorConfig.fused_gyro_bias_gain
    fused_torque_cutoff_hz: float = EstimatorConfig.fused_torque_cutoff_hz
    fused_accel_noise_m_s2: float = EstimatorConfig.fused_accel_noise_m_s2
    fused_foot_position_noise_m: float = EstimatorConfig.fused_foot_position_noise_m
    fused_foot_velocity_noise_m_s: float = EstimatorConfig.fused_foot_velocity_noise_m_s
    fused_foot_drift_m_sqrt_s: float = EstimatorConfig.fused_foot_drift_m_sqrt_s
    fused_slip_gate_m_s: float = EstimatorConfig.fused_slip_gate_m_s
    stance_from_contact: bool = WbcConfig.stance_from_contact
    terrain_model: str = TerrainBeliefConfig.terrain_model
    map_resolution_m: float = TerrainBeliefConfig.map_resolution_m
    map_noise_m: float = TerrainBeliefConfig.map_noise_m
    map_fit_radius_m: float = TerrainBeliefConfig.map_fit_radius_m
    touch_prior_weight_m2: float = TerrainBeliefConfig.touch_prior_weight_m2
    touch_fit_radius_m: float = TerrainBeliefConfig.touch_fit_radius_m
    touch_explore_m: float = TerrainBeliefConfig.touch_explore_m
    touch_bottom_anchor: bool = TerrainBeliefConfig.touch_bottom_anchor
    touch_fit_same_leg: bool = TerrainBeliefConfig.touch_fit_same_leg
    # Slip detection, the online friction estimate and recovery (docs/ice.md).
    slip_recovery: str = SlipConfig.slip_recovery
    slip_speed_threshold_m_s: float = SlipConfig.slip_speed_threshold_m_s
    slip_filter_hz: float = SlipConfig.slip_filter_hz
    slip_hold_s: float = SlipConfig.slip_hold_s
    slip_settle_s: float = SlipConfig.slip_settle_s
    slip_min_normal_n: float = SlipConfig.slip_min_normal_n
    slip_mu_safety: float = SlipConfig.slip_mu_safety
    slip_cell_m: float = SlipConfig.slip_cell_m
    slip_alignment_min: float = SlipConfig.slip_alignment_min
    slip_mu_min: float = SlipConfig.slip_mu_min

    def __post_init__(self) -> None:
        # Building the parts validates every key (each part names its keys controller.<key>).
        for part in ("control", "beliefs", "estimation", "terrain_belief", "slip"):
            getattr(self, part)
        if self.terrain_model != "given" and self.normal_error_deg != 0.0:
            fail(
                "controller.normal_error_deg",
                self.normal_error_deg,
                "must be 0 unless controller.terrain_model = 'given' (with 'map' and 'touch' "
                f"the normals are estimated; here terrain_model = {self.terrain_model!r})",
            )

    def _part(self, cls: type) -> Any:
        return cls(**{f.name: getattr(self, f.name) for f in fields(cls)})

    @functools.cached_property
    def wbc(self) -> WbcConfig:
        """The whole-body controller's settings."""
        return self._part(WbcConfig)

    @functools.cached_property
    def baselines(self) -> BaselineGains:
        """The baselines' gains."""
        return self._part(BaselineGains)

    @functools.cached_property
    def control(self) -> ControlConfig:
        """What :func:`steepwalk.control.factory.make_controller` builds the controller from."""
        return ControlConfig(kind=self.kind, wbc=self.wbc, baselines=self.baselines)

    @functools.cached_property
    def estimation(self) -> EstimatorConfig:
        """The state estimator's settings."""
        return self._part(EstimatorConfig)

    @functools.cached_property
    def terrain_belief(self) -> TerrainBeliefConfig:
        """Where the controller's terrain comes from (``terrain_model`` and its settings)."""
        return self._part(TerrainBeliefConfig)

    @functools.cached_property
    def slip(self) -> SlipConfig:
        """Slip detection, the friction estimate and ``slip_recovery``."""
        return self._part(SlipConfig)

    @functools.cached_property
    def beliefs(self) -> BeliefErrors:
        """The errors of what the controller is told (:mod:`steepwalk.experiments.beliefs`)."""
        return self._part(BeliefErrors)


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
        check_choice("task.kind", self.kind, ("stand", "shift", "walk"))
        check_range("task.duration_s", self.duration_s, 0.0, 1e5, lo_open=True)
        check_range("task.stand_s", self.stand_s, 0.0, 1e5)
        check_range("task.distance_goal_m", self.distance_goal_m, 0.0, 100.0)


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
    args = typing.get_args(typ)
    if origin in (typing.Union, types.UnionType) and len(args) == 2 and type(None) in args:
        # An optional setting: "none" (any case) on the command line is None.
        if value is None or (isinstance(value, str) and value.strip().lower() == "none"):
            return None
        return _coerce(key, value, next(a for a in args if a is not type(None)))
    if origin is tuple:
        args = typing.get_args(typ)
        if isinstance(value, str):
            text = value.strip().strip("[]()")
            value = [v.strip() for v in text.split(",") if v.strip()] if text else []
        if not isinstance(value, list | tuple):
            fail(key, value, "must be a list, e.g. [1, 2, 3] or 1,2,3 on the command line")
        elem = args[0]
        return tuple(_coerce(key, v, elem) for v in value)
    if typ is bool:
        if isinstance(value, bool):
            return value
        if isinstance(value, str) and value.lower() in ("true", "on", "yes", "1"):
            return True
        if isinstance(value, str) and value.lower() in ("false", "off", "no", "0"):
            return False
        fail(key, value, "must be true or false")
    if typ is int:
        if isinstance(value, bool):
            fail(key, value, "must be an integer")
        try:
            as_float = float(value)
        except (TypeError, ValueError):
            fail(key, value, "must be an integer")
        if not as_float.is_integer():
            fail(key, value, "must be an integer")
        return int(as_float)
    if typ is float:
        if isinstance(value, bool):
            fail(key, value, "must be a number")
        try:
            return float(value)
        except (TypeError, ValueError):
            fail(key, value, "must be a number")
    if typ is str:
        if not isinstance(value, str):
            fail(key, value, "must be a string")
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
    return apply_values(scenario, grouped)


def apply_values(scenario: Scenario, grouped: dict[str, dict[str, Any]]) -> Scenario:
    """Return ``scenario`` with ``{section: {key: value}}`` (TOML values or strings) applied."""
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
    return for_robot(scenario, overrides)


def for_robot(scenario: Scenario, overrides: list[str] | tuple[str, ...] = ()) -> Scenario:
    """``scenario`` (the file's values: HyQ's) with its overrides, for the robot they name.

    For a robot other than HyQ (``robot.name``) the gait, controller and task values are first
    scaled by :mod:`steepwalk.experiments.scaling`'s rules and then replaced by the robot's
    ``configs/robots/<name>.toml``, if any; the overrides come last and win. For HyQ this is
    :func:`apply_overrides`. A shaped terrain is then checked against the robot
    (:mod:`steepwalk.experiments.terrain_reach`).
    """
    final = apply_overrides(scenario, overrides)
    name = final.robot.name
    if name != "hyq":
        from steepwalk.experiments.scaling import robot_overrides, scale_to_robot

        parts = {"gait": scenario.gait, "controller": scenario.controller, "task": scenario.task}
        scaled = replace(scenario, robot=final.robot, **scale_to_robot(parts, name))
        final = apply_overrides(apply_values(scaled, robot_overrides(name)), overrides)
    if is_shaped(final.terrain):  # the shaped terrain's checks that need the robot
        from steepwalk.experiments.terrain_reach import check_terrain_for_robot

        check_terrain_for_robot(final)
    if final.controller.touch_bottom_anchor and final.terrain.kind != "groove":
        fail(
            "controller.touch_bottom_anchor",
            True,
            "needs terrain.kind = 'groove' (the groove's bottom line), "
            f"here {final.terrain.kind!r}",
        )
    return final


__all__ = [
    "SECTIONS",
    "BaselineGains",
    "BeliefErrors",
    "ConfigError",
    "ControlConfig",
    "ControllerConfig",
    "EstimatorConfig",
    "GaitConfig",
    "NuisanceConfig",
    "RobotConfig",
    "Scenario",
    "SimConfig",
    "TaskConfig",
    "TerrainConfig",
    "WbcConfig",
    "apply_overrides",
    "apply_values",
    "available_scenarios",
    "for_robot",
    "load_scenario",
    "parse_override",
    "scenario_from_dict",
]

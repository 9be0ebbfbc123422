"""Parameters that scale: the gait and the gains of another robot, from HyQ's by its size and mass.

The scenario files hold the paper's values (Table 1), which are HyQ's. For another robot
(``robot.name``), every dimensional setting a file gives is scaled by one rule, written here
once, from the robot's leg length and mass relative to HyQ's (both read from the URDFs):

* ``kL = reach / HyQ's`` (hip to foot with the leg straight, :attr:`RobotDescription.reach_m`:
  HyQ 0.776 m, Go2 0.436 m), ``kM = mass / HyQ's`` (86.77 kg, Go2 16.09 kg);
* dynamic similarity at equal Froude number (gravity is the same): times scale with
  ``sqrt(kL)``, so frequencies with ``kL^-1/2``;
* hence, by dimension: lengths ``kL`` (step length and height, the margin d, m/rad singular
  values; the stance width and the height keep HyQ's leg posture instead, :meth:`Scale.posture`,
  because the robots' hips and thigh offsets are not HyQ's scaled); times ``kL^1/2`` (phase
  durations); speeds ``kL^1/2``;
  forces ``kM`` (force bounds, contact threshold, load ramp); linear stiffness ``kM kL^-1``
  (``m w^2``); linear damping ``kM kL^-1/2`` (``m w``); angular and joint stiffness ``kM kL``
  (``I w^2`` with ``I ~ m L^2``); angular and joint damping ``kM kL^3/2``; torques ``kM kL``;
  compliance ``kL kM^-1``;
* unchanged: angles, friction coefficients, rates, the belief errors (an experiment sets
  them in metres for the robot at hand), the dimensionless QP weights (``S``,
  ``alpha``, ``W_tau``'s and the tangential weights: kept as the paper's, an assumption the
  per-robot runs check), the gait sequence and every switch.

For HyQ ``kL = kM = 1`` exactly (its description is the reference), so every value is
multiplied by 1.0 and stays bit-identical: Table 1 is reproduced by the same rules.

The task's distance goal is a length too (the walk is measured in the robot's own size:
HyQ's 2.5 m is 3.2 reaches, Go2's is 1.40 m); the groove needs no scaling (a V is
scale-free), and its length ``terrain.length_m`` is left as it is (the walls are planes).

Per-robot overrides: ``configs/robots/<name>.toml`` may set any ``[gait]``, ``[controller]``
or ``[task]`` key; its values replace the scaled ones (and ``--set`` replaces both).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from steepwalk.errors import ConfigError
from steepwalk.robot.description import RobotDescription, hyq_description, robot_description

ROBOT_OVERRIDES_DIR = Path(__file__).resolve().parents[2] / "configs" / "robots"
"""Folder of the per-robot override files (``<name>.toml``)."""

# Each scaled key: (length exponent, mass exponent) of its unit, in kL and kM.
_LENGTH, _TIME, _SPEED = (1.0, 0.0), (0.5, 0.0), (0.5, 0.0)
_FORCE, _TORQUE = (0.0, 1.0), (1.0, 1.0)
_K_LIN, _D_LIN = (-1.0, 1.0), (-0.5, 1.0)
_K_ROT, _D_ROT = (1.0, 1.0), (1.5, 1.0)
POSTURE = (1.0, 0.0, "posture")
"""The stance width's and the height's rule: the same leg posture (:meth:`Scale.posture`)."""

RULES: dict[str, dict[str, tuple[float, float]]] = {
    "gait": {
        "t_move_com_s": _TIME,
        "t_load_s": _TIME,
        "t_swing_s": _TIME,
        "step_length_offset_m": _LENGTH,
        "step_height_m": _LENGTH,
        "stability_margin_m": _LENGTH,
        "height_m": POSTURE,
        "foot_x_offset_m": _LENGTH,
        "stance_width_m": POSTURE,
        "search_speed_m_s": _SPEED,
        "min_singular_value": _LENGTH,
        "stance_reanchor_m": _LENGTH,
        "foothold_retreat_m": _LENGTH,
        "probe_radius_m": _LENGTH,
        "t_probe_s": _TIME,
        "probe_height_m": _LENGTH,
    },
    "controller": {
        "kp_com_n_m": _K_LIN,
        "kd_com_ns_m": _D_LIN,
        "kp_base_nm_rad": _K_ROT,
        "kd_base_nms_rad": _D_ROT,
        "torque_limit_margin_nm": _TORQUE,
        "f_min_n": _FORCE,
        "f_max_n": _FORCE,
        "kp_stance_nm_rad": _K_ROT,
        "kd_stance_nms_rad": _D_ROT,
        "kp_swing_nm_rad": _K_ROT,
        "kd_swing_nms_rad": _D_ROT,
        "pd_load_ramp_n": _FORCE,
        "kp_joint_pd_nm_rad": _K_ROT,
        "kd_joint_pd_nms_rad": _D_ROT,
        "kp_pd_gravity_nm_rad": _K_ROT,
        "kd_pd_gravity_nms_rad": _D_ROT,
        "contact_threshold_n": _FORCE,
        "foot_compliance_mm_per_kn": (1.0, -1.0),
    },
    "task": {
        "duration_s": _TIME,
        "stand_s": _TIME,
        "distance_goal_m": _LENGTH,
    },
}
"""Unit of every scaled setting, as ``(length exponent, mass exponent)``: ``kL^a kM^b``."""


@dataclass(frozen=True)
class Scale:
    """The length and mass ratios of a robot to HyQ.

    Attributes:
        length: ``kL``, leg length over HyQ's.
        mass: ``kM``, mass over HyQ's.
    """

    length: float
    mass: float
    leg: tuple[float, float, float] = (0.0, 0.0, 1.0)
    hyq_leg: tuple[float, float, float] = (0.0, 0.0, 1.0)

    @classmethod
    def of(cls, robot: RobotDescription) -> Scale:
        """The ratios of ``robot`` to HyQ (exactly 1 and 1 for HyQ) and both legs' front view."""
        hyq = hyq_description()
        return cls(
            robot.reach_m / hyq.reach_m,
            robot.mass_kg / hyq.mass_kg,
            _frontal_leg(robot),
            _frontal_leg(hyq),
        )

    def factor(self, unit: tuple) -> float:
        """``kL^a kM^b`` for ``unit = (a, b)`` (1.0 exactly for HyQ)."""
        a, b = unit[:2]
        return math.pow(self.length, a) * math.pow(self.mass, b)

    def apply(self, value: Any, unit: tuple) -> Any:
        """``value`` (a number or a tuple) in HyQ's units, scaled to this robot."""
        factor = self.factor(unit)
        if isinstance(value, tuple):
            return tuple(v * factor for v in value)
        return value * factor

    def posture(self, stance_width_m: float, height_m: float) -> tuple[float, float]:
        """HyQ's stance width and height for this robot: the same leg posture, front view.

        In HyQ's stance its leg leaves the HAA axis at the angle ``phi = atan2(w - y_hip, h)``
        from the vertical, its foot ``c = hypot(w - y_hip, h)`` from the axis, a fraction
        ``c / D`` of its straight leg's drop ``D``. The robot's leg keeps ``phi`` and that
        fraction; its thigh's lateral offset ``y0`` (Go2 0.0955 m, ANYmal 0.197 m, HyQ 0)
        turns with it: the foot is ``(y0 cos phi + c sin phi, c cos phi - y0 sin phi)`` from
        the axis. Width and height are HyQ's changed by the ratios of these to HyQ's own, so
        that HyQ's come back exactly (``x / x`` is 1).
        """
        phi = math.atan2(stance_width_m - self.hyq_leg[0], height_m)
        fraction = math.hypot(stance_width_m - self.hyq_leg[0], height_m) / self.hyq_leg[2]

        def foot(leg: tuple[float, float, float]) -> tuple[float, float]:
            _, y0, drop = leg
            c = fraction * drop
            return (
                y0 * math.cos(phi) + c * math.sin(phi),
                c * math.cos(phi) - y0 * math.sin(phi),
            )

        (lat, vert), (lat_h, vert_h) = foot(self.leg), foot(self.hyq_leg)
        width = (
            stance_width_m
            + (lat / lat_h - 1.0) * (stance_width_m - self.hyq_leg[0])
            + (self.leg[0] - self.hyq_leg[0])
        )
        return width, height_m * (vert / vert_h)


def _frontal_leg(robot: RobotDescription) -> tuple[float, float, float]:
    """(hip |y|, the straight leg's lateral offset ``y0``, its drop ``D``) of the LF leg, m."""
    hip, foot = robot.hip_in_base_m[0], robot.foot_at_zero_m[0]
    return float(abs(hip[1])), float(abs(foot[1]) - abs(hip[1])), float(hip[2] - foot[2])


def scale_section(config: Any, section: str, scale: Scale, keep: frozenset[str]) -> Any:
    """``config`` (a section's dataclass) with every rule's key scaled, except ``keep``'s."""
    updates = {
        key: scale.apply(getattr(config, key), unit)
        for key, unit in RULES[section].items()
        if key not in keep and len(unit) == 2
    }
    posture = [k for k, unit in RULES[section].items() if len(unit) == 3]
    if posture:
        width, height = scale.posture(config.stance_width_m, config.height_m)
        for key, value in (("stance_width_m", width), ("height_m", height)):
            if key not in keep:
                updates[key] = value
    return replace(config, **updates)


def robot_overrides(name: str) -> dict[str, dict[str, Any]]:
    """The per-robot overrides of ``configs/robots/<name>.toml`` ({} if there is none).

    Raises:
        ConfigError: if the file is malformed or has a section other than gait, controller,
            task.
    """
    path = ROBOT_OVERRIDES_DIR / f"{name}.toml"
    if not path.is_file():
        return {}
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: malformed TOML: {exc}") from exc
    bad = sorted(set(data) - set(RULES))
    if bad:
        raise ConfigError(
            f"{path}: unknown section(s) {', '.join(bad)}; valid sections are {', '.join(RULES)}"
        )
    return data


def scale_to_robot(
    sections: dict[str, Any], name: str, keep: dict[str, frozenset[str]] | None = None
) -> dict:
    """The gait, controller and task sections of ``sections`` scaled to robot ``name``.

    Args:
        sections: ``{"gait": GaitConfig, "controller": ControllerConfig, "task": TaskConfig}``
            (HyQ's values, the scenario file's).
        name: the robot.
        keep: per section, the keys not to scale; none if None.

    Returns:
        The same sections, scaled by :class:`Scale` (unchanged for HyQ: every factor is 1.0).
    """
    scale = Scale.of(robot_description(name))
    return {
        section: scale_section(config, section, scale, (keep or {}).get(section, frozenset()))
        for section, config in sections.items()
    }


__all__ = [
    "ROBOT_OVERRIDES_DIR",
    "RULES",
    "Scale",
    "robot_overrides",
    "scale_section",
    "scale_to_robot",
]

"""The shaped terrain's checks that need the robot: a turn it can follow, walls within reach.

:class:`~steepwalk.terrain.TerrainConfig` checks each key alone; what depends on the robot is
checked here, where the scenario is assembled (:func:`steepwalk.experiments.config.for_robot`),
before anything runs, only when a shape key is set:

* ``terrain.turn_radius_m`` (with ``turn_deg``): at least the distance from the trunk's centre
  to its farthest foot of the nominal stance, ``hypot(hip_x + foot_x_offset_m,
  stance_width_m)``: below it the inner feet would have to step backwards.
* ``terrain.divergence_deg``: the planner keeps each foot's place across its wall
  (:func:`steepwalk.planning.swing.foothold`), so as a wall's line moves out by
  ``w(s) = s tan(divergence)`` the foot moves out by ``w`` relative to the trunk at the same
  height. The largest ``|w|`` every leg reaches from the nominal stance (IK, joint limits and
  the planner's ``gait.min_singular_value``, the search's own workspace test) must be reached
  no earlier than ``terrain.length_m`` along the axis; the message says where the walls leave
  the legs' reach and by how much at the end.
"""

from __future__ import annotations

import math

import numpy as np

from steepwalk.planning.swing import workspace_limit_reached_xyz
from steepwalk.robot.leg_kinematics import LegKinematics, nominal_stance
from steepwalk.robot.legs import LEGS
from steepwalk.robot.model import HyqModel
from steepwalk.shaped_terrain import is_shaped
from steepwalk.terrain import TerrainGeometry
from steepwalk.validation import fail


def min_turn_radius_m(kin: LegKinematics, foot_x_offset_m: float, stance_width_m: float) -> float:
    """The smallest turn radius, m: the trunk centre's distance to its farthest nominal foot."""
    hip_x = float(np.max(np.abs(kin.hip_in_base[:, 0])))
    return math.hypot(hip_x + foot_x_offset_m, stance_width_m)


def lateral_reach_m(
    kin: LegKinematics,
    p_base_in_world: np.ndarray,
    R_base_to_world: np.ndarray,
    p_feet_in_world: np.ndarray,
    outward: float,
    min_singular_value: float,
    limit_m: float = 0.5,
) -> tuple[float, str]:
    """How far every foot can move out from its wall (``outward`` +1) or in (-1), m.

    Each foot moves by ``w`` along world y away from the mid-plane (in for ``outward = -1``),
    the trunk where it is. Bisection to 0.1 mm on ``[0, limit_m]``.

    Returns:
        ``(w, leg)``: the largest ``w`` all legs reach and the first leg that fails beyond it.
    """

    def failing(w: float) -> str | None:
        for i, leg in enumerate(LEGS):
            side = 1.0 if leg[0] == "L" else -1.0
            p = p_feet_in_world[i] + np.array([0.0, outward * side * w, 0.0])
            x, y, z = (float(c) for c in R_base_to_world.T @ (p - p_base_in_world))
            if workspace_limit_reached_xyz(kin, i, x, y, z, min_singular_value):
                return leg
        return None

    if failing(limit_m) is None:
        return limit_m, ""
    lo, hi = 0.0, limit_m
    while hi - lo > 1e-4:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if failing(mid) is None else (lo, mid)
    return lo, failing(hi) or ""


def check_terrain_for_robot(scenario) -> None:
    """Reject a turn the robot cannot follow or walls that leave its legs' reach (ConfigError).

    Args:
        scenario: the assembled :class:`~steepwalk.experiments.config.Scenario`.
    """
    t, g = scenario.terrain, scenario.gait
    if not is_shaped(t) or t.kind != "groove":
        return
    model = HyqModel(description=scenario.robot.description())
    kin = LegKinematics(model.model, model.description)
    robot = scenario.robot.name
    if t.turn_deg != 0.0:
        r_min = min_turn_radius_m(kin, g.foot_x_offset_m, g.stance_width_m)
        if t.turn_radius_m < r_min:
            fail(
                "terrain.turn_radius_m",
                t.turn_radius_m,
                f"must be >= {r_min:.3f} m for {robot} (the trunk centre's distance to its "
                f"farthest foot at gait.stance_width_m = {g.stance_width_m}): on a tighter arc "
                "the inner feet would step backwards",
            )
    if t.divergence_deg == 0.0:
        return
    start = nominal_stance(
        kin,
        TerrainGeometry.from_degrees("groove", t.theta_deg, t.length_m),
        foot_x_offset_m=g.foot_x_offset_m,
        stance_width_m=g.stance_width_m,
        trunk_pitch_rad=math.radians(g.trunk_pitch_deg),
        height_m=g.height_m,
        foot_penetration_m=scenario.sim.foot_penetration_m,
        com_in_base=model.com_in_base,
        foot_radius_m=model.description.foot_radius_m,
    )
    tan_div = math.tan(math.radians(t.divergence_deg))
    w_end = t.length_m * tan_div
    reach, leg = lateral_reach_m(
        kin,
        start.p_base_in_world,
        start.R_base_to_world,
        start.p_feet_in_world,
        math.copysign(1.0, w_end),
        g.min_singular_value,
    )
    if abs(w_end) > reach:
        s_reach = reach / abs(tan_div)
        way = "apart" if w_end > 0 else "together"
        fail(
            "terrain.divergence_deg",
            t.divergence_deg,
            f"the walls move {way} beyond {robot}'s legs within terrain.length_m = "
            f"{t.length_m:g} m: from {s_reach:.2f} m along the axis each wall is more than "
            f"{reach:.3f} m {'out' if w_end > 0 else 'in'}, the most the legs span from the "
            f"stance of gait.stance_width_m = {g.stance_width_m} ({leg} first); at "
            f"{t.length_m:g} m the feet would be {abs(w_end) - reach:.3f} m beyond it; valid "
            f"here: |divergence_deg| <= {math.degrees(math.atan(reach / t.length_m)):.2f} (or a "
            f"shorter terrain.length_m)",
        )


__all__ = ["check_terrain_for_robot", "lateral_reach_m", "min_turn_radius_m"]

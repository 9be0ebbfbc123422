"""The static-walk planner run open loop, on its own references as the estimate (checks, plots).

No simulator: contact is a foot's reference centre within reach of a terrain's surface.
"""

from __future__ import annotations

import numpy as np

from steepwalk.planning.gait import State
from steepwalk.planning.motion_reference import MotionReference
from steepwalk.planning.static_walk import StaticWalkPlanner
from steepwalk.terrain import TerrainGeometry


def run_open_loop(
    planner: StaticWalkPlanner,
    duration_s: float,
    dt_s: float,
    true_terrain: TerrainGeometry | None = None,
    t0_s: float = 0.0,
) -> list[MotionReference]:
    """Run the planner on its own references as the "estimate", for checks and plots.

    Contact of a foot is detected when its reference centre is within ``foot_radius_m -
    penetration_m`` (+ 0.1 mm) of ``true_terrain`` (default: the planner's terrain). The planner
    must have been :meth:`StaticWalkPlanner.reset`; the walk is started at ``t0_s``.

    Returns:
        A copy of the reference at every cycle, the first at ``t0_s``.
    """
    terrain = true_terrain or planner.terrain
    threshold = planner.foot_radius_m - planner.penetration_m + 1e-4
    planner.start(t0_s)
    out = []
    t = t0_s
    r = planner.ref
    n_steps = int(round(duration_s / dt_s))
    for k in range(n_steps + 1):
        t = t0_s + k * dt_s
        contact = np.array([terrain.signed_distance(p) <= threshold for p in r.p_feet_des_in_world])
        planner.update(
            t,
            r.p_base_in_world.copy(),
            r.R_base_to_world_des.copy(),
            r.com_in_world.copy(),
            r.p_feet_des_in_world.copy(),
            contact,
        )
        out.append(r.copy())
        if r.state is State.DONE:
            break
    return out


__all__ = ["run_open_loop"]

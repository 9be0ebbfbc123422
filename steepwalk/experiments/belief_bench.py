"""Timing of the controller's terrain beliefs (``steepwalk bench``'s terrain table).

What a belief costs per control cycle is its ``update`` (the estimate's feet and contacts) and
the planner's one query of the four feet's normals (:meth:`normals_at`; footholds and the CoM
height ask :meth:`face_at` and :meth:`footing_height_at` at phase changes only). The touch
belief is timed after a whole groove50 walk's touchdowns (72 steps, feet 0.45 m from the
mid-plane, every other foothold 5 cm down the wall), a touchdown (record and refits) apart; the
map belief on a 5 cm map of the groove; the told planar terrain for comparison.
"""

from __future__ import annotations

import math
import time

import numpy as np

from steepwalk.estimation.map_terrain import MapTerrain
from steepwalk.estimation.touch_terrain import TouchTerrain
from steepwalk.experiments.bench import time_call
from steepwalk.terrain import TerrainGeometry

_THETA = math.radians(50.0)
_WORLD = TerrainGeometry("groove", _THETA)
_R_EFF = 0.02  # HyQ's foot radius less the planned penetration, m


def walk_touchdowns(
    steps_per_leg: int = 18, explore_m: float = 0.05, width_m: float = 0.45
) -> list[tuple[int, np.ndarray]]:
    """Touchdowns ``(leg, foot centre (3,))`` of a straight walk in the 50 deg groove.

    Each leg steps 0.14 m forward per step (2.5 m in 18 steps), every other foothold
    ``explore_m`` down the wall; the foot centres are ``_R_EFF`` above the true walls.
    """
    touches = []
    for k in range(steps_per_leg):
        up = explore_m * (k % 2)
        for leg, (x0, side) in enumerate(((0.37, 1), (-0.37, 1), (0.37, -1), (-0.37, -1))):
            y = side * (width_m - up * math.cos(_THETA))
            p = np.array([x0 + 0.14 * k, y, abs(y) * math.tan(_THETA)])
            touches.append((leg, p + _R_EFF * _WORLD.normal_at(p)))
    return touches


def belief_bench_rows(repeats: int = 2000) -> list[dict]:
    """Rows ``{name, median_us, p99_us, n}`` of the beliefs' per-cycle costs."""
    touch = TouchTerrain(TerrainGeometry("groove", _THETA + math.radians(10.0)), _R_EFF)
    touches = walk_touchdowns()
    for leg, p in touches[:-1]:
        touch.add_touch(leg, p)
    feet = np.array([p for _, p in touches[-8:-4]])
    down = np.ones(4, dtype=bool)
    out = np.empty((4, 3))
    touch.update(feet, down, down)

    def touch_cycle(_k):
        touch.update(feet, down, down)
        touch.normals_at(feet, out)

    grid = MapTerrain(_WORLD, resolution_m=0.05, noise_m=0.005, fit_radius_m=0.1)
    rows = [
        ("touch: update + normals of the 4 feet (a walk's 72 touches)", touch_cycle, repeats),
        ("map: normals of the 4 feet", lambda _k: grid.normals_at(feet, out), repeats),
        ("given: normals of the 4 feet (planar groove)", lambda _k: _WORLD.normals_at(feet, out),
         repeats),
    ]  # fmt: skip
    timed = [{"name": n, **time_call(fn, r, warmup=min(50, r))} for n, fn, r in rows]
    timed.insert(1, {"name": "touch: the walk's last touchdown (record, fit, refits around it)",
                     **_touchdown_times(touches, max(3, min(20, repeats // 100)))})  # fmt: skip
    return timed


def _touchdown_times(touches: list, repeats: int) -> dict:
    """The last touchdown of ``touches`` recorded on a belief holding the others, us."""
    samples = np.empty(repeats)
    for k in range(repeats):
        belief = TouchTerrain(TerrainGeometry("groove", _THETA + math.radians(10.0)), _R_EFF)
        for leg, p in touches[:-1]:
            belief.add_touch(leg, p)
        leg, p = touches[-1]
        t0 = time.perf_counter_ns()
        belief.add_touch(leg, p)
        samples[k] = (time.perf_counter_ns() - t0) * 1e-3
    return {"median_us": float(np.median(samples)), "p99_us": float(np.percentile(samples, 99)),
            "n": repeats}  # fmt: skip


__all__ = ["belief_bench_rows", "walk_touchdowns"]

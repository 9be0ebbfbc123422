"""How far the controller's terrain was from the truth: ``normal_error_deg``, ``heading_error_deg``.

Both are ``summary.json`` contract fields, sampled at the log's rate (every ``LOG_PERIOD_S``,
from ground truth, after the step, as the log row is):

* ``normal_error_deg``: ``{median, p95, max}`` over the samples and the stance feet (the
  planner's stance intent) of the angle between the normal the QP used for that foot (the
  planner's reference normal, or the vertical one of the ``wbc_flat`` baseline) and the true
  surface normal at the foot; None when no foot was in stance.
* ``heading_error_deg``: the largest absolute yaw of the true trunk from the walking axis, deg:
  on a terrain with an axis (a shaped groove, :class:`~steepwalk.shaped_terrain.AxisTerrain`)
  the axis heading at the trunk's place (a turn's arc), elsewhere world +x (the straight
  terrains' axis).
"""

from __future__ import annotations

import math

import numpy as np

from steepwalk.terrain import Terrain

_VERTICAL = np.array([0.0, 0.0, 1.0])


class TerrainErrors:
    """The normal and heading errors of a run (see the module docstring).

    Args:
        world: the true terrain.
        capacity: samples expected (grown as needed).
    """

    def __init__(self, world: Terrain, capacity: int = 1024) -> None:
        self.world = world
        self._p_feet = np.empty((capacity, 4, 3))
        self._stance = np.empty((capacity, 4), dtype=bool)
        self._used = np.empty((capacity, 4, 3))
        self._n = 0
        self.max_heading_error_deg = 0.0
        self._axis = getattr(world, "axis_coordinates", None)  # (x, y) -> (s, d, heading)

    def update(
        self,
        p_feet_in_world: np.ndarray,
        R_base_to_world: np.ndarray,
        stance: np.ndarray,
        normals_used_in_world: np.ndarray,
        p_base_in_world: np.ndarray | None = None,
    ) -> None:
        """Add one sample (kept; the angles are taken at once, off the loop, when asked for).

        Args:
            p_feet_in_world: (4, 3) true foot centres, m, world.
            R_base_to_world: true trunk orientation (3, 3).
            stance: (4,) the feet the QP loaded (the planner's stance intent).
            normals_used_in_world: (4, 3) the normals the QP used, world.
            p_base_in_world: the true trunk's place (3,), m: where the axis heading is read
                on a terrain with an axis (None: its heading at the axis' start).
        """
        R = R_base_to_world
        yaw = math.atan2(R[1, 0], R[0, 0])
        if self._axis is not None:
            x, y = (0.0, 0.0) if p_base_in_world is None else p_base_in_world[:2]
            yaw -= self._axis(float(x), float(y))[2]
            yaw = math.atan2(math.sin(yaw), math.cos(yaw))
        yaw = abs(math.degrees(yaw))
        if yaw > self.max_heading_error_deg:
            self.max_heading_error_deg = yaw
        n = self._n
        if n == len(self._stance):
            self._p_feet, self._stance, self._used = (
                np.concatenate([a, np.empty_like(a)])
                for a in (self._p_feet, self._stance, self._used)
            )
        self._p_feet[n] = p_feet_in_world
        self._stance[n] = stance
        self._used[n] = normals_used_in_world
        self._n = n + 1

    @property
    def angles_deg(self) -> np.ndarray:
        """Every sampled stance foot's normal error, deg (sample by sample, legs in order)."""
        stance = self._stance[: self._n]
        p = self._p_feet[: self._n][stance]
        if len(p) == 0:
            return np.empty(0)
        true_n = self.world.normals_at(p)
        used = self._used[: self._n][stance]
        cos = np.einsum("ij,ij->i", true_n, used) / np.linalg.norm(used, axis=1)
        return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))

    def normal_error_deg(self) -> dict:
        """``{median, p95, max}`` of the normal errors, deg (each None without a sample)."""
        a = self.angles_deg
        if a.size == 0:
            return {"median": None, "p95": None, "max": None}
        return {
            "median": float(np.median(a)),
            "p95": float(np.percentile(a, 95)),
            "max": float(a.max()),
        }


def normals_used(ref, controller) -> np.ndarray:
    """The normals (4, 3) the controller's QP uses: the reference's, or vertical (``wbc_flat``)."""
    if getattr(controller, "vertical_normals", False):
        return np.tile(_VERTICAL, (len(ref.normals_in_world), 1))
    return ref.normals_in_world


__all__ = ["TerrainErrors", "normals_used"]

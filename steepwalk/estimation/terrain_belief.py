"""The controller's belief of the terrain (``controller.terrain_model``): given, map or touch.

* ``given``: the terrain the scenario tells the controller (the true one with
  ``slope_error_deg``; ``normal_error_deg`` tilts its normals alone): the paper's experiment,
  nothing estimated. :func:`make_terrain_belief` returns None (the planner holds the told
  terrain itself, as before).
* ``map``: :class:`~steepwalk.estimation.map_terrain.MapTerrain`, a noisy height map of the
  true surface with normals from local plane fits (a depth camera).
* ``touch``: :class:`~steepwalk.estimation.touch_terrain.TouchTerrain`, the told terrain as a
  prior, corrected by plane fits through the touchdowns (proprioception).

On a shaped groove the belief's axis (heading, distance, the footholds' places across the
groove) is the told terrain's (:class:`_AxisOfTold`).

A belief implements the :class:`~steepwalk.terrain.Terrain` protocol, so the planner holds it
as its terrain: the contact normals of every QP row, the footholds, the swing directions and
the CoM height reference (eq. 14's) all come from it. Each control cycle the runner feeds it
the estimate (:class:`TerrainBelief`'s ``update``: the estimated feet and their detected
contacts).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from steepwalk.estimation.config import TerrainBeliefConfig
from steepwalk.estimation.map_terrain import MapTerrain
from steepwalk.estimation.touch_terrain import TouchTerrain
from steepwalk.shaped_terrain import AxisTerrain
from steepwalk.terrain import Terrain


@runtime_checkable
class TerrainBelief(Terrain, Protocol):
    """A :class:`~steepwalk.terrain.Terrain` that the estimate updates every control cycle."""

    def update(
        self, p_feet_in_world: np.ndarray, contact: np.ndarray, planned_stance: np.ndarray
    ) -> int:
        """Take one cycle's estimate; return the touchdowns recorded.

        Args:
            p_feet_in_world: (4, 3) estimated foot centres, m, world.
            contact: (4,) detected contacts.
            planned_stance: (4,) the planner's stance intent of the last cycle.
        """

    def summary(self) -> dict:
        """What the belief has learnt, for ``summary.json`` (``terrain_belief``)."""


class _AxisOfTold:
    """The groove axis of a belief: the told terrain's (its axis queries forwarded).

    A shaped groove's axis (:class:`~steepwalk.shaped_terrain.AxisTerrain`) carries the walk's
    heading, its distance and the footholds' places across the groove; a belief estimates the
    surface and its normals, not the axis, so it answers these queries with the told terrain's
    (``given``'s, ``touch``'s prior). Estimating the axis from the two walls' footholds is
    not done.
    """

    _axis: AxisTerrain

    def axis_coordinates(self, x_m: float, y_m: float) -> tuple[float, float, float]:
        """``(s, d, heading)`` of the told terrain's axis."""
        return self._axis.axis_coordinates(x_m, y_m)

    def point_from_axis(self, s_m: float, d_m: float) -> np.ndarray:
        """The told axis's world point (x, y) at ``s_m``, ``d_m``."""
        return self._axis.point_from_axis(s_m, d_m)

    def wall_offset_at_s(self, s_m: float) -> float:
        """The told walls' offset from the axis at ``s_m``, m."""
        return self._axis.wall_offset_at_s(s_m)

    def midline_height_at(self, x_m: float, y_m: float) -> float:
        """The told axis's height near (x, y), m."""
        return self._axis.midline_height_at(x_m, y_m)


class _TouchTerrainOnAxis(_AxisOfTold, TouchTerrain):
    """``touch`` on a terrain with an axis."""


class _MapTerrainOnAxis(_AxisOfTold, MapTerrain):
    """``map`` on a terrain with an axis."""


def make_terrain_belief(
    config: TerrainBeliefConfig,
    told: Terrain,
    world: Terrain,
    contact_offset_m: float,
    seed: int = 0,
) -> TerrainBelief | None:
    """The belief of ``config.terrain_model``; None for ``given`` (the told terrain is used).

    Args:
        config: the ``terrain_model`` and its settings.
        told: the terrain the controller is told (``given``'s terrain, ``touch``'s prior).
        world: the true terrain (``map`` samples its heights, as a camera would see them).
        contact_offset_m: ``touch``: height of a foot centre above the surface at a
            touchdown, m (foot radius less the planned penetration).
        seed: ``map``: the noise's seed.
    """
    on_axis = isinstance(told, AxisTerrain)
    if config.terrain_model == "map":
        belief = (_MapTerrainOnAxis if on_axis else MapTerrain)(
            world,
            resolution_m=config.map_resolution_m,
            noise_m=config.map_noise_m,
            fit_radius_m=config.map_fit_radius_m,
            seed=seed,
        )
    elif config.terrain_model == "touch":
        belief = (_TouchTerrainOnAxis if on_axis else TouchTerrain)(
            told,
            contact_offset_m,
            prior_weight_m2=config.touch_prior_weight_m2,
            fit_radius_m=config.touch_fit_radius_m,
            bottom_anchor=config.touch_bottom_anchor,
            same_leg=config.touch_fit_same_leg,
        )
    else:
        return None
    if on_axis:
        belief._axis = told
    return belief


__all__ = ["TerrainBelief", "make_terrain_belief"]

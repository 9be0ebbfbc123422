"""The controller's belief of the terrain (``controller.terrain_model``): given, map or touch.

* ``given``: the terrain the scenario tells the controller (the true one with
  ``slope_error_deg``; ``normal_error_deg`` tilts its normals alone): the paper's experiment,
  nothing estimated. :func:`make_terrain_belief` returns None (the planner holds the told
  terrain itself, as before).
* ``map``: :class:`~steepwalk.estimation.map_terrain.MapTerrain`, a noisy height map of the
  true surface with normals from local plane fits (a depth camera).
* ``touch``: :class:`~steepwalk.estimation.touch_terrain.TouchTerrain`, the told terrain as a
  prior, corrected by plane fits through the touchdowns (proprioception).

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
    if config.terrain_model == "map":
        return MapTerrain(
            world,
            resolution_m=config.map_resolution_m,
            noise_m=config.map_noise_m,
            fit_radius_m=config.map_fit_radius_m,
            seed=seed,
        )
    if config.terrain_model == "touch":
        return TouchTerrain(
            told,
            contact_offset_m,
            prior_weight_m2=config.touch_prior_weight_m2,
            fit_radius_m=config.touch_fit_radius_m,
        )
    return None


__all__ = ["TerrainBelief", "make_terrain_belief"]

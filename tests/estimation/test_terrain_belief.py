"""The factory of the controller's terrain belief (controller.terrain_model)."""

import math

import numpy as np

from steepwalk.estimation.config import TerrainBeliefConfig
from steepwalk.estimation.map_terrain import MapTerrain
from steepwalk.estimation.terrain_belief import TerrainBelief, make_terrain_belief
from steepwalk.estimation.touch_terrain import TouchTerrain
from steepwalk.terrain import TerrainGeometry

WORLD = TerrainGeometry.from_degrees("groove", 50.0)
TOLD = TerrainGeometry.from_degrees("groove", 60.0)


def test_given_builds_nothing():
    """given: no belief (the planner keeps the told terrain, the paper's experiment)."""
    assert make_terrain_belief(TerrainBeliefConfig(), TOLD, WORLD, 0.02) is None


def test_touch_starts_from_the_told_terrain():
    """touch: a TouchTerrain on the told prior with the configured fit settings."""
    cfg = TerrainBeliefConfig(terrain_model="touch", touch_prior_weight_m2=1e-3)
    b = make_terrain_belief(cfg, TOLD, WORLD, 0.02)
    assert isinstance(b, TouchTerrain) and isinstance(b, TerrainBelief)
    assert b.prior is TOLD and b.prior_weight_m2 == 1e-3 and b.contact_offset_m == 0.02
    p = np.array([[0.3, 0.45, 0.6]])
    assert np.array_equal(b.normals_at(p), TOLD.normals_at(p))


def test_map_samples_the_world_not_the_told_terrain():
    """map: a MapTerrain of the true surface (the told error plays no part), seeded."""
    cfg = TerrainBeliefConfig(terrain_model="map", map_noise_m=0.0, map_resolution_m=0.1,
                              map_fit_radius_m=0.2)  # fmt: skip
    b = make_terrain_belief(cfg, TOLD, WORLD, 0.02, seed=3)
    assert isinstance(b, MapTerrain) and isinstance(b, TerrainBelief)
    n = b.normal_at(np.array([0.3, 0.45, 0.6]))
    assert math.degrees(math.acos(min(1.0, n @ WORLD.faces[0].normal))) < 1e-6


def test_a_belief_on_a_turning_groove_answers_with_the_told_axis():
    """On a shaped groove with an axis, touch and map forward the axis queries to the told one."""
    from steepwalk.shaped_terrain import AxisTerrain, terrain_from_config
    from steepwalk.terrain import TerrainConfig

    turn = terrain_from_config(TerrainConfig(turn_deg=30.0, turn_radius_m=2.0))
    for model in ("touch", "map"):
        belief = make_terrain_belief(TerrainBeliefConfig(terrain_model=model), turn, turn, 0.02)
        assert isinstance(belief, AxisTerrain)
        for x, y in ((0.2, 0.1), (1.5, 0.3), (3.0, 1.2)):
            assert belief.axis_coordinates(x, y) == turn.axis_coordinates(x, y)
        assert belief.wall_offset_at_s(1.0) == turn.wall_offset_at_s(1.0)
    planar = make_terrain_belief(TerrainBeliefConfig(terrain_model="touch"), TOLD, WORLD, 0.02)
    assert not isinstance(planar, AxisTerrain)

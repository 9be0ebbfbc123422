"""The controller's belief errors: where each one acts, and nothing when they are zero."""

import math

import numpy as np
import pytest

from steepwalk.errors import ConfigError
from steepwalk.experiments.beliefs import (
    BeliefErrors,
    believed_model,
    believed_normals_terrain,
    believed_terrain,
)
from steepwalk.robot.model import HyqModel
from steepwalk.shaped_terrain import ShapedTerrain, terrain_from_config
from steepwalk.terrain import TerrainConfig


def test_slope_error_tilts_the_told_terrain():
    """The told groove is the true one with slope_error_deg added to its walls."""
    told = believed_terrain(TerrainConfig(theta_deg=50.0), BeliefErrors(slope_error_deg=-5.0))
    assert told.kind == "groove" and told.theta_rad == pytest.approx(math.radians(45.0))


def test_normal_error_gives_a_normals_terrain_only_when_set():
    """No normal error: no separate normals; with one, the same kind tilted by the error."""
    told = believed_terrain(TerrainConfig(), BeliefErrors())
    assert believed_normals_terrain(told, BeliefErrors()) is None
    tilted = believed_normals_terrain(told, BeliefErrors(normal_error_deg=10.0))
    assert tilted.kind == told.kind
    assert tilted.theta_rad == pytest.approx(told.theta_rad + math.radians(10.0))


def test_a_shaped_terrain_is_told_exactly_with_the_slope_error_on_every_inclination():
    """Shape keys set: the told terrain is the shaped one, both inclinations offset."""
    cfg = TerrainConfig(theta_deg=40.0, theta_end_deg=55.0, roughness_m=0.01)
    told = believed_terrain(cfg, BeliefErrors(slope_error_deg=5.0))
    assert isinstance(told, ShapedTerrain)
    assert told.theta_rad == pytest.approx(math.radians(45.0))
    assert told.theta_end_rad == pytest.approx(math.radians(60.0))
    exact = believed_terrain(cfg, BeliefErrors())
    assert exact.height_at(1.0, 0.5) == terrain_from_config(cfg).height_at(1.0, 0.5)


def test_a_normal_error_on_a_shaped_terrain_is_refused():
    """normal_error_deg tilts faces; a shaped terrain has none: a ConfigError names the key."""
    told = believed_terrain(TerrainConfig(roughness_m=0.01), BeliefErrors())
    with pytest.raises(ConfigError, match=r"controller\.normal_error_deg = 5\.0 is invalid"):
        believed_normals_terrain(told, BeliefErrors(normal_error_deg=5.0))


def test_com_offset_moves_the_models_com():
    """The model's CoM in the base frame moves by the offset; errors beyond 0.2 m are refused."""
    q = np.array([-0.2, 0.7, -1.4, -0.2, -0.7, 1.4] * 2)
    moved = believed_model(BeliefErrors(com_offset_x_m=0.02), 0.0).com_in_base(q)
    np.testing.assert_allclose(moved - HyqModel().com_in_base(q), [0.02, 0, 0], atol=1e-12)
    with pytest.raises(ConfigError, match=r"controller.com_offset_y_m = 0.3 is invalid"):
        BeliefErrors(com_offset_y_m=0.3)


def test_nuisance_model_errors_reach_the_controller_model():
    """nuisance.model_mass_error_rel perturbs the believed model's links; zero leaves them."""
    from steepwalk.sim.config import NuisanceConfig

    plain = believed_model(BeliefErrors(), 0.0, nuisance=NuisanceConfig())
    wrong = believed_model(
        BeliefErrors(), 0.0, nuisance=NuisanceConfig(model_mass_error_rel=0.1, seed=1)
    )
    np.testing.assert_array_equal(plain.body_inertias, HyqModel().body_inertias)
    r = wrong.body_inertias[:, 0] / plain.body_inertias[:, 0]
    assert np.all(np.abs(r - 1) <= 0.1) and np.any(r != 1)

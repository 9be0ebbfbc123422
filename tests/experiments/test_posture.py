"""The posture optimiser: its posture holds every support statically, in the cones and limits."""

from __future__ import annotations

import numpy as np
import pytest

from steepwalk.errors import ConfigError
from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.posture import (
    BOUNDS,
    VARIABLES,
    PostureProblem,
    apply_posture,
    scenario_posture,
)
from steepwalk.experiments.static_limits import three_foot_ratio
from steepwalk.robot.model import HyqModel
from steepwalk.terrain import TerrainGeometry
from tests.statics import rnea_torques

MU = 0.5


@pytest.fixture(scope="module")
def groove60():
    """The optimised posture of groove60 (the controller's mu 0.5) and its problem."""
    scenario = load_scenario("groove60", ["gait.posture=min_torque"])
    model = HyqModel()
    problem = PostureProblem(model, TerrainGeometry.from_degrees("groove", 60.0), MU, 0.002, 0.09)
    return scenario, problem, scenario_posture(scenario)


def test_optimised_posture_lowers_the_peak_torque_ratio_below_the_limits(groove60):
    """At 60 deg the given posture needs > 1 x the limits on three feet; the optimised one < 1."""
    _, _, result = groove60
    assert result.start_ratio > 1.0 > result.ratio
    for v in VARIABLES:
        lo, hi = BOUNDS[v]
        assert lo - 1e-9 <= result.values[v] <= hi + 1e-9


def test_every_support_of_the_posture_is_in_equilibrium_in_the_cones_and_limits(groove60):
    """RNEA with the LP's foot forces: base wrench 0, |tau_j| <= ratio tau_max, |f_t| <= mu f_n."""
    _, problem, result = groove60
    model = problem.model
    limit = model.description.torque_limit_nm
    for legs, q, normals in problem.supports(result.values):
        t, _, forces = three_foot_ratio(model, q, legs, normals, MU)
        tau = rnea_torques(model, q, forces, legs)
        np.testing.assert_allclose(tau[:6], 0.0, atol=1e-5)  # the base in equilibrium
        assert np.all(np.abs(tau[6:]) <= t * limit + 1e-5) and t <= result.ratio + 1e-9
        n = normals[list(legs)]
        fn = np.einsum("ij,ij->i", forces, n)
        ft = np.linalg.norm(forces - fn[:, None] * n, axis=1)
        assert np.all(fn > 0) and np.all(ft <= MU * fn + 1e-6)


def test_apply_posture_replaces_the_gait_posture_only_when_asked(groove60):
    """gait.posture=given keeps the scenario; min_torque writes the optimised values into gait."""
    scenario, _, result = groove60
    given = load_scenario("groove60", ["gait.posture=given"])
    assert apply_posture(given) is given
    applied = apply_posture(scenario)
    assert {v: getattr(applied.gait, v) for v in VARIABLES} == result.values
    assert applied.gait.t_load_s == given.gait.t_load_s


def test_posture_key_is_checked():
    """An unknown gait.posture names the key and the valid values."""
    with pytest.raises(ConfigError, match=r"gait.posture = 'best' is invalid: must be one of"):
        load_scenario("groove60", ["gait.posture=best"])

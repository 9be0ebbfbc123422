"""The summary's normal_error_deg and heading_error_deg."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from steepwalk.experiments.terrain_errors import TerrainErrors, normals_used
from steepwalk.shaped_terrain import terrain_from_config
from steepwalk.terrain import TerrainConfig, TerrainGeometry

GROOVE = TerrainGeometry.from_degrees("groove", 50.0)
FEET = np.array(
    [[0.37, 0.45, 0.56], [-0.37, 0.45, 0.56], [0.37, -0.45, 0.56], [-0.37, -0.45, 0.56]]
)


def _yaw(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def test_a_told_slope_error_is_the_normal_error():
    """Normals from a groove told 10 deg steeper are 10 deg off at every stance foot."""
    told = TerrainGeometry.from_degrees("groove", 60.0)
    e = TerrainErrors(GROOVE)
    stance = np.array([True, True, False, True])
    for _ in range(3):
        e.update(FEET, np.eye(3), stance, told.normals_at(FEET))
    assert e.angles_deg.size == 9  # three samples of three stance feet
    for v in e.normal_error_deg().values():
        assert v == pytest.approx(10.0, abs=1e-9)


def test_exact_normals_and_no_stance():
    """The true normals give 0; samples without a stance foot add nothing (None if all)."""
    e = TerrainErrors(GROOVE)
    assert e.normal_error_deg() == {"median": None, "p95": None, "max": None}
    e.update(FEET, np.eye(3), np.zeros(4, dtype=bool), GROOVE.normals_at(FEET))
    assert e.angles_deg.size == 0
    e.update(FEET, np.eye(3), np.ones(4, dtype=bool), GROOVE.normals_at(FEET))
    assert e.normal_error_deg()["max"] == pytest.approx(0.0, abs=1e-6)


def test_heading_error_is_the_largest_yaw_from_x():
    """heading_error_deg is the largest |yaw| of the trunk over the samples, either side."""
    e = TerrainErrors(GROOVE)
    for deg in (1.0, -3.5, 2.0):
        e.update(FEET, _yaw(deg), np.zeros(4, dtype=bool), GROOVE.normals_at(FEET))
    assert e.max_heading_error_deg == pytest.approx(3.5)


def test_heading_error_on_a_turn_is_from_the_axis_heading_there():
    """On a turning groove the heading error is the yaw from the axis' heading at the trunk.

    A 30 deg left turn: a trunk turned 30 deg past the arc is on the axis heading (no error),
    one still pointing along world x is 30 deg off; before the turn, x is the axis.
    """
    turn = terrain_from_config(TerrainConfig(turn_deg=30.0, turn_radius_m=2.0))
    end = turn.point_from_axis(3.0, 0.0)
    e = TerrainErrors(turn)
    e.update(FEET, _yaw(30.0), np.zeros(4, dtype=bool), GROOVE.normals_at(FEET), [*end, 0.6])
    e.update(FEET, _yaw(0.0), np.zeros(4, dtype=bool), GROOVE.normals_at(FEET), [0.1, 0.0, 0.6])
    assert e.max_heading_error_deg == pytest.approx(0.0, abs=1e-6)
    e.update(FEET, _yaw(0.0), np.zeros(4, dtype=bool), GROOVE.normals_at(FEET), [*end, 0.6])
    assert e.max_heading_error_deg == pytest.approx(30.0, abs=1e-6)


def test_baseline_two_uses_vertical_normals():
    """For the wbc_flat baseline (theta = 0) the QP's normals are vertical, not the planner's."""
    ref = SimpleNamespace(normals_in_world=GROOVE.normals_at(FEET))
    flat = normals_used(ref, SimpleNamespace(vertical_normals=True))
    np.testing.assert_array_equal(flat, np.tile([0.0, 0.0, 1.0], (4, 1)))
    assert normals_used(ref, SimpleNamespace()) is ref.normals_in_world

"""The shaped terrain's checks against the robot (steepwalk.experiments.terrain_reach)."""

from __future__ import annotations

import pytest

from steepwalk.errors import ConfigError
from steepwalk.experiments.config import load_scenario


def test_the_shaped_scenarios_pass_their_checks():
    """The three shaped scenarios load (their walls stay within HyQ's reach)."""
    for name in ("groove50-irregular", "groove50-diverging", "groove-steepening"):
        assert load_scenario(name).terrain.kind == "groove"


def test_walls_diverging_beyond_reach_are_rejected_saying_where_and_by_how_much():
    """5 deg over 4 m: the message names the key, where the legs give out and the excess."""
    with pytest.raises(ConfigError, match=r"terrain\.divergence_deg = 5\.0 is invalid") as info:
        load_scenario("groove50", ["terrain.divergence_deg=5"])
    msg = str(info.value)
    assert "m along the axis" in msg and "beyond it" in msg and "|divergence_deg| <=" in msg


def test_a_shorter_groove_admits_the_same_divergence():
    """The check is within terrain.length_m: 5 deg over 1.5 m stays within reach."""
    assert load_scenario("groove50", ["terrain.divergence_deg=5", "terrain.length_m=1.5"])


def test_a_turn_tighter_than_the_robot_is_rejected():
    """A 0.5 m radius is below HyQ's 0.585 m (trunk centre to its farthest foot)."""
    with pytest.raises(
        ConfigError, match=r"terrain\.turn_radius_m = 0\.5 is invalid: must be >= 0\.585"
    ):
        load_scenario("groove50", ["terrain.turn_deg=30", "terrain.turn_radius_m=0.5"])

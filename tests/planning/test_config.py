"""The [gait] section: Table 1 defaults, and legs looked up by name."""

import pytest

from steepwalk.errors import ConfigError
from steepwalk.planning.config import GaitConfig


def test_defaults_are_table_1():
    """Sequence RH, RF, LH, LF; t_mcom 4 s, t_load 2.5 s, t_sw 2 s; stepH 0.1 m."""
    g = GaitConfig()
    assert g.sequence == ("RH", "RF", "LH", "LF")
    assert (g.t_move_com_s, g.t_load_s, g.t_swing_s, g.step_height_m) == (4.0, 2.5, 2.0, 0.1)


def test_unknown_leg_and_bad_timing_are_refused():
    """An unknown leg in the sequence and a zero swing time name gait.<key>."""
    with pytest.raises(ConfigError, match=r"gait.sequence = \('XX',\) is invalid: unknown leg"):
        GaitConfig(sequence=("XX",))
    with pytest.raises(ConfigError, match=r"gait.t_swing_s = 0.0 is invalid"):
        GaitConfig(t_swing_s=0.0)


def test_reference_rate_defaults_to_every_cycle_and_rejects_zero():
    """gait.reference_rate_hz is 1000 (every 1 ms cycle) by default; 0 Hz names the key."""
    assert GaitConfig().reference_rate_hz == 1000.0
    with pytest.raises(
        ConfigError, match=r"gait.reference_rate_hz = 0.0 is invalid: .*\[1, 1e\+06\]"
    ):
        GaitConfig(reference_rate_hz=0.0)

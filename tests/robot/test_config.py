"""The [robot] section: torque limits on or off, and their validation."""

import numpy as np
import pytest

from steepwalk.errors import ConfigError
from steepwalk.robot.config import RobotConfig


def test_limits_are_an_array_when_on_and_none_when_off():
    """joint_torque_limits_nm gives n_joints copies of the limit, or None with limits off."""
    np.testing.assert_array_equal(RobotConfig().joint_torque_limits_nm(12), np.full(12, 150.0))
    assert RobotConfig(torque_limits="off").joint_torque_limits_nm(12) is None


def test_bad_values_name_the_key():
    """An unknown switch or a non-positive limit is refused with the robot.<key> message."""
    with pytest.raises(ConfigError, match=r"robot.torque_limits = 'maybe' is invalid"):
        RobotConfig(torque_limits="maybe")
    with pytest.raises(ConfigError, match=r"robot.torque_limit_nm = 0.0 is invalid"):
        RobotConfig(torque_limit_nm=0.0)

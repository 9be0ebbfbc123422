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


def test_robot_name_selects_the_urdfs_limits():
    """robot.name picks the robot; its limits are the URDF's unless torque_limit_nm overrides."""
    go2 = RobotConfig(name="go2")
    np.testing.assert_array_equal(go2.joint_torque_limits_nm(12), np.tile([23.7, 23.7, 45.43], 4))
    np.testing.assert_array_equal(
        RobotConfig(name="go2", torque_limit_nm=20.0).limits_nm(), np.full(12, 20.0)
    )
    assert (
        go2.max_torque_limit_nm() == 45.43
        and RobotConfig(torque_limits="off").max_torque_limit_nm() is None
    )
    with pytest.raises(ValueError, match="12 joints, not 8"):
        go2.joint_torque_limits_nm(8)


def test_unknown_robot_name_is_rejected():
    """An unknown robot.name is refused with a message listing the valid robots."""
    valid = "'hyq', 'go2', 'go1', 'a1', 'anymal_c', 'b1'"
    with pytest.raises(
        ConfigError, match=rf"robot.name = 'go3' is invalid: must be one of {valid}"
    ):
        RobotConfig(name="go3")

"""The robot boundary: HyQ's description agrees with its naming, its URDF and its model."""

import numpy as np
import pytest

from steepwalk.robot.description import hyq_description
from steepwalk.robot.leg_kinematics import LegKinematics
from steepwalk.robot.legs import FOOT_RADIUS_M, JOINT_NAMES, LEGS, leg_joint_slice
from steepwalk.robot.model import HyqModel


@pytest.fixture(scope="module")
def hyq():
    return HyqModel()


def test_naming_is_the_legs_module():
    """Legs, joint names, joint slices and foot radius are those of steepwalk.robot.legs."""
    d = hyq_description()
    assert d.legs == LEGS and d.joint_names == JOINT_NAMES and d.foot_radius_m == FOOT_RADIUS_M
    assert (d.n_legs, d.n_joints) == (4, 12)
    assert all(d.leg_joints(leg) == leg_joint_slice(leg) for leg in LEGS)
    with pytest.raises(ValueError, match="unknown leg 'XX'"):
        d.leg_joints("XX")


def test_numbers_are_the_urdf_models(hyq):
    """Limits, mass and hips equal the Pinocchio model's and the leg kinematics' own."""
    d = hyq.description
    assert d is hyq_description()
    np.testing.assert_array_equal(d.torque_limit_nm, hyq.effort_limit_nm)
    np.testing.assert_array_equal(d.q_lower_rad, hyq.q_lower_rad)
    np.testing.assert_array_equal(d.q_upper_rad, hyq.q_upper_rad)
    assert d.mass_kg == hyq.mass_kg
    np.testing.assert_array_equal(d.hip_in_base_m, LegKinematics(hyq.model).hip_in_base)

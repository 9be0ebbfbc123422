"""The robot boundary: each robot's description agrees with its naming, its URDF and its model."""

import math

import numpy as np
import pytest

from steepwalk.errors import ConfigError
from steepwalk.robot.description import ROBOT_NAMES, hyq_description, robot_description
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


# -- every robot of example-robot-data ----------------------------------------------------------
def _urdf(name):
    """(links' total mass, {joint: (parent link, child link, lower, upper, effort)}) by XML."""
    import xml.etree.ElementTree as ET

    root = ET.parse(robot_description(name).urdf_path).getroot()
    mass = sum(float(m.get("value")) for m in root.iter("mass"))
    joints = {}
    for j in root.findall("joint"):
        lim = j.find("limit")
        vals = (
            (0.0, 0.0, 0.0)
            if lim is None
            else (lim.get("lower"), lim.get("upper"), lim.get("effort"))
        )
        joints[j.get("name")] = (j.find("parent").get("link"), j.find("child").get("link"),
                                 *map(float, vals))  # fmt: skip
    return mass, joints


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_every_robot_has_its_urdfs_mass_limits_and_joint_order(name):
    """Mass, joint and torque limits are the URDF's; each leg is a HAA-HFE-KFE chain."""
    d = robot_description(name)
    mass, joints = _urdf(name)
    assert d.mass_kg == pytest.approx(mass, rel=1e-12)
    assert (d.legs, d.n_joints) == (LEGS, 12)
    for k, jname in enumerate(d.urdf_joint_names):
        _, _, lower, upper, effort = joints[jname]
        assert (d.q_lower_rad[k], d.q_upper_rad[k], d.torque_limit_nm[k]) == (lower, upper, effort)
    for i, leg in enumerate(LEGS):
        haa, hfe, kfe = (joints[j] for j in d.urdf_joint_names[3 * i : 3 * i + 3])
        # the chain: HFE hangs below the HAA's link (through fixed links, if any), KFE below HFE
        assert _below(joints, hfe[0], haa[1]) and _below(joints, kfe[0], hfe[1])
        # the leg's slot: front legs' hips ahead of the CoM-less base origin, left legs at +y
        hip = d.hip_in_base_m[i]
        assert np.sign(hip[0]) == (1 if leg[1] == "F" else -1)
        assert np.sign(hip[1]) == (1 if leg[0] == "L" else -1)
    assert 0.01 <= d.foot_radius_m <= 0.05
    assert np.all(d.thigh_length_m > 0.15) and np.all(d.shank_length_m > 0.15)


def _below(joints, link, ancestor):
    """True if ``link`` is ``ancestor`` or hangs from it through fixed joints only."""
    parent_of = {child: (parent, j) for j, (parent, child, *_) in joints.items()}
    while link != ancestor:
        if link not in parent_of:
            return False
        link = parent_of[link][0]
    return True


def test_hyq_is_as_it_was():
    """HyQ's description keeps every number steepwalk used before it read any other robot."""
    d = robot_description("hyq")
    assert d is hyq_description() and d.title == "HyQ"
    assert d.mass_kg == pytest.approx(86.774005, abs=1e-9) and d.foot_radius_m == 0.02175
    np.testing.assert_array_equal(d.torque_limit_nm, np.full(12, 150.0))
    hips = [[0.3735, 0.207], [-0.3735, 0.207], [0.3735, -0.207], [-0.3735, -0.207]]
    np.testing.assert_array_equal(d.hip_in_base_m[:, :2], hips)
    assert d.foot_frames == d.foot_links and not np.any(d.foot_centre_in_link_m)


def test_foot_spheres_come_from_the_collision_geometry():
    """A collision sphere gives radius and centre (ANYmal's is off the link); Go2's mesh its box."""
    assert robot_description("a1").foot_radius_m == 0.02
    anymal = robot_description("anymal_c")
    assert anymal.foot_radius_m == 0.03
    np.testing.assert_array_equal(anymal.foot_centre_in_link_m, np.tile([0, 0, 0.0225], (4, 1)))
    assert anymal.foot_frames["LF"] == "LF_FOOT_centre"
    assert robot_description("go2").foot_radius_m == pytest.approx(0.0206, abs=5e-4)


def test_unknown_robot_is_rejected_listing_the_valid_ones():
    """robot.name = 'spot' raises a ConfigError that names the key and every valid robot."""
    with pytest.raises(ConfigError, match=r"robot.name = 'spot' is invalid.*hyq.*go2.*b1"):
        robot_description("spot")


def test_reach_is_the_straight_legs_hip_to_foot_distance():
    """reach_m: HyQ's 0.08 + 0.35 + 0.346 m; Go2's includes its thigh's lateral offset."""
    assert robot_description("hyq").reach_m == pytest.approx(0.776, abs=1e-12)
    go2 = robot_description("go2")
    assert go2.reach_m == pytest.approx(math.hypot(0.426, 0.0955), abs=1e-9)
    assert go2.leg_length_m == pytest.approx(0.426)

"""The generated MJCF agrees with the Pinocchio model and follows the URDF, for every robot."""

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from steepwalk.robot.config import RobotConfig
from steepwalk.robot.description import ROBOT_NAMES
from steepwalk.robot.legs import FOOT_LINKS, FOOT_RADIUS_M, JOINT_NAMES, LEGS, URDF_JOINT_NAMES
from steepwalk.robot.mjcf import (
    IMU_SITE,
    TRUNK_BODY,
    foot_geom_names,
    matrix_to_quat_wxyz,
    urdf_effort_limits_nm,
)
from steepwalk.robot.model import HyqModel
from steepwalk.robot.urdf_parse import rpy_to_matrix
from steepwalk.sim.config import SimConfig
from steepwalk.sim.frames import (
    mujoco_qpos_from_pinocchio,
    velocity_map_pinocchio_to_mujoco,
)
from steepwalk.sim.world import build_mjcf
from steepwalk.terrain import TerrainGeometry

GROOVE = TerrainGeometry.from_degrees("groove", 50.0)


@pytest.fixture(scope="module")
def mj():
    xml = build_mjcf(GROOVE, 1.0, SimConfig(), RobotConfig(), visual_meshes=False)
    m = mujoco.MjModel.from_xml_string(xml)
    return m, mujoco.MjData(m)


@pytest.fixture(scope="module")
def hyq():
    return HyqModel()


def _random_q(hyq, rng):
    q = hyq.neutral()
    q[:3] = rng.normal(size=3)
    q[3:7] = pin.Quaternion(pin.exp3(rng.normal(size=3))).coeffs()
    q[7:] = rng.uniform(hyq.q_lower_rad, hyq.q_upper_rad)
    return q


def test_joint_and_actuator_order_is_steepwalks(mj):
    """MuJoCo's hinge joints and actuators follow legs.JOINT_NAMES (LF, LH, RF, RH)."""
    m, _ = mj
    assert tuple(m.joint(i).name for i in range(1, m.njnt)) == URDF_JOINT_NAMES
    assert tuple(m.actuator(i).name for i in range(m.nu)) == JOINT_NAMES
    assert m.nq == 19 and m.nv == 18 and m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE


def test_total_mass_matches_pinocchio(mj, hyq):
    """Total mass is the URDF's (fixed links merged), equal to Pinocchio's to 1e-9 kg."""
    m, _ = mj
    assert m.body_subtreemass[m.body(TRUNK_BODY).id] == pytest.approx(hyq.mass_kg, abs=1e-9)
    assert hyq.mass_kg == pytest.approx(86.774, abs=1e-3)


def test_com_feet_and_foot_jacobians_match_pinocchio(mj, hyq):
    """At random configurations, CoM, foot centres and foot Jacobians agree to 1e-6."""
    m, d = mj
    rng = np.random.default_rng(1)
    jacp = np.zeros((3, m.nv))
    for _ in range(10):
        q = _random_q(hyq, rng)
        hyq.update(q)
        d.qpos[:] = mujoco_qpos_from_pinocchio(q)
        mujoco.mj_forward(m, d)
        np.testing.assert_allclose(
            d.subtree_com[m.body(TRUNK_BODY).id], hyq.com_in_world(), atol=1e-6
        )
        T = velocity_map_pinocchio_to_mujoco(d.xmat[m.body(TRUNK_BODY).id].reshape(3, 3))
        for i, leg in enumerate(LEGS):
            g = m.geom(FOOT_LINKS[leg])
            np.testing.assert_allclose(d.geom_xpos[g.id], hyq.foot_position_in_world(i), atol=1e-6)
            mujoco.mj_jac(m, d, jacp, None, d.geom_xpos[g.id], g.bodyid[0])
            np.testing.assert_allclose(jacp @ T, hyq.foot_jacobian_in_world(i), atol=1e-6)


def test_com_jacobian_matches_pinocchio(mj, hyq):
    """The whole-body CoM Jacobian (mj_jacSubtreeCom) equals Pinocchio's to 1e-6."""
    m, d = mj
    q = _random_q(hyq, np.random.default_rng(2))
    d.qpos[:] = mujoco_qpos_from_pinocchio(q)
    mujoco.mj_forward(m, d)
    jac = np.zeros((3, m.nv))
    mujoco.mj_jacSubtreeCom(m, d, jac, m.body(TRUNK_BODY).id)
    T = velocity_map_pinocchio_to_mujoco(d.xmat[m.body(TRUNK_BODY).id].reshape(3, 3))
    J_pin = pin.jacobianCenterOfMass(hyq.model, hyq.data, q)
    np.testing.assert_allclose(jac @ T, J_pin, atol=1e-6)


def test_joint_ranges_and_foot_radius_from_urdf(mj, hyq):
    """Joint ranges equal the URDF's (via Pinocchio) and the foot spheres have r = 0.02175 m."""
    m, _ = mj
    np.testing.assert_allclose(m.jnt_range[1:, 0], hyq.q_lower_rad, atol=1e-12)
    np.testing.assert_allclose(m.jnt_range[1:, 1], hyq.q_upper_rad, atol=1e-12)
    for leg in LEGS:
        assert m.geom(FOOT_LINKS[leg]).size[0] == pytest.approx(FOOT_RADIUS_M)


@pytest.mark.parametrize("limits", ["on", "off"])
def test_actuators_are_torque_motors_with_urdf_limits(limits):
    """Motors have gear 1, range +-150 Nm (the URDF's effort), limited only when limits are on."""
    xml = build_mjcf(GROOVE, 1.0, SimConfig(), RobotConfig(torque_limits=limits), False)
    m = mujoco.MjModel.from_xml_string(xml)
    np.testing.assert_allclose(m.actuator_gear[:, 0], 1.0)
    np.testing.assert_allclose(m.actuator_ctrlrange[:, 1], urdf_effort_limits_nm())
    assert bool(m.actuator_ctrllimited.all()) == (limits == "on")
    assert not m.actuator_ctrllimited.any() or limits == "on"


def test_robot_collides_only_with_terrain(mj):
    """No robot geom pair can collide; every collidable robot geom collides with the terrain."""
    m, _ = mj
    robot = np.flatnonzero(m.geom_bodyid != 0)
    terrain = np.flatnonzero(m.geom_bodyid == 0)
    assert not (m.geom_contype[robot][:, None] & m.geom_conaffinity[robot][None, :]).any()
    colliding = robot[m.geom_contype[robot] != 0]
    names = {m.geom(i).name for i in colliding}
    assert {FOOT_LINKS[leg] for leg in LEGS} <= names
    assert any(n.endswith("_shin") for n in names) and any(n.endswith("_thigh") for n in names)
    assert (m.geom_conaffinity[terrain] & 1).all() and (m.geom_priority[terrain] > 0).all()


def test_imu_site_is_the_urdf_frame(mj):
    """The IMU site sits on the trunk, rotated by pi about y (the URDF's trunk_imu joint)."""
    m, _ = mj
    s = m.site(IMU_SITE)
    assert s.bodyid[0] == m.body(TRUNK_BODY).id
    q = matrix_to_quat_wxyz(rpy_to_matrix(np.array([0.0, -np.pi, 0.0])))
    assert abs(abs(q @ s.quat) - 1.0) < 1e-9


def test_visual_meshes_compile(tmp_path, monkeypatch):
    """With visual meshes the model compiles and the meshes are visual-only."""
    monkeypatch.setenv("STEEPWALK_CACHE", str(tmp_path))
    m = mujoco.MjModel.from_xml_string(build_mjcf(GROOVE, 1.0, SimConfig(), RobotConfig()))
    meshes = np.flatnonzero(m.geom_type == mujoco.mjtGeom.mjGEOM_MESH)
    assert len(meshes) == 13  # trunk + 4 x (hip, thigh, shin)
    assert not m.geom_contype[meshes].any() and not m.geom_conaffinity[meshes].any()


# -- every robot of example-robot-data -----------------------------------------------------------
@pytest.fixture(scope="module", params=ROBOT_NAMES)
def robot_models(request):
    """(RobotConfig, MuJoCo model and data, HyqModel) of one robot, without visual meshes."""
    robot = RobotConfig(name=request.param)
    m = mujoco.MjModel.from_xml_string(build_mjcf(GROOVE, 1.0, SimConfig(), robot, False))
    return robot, m, mujoco.MjData(m), HyqModel(description=robot.description())


def test_every_robot_follows_steepwalks_order_and_the_urdfs_limits(robot_models):
    """Hinges, actuators and sensors in steepwalk's order; ranges and ctrlranges the URDF's."""
    robot, m, _, model = robot_models
    d = robot.description()
    assert tuple(m.joint(i).name for i in range(1, m.njnt)) == d.urdf_joint_names
    assert tuple(m.actuator(i).name for i in range(m.nu)) == JOINT_NAMES
    np.testing.assert_allclose(m.jnt_range[1:, 0], d.q_lower_rad, rtol=1e-11)
    np.testing.assert_allclose(m.jnt_range[1:, 1], d.q_upper_rad, rtol=1e-11)
    np.testing.assert_allclose(m.actuator_ctrlrange[:, 1], d.torque_limit_nm, rtol=1e-11)
    np.testing.assert_array_equal(urdf_effort_limits_nm(robot), d.torque_limit_nm)
    assert m.site_bodyid[m.site(IMU_SITE).id] == m.body(TRUNK_BODY).id
    for g in foot_geom_names(robot):
        assert m.geom(g).size[0] == pytest.approx(d.foot_radius_m, rel=1e-11)


def test_every_robot_agrees_with_pinocchio(robot_models):
    """Mass, CoM, foot centres and foot Jacobians of MuJoCo and Pinocchio agree (1e-9)."""
    robot, m, d, model = robot_models
    assert m.body_subtreemass[m.body(TRUNK_BODY).id] == pytest.approx(model.mass_kg, abs=1e-9)
    rng = np.random.default_rng(2)
    jacp = np.zeros((3, m.nv))
    for _ in range(5):
        q = model.neutral()
        q[:3] = rng.normal(size=3)
        q[3:7] = pin.Quaternion(pin.exp3(rng.normal(size=3))).coeffs()
        q[7:] = rng.uniform(np.maximum(model.q_lower_rad, -3), np.minimum(model.q_upper_rad, 3))
        model.update(q)
        d.qpos[:] = mujoco_qpos_from_pinocchio(q)
        mujoco.mj_forward(m, d)
        trunk = m.body(TRUNK_BODY).id
        np.testing.assert_allclose(d.subtree_com[trunk], model.com_in_world(), atol=1e-9)
        T = velocity_map_pinocchio_to_mujoco(d.xmat[trunk].reshape(3, 3))
        for i, g in enumerate(foot_geom_names(robot)):
            gid = m.geom(g).id
            np.testing.assert_allclose(d.geom_xpos[gid], model.foot_position_in_world(i), atol=1e-9)
            mujoco.mj_jacGeom(m, d, jacp, None, gid)
            np.testing.assert_allclose(jacp @ T, model.foot_jacobian_in_world(i), atol=1e-9)


def test_hyqs_robot_mjcf_is_byte_for_byte_as_before():
    """HyQ's body tree, actuators and sensors hash as before robots were generalised (78d470b)."""
    import hashlib
    import xml.etree.ElementTree as ET

    from steepwalk.robot.mjcf import robot_mjcf

    p = robot_mjcf(RobotConfig(), visual_meshes=False)
    txt = "".join(ET.tostring(e, encoding="unicode") for e in [p.body, *p.actuators, *p.sensors])
    digest = hashlib.sha256(txt.encode()).hexdigest()
    assert digest == "3c0f0efc56730d2c984554337aff20c6ecbecf9f6e1fb249efa03fdf6f2c4daa"

"""The compiled leg chains (steepwalk.robot.leg_chain) against Pinocchio."""

import numpy as np
import pinocchio as pin
import pytest

from steepwalk.robot.description import ROBOT_NAMES, robot_description
from steepwalk.robot.leg_chain import ChainCom, leg_chain_kinematics
from steepwalk.robot.leg_kinematics import LegKinematics
from steepwalk.robot.model import HyqModel


def test_compiled_leg_chain_equals_pinocchio_frames_and_com():
    """leg_chain_kinematics: Pinocchio's feet, frame Jacobians, CoM and CoM Jacobian (1e-14)."""
    rng = np.random.default_rng(5)
    m = HyqModel(extra_trunk_mass_kg=3.0, com_offset_in_base_m=(0.02, 0.01, 0.0))
    p, Jv, Jw = np.empty((4, 3)), np.empty((4, 3, 3)), np.empty((4, 3, 3))
    com, mJ = np.empty(3), np.empty((3, 12))
    for _ in range(20):
        q = m.neutral()
        q[7:] = rng.uniform(-np.pi, np.pi, 12)
        m.update(q)
        mass = leg_chain_kinematics(m.leg_chain, m.body_inertias, q[7:].copy(), p, Jv, Jw, com, mJ)
        assert mass == pytest.approx(m.mass_kg, rel=1e-15)
        for i, fid in enumerate(m.foot_frame_ids):
            J = pin.getFrameJacobian(m.model, m.data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            np.testing.assert_allclose(p[i], m.data.oMf[fid].translation, rtol=0, atol=1e-14)
            np.testing.assert_allclose(Jv[i], J[:3, 6 + 3 * i : 9 + 3 * i], rtol=0, atol=1e-14)
            np.testing.assert_allclose(Jw[i], J[3:, 6 + 3 * i : 9 + 3 * i], rtol=0, atol=1e-14)
        J_com = pin.jacobianCenterOfMass(m.model, m.data, q, False)[:, 6:]
        np.testing.assert_allclose(com, m.data.com[0], rtol=0, atol=1e-14)
        np.testing.assert_allclose(mJ / mass, J_com, rtol=0, atol=1e-14)


def test_chain_and_closed_form_agree_to_rounding_not_to_the_bit():
    """The chain product and the closed-form leg (leg_kinematics.py) agree to 1e-10, not the bit."""
    rng = np.random.default_rng(6)
    m = HyqModel()
    kin = LegKinematics(m.model)
    p, Jv, Jw = np.empty((4, 3)), np.empty((4, 3, 3)), np.empty((4, 3, 3))
    com, mJ = np.empty(3), np.empty((3, 12))
    for _ in range(20):
        q = rng.uniform(-np.pi, np.pi, 12)
        leg_chain_kinematics(m.leg_chain, m.body_inertias, q, p, Jv, Jw, com, mJ)
        np.testing.assert_allclose(p, kin.forward(q), rtol=0, atol=1e-10)
        assert not np.array_equal(p, kin.forward(q))  # two computations, two roundings
        np.testing.assert_allclose(Jv, kin.foot_jacobians(q), rtol=0, atol=1e-10)


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_every_robots_compiled_chain_equals_pinocchio(name):
    """Each robot's chain tables (RZ joints, foot-centre frames) give Pinocchio's feet and CoM."""
    rng = np.random.default_rng(7)
    m = HyqModel(description=robot_description(name))
    p, Jv, Jw = np.empty((4, 3)), np.empty((4, 3, 3)), np.empty((4, 3, 3))
    com, mJ = np.empty(3), np.empty((3, 12))
    for _ in range(10):
        q = m.neutral()
        q[7:] = rng.uniform(-np.pi, np.pi, 12)
        m.update(q)
        mass = leg_chain_kinematics(m.leg_chain, m.body_inertias, q[7:].copy(), p, Jv, Jw, com, mJ)
        assert mass == pytest.approx(m.mass_kg, rel=1e-12)
        np.testing.assert_allclose(p, m.foot_positions_in_world(), rtol=0, atol=1e-12)
        np.testing.assert_allclose(com, m.data.com[0], rtol=0, atol=1e-12)
        for i in range(4):
            J = m.foot_jacobian_in_world(i)[:, 6 + 3 * i : 9 + 3 * i]
            np.testing.assert_allclose(Jv[i], J, rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", ["hyq", "go2"])
def test_chain_com_is_the_models_com_and_its_jacobian_the_derivative(name):
    """ChainCom: HyqModel.com_in_base to 1e-14; with_jacobian's J against central differences."""
    rng = np.random.default_rng(8)
    m = HyqModel(description=robot_description(name), extra_trunk_mass_kg=2.0)
    com = ChainCom(m.leg_chain, m.body_inertias)
    for _ in range(10):
        q = rng.uniform(-np.pi, np.pi, 12)
        c = com(q)
        np.testing.assert_allclose(c, m.com_in_base(q), rtol=0, atol=1e-14)
        c2, J = com.with_jacobian(q)
        assert np.array_equal(c, c2) and J.shape == (3, 12)
        h = 1e-6
        J_fd = np.column_stack([(com(q + h * e) - com(q - h * e)) / (2 * h) for e in np.eye(12)])
        np.testing.assert_allclose(J, J_fd, rtol=0, atol=1e-9)
    c = com(q)
    c[:] = 0.0  # a copy: the next call is not disturbed
    np.testing.assert_allclose(com(q), m.com_in_base(q), rtol=0, atol=1e-14)

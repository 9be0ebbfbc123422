"""Tests of the analytic leg kinematics against Pinocchio."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from steepwalk.robot.leg_kinematics import (
    LegKinematics,
    nominal_stance,
)
from steepwalk.robot.legs import FOOT_RADIUS_M, N_JOINTS
from steepwalk.robot.model import HyqModel
from steepwalk.terrain import TerrainGeometry


@pytest.fixture(scope="module")
def hyq() -> HyqModel:
    return HyqModel()


@pytest.fixture(scope="module")
def kin(hyq: HyqModel) -> LegKinematics:
    return LegKinematics(hyq.model)


def _random_q(kin: LegKinematics, rng: np.random.Generator) -> np.ndarray:
    return rng.uniform(kin.q_lower_rad, kin.q_upper_rad)


def _pin_feet_in_base(hyq: HyqModel, q_joints: np.ndarray) -> np.ndarray:
    q = hyq.configuration(np.zeros(3), np.eye(3), q_joints)
    hyq.update(q, with_jacobians=True)
    return hyq.foot_positions_in_world()


def test_forward_matches_pinocchio(hyq, kin):
    """FK equals Pinocchio's foot-frame positions (base at identity) at random angles."""
    rng = np.random.default_rng(0)
    for _ in range(50):
        q = rng.uniform(-np.pi, np.pi, N_JOINTS)
        np.testing.assert_allclose(kin.forward(q), _pin_feet_in_base(hyq, q), atol=1e-9)


def test_forward_writes_out(kin):
    """``forward(.., out=)`` writes into and returns the given array."""
    out = np.zeros((4, 3))
    res = kin.forward(np.zeros(N_JOINTS), out=out)
    assert res is out and np.all(out[:, 2] < -0.7)


def test_jacobian_matches_finite_differences(kin):
    """The analytic foot Jacobian equals central finite differences of FK."""
    rng = np.random.default_rng(1)
    eps = 1e-6
    for _ in range(20):
        q = rng.uniform(-np.pi, np.pi, N_JOINTS)
        J = kin.foot_jacobians(q)
        for leg in range(4):
            for k in range(3):
                dq = np.zeros(N_JOINTS)
                dq[3 * leg + k] = eps
                fd = (kin.forward(q + dq)[leg] - kin.forward(q - dq)[leg]) / (2 * eps)
                np.testing.assert_allclose(J[leg, :, k], fd, atol=1e-7)


def test_jacobian_matches_pinocchio(hyq, kin):
    """The foot Jacobian equals Pinocchio's joint columns (base fixed at identity)."""
    rng = np.random.default_rng(2)
    for _ in range(10):
        q = _random_q(kin, rng)
        _pin_feet_in_base(hyq, q)
        J = kin.foot_jacobians(q)
        for leg in range(4):
            J_pin = hyq.foot_jacobian_in_world(leg)[:, 6 + 3 * leg : 9 + 3 * leg]
            np.testing.assert_allclose(J[leg], J_pin, atol=1e-9)


def test_min_singular_value_vanishes_when_stretched(kin):
    """The foot Jacobian's lowest singular value is ~0 with a straight knee."""
    sv = kin.min_singular_values(np.zeros(N_JOINTS))
    assert np.all(sv < 1e-9)
    bent = kin.min_singular_values(np.array([-0.2, 0.695, -1.399, -0.2, -0.695, 1.399] * 2))
    assert np.all(bent > 0.1)


def test_joint_velocities_invert_jacobian(kin):
    """joint_velocities() returns qd with J qd equal to the asked foot velocities."""
    q = np.array([-0.2, 0.695, -1.399, -0.2, -0.695, 1.399] * 2)
    v = np.random.default_rng(4).normal(size=(4, 3))
    qd = kin.joint_velocities(q, v, min_singular_value=0.0)
    np.testing.assert_allclose(kin.foot_velocities(q, qd), v, atol=1e-9)


def test_nominal_stance_on_the_walls(hyq, kin):
    """The nominal stance puts each foot at its resting penetration and CoM at height_m."""
    terrain = TerrainGeometry.from_degrees("groove", 50.0)

    def com_in_base(qj):
        hyq.update(hyq.configuration(np.zeros(3), np.eye(3), qj), with_jacobians=False)
        return hyq.com_in_world()

    st = nominal_stance(
        kin,
        terrain,
        foot_x_offset_m=0.0,
        stance_width_m=0.33,
        height_m=0.6,
        foot_penetration_m=0.002,
        com_in_base=com_in_base,
    )
    for i in range(4):
        d = terrain.signed_distance(st.p_feet_in_world[i])
        assert d == pytest.approx(FOOT_RADIUS_M - 0.002, abs=1e-12)
    np.testing.assert_allclose(np.abs(st.p_feet_in_world[:, :2]), [[0.3735, 0.33]] * 4, atol=1e-12)
    assert st.com_in_world[2] - st.p_feet_in_world[:, 2].mean() == pytest.approx(0.6, abs=1e-9)
    feet = kin.forward(st.q_joints_rad) + st.p_base_in_world
    np.testing.assert_allclose(feet, st.p_feet_in_world, atol=1e-9)
    hyq.update(hyq.configuration(st.p_base_in_world, st.R_base_to_world, st.q_joints_rad), False)
    np.testing.assert_allclose(hyq.com_in_world(), st.com_in_world, atol=1e-9)
    # Near the stance measured on the walls (notes: HAA -0.2, |KFE| 1.4 rad with the trunk
    # 0.60 m above the feet; here the CoM, 4.6 cm below the base origin, is 0.60 m above).
    assert np.all(np.abs(st.q_joints_rad[0::3] + 0.2) < 0.1)
    assert np.all(np.abs(np.abs(st.q_joints_rad[2::3]) - 1.4) < 0.3)


def test_rejects_non_hyq_geometry():
    """A model whose HAA axis is not along base x is rejected with a message."""
    model = HyqModel().model
    jid = model.getJointId("lf_haa_joint")
    model.jointPlacements[jid] = pin.SE3(np.eye(3), model.jointPlacements[jid].translation)
    with pytest.raises(ValueError, match="HAA axis"):
        LegKinematics(model)

"""Tests of the analytic inverse kinematics of steepwalk.robot.leg_kinematics."""

from __future__ import annotations

import numpy as np
import pytest

from steepwalk.robot.leg_kinematics import (
    LegKinematics,
    UnreachableFootTargetError,
)
from steepwalk.robot.legs import LEG_INDEX, LEGS, N_JOINTS
from steepwalk.robot.model import HyqModel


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


def test_ik_inverts_fk_on_branch(kin):
    """IK(FK(q)) == q for q on HyQ's branch inside the joint limits."""
    rng = np.random.default_rng(3)
    n_checked = 0
    while n_checked < 200:
        q = _random_q(kin, rng)
        # Stay away from the straight knee (the two branches meet there).
        if np.any(np.abs(q[2::3]) < 0.05):
            continue
        res = kin.inverse(kin.forward(q))
        assert res.ok
        np.testing.assert_allclose(res.q_joints_rad, q, atol=1e-9)
        n_checked += 1


def test_ik_branch_signs(kin):
    """Front legs get KFE < 0 and hind legs KFE > 0."""
    q = np.array([-0.2, 0.695, -1.399, -0.2, -0.695, 1.399] * 2)
    res = kin.inverse(kin.forward(q))
    for leg in LEGS:
        kfe = res.q_joints_rad[3 * LEG_INDEX[leg] + 2]
        assert (kfe < 0) if leg.endswith("F") else (kfe > 0)


def test_ik_unreachable_flagged_and_strict_raises(kin):
    """A target beyond the stretched leg is flagged, points at the target, and strict raises."""
    p = kin.forward(np.array([-0.2, 0.695, -1.399, -0.2, -0.695, 1.399] * 2))
    p[0] = kin.hip_in_base[0] + np.array([0.0, 0.0, -2.0])
    res = kin.inverse(p)
    assert not res.reachable[0] and res.reachable[1:].all() and not res.ok
    p_got = kin.forward(res.q_joints_rad)[0]
    direction = (p_got - kin.hip_in_base[0]) / np.linalg.norm(p_got - kin.hip_in_base[0])
    assert direction[2] < -0.99
    with pytest.raises(UnreachableFootTargetError, match="LF"):
        kin.inverse(p, strict=True)


def test_ik_too_close_to_haa_axis_flagged(kin):
    """A target nearer the HAA axis than the leg's lateral offset allows is flagged."""
    p = kin.forward(np.zeros(N_JOINTS))
    p[2] = kin.hip_in_base[2]
    assert not kin.inverse(p).reachable[2]

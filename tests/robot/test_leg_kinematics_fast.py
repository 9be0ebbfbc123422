"""The scalar fast paths of LegKinematics equal the vectorised NumPy reference (1e-9)."""

from __future__ import annotations

import numpy as np
import pytest

from steepwalk.robot.leg_kinematics import LegKinematics
from steepwalk.robot.model import HyqModel


@pytest.fixture(scope="module")
def kin() -> LegKinematics:
    return LegKinematics(HyqModel().model)


def _qs(kin: LegKinematics, n: int = 200) -> np.ndarray:
    rng = np.random.default_rng(7)
    return rng.uniform(kin.q_lower_rad, kin.q_upper_rad, size=(n, 12))


def test_forward_and_jacobians_match_reference(kin):
    """FK and the closed-form foot Jacobians equal the NumPy cross-product reference."""
    out_p, out_j = np.empty((4, 3)), np.empty((4, 3, 3))
    for q in _qs(kin):
        np.testing.assert_allclose(kin.forward(q), kin._reference_forward(q), atol=1e-10)
        ref = kin._reference_foot_jacobians(q)
        np.testing.assert_allclose(kin.foot_jacobians(q), ref, atol=1e-10)
        assert kin.forward(q, out=out_p) is out_p
        assert kin.foot_jacobians(q, out=out_j) is out_j
        np.testing.assert_allclose(out_j, ref, atol=1e-10)
        for i in range(4):
            np.testing.assert_allclose(kin.leg_jacobian(i, *q[3 * i : 3 * i + 3]),
                                       ref[i].reshape(-1), atol=1e-10)  # fmt: skip
            np.testing.assert_allclose(kin.leg_forward(i, *q[3 * i : 3 * i + 3]),
                                       out_p[i], atol=1e-10)  # fmt: skip


@pytest.mark.parametrize("damping", [1e-6, 1e-3, 0.05])
def test_joint_velocities_match_reference(kin, damping):
    """The adjugate solve of the damped inverse equals np.linalg.solve to 1e-9."""
    rng = np.random.default_rng(3)
    out = np.empty(12)
    for q in _qs(kin):
        v = rng.normal(scale=0.2, size=(4, 3))
        ref = kin._reference_joint_velocities(q, v, damping)
        np.testing.assert_allclose(kin.joint_velocities(q, v, damping), ref, atol=1e-9)
        assert kin.joint_velocities(q, v, damping, out=out) is out
        np.testing.assert_allclose(out, ref, atol=1e-9)


def test_inverse_matches_reference(kin):
    """IK (both HAA branches, reachability, limits) equals the reference, in and out of reach."""
    rng = np.random.default_rng(5)
    for q in _qs(kin):
        p = kin.forward(q)
        for target in (p, p + rng.normal(scale=0.3, size=(4, 3))):
            a, b = kin.inverse(target), kin._reference_inverse(target)
            np.testing.assert_array_equal(a.reachable, b.reachable)
            np.testing.assert_array_equal(a.within_limits, b.within_limits)
            np.testing.assert_allclose(a.q_joints_rad, b.q_joints_rad, atol=1e-9)
            for i in range(4):
                leg = kin.leg_inverse(i, *target[i])
                np.testing.assert_allclose(leg[:3], b.q_joints_rad[3 * i : 3 * i + 3], atol=1e-9)
                assert leg[3:] == (b.reachable[i], b.within_limits[i])


def test_min_singular_value_matches_svd(kin):
    """The closed-form lowest singular value equals the SVD's, also near singularities."""
    qs = _qs(kin)
    qs[:20, 2::3] = 1e-4 * np.sign(qs[:20, 2::3])  # nearly stretched knees
    for q in qs:
        ref = kin.min_singular_values(q)
        for i in range(4):
            got = kin.leg_min_singular_value(i, *q[3 * i : 3 * i + 3])
            assert got == pytest.approx(ref[i], abs=1e-9)

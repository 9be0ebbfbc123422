"""Tests of the regulariser weights W of eq. (8), section 5.3 and eq. (18)."""

from __future__ import annotations

import numpy as np
import pytest

from steepwalk.control.friction import contact_tangents
from steepwalk.control.grf_qp import solve_grf
from steepwalk.control.regularisers import (
    DEFAULT_W_TAU,
    force_norm_weight,
    joint_torque_weight,
    tangential_weight,
)

S50, C50 = np.sin(np.radians(50)), np.cos(np.radians(50))
N_GROOVE = np.array([[0, -S50, C50], [0, -S50, C50], [0, S50, C50], [0, S50, C50]])
# HyQ's standing joint angles, LF, LH, RF, RH (HAA, HFE, KFE), rad.
Q_STAND = np.array([-0.2, 0.75, -1.5, -0.2, -0.75, 1.5, 0.2, 0.75, -1.5, 0.2, -0.75, 1.5])


@pytest.fixture(scope="module")
def hyq_stance():
    from steepwalk.robot.model import HyqModel

    model = HyqModel()
    q = model.configuration(np.array([0, 0, 0.6]), np.eye(3), Q_STAND)
    model.update(q)
    com = model.com_in_world()
    p = model.foot_positions_in_world() - com
    J = np.stack([model.foot_jacobian_in_world(i)[:, 6 + 3 * i : 9 + 3 * i] for i in range(4)])
    return model.mass_kg, p, J


def test_force_norm_is_identity():
    """The force-norm W is the (3c, 3c) identity."""
    np.testing.assert_array_equal(force_norm_weight(3), np.eye(9))


def test_torque_weight_equals_weighted_torque_norm():
    """f^T W f = sum_i tau_i^T W_tau tau_i (+ eps |f|^2) with tau_i = -J_i^T f_i."""
    rng = np.random.default_rng(0)
    J = rng.normal(0, 0.3, (4, 3, 3))
    W = joint_torque_weight(J)
    f = rng.normal(0, 100, (4, 3))
    tau = -np.einsum("ikj,ik->ij", J, f)
    expected = np.sum(tau**2 * DEFAULT_W_TAU)
    assert f.ravel() @ W @ f.ravel() == pytest.approx(expected, rel=1e-6)
    np.testing.assert_allclose(W, W.T)
    assert np.linalg.eigvalsh(W).min() > 0


def test_torque_weight_pd_for_singular_leg():
    """A singular leg Jacobian still gives a positive-definite W (the eps I term)."""
    J = np.zeros((2, 3, 3))
    J[:, 0, 0] = 0.3
    assert np.linalg.eigvalsh(joint_torque_weight(J)).min() > 0


def test_tangential_weight_in_contact_frame():
    """f^T W_i f = Kt1 (f.t1)^2 + Kt2 (f.t2)^2 + (f.n)^2 per contact (eq. 18)."""
    rng = np.random.default_rng(1)
    W = tangential_weight(N_GROOVE, 10.0, 20.0)
    t1, t2 = contact_tangents(N_GROOVE)
    f = rng.normal(0, 100, (4, 3))
    expected = np.sum(
        10 * np.einsum("ij,ij->i", f, t1) ** 2
        + 20 * np.einsum("ij,ij->i", f, t2) ** 2
        + np.einsum("ij,ij->i", f, N_GROOVE) ** 2
    )
    assert f.ravel() @ W @ f.ravel() == pytest.approx(expected, rel=1e-10)


def test_torque_weight_lowers_stance_torques(hyq_stance):
    """Same wrench on a HyQ groove stance: the torque W gives smaller W_tau-weighted torques.

    Both regularisers act at a weight where the wrench is met to < 1e-3 N (W = I with alpha =
    1e-5, the torque W with Table 1's 0.01; the torque W is ~1e3 times smaller than I), so the
    comparison is between force distributions that achieve the same wrench.
    """
    mass, p, J = hyq_stance
    b = np.array([0, 0, mass * 9.81, 0, 0, 0])
    flat = np.tile([0, 0, 1.0], (4, 1))
    for normals, mu in ((N_GROOVE, 0.5), (flat, 1.0)):
        costs = {}
        for name, W, alpha in (("force", None, 1e-5), ("torque", joint_torque_weight(J), 1e-2)):
            res = solve_grf(p, normals, b, mu, 10, 8500, W=W, alpha=alpha)
            assert res.status == "optimal"
            assert np.abs(res.residual).max() < 1e-3
            tau = -np.einsum("ikj,ik->ij", J, res.forces)
            costs[name] = np.sum(tau**2 * DEFAULT_W_TAU)
        # The pyramids leave little room in the groove (0.4 % lower), more on flat ground (6 %).
        assert costs["torque"] < costs["force"], costs


def test_tangential_weight_moves_forces_towards_normals(hyq_stance):
    """Eq. (18) lowers the largest tangential/normal ratio compared with W = I."""
    mass, p, _ = hyq_stance
    n = np.tile([0, 0, 1.0], (4, 1))
    b = np.array([60.0, 40.0, mass * 9.81, 0, 0, 0])

    def worst_ratio(W):
        f = solve_grf(p, n, b, 0.5, 10, 8500, W=W).forces
        return np.max(np.linalg.norm(f[:, :2], axis=1) / f[:, 2])

    assert worst_ratio(tangential_weight(n, 10, 10)) <= worst_ratio(None) + 1e-9


def test_bad_arguments():
    """Bad shapes and weights raise ValueError naming the argument."""
    with pytest.raises(ValueError, match="J_legs"):
        joint_torque_weight(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="w_tau"):
        joint_torque_weight(np.zeros((4, 3, 3)), w_tau=(1, 0, 1))
    with pytest.raises(ValueError, match="kt1"):
        tangential_weight(N_GROOVE, 0.0, 1.0)


def test_joint_torque_weight_matches_explicit_blocks():
    """The vectorised block build equals blockdiag(J_i diag(w_i) J_i^T) + eps I, (3,) or (c, 3)."""
    rng = np.random.default_rng(2)
    J = rng.normal(size=(3, 3, 3))
    for w in (np.array([5e-3, 50e-3, 2e-3]), rng.uniform(1e-3, 1e-1, (3, 3))):
        wr = np.broadcast_to(w, (3, 3))
        expect = np.zeros((9, 9))
        for i in range(3):
            expect[3 * i : 3 * i + 3, 3 * i : 3 * i + 3] = J[i] @ np.diag(wr[i]) @ J[i].T
        expect += 1e-9 * np.eye(9)
        np.testing.assert_allclose(joint_torque_weight(J, w), expect, rtol=1e-13, atol=1e-15)
    with pytest.raises(ValueError, match="w_tau"):
        joint_torque_weight(J, np.ones(4))

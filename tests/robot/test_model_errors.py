"""Relative errors of the controller's model: each changes what it says, by at most its bound."""

import numpy as np
import pinocchio as pin
import pytest

from steepwalk.robot.model import HyqModel
from steepwalk.robot.model_errors import ModelErrors, perturb_model

URDF = HyqModel()


def _ratios(model, attr):
    """Per-body ratio of ``attr`` (mass) between a perturbed model and the URDF's."""
    return np.array(
        [getattr(model.model.inertias[j], attr) / getattr(URDF.model.inertias[j], attr)
         for j in range(1, URDF.model.njoints)]
    )  # fmt: skip


def test_link_masses_change_within_the_relative_error():
    """Every body's mass is scaled by a factor in [1 - e, 1 + e]; the total mass follows."""
    m = perturb_model(HyqModel(), ModelErrors(mass_rel=0.1, seed=4))
    r = _ratios(m, "mass")
    assert np.all(np.abs(r - 1) <= 0.1) and np.ptp(r) > 0.02
    assert m.mass_kg == pytest.approx(sum(i.mass for i in list(m.model.inertias)[1:]))
    assert m.mass_kg != pytest.approx(URDF.mass_kg, abs=1e-6)
    assert m.body_inertias[0, 0] == pytest.approx(m.model.inertias[1].mass)


def test_com_inertia_and_leg_lengths_change_within_their_bounds():
    """CoM levers, inertias and the thigh and shank lengths move by at most their bounds."""
    e = ModelErrors(com_rel=0.2, inertia_rel=0.05, leg_length_rel=0.03, seed=1)
    m = perturb_model(HyqModel(), e)
    for j in range(1, URDF.model.njoints):
        a, b = m.model.inertias[j], URDF.model.inertias[j]
        assert np.all(np.abs(a.lever - b.lever) <= 0.2 * np.abs(b.lever) + 1e-15)
        s = np.trace(a.inertia) / np.trace(b.inertia)
        np.testing.assert_allclose(a.inertia, s * b.inertia, rtol=1e-12)
        assert abs(s - 1) <= 0.05
    for fid in URDF.foot_frame_ids:
        kfe = URDF.model.frames[fid].parentJoint
        for new, old in (
            (m.model.jointPlacements[kfe], URDF.model.jointPlacements[kfe]),
            (m.model.frames[fid].placement, URDF.model.frames[fid].placement),
        ):
            ratio = np.linalg.norm(new.translation) / np.linalg.norm(old.translation)
            assert 0.97 <= ratio <= 1.03 and ratio != 1.0


def test_perturbed_chain_tables_match_pinocchio():
    """The estimator's chain tables follow the perturbed model: its feet are Pinocchio's."""
    m = perturb_model(HyqModel(), ModelErrors(leg_length_rel=0.05, seed=2))
    q = m.configuration(np.zeros(3), np.eye(3), np.array([-0.2, 0.7, -1.4, -0.2, -0.7, 1.4] * 2))
    m.update(q, with_jacobians=False)
    assert not np.allclose(m.leg_chain, URDF.leg_chain)
    from steepwalk.robot.leg_chain import leg_chain_kinematics

    p = np.empty((4, 3))
    leg_chain_kinematics(
        m.leg_chain, m.body_inertias, q[7:], p, np.empty((4, 3, 3)), np.empty((4, 3, 3)),
        np.empty(3), np.empty((3, 12)),
    )  # fmt: skip
    np.testing.assert_allclose(p, m.foot_positions_in_world(), atol=1e-12)


def test_same_seed_same_model_and_zero_errors_leave_it():
    """A seed gives one model; no error leaves the URDF's numbers exactly."""
    a = perturb_model(HyqModel(), ModelErrors(mass_rel=0.1, seed=7))
    b = perturb_model(HyqModel(), ModelErrors(mass_rel=0.1, seed=7))
    np.testing.assert_array_equal(a.body_inertias, b.body_inertias)
    c = perturb_model(HyqModel(), ModelErrors(seed=7))
    np.testing.assert_array_equal(c.body_inertias, URDF.body_inertias)
    assert pin.computeTotalMass(c.model) == URDF.mass_kg


def test_bad_error_is_refused():
    """A relative error outside [0, 1) is refused with its name."""
    with pytest.raises(ValueError, match="mass_rel"):
        ModelErrors(mass_rel=-0.1)

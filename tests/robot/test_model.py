"""The Pinocchio model: mass and foot Jacobians."""

import numpy as np
import pinocchio as pin
import pytest

from steepwalk.robot.legs import LEGS
from steepwalk.robot.model import NV, HyqModel


@pytest.fixture(scope="module")
def hyq():
    return HyqModel()


def test_mass_is_the_urdf_total(hyq):
    """The example-robot-data HyQ weighs about 86.77 kg (the paper's robot: 75 kg)."""
    assert hyq.mass_kg == pytest.approx(86.77, abs=0.01)


def test_foot_jacobians_match_finite_differences(hyq):
    """J_foot v equals d p_foot / dt along pin.integrate(q, v dt), at random configurations."""
    rng = np.random.default_rng(0)
    eps = 1e-6
    for _ in range(5):
        q = hyq.neutral()
        q[:3] = rng.normal(size=3)
        q[3:7] = pin.Quaternion(pin.exp3(rng.normal(size=3))).coeffs()
        q[7:] = rng.uniform(hyq.q_lower_rad, hyq.q_upper_rad)
        hyq.update(q)
        J = hyq.foot_jacobians_in_world()
        p = hyq.foot_positions_in_world()
        for k in range(NV):
            dv = np.zeros(NV)
            dv[k] = eps
            hyq.update(pin.integrate(hyq.model, q, dv), with_jacobians=False)
            fd = (hyq.foot_positions_in_world() - p) / eps
            for i in range(len(LEGS)):
                np.testing.assert_allclose(J[i][:, k], fd[i], atol=1e-5)


def test_effort_limits_are_150_nm(hyq):
    """Every joint's effort limit is the URDF's 150 Nm."""
    np.testing.assert_allclose(hyq.effort_limit_nm, 150.0)


def test_com_in_base_matches_the_whole_body_com_with_the_base_at_the_origin():
    """com_in_base(q) is the CoM of the model with an identity base pose, without side effects."""
    import numpy as np

    from steepwalk.robot.model import HyqModel

    m = HyqModel()
    q = m.neutral()
    q[7:] = np.linspace(-0.5, 0.5, 12)
    m.update(q)
    expected = m.com_in_world()
    before = m.data.com[0].copy()
    np.testing.assert_allclose(m.com_in_base(q[7:]), expected, atol=1e-12)
    np.testing.assert_array_equal(m.data.com[0], before)

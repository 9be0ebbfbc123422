"""Centroidal PD laws, eqs. (5)-(6), and the SO(3) log map."""

import numpy as np
import pinocchio as pin
import pytest

from steepwalk.control.centroidal_pd import GRAVITY_M_S2, CentroidalPD, so3_log


def _pd():
    return CentroidalPD(87.0, (1000, 1000, 500), (200, 200, 0), (1000,) * 3, (200,) * 3)


@pytest.mark.parametrize("angle", [0.0, 1e-8, 1e-3, 0.5, 2.0, np.pi - 1e-6])
def test_so3_log_inverts_the_exponential_map(angle):
    """log(exp(w)) == w for rotation angles across [0, pi)."""
    rng = np.random.default_rng(1)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    w = angle * axis
    np.testing.assert_allclose(so3_log(pin.exp3(w)), w, atol=1e-6)


def test_wrench_at_rest_on_target_is_the_weight():
    """With zero errors the desired wrench is m g upward and no moment."""
    pd = _pd()
    z = np.zeros(3)
    w = pd.update(z, z, np.eye(3), z, z, z, z, np.eye(3), z, np.eye(3))
    np.testing.assert_allclose(w, [0, 0, 87.0 * GRAVITY_M_S2, 0, 0, 0])


def test_gains_act_on_position_velocity_and_orientation_errors():
    """Each error enters through its Table 1 gain (N/m, Ns/m, Nm/rad, Nms/rad)."""
    pd = _pd()
    z = np.zeros(3)
    R_des = pin.exp3(np.array([0.0, 0.0, 0.1]))
    w = pd.update(
        np.zeros(3),
        np.array([0.0, 0.1, 0.0]),
        np.eye(3),
        np.array([0.2, 0, 0]),
        np.array([0.01, 0.0, 0.02]),
        z,
        z,
        R_des,
        z,
        np.eye(3),
    )
    np.testing.assert_allclose(w[:3], [10.0, -20.0, 10.0 + 87.0 * GRAVITY_M_S2])
    np.testing.assert_allclose(w[3:], [-40.0, 0.0, 100.0], atol=1e-12)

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
    w = pd.update(z, z, np.eye(3), z, z, z, z, np.eye(3), z)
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
    )
    np.testing.assert_allclose(w[:3], [10.0, -20.0, 10.0 + 87.0 * GRAVITY_M_S2])
    np.testing.assert_allclose(w[3:], [-40.0, 0.0, 100.0], atol=1e-12)


def _so3_log_reference(R):
    """The rotation vector from the angle and the skew part (and the axis near pi)."""
    theta = np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if theta < 1e-6:
        return 0.5 * w
    if np.pi - theta < 1e-4:
        k = int(np.argmax(np.diag(R)))
        a = R[:, k] + np.eye(3)[k]
        a /= np.sqrt(2 * (1 + R[k, k]))
        return theta * a * (1.0 if a @ w >= 0 else -1.0)
    return theta / (2 * np.sin(theta)) * w


def test_compiled_wrench_matches_the_numpy_formula():
    """The wrench kernel gives eqs. (5)-(6) of the docstring, and so3_log its reference (random)."""
    rng = np.random.default_rng(8)
    pd = CentroidalPD(87.0, rng.uniform(100, 2000, 3), rng.uniform(0, 300, 3),
                      rng.uniform(100, 2000, 3), rng.uniform(0, 300, 3))  # fmt: skip
    for angle in [0.0, 1e-7, 0.3, 2.5, np.pi - 1e-5] * 10:
        x, v, xd, vd, ad, w, wd = rng.normal(size=(7, 3))
        axis = rng.normal(size=3)
        R = pin.exp3(rng.normal(size=3))
        R_des = pin.exp3(angle * axis / np.linalg.norm(axis)) @ R
        b = pd.update(x, v, R, w, xd, vd, ad, R_des, wd)
        e = _so3_log_reference(R_des @ R.T)
        np.testing.assert_allclose(so3_log(R_des @ R.T), e, rtol=0, atol=1e-12)
        force = 87.0 * ad + pd.kp_com * (xd - x) + pd.kd_com * (vd - v)
        force[2] += 87.0 * GRAVITY_M_S2
        moment = pd.kp_base * e + pd.kd_base * (wd - w)
        # Near pi the log map amplifies the last bit of R_des R^T (matmul vs the kernel's sums).
        rtol = 1e-9 if angle > 3 else 1e-12
        np.testing.assert_allclose(b, np.concatenate([force, moment]), rtol=rtol, atol=1e-9)

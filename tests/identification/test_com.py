"""CoM identification from static poses: eq. (16)-(17), least squares, RLS, overrides."""

import json

import numpy as np
import pytest

from steepwalk.identification.com import (
    RecursiveLeastSquares,
    UnobservableComError,
    com_overrides_from_file,
    com_regression,
    fix_component,
    identify_com,
    skew,
)

MASS_KG = 86.8
THETA = np.deg2rad(50.0)
NOMINAL_FEET_IN_BASE = np.array(
    [[0.37, 0.33, -0.6], [-0.37, 0.33, -0.6], [0.37, -0.33, -0.6], [-0.37, -0.33, -0.6]]
)  # LF, LH, RF, RH


def _rotation(rng, max_tilt_rad):
    """A random rotation about a horizontal axis by at most ``max_tilt_rad``, with a random yaw."""
    axis = np.array([*rng.normal(size=2), 0.0])
    axis /= np.linalg.norm(axis)
    a = rng.uniform(-max_tilt_rad, max_tilt_rad)
    K = skew(axis)
    R_tilt = np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K
    y = rng.uniform(-np.pi, np.pi)
    R_yaw = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1.0]])
    return R_yaw @ R_tilt


def _static_poses(rng, com_in_base, n_poses, max_tilt_rad):
    """Feet and equilibrium forces (base frame) on groove walls, trunk tilted per pose.

    Forces start along the walls' normals (tilted 50 deg towards the groove's axis) and are
    corrected by the grasp matrix's pseudo-inverse so that they balance gravity and have no
    moment about ``com_in_base``.
    """
    normals_w = np.array(
        [[0, -np.sin(THETA), np.cos(THETA)]] * 2 + [[0, np.sin(THETA), np.cos(THETA)]] * 2
    )
    f_all, p_all = [], []
    for _ in range(n_poses):
        R = _rotation(rng, max_tilt_rad)
        g_b = R.T @ np.array([0.0, 0.0, -9.81])
        p = NOMINAL_FEET_IN_BASE + rng.uniform(-0.05, 0.05, (4, 3))
        n_b = normals_w @ R
        f0 = (MASS_KG * 9.81 / 4 / np.cos(THETA)) * n_b
        G = np.vstack([np.hstack([np.eye(3)] * 4), np.hstack([skew(pi - com_in_base) for pi in p])])
        w = np.concatenate([-MASS_KG * g_b, np.zeros(3)])
        f = f0.reshape(-1) + np.linalg.pinv(G) @ (w - G @ f0.reshape(-1))
        f_all.append(f.reshape(4, 3))
        p_all.append(p)
    return np.array(f_all), np.array(p_all)


def test_regression_rows_are_the_moment_balance():
    """A x - b is minus the net moment about x, for any x: the signs of eq. (17)."""
    rng = np.random.default_rng(0)
    f, p = rng.normal(size=(5, 4, 3)), rng.normal(size=(5, 4, 3))
    x = rng.normal(size=3)
    A, b = com_regression(f, p)
    moment = np.cross(p - x, f).sum(axis=1).reshape(-1)  # sum (p_i - x) x f_i
    np.testing.assert_allclose(A @ x - b, moment, atol=1e-12)


def test_synthetic_poses_are_in_equilibrium():
    """The synthetic forces balance gravity and have zero moment about the true CoM."""
    rng = np.random.default_rng(1)
    c = np.array([0.02, -0.015, -0.05])
    f, p = _static_poses(rng, c, 4, np.deg2rad(15))
    moments = np.cross(p - c, f).sum(axis=1)
    np.testing.assert_allclose(moments, 0.0, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(f.sum(axis=1), axis=1), MASS_KG * 9.81)


def test_exact_recovery_without_noise():
    """With tilted poses and exact data the least squares return the true CoM."""
    rng = np.random.default_rng(2)
    c = np.array([0.027, -0.011, -0.043])
    f, p = _static_poses(rng, c, 6, np.deg2rad(15))
    est = identify_com(*com_regression(f, p))
    np.testing.assert_allclose(est.com_m, c, atol=1e-10)
    assert est.residual_rms_nm < 1e-8
    assert np.isfinite(est.condition_number)


def test_bounded_error_with_noise():
    """1 % force noise and 2 mm foot noise leave the x, y estimate within 1 cm (many samples)."""
    rng = np.random.default_rng(3)
    c = np.array([0.027, -0.011, -0.043])
    f, p = _static_poses(rng, c, 200, np.deg2rad(20))
    f_noisy = f + rng.normal(0.0, 0.01 * MASS_KG * 9.81 / 4, f.shape)
    p_noisy = p + rng.normal(0.0, 0.002, p.shape)
    est = identify_com(*com_regression(f_noisy, p_noisy))
    assert np.abs(est.com_m[:2] - c[:2]).max() < 0.01
    assert abs(est.com_m[2] - c[2]) < 0.03  # z is seen only through the tilts


def test_level_trunk_leaves_z_unobservable_even_on_tilted_walls():
    """Level trunk at every pose: tilted foot forces, vertical sum; z cannot be identified."""
    rng = np.random.default_rng(4)
    c = np.array([0.02, 0.01, -0.05])
    f, p = _static_poses(rng, c, 5, 0.0)
    assert np.abs(f[:, :, 1]).max() > 100.0  # the individual forces are far from vertical
    A, b = com_regression(f, p)
    with pytest.raises(UnobservableComError, match="rank deficient") as info:
        identify_com(A, b)
    np.testing.assert_allclose(np.abs(info.value.null_directions), [[0, 0, 1]], atol=1e-9)
    # With z fixed at any prior, x and y are exact: the vertical net force has no z lever.
    est = identify_com(*fix_component(A, b, 2, 0.3))
    np.testing.assert_allclose(est.com_m, c[:2], atol=1e-10)


def test_only_zero_forces_is_unobservable():
    """No force at all: nothing is observable, and the error says so."""
    A, b = com_regression(np.zeros((3, 4, 3)), np.ones((3, 4, 3)))
    with pytest.raises(UnobservableComError):
        identify_com(A, b)


def test_rls_converges_to_least_squares_without_forgetting():
    """RLS with forgetting 1 and a vague prior equals the batch least squares."""
    rng = np.random.default_rng(5)
    c = np.array([0.027, -0.011, -0.043])
    f, p = _static_poses(rng, c, 30, np.deg2rad(15))
    f = f + rng.normal(0.0, 5.0, f.shape)
    A, b = com_regression(f, p)
    rls = RecursiveLeastSquares(3, forgetting=1.0, initial_covariance=1e6)
    for k in range(len(f)):
        x = rls.update(A[3 * k : 3 * k + 3], b[3 * k : 3 * k + 3])
    np.testing.assert_allclose(x, identify_com(A, b).com_m, atol=1e-6)


def test_rls_with_forgetting_follows_a_change():
    """With forgetting < 1 the estimate tracks a CoM that moves between two sets of poses."""
    rng = np.random.default_rng(6)
    c1, c2 = np.array([0.0, 0.0, -0.05]), np.array([0.02, 0.01, -0.05])
    rls = RecursiveLeastSquares(3, forgetting=0.9)
    for c in (c1, c2):
        f, p = _static_poses(rng, c, 100, np.deg2rad(15))
        A, b = com_regression(f, p)
        for k in range(len(f)):
            x = rls.update(A[3 * k : 3 * k + 3], b[3 * k : 3 * k + 3])
    np.testing.assert_allclose(x, c2, atol=1e-6)


def test_rls_rejects_a_bad_forgetting_factor():
    """A forgetting factor outside (0, 1] is refused with the valid range in the message."""
    with pytest.raises(ValueError, match=r"\(0, 1\]"):
        RecursiveLeastSquares(3, forgetting=1.5)


def test_overrides_from_file(tmp_path):
    """The overrides are the identified offset's x and y, as --set strings."""
    path = tmp_path / "com.json"
    path.write_text(json.dumps({"identified_offset_in_base_m": [0.0123, -0.004, 0.0]}))
    assert com_overrides_from_file(path) == [
        "controller.com_offset_x_m=0.012300",
        "controller.com_offset_y_m=-0.004000",
    ]
    path.write_text(
        json.dumps({"com_in_base_m": [0.03, 0.0, -0.1], "urdf_com_in_base_m": [0.02, 0.01, -0.1]})
    )
    assert com_overrides_from_file(path) == [
        "controller.com_offset_x_m=0.010000",
        "controller.com_offset_y_m=-0.010000",
    ]
    path.write_text("{}")
    with pytest.raises(ValueError, match="identify-com"):
        com_overrides_from_file(path)


@pytest.mark.parametrize(
    "text, message",
    [
        ("not json", r"com.json is not JSON \(Expecting value: line 1 column 1"),
        ("[1, 2, 3]", r"com.json holds a JSON array, not an object"),
        ("3.5", r"com.json holds a JSON number, not an object"),
        ('{"identified_offset_in_base_m": [1, "a", 2]}', r"= \[1, 'a', 2\] is not a list of 3"),
        ('{"com_in_base_m": [0, 0, 0], "urdf_com_in_base_m": [0, 0]}', r"urdf_com_in_base_m ="),
        ('{"identified_offset_in_base_m": [NaN, 0, 0]}', r"is not 3 finite numbers"),
    ],
)
def test_overrides_from_a_file_that_is_not_identify_coms_output(tmp_path, text, message):
    """Not JSON, not an object, or numbers of the wrong shape: the file and what is expected."""
    path = tmp_path / "com.json"
    path.write_text(text)
    with pytest.raises(ValueError, match=message) as exc:
        com_overrides_from_file(path)
    assert str(path) in str(exc.value)
    if "finite" not in message:
        assert "expected the com.json that `steepwalk identify-com` writes" in str(exc.value)

"""The CoM fit over static-pose samples, without a simulator: exact data give the exact CoM."""

import numpy as np
import pytest

from steepwalk.identification.com_fit import identify_from_samples

COM = np.array([0.021, -0.013, 0.004])
"""The true CoM of the synthetic robot, base frame, m."""

URDF_COM = np.array([0.001, 0.002, 0.0])
"""What the (wrong) model believes, base frame, m: the identified offset is COM - URDF_COM."""

FEET = np.array(
    [[0.37, 0.33, -0.6], [-0.37, 0.33, -0.6], [0.37, -0.33, -0.6], [-0.37, -0.33, -0.6]]
)


def _rot(axis: int, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    i, j = [k for k in range(3) if k != axis]
    R = np.eye(3)
    R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
    return R


def _forces(F: np.ndarray) -> np.ndarray:
    """Foot forces w_i F summing to F with no moment about COM (eq. 16), base frame."""
    rows = np.vstack([np.ones(4), np.cross(FEET - COM, F).T])  # (sum w_i p_i - c) x F = 0
    w = np.linalg.lstsq(rows, np.array([1.0, 0.0, 0.0, 0.0]), rcond=None)[0]
    return w[:, None] * F


def _samples(attitudes: list[np.ndarray], per_pose: int = 5) -> dict:
    rows = {k: [] for k in ("f", "pose", "t")}
    for k, R in enumerate(attitudes):
        F = R.T @ np.array([0.0, 0.0, 86.8 * 9.81])  # the ground holds the weight up
        for n in range(per_pose):
            rows["f"].append(_forces(F))
            rows["pose"].append(k)
            rows["t"].append(k + 0.01 * n)
    n = len(rows["f"])
    return {
        "time_s": np.array(rows["t"]),
        "pose": np.array(rows["pose"]),
        "f_feet_in_base": np.array(rows["f"]),
        "p_feet_in_base": np.broadcast_to(FEET, (n, 4, 3)).copy(),
        "urdf_com_in_base": np.tile(URDF_COM, (n, 1)),
        "model_com_in_base": np.tile(URDF_COM + [0, 0, 0.05], (n, 1)),
        "true_com_in_base": np.tile(COM, (n, 1)),
        "urdf_com_nominal_in_base": URDF_COM,
        "outcome": None,
        "sim_time_s": 10.0,
    }


def test_tilted_poses_identify_the_whole_com():
    """Trunk tilts of +-15 deg about x and y make z observable: the CoM and offset are exact."""
    tilts = [np.eye(3)] + [_rot(a, s * np.radians(15)) for a in (0, 1) for s in (1, -1)]
    r = identify_from_samples(_samples(tilts))
    assert r["z_observable"] and r["n_poses"] == 5 and r["n_samples"] == 25
    np.testing.assert_allclose(r["com_in_base_m"], COM, atol=1e-9)
    np.testing.assert_allclose(r["identified_offset_in_base_m"], COM - URDF_COM, atol=1e-9)
    np.testing.assert_allclose(r["rls_history"][-1]["com_in_base_m"], COM, atol=1e-9)
    assert r["residual_rms_nm"] == pytest.approx(0.0, abs=1e-8)


def test_a_level_trunk_leaves_z_at_the_model_value():
    """Level poses: x and y are exact, z is the model's prior (0.05 above the URDF's)."""
    r = identify_from_samples(_samples([np.eye(3)] * 3))
    assert not r["z_observable"] and r["condition_number_3d"] > r["max_condition"]
    np.testing.assert_allclose(r["com_in_base_m"][:2], COM[:2], atol=1e-9)
    assert r["com_in_base_m"][2] == pytest.approx(0.05)
    np.testing.assert_allclose(r["per_pose_spread_xy_m"], [0.0, 0.0], atol=1e-9)

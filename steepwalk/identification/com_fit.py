"""The CoM fit over the samples of static poses: least squares, per pose, and RLS.

The samples (what the robot recorded at each settled pose, plus the ground truth for the
report) come from the closed-loop procedure
:func:`steepwalk.experiments.com_experiment.collect_static_poses`; everything here is a pure
function of them, testable without a simulator. The regression is eq. (17) of
:mod:`steepwalk.identification.com`, solved in the base frame: in 3D if well conditioned
(condition number below ``max_condition``), else for x and y with z held at the controller's
model value (a level trunk leaves the CoM's height unobservable, see that module's docstring).
"""

from __future__ import annotations

import numpy as np

from steepwalk.errors import IdentificationError
from steepwalk.identification.com import (
    ComEstimate,
    RecursiveLeastSquares,
    UnobservableComError,
    com_regression,
    fix_component,
    identify_com,
)


class TooFewSamplesError(IdentificationError, RuntimeError):
    """Fewer than two settled samples: the robot did not hold the poses.

    Attributes:
        n_samples: the samples collected.
        outcome: the run's outcome (None, ``fell`` or ``slipped``).
    """

    def __init__(self, n_samples: int, outcome: str | None) -> None:
        super().__init__(
            f"only {n_samples} settled samples were collected (outcome {outcome}): "
            "the robot did not hold the poses"
        )
        self.n_samples, self.outcome = n_samples, outcome


def solve_com(
    A: np.ndarray, b: np.ndarray, z_prior: float, max_condition: float
) -> tuple[np.ndarray, ComEstimate, bool]:
    """Full 3D least squares if well conditioned, else x, y with z fixed at ``z_prior``.

    Returns:
        ``(com, estimate, z_observable)``: the CoM (3,), m, the least-squares estimate and
        whether z was identified.
    """
    try:
        est = identify_com(A, b, max_condition=max_condition)
        return est.com_m, est, True
    except UnobservableComError:
        est = identify_com(*fix_component(A, b, 2, z_prior), max_condition=max_condition)
        return np.array([*est.com_m, z_prior]), est, False


def _per_pose(samples: dict, z_prior: float, max_condition: float) -> list[dict]:
    """Least squares over each pose's samples alone (how the estimate varies over poses)."""
    f, p, poses = samples["f_feet_in_base"], samples["p_feet_in_base"], samples["pose"]
    per_pose = []
    for k in np.unique(poses):
        m = poses == k
        Ak, bk = com_regression(f[m], p[m])
        c_k, _, _ = solve_com(Ak, bk, z_prior, max_condition)
        per_pose.append(
            {
                "pose": int(k),
                "n_samples": int(m.sum()),
                "com_in_base_m": c_k.tolist(),
                "true_com_in_base_m": samples["true_com_in_base"][m].mean(axis=0).tolist(),
                "urdf_com_in_base_m": samples["urdf_com_in_base"][m].mean(axis=0).tolist(),
            }
        )
    return per_pose


def _rls_history(
    samples: dict, A: np.ndarray, b: np.ndarray, com: np.ndarray, z_obs: bool, z_prior: float,
    forgetting: float,
) -> list[dict]:  # fmt: skip
    """RLS over the samples in time order, started at the batch estimate ``com``."""
    n = 3 if z_obs else 2
    rls = RecursiveLeastSquares(n, forgetting=forgetting, initial=com[:n])
    history = []
    for i in range(len(samples["f_feet_in_base"])):
        Ai, bi = A[3 * i : 3 * i + 3], b[3 * i : 3 * i + 3]
        if not z_obs:
            Ai, bi = fix_component(Ai, bi, 2, z_prior)
        x = rls.update(Ai, bi)
        full = np.array([*x, z_prior]) if not z_obs else x
        history.append(
            {
                "time_s": float(samples["time_s"][i]),
                "pose": int(samples["pose"][i]),
                "com_in_base_m": full,
            }
        )
    return history


def _spreads(samples: dict, per_pose: list[dict], history: list[dict]) -> dict:
    """Spread in x and y of the per-pose estimates, and of the RLS after the first pose, m."""
    poses = samples["pose"]
    H = np.array([h["com_in_base_m"] for h in history])
    first_pose_end = int(np.searchsorted(poses, poses[0], side="right"))
    settled_H = H[first_pose_end:] if first_pose_end < len(H) else H
    pp = np.array([q["com_in_base_m"] for q in per_pose])
    return {
        "per_pose_spread_xy_m": (pp[:, :2].max(axis=0) - pp[:, :2].min(axis=0)).tolist(),
        "rls_spread_xy_m": (settled_H[:, :2].max(axis=0) - settled_H[:, :2].min(axis=0)).tolist(),
    }


def identify_from_samples(
    samples: dict, forgetting: float = 0.99, max_condition: float = 30.0
) -> dict:
    """Least squares, per-pose least squares and RLS over the samples; ``com.json``'s dict.

    Args:
        samples: the output of :func:`steepwalk.experiments.com_experiment.collect_static_poses`.
        forgetting: RLS forgetting factor per sample.
        max_condition: condition number above which the 3D problem counts as rank deficient
            (z is then fixed at the controller's model value).

    Raises:
        TooFewSamplesError: fewer than two samples.
    """
    f, p = samples["f_feet_in_base"], samples["p_feet_in_base"]
    if len(f) < 2:
        raise TooFewSamplesError(len(f), samples["outcome"])
    urdf_c, model_c = samples["urdf_com_in_base"], samples["model_com_in_base"]
    true_c = samples["true_com_in_base"]
    A, b = com_regression(f, p)
    s3 = np.linalg.svd(A, compute_uv=False)
    cond3 = float(s3[0] / s3[-1]) if s3[-1] > 0 else float("inf")
    z_prior = float(model_c[:, 2].mean())
    com, est, z_obs = solve_com(A, b, z_prior, max_condition)
    # The model's constant error: regress against the URDF CoM at each sample's posture.
    offset, _, _ = solve_com(*com_regression(f, p, com_reference=urdf_c), 0.0, max_condition)
    per_pose = _per_pose(samples, z_prior, 1e12 if z_obs else max_condition)
    history = _rls_history(samples, A, b, com, z_obs, z_prior, forgetting)
    true_nominal = samples["urdf_com_nominal_in_base"]
    err = com - true_nominal
    spreads = _spreads(samples, per_pose, history)
    return {
        "com_in_base_m": com.tolist(),
        "model_com_in_base_m": model_c.mean(axis=0).tolist(),
        "true_com_in_base_m": true_nominal.tolist(),
        "urdf_com_in_base_m": urdf_c.mean(axis=0).tolist(),
        "true_com_at_poses_in_base_m": true_c.mean(axis=0).tolist(),
        "identified_offset_in_base_m": offset.tolist(),
        "error_m": err.tolist(),
        "error_xy_m": float(np.hypot(err[0], err[1])),
        "error_vs_true_at_poses_m": (com - true_c.mean(axis=0)).tolist(),
        "model_error_xy_m": float(np.hypot(*(model_c.mean(axis=0) - true_c.mean(axis=0))[:2])),
        "z_observable": bool(z_obs),
        "condition_number_3d": cond3,
        "singular_values_3d_n": s3.tolist(),
        "max_condition": max_condition,
        "residual_rms_nm": est.residual_rms_nm,
        "n_samples": int(len(f)),
        "n_poses": len(per_pose),
        "per_pose": per_pose,
        "per_pose_spread_xy_m": spreads["per_pose_spread_xy_m"],
        "rls_forgetting": forgetting,
        "rls_spread_xy_m": spreads["rls_spread_xy_m"],
        "rls_history": [
            {**h, "com_in_base_m": np.asarray(h["com_in_base_m"]).tolist()} for h in history
        ],
        "outcome": samples["outcome"],
        "sim_time_s": samples["sim_time_s"],
    }


__all__ = ["TooFewSamplesError", "identify_from_samples", "solve_com"]

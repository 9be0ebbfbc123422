"""Synthetic results for the report's tests: run summaries, sweep records, every item's data."""

import re

from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.report.data import ReportData
from steepwalk.experiments.report.plan import CONTROLLER_MUS, SLOPE_ERRORS_DEG, THETAS_DEG
from steepwalk.robot.legs import JOINT_NAMES

ITEM_IDS = ["1", "2", "3", "4", "5a", "5c", "5b", "6a", "6b", "6c", "7", "8", "t"]
"""The claims table's items, in order."""


def summary(outcome="completed", **kw) -> dict:
    """A synthetic run summary (with the groove50 configuration)."""
    s = {
        "scenario": "groove50",
        "controller": "wbc",
        "outcome": outcome,
        "outcome_reason": "" if outcome in ("completed", "timeout") else "t=8.60s: trunk dropped",
        "distance_m": 2.5 if outcome == "completed" else 0.31,
        "sim_time_s": 412.3 if outcome == "completed" else 8.6,
        "max_stance_slip_m": 0.0008,
        "max_stance_foot_displacement_m": 0.004,
        "max_base_tilt_deg": 2.1,
        "feedback_ratio": 0.234,
        "max_tangential_ratio": 0.49,
        "torque_saturation_fraction": 0.0,
        "saturated_joint_cycles": [0] * 12,
        "steps_completed": 16 if outcome == "completed" else 0,
        "com_tracking_rms_m": 0.0042,
        "realtime_factor": 1.1,
        "mass_kg": 86.77,
        "config": load_scenario("groove50").to_dict(),
    }
    s.update(kw)
    return s


def sweep_records(key: str, values, outcome_of) -> list[dict]:
    return [
        {
            "run_id": f"{key}-{v}",
            "overrides": {key: str(v)},
            "summary": summary(outcome_of(v)),
        }
        for v in values
    ]


def full_data(quick=False) -> ReportData:
    """Synthetic results for every item of the report."""
    sat = [0] * 12
    sat[JOINT_NAMES.index("LH_HFE")] = 900
    sat[JOINT_NAMES.index("RF_HAA")] = 40
    theta = []
    for lim in ("on", "off"):
        for t in THETAS_DEG:
            ok = t < 60 or lim == "off"
            theta.append(
                {
                    "run_id": f"{t}{lim}",
                    "overrides": {"terrain.theta_deg": str(t), "robot.torque_limits": lim},
                    "summary": summary("completed" if ok else "fell", saturated_joint_cycles=sat),
                }
            )
    return ReportData(
        quick=quick,
        runs={
            "groove50": summary(),
            "groove60": summary("fell", saturated_joint_cycles=sat, torque_saturation_fraction=0.1),
            "groove60_nolimits": summary(),
            "com_offset": summary("fell"),
            "com_identified": summary(),
        },
        sweeps={
            "theta_sweep": theta,
            "slope_error_sweep": sweep_records(
                "controller.slope_error_deg",
                SLOPE_ERRORS_DEG,
                lambda e: "completed" if -15 <= e <= 18 else "slipped",
            ),
            "normal_error_sweep": sweep_records(
                "controller.normal_error_deg",
                SLOPE_ERRORS_DEG,
                lambda e: "completed" if -20 <= e <= 20 else "fell",
            ),
            "mu_sweep": sweep_records(
                "controller.mu", CONTROLLER_MUS, lambda m: "completed" if m <= 0.7 else "slipped"
            ),
        },
        compare=[
            {
                "controller": "wbc",
                "label": "x",
                "outcome": "completed",
                "time_to_failure_s": None,
                "max_stance_slip_m": 0.001,
                "max_base_tilt_deg": 2.0,
                "distance_m": 2.5,
                "steps_completed": 16,
                "sim_time_s": 400.0,
                "outcome_reason": "",
            },
            {
                "controller": "joint_pd",
                "label": "y",
                "outcome": "slipped",
                "time_to_failure_s": 3.25,
                "max_stance_slip_m": 0.03,
                "max_base_tilt_deg": 9.0,
                "distance_m": 0.0,
                "steps_completed": 0,
                "sim_time_s": 3.25,
                "outcome_reason": "t=3.25s: a stance foot moved 0.030 m",
            },
        ],  # fmt: skip
        identify_com={
            "error_xy_m": 0.00061,
            "model_error_xy_m": 0.0269,
            "rls_spread_xy_m": [0.0035, 0.0042],
            "per_pose_spread_xy_m": [0.0061, 0.0067],
            "z_observable": False,
            "com_in_base_m": [0.0393, 0.0145, -0.0484],
            "model_com_in_base_m": [0.0593, 0.0326, -0.0484],
            "true_com_in_base_m": [0.0394, 0.0151, -0.0485],
            "n_samples": 900,
            "n_poses": 9,
            "condition_number_3d": 438.0,
            "residual_rms_nm": 1.6,
        },
        friction=[
            {
                "mu_true": 0.5,
                "mu_est": 0.508,
                "mu_est_contact_point": 0.508,
                "mu_est_at_detection": 0.514,
                "mu_est_at_true_slip": 0.505,
                "mu_measured_forces_at_true_slip": 0.5,
                "robot_slip": {"foot": "RH", "push_n": 62.0},
                "detection_delay_s": 0.023,
            },
        ],  # fmt: skip
        bench={
            "qp": [
                {"name": "solve_grf daqp", "median_us": 41.5, "p99_us": 62.3, "n": 300},
                {
                    "name": "solve_grf daqp + 12 torque rows",
                    "median_us": 63.0,
                    "p99_us": 84.9,
                    "n": 300,
                },
            ],  # fmt: skip
            "cycle": [
                {
                    "name": "whole controller cycle (estimation + PD laws + QP + torque map)",
                    "median_us": 643.6,
                    "p99_us": 902.8,
                    "n": 300,
                },
            ],  # fmt: skip
            "repeats": 300,
        },
        tracking={"lf_force_rms_n": 12.3, "orientation_rms_deg": 0.81},
    )


def claims_table(md: str) -> dict[str, list[str]]:
    """The claims table: item id -> its cells."""
    section = md.split("## Claims", 1)[1].split("\n## ", 1)[0]
    out = {}
    for line in section.splitlines():
        if line.startswith("| ") and not line.startswith("| # "):
            cells = [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
            out[cells[0]] = cells
    return out

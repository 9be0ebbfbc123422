"""Which estimate a sensor nuisance reaches: the numbers behind docs/robustness.md's causes.

Runs ``SCENARIO`` (default groove50) for ``--duration`` simulated seconds with the given
``--set`` overrides, the same loop as ``steepwalk run``, and compares every period the
controller's estimate with the simulator's truth:

* orientation error, deg (RMS and max): what the attitude PD of eq. (6) and the gravity
  torques see;
* angular-velocity error, rad/s (RMS);
* base-position error, mm (RMS of the period-to-period change: the noise the CoM PD sees);
* normal-force estimate error of the planned stance feet, N (RMS, estimate minus MuJoCo's);
* false contacts: periods in which a foot the planner has in swing (or search) is flagged in
  contact by the estimator while the simulator has it in the air, and the false touchdowns
  among them: a swing ended (state SWING/SEARCH -> LOAD) with the foot in the air, so a leg
  in the air is loaded;
* cycles whose QP was not optimal, the run's outcome, its largest stance slip and tilt.

Usage::

    python tools/robustness_probe.py --duration 25 --set nuisance.torque_noise_nm=2 \
        --set controller.estimator=fused
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np

from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.runner import build_stack
from steepwalk.planning.gait import State

SWINGING = (State.SWING, State.SEARCH)


def _angle_deg(A: np.ndarray, B: np.ndarray) -> float:
    c = (np.trace(A.T @ B) - 1.0) / 2.0
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def probe(scenario_name: str, overrides: list[str], duration_s: float) -> dict:
    """Run the loop for ``duration_s`` and return the measurements of the module doc."""
    scenario = load_scenario(scenario_name, overrides)
    stack = build_stack(scenario)
    rot, omega_err, dp_err, fn_err = [], [], [], []
    false_contact = false_touchdown = not_optimal = 0
    prev_err = None
    prev_state = stack.task.reference.state
    outcome = None
    n = int(round(duration_s / stack.backend.control_period_s))
    for _ in range(n):
        est, ref, tau = stack.control()
        gt_before = stack.backend.ground_truth()
        if ref.state is State.LOAD and prev_state in SWINGING:
            leg = [i for i in range(4) if not ref.stance[i] or ref.f_max_n[i] < 1.0]
            if any(not gt_before.foot_in_contact[i] for i in leg):
                false_touchdown += 1
        prev_state = ref.state
        for i in range(4):
            if not ref.stance[i] and est.contact[i] and not gt_before.foot_in_contact[i]:
                false_contact += 1
        rot.append(_angle_deg(est.R_base_to_world, gt_before.R_base_to_world))
        omega_err.append(np.linalg.norm(est.omega_base_in_world - gt_before.omega_base_in_world))
        err = est.p_base_in_world - gt_before.p_base_in_world
        if prev_err is not None:
            dp_err.append(np.linalg.norm(err - prev_err))
        prev_err = err.copy()
        normals = stack.metrics.normals_true
        for i in range(4):
            if ref.stance[i] and gt_before.foot_in_contact[i]:
                fn_est = float(est.f_feet_in_world[i] @ normals[i])
                fn_true = float(gt_before.f_feet_in_world[i] @ normals[i])
                fn_err.append(fn_est - fn_true)
        not_optimal += stack.controller.last_qp_status_code not in (0, -1)
        stack.backend.step(tau)
        _, outcome = stack.judge(ref)
        if outcome is not None:
            break

    def rms(x):
        return float(np.sqrt(np.mean(np.square(x)))) if len(x) else None

    return {
        "overrides": overrides,
        "duration_s": duration_s,
        "outcome": outcome or "running",
        "orientation_error_deg_rms": rms(rot),
        "orientation_error_deg_max": float(np.max(rot)),
        "omega_error_rad_s_rms": rms(omega_err),
        "base_position_jitter_mm_rms": 1e3 * rms(dp_err),
        "stance_normal_force_error_n_rms": rms(fn_err),
        "false_contact_periods": false_contact,
        "false_touchdowns": false_touchdown,
        "qp_not_optimal_cycles": not_optimal,
        "loop_faults": dict(stack.guard.counts),
        "max_stance_slip_mm": 1e3 * stack.metrics.max_stance_slip_m,
        "max_base_tilt_deg": stack.metrics.max_base_tilt_deg,
    }


def main() -> None:
    """Parse the arguments, probe, print one JSON line."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario", nargs="?", default="groove50")
    p.add_argument("--duration", type=float, default=25.0)
    p.add_argument("--set", action="append", default=[])
    a = p.parse_args()
    print(json.dumps(probe(a.scenario, a.set, a.duration)))


if __name__ == "__main__":
    main()

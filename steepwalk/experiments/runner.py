"""Run one scenario: build the world and the controller, close the loop, write the outputs.

Data flows one way, every 1 ms control period::

    backend.observe() -> StateEstimator -> planner -> controller -> backend.step(torques)

The controller side sees only the :class:`~steepwalk.sim.backend.Observation` and what the
scenario tells it (terrain inclination with its error, friction, its own model of the robot).
Ground truth is read for the metrics and the log only.

Outputs in the run directory: ``summary.json`` (the contract below), ``log.npz`` (named arrays,
units in its ``units`` entry, one row every ``LOG_PERIOD_S``), PNG plots, and with ``--video``
``video.mp4``; with ``controller.terrain_model = "touch"`` also ``terrain_belief.npz`` (every
touchdown's plane fit and the true normal there:
:meth:`~steepwalk.estimation.touch_terrain.TouchTerrain.fits_table`). An interrupted run
(Ctrl-C) or a controller exception still writes the summary and the log of what happened
until then.

``summary.json`` fields (a contract: add, never rename): ``scenario``, ``controller``,
``outcome`` (``completed``, ``fell``, ``slipped``, ``timeout``, ``error``), ``distance_m``,
``sim_time_s``, ``wall_time_s``, ``realtime_factor``, ``max_stance_slip_m``,
``max_base_tilt_deg``, ``feedback_ratio``, ``max_tangential_ratio``,
``torque_saturation_fraction``, ``qp_solve_us`` and ``wbc_cycle_us`` (each ``{median, p99}``),
``steps_completed``, ``normal_error_deg`` (``{median, p95, max}``) and ``heading_error_deg``
(:mod:`~steepwalk.experiments.terrain_errors`). Beyond the contract, among others:
``com_tracking_rms_m`` (desired CoM vs the true one: it includes the drift of leg odometry)
and ``com_tracking_rms_est_m`` (desired vs the controller's own estimate: the tracking the
controller is responsible for), ``odometry_error_m``, ``max_stance_foot_displacement_m``,
``saturated_joint_cycles``, ``loop_faults`` (the software faults the loop met and survived,
:mod:`~steepwalk.experiments.loop_guard`), ``terrain_belief`` (what the controller's terrain
belief learnt: touches and the conditioning of their fits), ``stance_reanchors`` (stance feet
the planner re-planned where they stood, ``gait.stance_reanchor_m``), ``foothold_retreats``
(the footholds moved along their face into reach, ``gait.foothold_retreat_m``: time s, leg index,
distance m each) and
``estimator_slip_gated_cycles`` (per foot, the updates the ``fused`` estimator's slip gate took
it as slipping; empty for the ``kinematic`` estimator).
"""

from __future__ import annotations

import gc
import json
import math
import signal
import threading
import time
import traceback
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path

import numpy as np

from steepwalk.estimation.fused import FusedStateEstimator
from steepwalk.estimation.slip import SlipMonitor
from steepwalk.experiments.config import Scenario
from steepwalk.experiments.metrics import RunMetrics
from steepwalk.experiments.run_log import RunLog
from steepwalk.experiments.stack import (  # noqa: F401 - re-exported, runner's API
    Stack,
    build_stack,
    controller_model,
    controller_terrain,
    true_terrain,
)
from steepwalk.experiments.terrain_errors import TerrainErrors, normals_used
from steepwalk.physics import GRAVITY_M_S2
from steepwalk.planning.gait import State
from steepwalk.planning.swing import FootholdOutOfReachError
from steepwalk.sim.backend import CONTROL_PERIOD_S

LOG_PERIOD_S = 0.01

LOOP_PHASES = ("physics", "observation", "estimation", "planning", "control", "metrics", "logging")
"""The phases of one control period that ``steepwalk bench --loop`` times, in the columns of
:meth:`_Run.execute`'s ``phase_ns``: ``backend.step``, ``backend.observe``, the estimator, the
task's planner, the controller, ground truth with ``metrics.update``, and the log row."""


def default_out_dir(scenario_name: str) -> Path:
    """``runs/<scenario>-<timestamp>/`` under the current directory."""
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    return Path("runs") / f"{scenario_name}-{stamp}"


def _log_channels() -> dict:
    return {
        "time_s": ((), "s"),
        "com_des_in_world": ((3,), "m"),
        "com_true_in_world": ((3,), "m"),
        "com_est_in_world": ((3,), "m"),
        "p_base_true_in_world": ((3,), "m"),
        "p_base_est_in_world": ((3,), "m"),
        "rpy_des_rad": ((3,), "rad (roll, pitch, yaw of the trunk, ZYX)"),
        "rpy_true_rad": ((3,), "rad"),
        "f_des_in_world": ((4, 3), "N (QP ground force on each foot)"),
        "f_meas_in_world": ((4, 3), "N (simulator contact force on each foot)"),
        "f_est_in_world": ((4, 3), "N (estimated from joint torques)"),
        "fn_meas_n": ((4,), "N (measured normal force, true terrain normal)"),
        "ft_meas_n": ((4,), "N (measured tangential force norm)"),
        "stance_planned": ((4,), "1 (planner intent)"),
        "stance_true": ((4,), "1 (planned stance and true contact)"),
        "slip_m": ((4,), "m (sliding at the contact since the stance began)"),
        "foot_displacement_m": ((4,), "m (foot centre displacement since the stance began)"),
        "p_feet_true_in_world": ((4, 3), "m"),
        "p_feet_des_in_world": ((4, 3), "m"),
        "q_rad": ((12,), "rad"),
        "q_des_rad": ((12,), "rad"),
        "tau_cmd_nm": ((12,), "Nm (after saturation)"),
        "tau_pd_nm": ((12,), "Nm (joint PD part)"),
        "f_max_n": ((4,), "N (normal-force upper bound of each foot)"),
        "gait_state": (
            (),
            "index in steepwalk.planning.gait.State: 0 stand, 1 move_com, 2 unload, 3 swing, "
            "4 search, 5 load, 6 done",
        ),
        "qp_status": ((), "0 optimal, 1 best effort, 2 fallback, -1 no QP this cycle"),
        # Slip detection (docs/ice.md): what the robot measures, and the truth beside it.
        "slip_detected": ((4,), "1 (slip detected on the stance foot)"),
        "slip_speed_est_m_s": ((4,), "m/s (filtered tangential speed of the stance foot, eq. S1)"),
        "force_ratio_est": ((4,), "1 (|f_t|/f_n of the estimated force; NaN below the minimum)"),
        "mu_estimate": ((4,), "1 (largest force ratio of the slip in progress; NaN: none)"),
        "mu_assumed": ((4,), "1 (friction the belief gives for the foot's cell)"),
        "slip_speed_true_m_s": ((4,), "m/s (true sliding speed at the contact, simulator)"),
    }


DERIVED_LOG_CHANNELS = ("fn_meas_n", "ft_meas_n")
"""Log channels computed after the loop from others (:func:`_fill_derived_log`)."""

_GAIT_STATE_INDEX = {state: float(i) for i, state in enumerate(State)}


def _rpy(R: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw (ZYX Euler angles) of a rotation matrix, rad."""
    pitch = math.asin(max(-1.0, min(1.0, -float(R[2, 0]))))
    return np.array([math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0])])


def _percentiles(samples_us: list[float]) -> dict:
    if not samples_us:
        return {"median": None, "p99": None}
    a = np.asarray(samples_us)
    return {"median": float(np.median(a)), "p99": float(np.percentile(a, 99))}


class RunProgress:
    """The progress bar of a run, towards what ends it.

    A walk ends at its distance goal (``task.distance_goal_m``, reached long before the time
    limit: the 2.5 m of groove50 take about 800 of its 1,500 s), so its bar counts metres
    walked, with the simulated time as a postfix. A stand, the CoM shifts, a walk without a
    distance goal (it stops after ``gait.n_cycles``) and a walk whose time limit was cut below
    the task's (``--duration``) end at the time limit, so theirs counts simulated seconds. The
    time left is tqdm's estimate from the bar's rate.

    Args:
        scenario: the scenario run.
        duration_s: the run's simulated time limit, s.
        enabled: False shows nothing (every method is then a no-op).
        file: the stream to draw on (stderr if None).
    """

    def __init__(self, scenario: Scenario, duration_s: float, enabled: bool = True, file=None):
        from tqdm import tqdm

        task = scenario.task
        self.enabled = enabled
        self.duration_s = float(duration_s)
        self.by_distance = (
            task.kind == "walk" and task.distance_goal_m > 0 and duration_s >= task.duration_s
        )
        if self.by_distance:
            total, unit, counts = task.distance_goal_m, "m", "{n:.2f}/{total:.2f} m"
        else:
            total, unit, counts = duration_s, "sim-s", "{n:.1f}/{total:.1f} sim-s"
        self.bar = tqdm(
            total=round(total, 3),
            unit=unit,
            disable=not enabled,
            file=file,
            bar_format="{l_bar}{bar}| " + counts + " [{elapsed}<{remaining}{postfix}]",
        )

    def update(self, sim_time_s: float, distance_m: float, wall_s: float) -> None:
        """Show the state after ``sim_time_s`` of simulation and ``wall_s`` of wall time.

        Args:
            sim_time_s: simulated time, s.
            distance_m: forward travel of the trunk since the start, m.
            wall_s: wall time of the loop so far, s (for the real-time factor).
        """
        rtf = sim_time_s / max(wall_s, 1e-9)
        if self.by_distance:
            self.bar.n = round(min(max(distance_m, 0.0), self.bar.total), 3)
            text = f"t {sim_time_s:.0f}/{self.duration_s:.0f} sim-s, RTF {rtf:.2f}"
        else:
            self.bar.n = round(sim_time_s, 3)
            text = f"RTF {rtf:.2f}, x {distance_m:.2f} m"
        self.bar.set_postfix_str(text, refresh=True)

    def close(self) -> None:
        """Leave the bar as it is."""
        self.bar.close()


def run_scenario(
    scenario: Scenario,
    out_dir: Path | None = None,
    duration_s: float | None = None,
    video: bool = False,
    viewer: bool = False,
    progress: bool = True,
    plots: bool = True,
) -> dict:
    """Simulate ``scenario`` and write its outputs; return the summary dict.

    Args:
        scenario: a validated scenario.
        out_dir: where to write; None writes nothing (tests).
        duration_s: simulated time limit, s; None uses ``scenario.task.duration_s``.
        video: render ``video.mp4`` headless.
        viewer: show MuJoCo's passive viewer (needs a display).
        progress: show a progress bar on stderr.
        plots: write the PNG plots.
    """
    duration = float(duration_s if duration_s is not None else scenario.task.duration_s)
    if out_dir is not None:
        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
    wall0 = time.perf_counter()
    stack = build_stack(scenario)
    run = _Run(stack, duration)
    if video and out_dir is not None:
        from steepwalk.sim.video import VideoRecorder

        # Real time for short runs; a long walk is sped up to about a minute and a half of video.
        speedup = max(1.0, round(duration / 90.0))
        run.recorder = VideoRecorder(stack.backend, out_dir / "video.mp4", speedup=speedup)
    if viewer:
        run.view = stack.backend.launch_viewer()
    run.execute(RunProgress(scenario, duration, enabled=progress))
    if run.recorder is not None:
        run.recorder.close()
    if run.view is not None:
        run.view.close()
    stack.backend.close()
    summary = _summary(run, time.perf_counter() - wall0)
    if out_dir is not None:
        _write_outputs(run, summary, out_dir, plots)
    if run.error_text and run.outcome == "error":
        summary["traceback"] = run.error_text
    return summary


def run_timed(scenario: Scenario, duration_s: float) -> tuple[_Run, np.ndarray]:
    """The loop of :func:`run_scenario` with its phases timed; nothing written, no progress bar.

    Args:
        scenario: a validated scenario.
        duration_s: simulated time limit, s.

    Returns:
        ``(run, phase_ns)``: the finished run (its stack, log, outcome and ``loop_wall_s``;
        the backend still open) and the wall time of each period's phases, ns, an int64
        array (periods run, len(:data:`LOOP_PHASES`)).
    """
    run = _Run(build_stack(scenario), float(duration_s))
    phase_ns = np.zeros((run.n_steps, len(LOOP_PHASES)), dtype=np.int64)
    run.execute(RunProgress(scenario, run.duration_s, enabled=False), phase_ns=phase_ns)
    return run, phase_ns[: run.step + 1]


@dataclass
class _Run:
    """One run's closed loop and what it leaves: the log, the cycle times, the outcome.

    Attributes:
        stack: the run's parts.
        duration_s: the simulated time limit, s.
        n_steps: control periods until the time limit.
        log_every: control periods between two log rows.
        log: one row every ``LOG_PERIOD_S`` (``log.npz``).
        terrain_errors: the normal and heading errors, sampled with the log rows.
        cycle_us: wall time of each period's estimate-plan-control, us.
        recorder, view: the optional video recorder and viewer, fed at the log's rate.
        step: index of the last period run.
        outcome: ``completed``, ``fell``, ``slipped``, ``timeout``, ``error`` (None until set).
        error_text: why an interrupted or crashed run ended.
        loop_wall_s: wall time of the loop, s.
    """

    stack: Stack
    duration_s: float
    n_steps: int = 0
    log_every: int = 0
    log: RunLog = field(init=False)
    cycle_us: np.ndarray = field(init=False)
    terrain_errors: TerrainErrors = field(init=False)
    recorder: object = None
    view: object = None
    step: int = 0
    outcome: str | None = None
    error_text: str = ""
    loop_wall_s: float = 0.0

    def __post_init__(self) -> None:
        self.n_steps = int(round(self.duration_s / CONTROL_PERIOD_S))
        self.log_every = int(round(LOG_PERIOD_S / CONTROL_PERIOD_S))
        self.cycle_us = np.zeros(self.n_steps)
        self.log = RunLog(
            _log_channels(),
            capacity=max(16, self.n_steps // self.log_every + 2),
            derived=DERIVED_LOG_CHANNELS,
        )
        self.terrain_errors = TerrainErrors(
            self.stack.metrics.terrain, capacity=max(16, self.n_steps // self.log_every + 2)
        )

    @property
    def sim_time_s(self) -> float:
        """Simulated time run, s."""
        return (self.step + 1) * CONTROL_PERIOD_S

    def execute(self, progress: RunProgress, phase_ns: np.ndarray | None = None) -> None:
        """Run the loop to its end; an interrupt or a crash still leaves the record.

        Args:
            progress: the progress bar.
            phase_ns: None runs the plain loop; an int64 array (n_steps, len(LOOP_PHASES))
                runs the timed variant (:meth:`_timed_loop`, for ``steepwalk bench --loop``),
                which fills it with each period's wall time per phase, ns.
        """
        # SIGTERM (a job scheduler, `kill`, a sweep's time limit) ends the run like Ctrl-C does:
        # the summary and the log of what ran are still written.
        previous_sigterm = None
        if threading.current_thread() is threading.main_thread():
            previous_sigterm = signal.signal(signal.SIGTERM, _interrupt)
        # What exists before the loop stays; the collector need not scan it every few hundred
        # cycles (a few % of the loop's time). Unfrozen after, so nothing outlives the run.
        gc.collect()
        gc.freeze()
        loop_wall0 = time.perf_counter()
        try:
            if phase_ns is None:
                self._loop(progress, loop_wall0)
            else:
                self._timed_loop(progress, loop_wall0, phase_ns)
        except KeyboardInterrupt as exc:
            self.outcome = self.outcome or "timeout"
            self.error_text = f"interrupted ({exc})" if str(exc) else "interrupted by the user"
        except FootholdOutOfReachError as exc:  # the terrain, not a defect: its reason alone
            self.outcome = "error"
            self.error_text = str(exc)
        except Exception:  # noqa: BLE001 - a crash still leaves its summary and log
            self.outcome = "error"
            self.error_text = traceback.format_exc()
        finally:
            gc.unfreeze()
            progress.close()
            if previous_sigterm is not None:
                signal.signal(signal.SIGTERM, previous_sigterm)
        self.loop_wall_s = time.perf_counter() - loop_wall0
        _fill_derived_log(self.log, self.stack.metrics.terrain)

    def _loop(self, progress: RunProgress, loop_wall0: float) -> None:
        stack, log_every, cycle_us = self.stack, self.log_every, self.cycle_us
        backend, task, ctrl, metrics = stack.backend, stack.task, stack.controller, stack.metrics
        recorder, view, log = self.recorder, self.view, self.log
        clock = time.perf_counter_ns
        for step in range(self.n_steps):
            self.step = step
            t0 = clock()
            est, ref, tau = stack.control()
            cycle_us[step] = (clock() - t0) * 1e-3
            backend.step(tau)
            gt, self.outcome = stack.judge(ref)
            if step % log_every == 0:
                _append_log(log, gt, est, ref, ctrl, metrics, stack.slip)
                _sample_terrain_errors(self.terrain_errors, gt, ref, ctrl)
                if recorder is not None:
                    recorder.capture(gt.time_s)
                if view is not None:
                    view.sync()
            if step % 250 == 0 and progress.enabled:
                progress.update(gt.time_s, metrics.distance_m, time.perf_counter() - loop_wall0)
            if self.outcome is not None:
                return
            if task.done:
                self.outcome = "completed"
                return
        self.outcome = task.outcome_at_time_limit()

    def _timed_loop(self, progress: RunProgress, loop_wall0: float, phase_ns: np.ndarray) -> None:
        """:meth:`_loop` with a clock read between its phases (the benchmark's variant).

        The same calls in the same order as :meth:`_loop` (``Stack.control`` spelled out, its
        loop guard included), so the run is the same; the plain loop stays free of the timers.
        Fills ``phase_ns[step]`` with the wall time of each of :data:`LOOP_PHASES`, ns.
        """
        stack, log_every, cycle_us = self.stack, self.log_every, self.cycle_us
        backend, task, ctrl, metrics = stack.backend, stack.task, stack.controller, stack.metrics
        recorder, view, log, guard = self.recorder, self.view, self.log, stack.guard
        clock = time.perf_counter_ns
        for step in range(self.n_steps):
            self.step = step
            t0 = clock()
            obs = backend.observe()
            t1 = clock()
            if not guard.accept(obs):  # as Stack.control: hold the last command
                est, ref, tau = stack.estimator.state, task.reference, guard.held_torques()
                t2 = t3 = t4 = clock()
            else:
                est = stack.estimate(obs)
                t2 = clock()
                ref = task.update(obs.time_s, est)
                stack.slip.update(est, ref.stance, ref.normals_in_world)
                t3 = clock()
                tau = guard.torques(ctrl.update(est, ref))
                t4 = clock()
            cycle_us[step] = (t4 - t0) * 1e-3
            backend.step(tau)
            t5 = clock()
            gt, self.outcome = stack.judge(ref)
            t6 = clock()
            if step % log_every == 0:
                _append_log(log, gt, est, ref, ctrl, metrics, stack.slip)
                _sample_terrain_errors(self.terrain_errors, gt, ref, ctrl)
                if recorder is not None:
                    recorder.capture(gt.time_s)
                if view is not None:
                    view.sync()
            t7 = clock()
            row = phase_ns[step]
            row[0], row[1], row[2], row[3] = t5 - t4, t1 - t0, t2 - t1, t3 - t2
            row[4], row[5], row[6] = t4 - t3, t6 - t5, t7 - t6
            if step % 250 == 0 and progress.enabled:
                progress.update(gt.time_s, metrics.distance_m, time.perf_counter() - loop_wall0)
            if self.outcome is not None:
                return
            if task.done:
                self.outcome = "completed"
                return
        self.outcome = task.outcome_at_time_limit()


def _summary(run: _Run, wall_time_s: float) -> dict:
    """``summary.json``'s dict (the contract of the module docstring, then the rest)."""
    stack, log = run.stack, run.log
    scenario, ctrl, metrics = stack.scenario, stack.controller, stack.metrics
    sim_time = run.sim_time_s
    return {
        "scenario": scenario.name,
        "controller": scenario.controller.kind,
        "outcome": run.outcome,
        "distance_m": metrics.distance_m,
        "sim_time_s": sim_time,
        "wall_time_s": wall_time_s,
        "realtime_factor": sim_time / max(run.loop_wall_s, 1e-9),
        "max_stance_slip_m": metrics.max_stance_slip_m,
        "max_base_tilt_deg": metrics.max_base_tilt_deg,
        "feedback_ratio": ctrl.feedback_ratio,
        "max_tangential_ratio": metrics.max_tangential_ratio,
        "torque_saturation_fraction": ctrl.saturation.fraction,
        "qp_solve_us": _percentiles(ctrl.qp_solve_us),
        "wbc_cycle_us": _percentiles(run.cycle_us[: run.step + 1].tolist()),
        "steps_completed": stack.task.steps_completed,
        "normal_error_deg": run.terrain_errors.normal_error_deg(),
        "heading_error_deg": run.terrain_errors.max_heading_error_deg,
        # Beyond the contract:
        "outcome_reason": metrics.reason or run.error_text,
        "slip_per_foot_m": metrics.slip_per_foot_m.tolist(),
        "max_stance_foot_displacement_m": metrics.max_stance_foot_displacement_m,
        "foot_displacement_per_foot_m": metrics.displacement_per_foot_m.tolist(),
        "max_height_drop_m": metrics.max_height_drop_m,
        "com_tracking_rms_m": _com_rms(log, "com_true_in_world"),
        "com_tracking_rms_est_m": _com_rms(log, "com_est_in_world"),
        "odometry_error_m": _odometry_error(log),
        "saturated_joint_cycles": ctrl.saturation.saturated_per_joint.tolist(),
        "qp_counts": ctrl.qp_counts(),
        "loop_faults": dict(stack.guard.counts),
        "stance_reanchors": len(stack.task.planner.reanchors),
        "foothold_retreats": [[t, int(i), m] for t, i, m in stack.task.planner.retreats],
        "estimator_slip_gated_cycles": (
            stack.estimator.gated_cycles.tolist()
            if isinstance(stack.estimator, FusedStateEstimator)
            else []
        ),
        "terrain_belief": (
            {"model": "given"} if stack.terrain_belief is None else stack.terrain_belief.summary()
        ),
        "mass_kg": stack.true_model.mass_kg,
        "config": scenario.to_dict(),
    }


def _write_outputs(run: _Run, summary: dict, out_dir: Path, plots: bool) -> None:
    """``log.npz``, ``summary.json`` and (``plots``) the PNG plots in ``out_dir``."""
    scenario = run.stack.scenario
    run.log.save(out_dir / "log.npz")
    belief = run.stack.terrain_belief
    if belief is not None and hasattr(belief, "fits_table"):
        # The touchdowns' fits beside the true normals there (docs/terrain.md's figure).
        table = belief.fits_table()
        table["normal_true"] = run.stack.metrics.terrain.normals_at(table["p_touch_in_world"])
        np.savez(out_dir / "terrain_belief.npz", **table)
    (out_dir / "summary.json").write_text(json.dumps(summary, indent=2, default=_json))
    if plots:
        from steepwalk.experiments.plots import plot_run

        plot_run(
            run.log.arrays(),
            out_dir,
            scenario.terrain.mu,
            scenario.controller.wbc.mu,
            run.stack.true_model.mass_kg * GRAVITY_M_S2,
            scenario.robot.max_torque_limit_nm(),
        )


def _interrupt(signum, frame):
    raise KeyboardInterrupt(f"signal {signum}")


def _json(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, tuple):
        return list(o)
    raise TypeError(type(o))


def _com_rms(log: RunLog, actual: str) -> float | None:
    """RMS distance of the desired CoM from the true (or the estimated) one, m."""
    if log.n == 0:
        return None
    e = log["com_des_in_world"] - log[actual]
    return float(np.sqrt(np.mean(np.sum(e**2, axis=1))))


def _odometry_error(log: RunLog) -> list[float] | None:
    """Leg odometry's base-position error at the end of the log (estimate - truth), m."""
    if log.n == 0:
        return None
    return (log["p_base_est_in_world"][-1] - log["p_base_true_in_world"][-1]).tolist()


def _append_log(log: RunLog, gt, est, ref, ctrl, metrics: RunMetrics, slip: SlipMonitor) -> None:
    """One row of ``log.npz`` (every channel but :data:`DERIVED_LOG_CHANNELS`)."""
    log.append(
        time_s=gt.time_s,
        com_des_in_world=ref.com_in_world,
        com_true_in_world=gt.com_in_world,
        com_est_in_world=est.com_in_world,
        p_base_true_in_world=gt.p_base_in_world,
        p_base_est_in_world=est.p_base_in_world,
        rpy_des_rad=_rpy(ref.R_base_to_world_des),
        rpy_true_rad=_rpy(gt.R_base_to_world),
        f_des_in_world=ctrl.f_des_in_world,
        f_meas_in_world=gt.f_feet_in_world,
        f_est_in_world=est.f_feet_in_world,
        stance_planned=ref.stance,
        stance_true=ref.stance & gt.foot_in_contact,
        slip_m=metrics.current_slip_m,
        foot_displacement_m=metrics.current_displacement_m,
        p_feet_true_in_world=gt.p_feet_in_world,
        p_feet_des_in_world=ref.p_feet_des_in_world,
        q_rad=est.q_joints_rad,
        q_des_rad=ref.q_joints_des,
        tau_cmd_nm=ctrl.tau_cmd_nm,
        tau_pd_nm=ctrl.tau_pd_nm,
        f_max_n=ref.f_max_n,
        gait_state=_GAIT_STATE_INDEX[ref.state],
        qp_status=float(ctrl.last_qp_status_code),
        slip_detected=slip.detector.slipping,
        slip_speed_est_m_s=slip.detector.speed_m_s,
        force_ratio_est=slip.detector.force_ratio,
        mu_estimate=slip.mu_estimate,
        mu_assumed=slip.mu_assumed,
        slip_speed_true_m_s=np.linalg.norm(gt.v_feet_slip_in_world, axis=1),
    )


def _sample_terrain_errors(errors: TerrainErrors, gt, ref, ctrl) -> None:
    """One sample of the normal errors (stance feet in true contact) and the heading."""
    errors.update(
        gt.p_feet_in_world,
        gt.R_base_to_world,
        ref.stance & gt.foot_in_contact,
        normals_used(ref, ctrl),
        gt.p_base_in_world,
    )


def _fill_derived_log(log: RunLog, terrain) -> None:
    """The measured foot force's normal and tangential parts about the true terrain normal.

    From the logged ``f_meas_in_world`` and ``p_feet_true_in_world`` after the loop, with the
    normal the metrics used at each logged cycle (the true terrain's under the foot centre):
    ``f_n = f . n``, ``|f_t| = |f - f_n n|``.
    """
    if log.n == 0:
        return
    f, p = log["f_meas_in_world"], log["p_feet_true_in_world"]
    normals = terrain.normals_at(p.reshape(-1, 3)).reshape(p.shape)
    fn = np.einsum("nij,nij->ni", f, normals)
    log.fill("fn_meas_n", fn)
    log.fill("ft_meas_n", np.linalg.norm(f - fn[..., None] * normals, axis=2))

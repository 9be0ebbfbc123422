"""Closed-loop runs in MuJoCo, CI-sized: the whole stack, sensors to torques."""

import json

import numpy as np
import pytest

from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.run_log import load_log
from steepwalk.experiments.runner import run_scenario

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def stand_run(tmp_path_factory):
    """stand50, CI-sized: 1 s of standing, then the first CoM shift (into RH's triangle)."""
    out = tmp_path_factory.mktemp("stand50")
    s = load_scenario("stand50", ["task.stand_s=1"])
    summary = run_scenario(s, out_dir=out, duration_s=6.0, progress=False)
    return summary, out


def test_stand_and_shift_holds_in_the_50deg_groove(stand_run):
    """Standing and shifting the CoM in the groove: no fall, no slip over 5 mm, CoM tracked."""
    summary, _ = stand_run
    assert summary["outcome"] in ("timeout", "completed"), summary["outcome_reason"]
    assert summary["max_stance_slip_m"] < 0.005
    assert summary["com_tracking_rms_m"] < 0.01
    assert summary["torque_saturation_fraction"] == 0.0
    assert summary["qp_counts"]["fallback"] == 0


def test_measured_forces_stay_inside_the_controllers_cone(stand_run):
    """Every loaded stance foot's measured |f_t|/f_n stays at most 0.55 (controller mu 0.5)."""
    summary, _ = stand_run
    assert 0.0 < summary["max_tangential_ratio"] <= 0.55


def test_the_qp_forces_balance_the_measured_weight(stand_run):
    """The measured contact forces carry the robot's weight, as the QP's forces do."""
    summary, out = stand_run
    log, units = load_log(out / "log.npz")
    weight = summary["mass_kg"] * 9.81
    late = log["time_s"] > 0.5
    np.testing.assert_allclose(log["f_meas_in_world"][late].sum(axis=1)[:, 2], weight, rtol=0.03)
    np.testing.assert_allclose(log["f_des_in_world"][late].sum(axis=1)[:, 2], weight, rtol=0.03)
    assert units["f_meas_in_world"].startswith("N")


def test_outputs_are_written(stand_run):
    """summary.json holds the contract fields; plots and the log exist."""
    _, out = stand_run
    summary = json.loads((out / "summary.json").read_text())
    for key in (
        "scenario",
        "controller",
        "outcome",
        "distance_m",
        "sim_time_s",
        "wall_time_s",
        "realtime_factor",
        "max_stance_slip_m",
        "max_base_tilt_deg",
        "feedback_ratio",
        "max_tangential_ratio",
        "torque_saturation_fraction",
        "qp_solve_us",
        "wbc_cycle_us",
        "steps_completed",
        "normal_error_deg",
        "heading_error_deg",
    ):
        assert key in summary
    assert set(summary["qp_solve_us"]) == {"median", "p99"}
    # The told terrain is the true one: the QP's normals are exact, the trunk heads along x.
    assert set(summary["normal_error_deg"]) == {"median", "p95", "max"}
    assert summary["normal_error_deg"]["max"] < 1e-6
    assert summary["heading_error_deg"] < 1.0
    assert summary["terrain_belief"] == {"model": "given"}
    for png in ("com_tracking.png", "friction_cones.png", "lf_contact_force.png"):
        assert (out / png).stat().st_size > 1000


def test_an_interrupted_run_still_leaves_summary_and_log(tmp_path, monkeypatch):
    """Ctrl-C in the middle of the loop: summary.json and log.npz of what ran are written."""
    from steepwalk.sim import mujoco_backend

    real_step = mujoco_backend.MujocoBackend.step
    calls = {"n": 0}

    def step(self, tau):
        calls["n"] += 1
        if calls["n"] == 300:
            raise KeyboardInterrupt
        real_step(self, tau)

    monkeypatch.setattr(mujoco_backend.MujocoBackend, "step", step)
    s = load_scenario("stand50")
    summary = run_scenario(s, out_dir=tmp_path, duration_s=5.0, progress=False, plots=False)
    assert summary["outcome"] == "timeout"
    assert "interrupted" in summary["outcome_reason"]
    on_disk = json.loads((tmp_path / "summary.json").read_text())
    assert on_disk["sim_time_s"] == pytest.approx(0.3, abs=0.002)
    log, _ = load_log(tmp_path / "log.npz")
    assert len(log["time_s"]) == 30


def test_a_crash_in_the_loop_is_an_error_outcome(tmp_path, monkeypatch):
    """An exception in the controller ends the run with outcome error and its traceback."""
    from steepwalk.control.wbc import WholeBodyController

    def boom(self, est, ref):
        raise RuntimeError("injected failure")

    monkeypatch.setattr(WholeBodyController, "compute", boom)
    summary = run_scenario(
        load_scenario("stand50"), out_dir=tmp_path, duration_s=0.1, progress=False, plots=False
    )
    assert summary["outcome"] == "error"
    assert "injected failure" in summary["outcome_reason"]
    assert (tmp_path / "summary.json").exists()


def test_sigterm_also_leaves_summary_and_log(tmp_path):
    """A run killed with SIGTERM (scheduler, kill) writes its summary like Ctrl-C."""
    import os
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "run"
    # 600 s of the walk (it completes at about 800 s): still running when the signal comes 8 s
    # after the start at any real-time factor below 75 (stand50 completes its task at 82 s,
    # which a fast machine reached within the 8 s).
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "steepwalk.cli",
            "run",
            "groove50",
            "--duration",
            "600",
            "--out",
            str(out),
            "-q",
        ],
    )
    deadline = time.time() + 120
    log = out / "log.npz"
    # wait until the loop is running (the output folder exists early; give it a moment)
    while not out.exists() and time.time() < deadline:
        time.sleep(0.2)
    time.sleep(8)
    os.kill(proc.pid, signal.SIGTERM)
    proc.wait(timeout=120)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"] == "timeout" and "interrupted" in summary["outcome_reason"]
    assert 0 < summary["sim_time_s"] < 600 and log.exists()


def _progress_text(scenario, duration_s, sim_time_s, distance_m):
    import io

    from steepwalk.experiments.runner import RunProgress

    stream = io.StringIO()
    bar = RunProgress(scenario, duration_s, enabled=True, file=stream)
    bar.update(sim_time_s, distance_m, wall_s=100.0)
    bar.close()
    return bar, stream.getvalue()


def test_a_walks_progress_counts_metres_to_its_distance_goal():
    """groove50 ends at its 2.5 m goal (near 800 s), not at its 1,500 s limit: the bar is metres."""
    bar, text = _progress_text(load_scenario("groove50"), 1500.0, 400.0, 1.25)
    assert bar.by_distance and bar.bar.total == 2.5 and bar.bar.n == 1.25
    assert "50%" in text and "1.25/2.50 m" in text and "t 400/1500 sim-s" in text
    bar, _ = _progress_text(load_scenario("groove50"), 1500.0, 1.0, -0.004)  # a sway back
    assert bar.bar.n == 0.0


def test_a_stands_progress_counts_simulated_seconds():
    """A stand, a walk without a distance goal or with a cut time limit: the bar is sim-s."""
    bar, text = _progress_text(load_scenario("stand50"), 90.0, 45.0, 0.0)
    assert not bar.by_distance and bar.bar.total == 90.0 and "45.0/90.0 sim-s" in text
    cycles = load_scenario("flat", ["task.distance_goal_m=0", "gait.n_cycles=2"])
    bar, _ = _progress_text(cycles, 60.0, 30.0, 0.5)
    assert not bar.by_distance and bar.bar.n == 30.0
    bar, _ = _progress_text(load_scenario("groove50"), 20.0, 10.0, 0.01)  # --duration 20
    assert not bar.by_distance and bar.bar.total == 20.0


def test_the_timed_loop_runs_the_same_run_as_the_plain_one(tmp_path):
    """bench --loop's timed variant of the loop leaves the log and summary of the plain loop."""
    from steepwalk.experiments.runner import LOOP_PHASES, run_timed

    s = load_scenario("groove50", ["task.stand_s=0.3"])
    plain = run_scenario(s, out_dir=tmp_path, duration_s=0.8, progress=False, plots=False)
    run, phase_ns = run_timed(s, 0.8)
    assert phase_ns.shape == (800, len(LOOP_PHASES)) and (phase_ns > 0).all()
    assert run.outcome == plain["outcome"] and run.stack.metrics.distance_m == plain["distance_m"]
    assert run.stack.metrics.max_stance_slip_m == plain["max_stance_slip_m"]
    assert run.stack.controller.feedback_ratio == plain["feedback_ratio"]
    log, _ = load_log(tmp_path / "log.npz")
    timed = run.log.arrays()
    assert set(log) == set(timed)
    for name, values in log.items():
        np.testing.assert_array_equal(values, timed[name].astype(np.float32), err_msg=name)


def test_the_derived_force_channels_split_the_measured_force_about_the_true_normal():
    """fn_meas_n = f . n and ft_meas_n = |f - fn n| per foot, with n the wall under the foot."""
    from steepwalk.experiments.run_log import RunLog
    from steepwalk.experiments.runner import (
        DERIVED_LOG_CHANNELS,
        _fill_derived_log,
        _log_channels,
    )
    from steepwalk.terrain import TerrainGeometry

    groove = TerrainGeometry.from_degrees("groove", 50.0)
    channels = {
        k: v
        for k, v in _log_channels().items()
        if k in ("f_meas_in_world", "p_feet_true_in_world", *DERIVED_LOG_CHANNELS)
    }
    log = RunLog(channels, capacity=4, derived=DERIVED_LOG_CHANNELS)
    rng = np.random.default_rng(0)
    feet = np.array([[0.3, 0.4, 0.4], [-0.3, 0.4, 0.4], [0.3, -0.4, 0.4], [-0.3, -0.4, 0.4]])
    for _ in range(6):
        log.append(f_meas_in_world=rng.normal(0, 200, (4, 3)), p_feet_true_in_world=feet)
    _fill_derived_log(log, groove)
    for row in range(6):
        for i in range(4):
            f, n = log["f_meas_in_world"][row, i], groove.normal_at(feet[i])
            assert log["fn_meas_n"][row, i] == pytest.approx(f @ n, abs=1e-9)
            assert log["ft_meas_n"][row, i] == pytest.approx(
                np.linalg.norm(f - (f @ n) * n), abs=1e-9
            )


@pytest.mark.parametrize("model", ["touch", "map"])
def test_the_planner_holds_the_belief_and_the_estimate_feeds_it(model):
    """With map or touch the planner's terrain is the belief; touch records the start stance."""
    from steepwalk.experiments.runner import build_stack

    stack = build_stack(load_scenario("stand50", [f"controller.terrain_model={model}"]))
    try:
        belief = stack.terrain_belief
        assert stack.task.planner.terrain is belief
        for _ in range(20):
            stack.backend.step(stack.control()[2])
        if model == "touch":
            assert belief.count == 4  # each foot's first contact, once
            assert belief.summary()["touches"] == 4
        ref = stack.task.reference
        truth = stack.metrics.terrain.normals_at(stack.backend.ground_truth().p_feet_in_world)
        cos = np.einsum("ij,ij->i", ref.normals_in_world, truth)
        assert np.all(cos > np.cos(np.radians(3.0)))  # the prior is exact, the map close
    finally:
        stack.backend.close()


def test_a_shaped_scenario_builds_height_fields_and_starts_on_them():
    """groove50-irregular: the world is height fields, the feet start on the rough surface."""
    from steepwalk.experiments.runner import build_stack, true_terrain
    from steepwalk.shaped_terrain import ShapedTerrain

    scenario = load_scenario("groove50-irregular")
    stack = build_stack(scenario)
    try:
        assert isinstance(true_terrain(scenario), ShapedTerrain)
        assert stack.backend.model.nhfield == 7
        lift = scenario.sim.foot_penetration_m
        gaps = stack.metrics.terrain.signed_distances(stack.start.p_feet_in_world)
        radius = stack.true_model.description.foot_radius_m
        np.testing.assert_allclose(gaps, radius - lift, atol=2e-4)
    finally:
        stack.backend.close()


def test_touch_with_probes_walks_the_rough_groove_on_local_fits(tmp_path):
    """groove50-irregular, closed loop, one gait cycle (four steps with two probes each; 60 s).

    The belief records the start stance and each step's three touches (two probes, the
    touchdown); the fits through three or more of them are triangles (conditioning 0.5 or more
    at the median, none below 0.2, where a wall's collinear footholds alone give 0.07);
    the normals the QP used stay within 8 deg of the true rough surface's, and nothing slides
    or tilts.
    """
    s = load_scenario("groove50-irregular")
    summary = run_scenario(s, out_dir=tmp_path, duration_s=60.0, progress=False, plots=False)
    assert summary["outcome"] == "timeout" and summary["steps_completed"] >= 4
    fits = np.load(tmp_path / "terrain_belief.npz")
    landed = fits["n_points"] >= 3
    assert summary["terrain_belief"]["touches"] >= 4 + 3 * 4
    cond = fits["conditioning"][landed]
    assert landed.sum() >= 4 and np.median(cond) > 0.5 and cond.min() > 0.2
    assert sorted(set(fits["leg"][landed].tolist())) == [0, 1, 2, 3]  # every leg stepped
    assert summary["normal_error_deg"]["p95"] < 8.0
    assert summary["max_stance_slip_m"] < 2e-3 and summary["max_base_tilt_deg"] < 2.0

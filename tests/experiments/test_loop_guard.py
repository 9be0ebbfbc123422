"""Software faults in the loop are counted, answered with a fallback, and never raise."""

import dataclasses

import numpy as np
import pytest

from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.loop_guard import FAULTS, LoopGuard
from steepwalk.experiments.runner import run_scenario
from steepwalk.sim.backend import MockBackend

Q0 = np.zeros(12)


def _obs(t=0.001, **fields):
    b = MockBackend()
    b.reset(np.zeros(3), np.eye(3), Q0)
    return dataclasses.replace(b.observe(), time_s=t, **fields)


def test_a_nan_observation_is_refused_and_counted():
    """A NaN in any sensor array refuses the observation and counts it."""
    g = LoopGuard(12)
    assert g.accept(_obs(0.001))
    for name, shape in (("q_joints_rad", 12), ("omega_base_in_base_rad_s", 3)):
        bad = np.zeros(shape)
        bad[1] = np.nan
        assert not g.accept(_obs(0.002, **{name: bad}))
    assert not g.accept(_obs(0.002, R_base_to_world=np.full((3, 3), np.inf)))
    assert g.counts["nonfinite_observation"] == 3


def test_a_stale_observation_is_refused_and_counted():
    """An observation whose time did not advance is refused; the next new one is accepted."""
    g = LoopGuard(12)
    assert g.accept(_obs(0.001))
    assert not g.accept(_obs(0.001))
    assert g.accept(_obs(0.002))
    assert g.counts["stale_observation"] == 1


def test_healthy_commands_pass_unchanged_and_bad_ones_are_repaired():
    """A healthy command is returned as is; NaN entries take the last torque; excess is clipped."""
    g = LoopGuard(12, np.full(12, 150.0))
    tau = np.linspace(-100, 100, 12)
    assert g.torques(tau) is tau
    bad = tau.copy()
    bad[3] = np.nan
    bad[5] = 400.0
    out = g.torques(bad)
    assert out[3] == tau[3] and out[5] == 150.0 and np.all(np.isfinite(out))
    assert g.counts["nonfinite_torque"] == 1 and g.counts["torque_out_of_limits"] == 1
    np.testing.assert_array_equal(g.held_torques(), out)


def test_every_fault_has_a_count_starting_at_zero():
    """The counts are the documented faults, all zero at the start."""
    assert LoopGuard(12).counts == dict.fromkeys(FAULTS, 0)
    with pytest.raises(ValueError, match="torque_limit_nm"):
        LoopGuard(12, np.zeros(12))


@pytest.fixture(scope="module")
def faulty_run():
    """0.3 s of stand50 with NaN observations, stale ones, NaN commands and a failing solver."""
    from steepwalk.control.qp_solvers import DaqpSolver
    from steepwalk.control.wbc import WholeBodyController
    from steepwalk.sim.mujoco_backend import MujocoBackend

    mp = pytest.MonkeyPatch()
    real_observe, real_update, real_solve = (
        MujocoBackend.observe,
        WholeBodyController.update,
        DaqpSolver.solve,
    )
    calls = {"obs": 0, "ctrl": 0, "qp": 0}

    def observe(self):
        obs = real_observe(self)
        calls["obs"] += 1
        k = calls["obs"]
        if 100 <= k < 105:
            q = obs.q_joints_rad.copy()
            q[0] = np.nan
            return dataclasses.replace(obs, q_joints_rad=q)
        if k == 149:
            calls["t149"] = obs.time_s
        if 150 <= k < 153:  # the packet of step 149 again, three times
            return dataclasses.replace(obs, time_s=calls["t149"])
        return obs

    def update(self, est, ref):
        tau = real_update(self, est, ref)
        calls["ctrl"] += 1
        if calls["ctrl"] in (200, 201):
            tau = tau.copy()
            tau[2] = np.nan
        return tau

    def solve(self, problem, warm_start=None):
        calls["qp"] += 1
        if 250 <= calls["qp"] < 260:
            raise RuntimeError("injected solver failure")
        return real_solve(self, problem, warm_start)

    mp.setattr(MujocoBackend, "observe", observe)
    mp.setattr(WholeBodyController, "update", update)
    mp.setattr(DaqpSolver, "solve", solve)
    try:
        yield run_scenario(load_scenario("stand50"), duration_s=0.3, progress=False, plots=False)
    finally:
        mp.undo()


def test_the_loop_survives_and_counts_every_injected_fault(faulty_run):
    """The run is not an error; 5 NaN and 3 stale observations, 2 NaN commands are counted."""
    s = faulty_run
    assert s["outcome"] != "error", s.get("outcome_reason")
    assert s["loop_faults"]["nonfinite_observation"] == 5
    assert s["loop_faults"]["stale_observation"] == 3
    assert s["loop_faults"]["nonfinite_torque"] == 2


def test_a_failing_solver_falls_back_and_is_counted(faulty_run):
    """Ten raising solves are ten QP fallbacks; the robot still stands (no slip, no tilt)."""
    s = faulty_run
    assert s["qp_counts"]["fallback"] >= 10
    assert s["max_base_tilt_deg"] < 1.0 and s["max_stance_slip_m"] < 1e-3

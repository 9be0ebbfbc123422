"""A CI-sized closed-loop walk: one whole gait cycle in the 50 deg groove, in MuJoCo."""

import numpy as np
import pytest

from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.run_log import load_log
from steepwalk.experiments.runner import run_scenario

pytestmark = pytest.mark.slow

# stand 0.5 s, then four steps of 4 + 2.5 + 2 + 2.5 s (Table 1), and the next move-CoM begun.
DURATION_S = 0.5 + 4 * 11.0 + 2.0


@pytest.fixture(scope="module")
def walk(tmp_path_factory):
    """groove50 for one gait cycle (RH, RF, LH, LF)."""
    out = tmp_path_factory.mktemp("walk")
    s = load_scenario("groove50", ["task.stand_s=0.5"])
    summary = run_scenario(s, out_dir=out, duration_s=DURATION_S, progress=False, plots=False)
    log, _ = load_log(out / "log.npz")
    return summary, log


def test_one_gait_cycle_progresses_without_slip_or_fall(walk):
    """Four steps: forward progress, no fall, no stance foot sliding more than 1 cm."""
    summary, _ = walk
    assert summary["outcome"] == "timeout", summary["outcome_reason"]  # survived to the limit
    assert summary["steps_completed"] >= 4
    assert summary["distance_m"] > 0.1
    assert summary["max_stance_slip_m"] < 0.01
    assert summary["max_base_tilt_deg"] < 5.0
    assert summary["qp_counts"]["fallback"] == 0


def test_commanded_torques_are_continuous_across_load_and_unload(walk):
    """No torque jump when a leg is unloaded, lifted, touches down or is loaded.

    The log samples every 10 ms; between two samples the commanded torque of any joint changes
    by less than 15 Nm in the unload, swing and load phases (a lift-off or touchdown without the
    f_max splines steps the stance torques by about 100 Nm).
    """
    _, log = walk
    tau = log["tau_cmd_nm"]
    state = log["gait_state"]
    jumps = np.abs(np.diff(tau, axis=0)).max(axis=1)
    in_transition = np.isin(state[1:], (2, 3, 4, 5)) | np.isin(state[:-1], (2, 3, 4, 5))
    assert in_transition.sum() > 1000
    assert jumps[in_transition].max() < 15.0

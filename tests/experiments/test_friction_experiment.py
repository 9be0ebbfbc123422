"""estimate-friction in closed loop, CI-sized: one push on flat ground until a foot slips."""

import pytest

from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.friction_experiment import estimate_friction

pytestmark = pytest.mark.slow


def test_push_apart_finds_mu_within_10_percent():
    """mu = 0.6: a foot slips, robot-side and ground truth agree on which, estimate within 10 %."""
    r = estimate_friction(load_scenario("flat", ["terrain.mu=0.6"]))
    assert r["robot_slip"] is not None and r["true_slip"] is not None
    assert r["robot_slip"]["foot"] == r["true_slip"]["foot"]
    assert r["mu_est"] == pytest.approx(0.6, rel=0.1)
    assert r["mu_est_contact_point"] == pytest.approx(0.6, rel=0.05)
    assert r["mu_measured_forces_at_true_slip"] == pytest.approx(0.6, rel=0.01)
    assert r["max_abs_tau_nm"] < 150.0

"""Robustness campaigns: the interval, the campaign file's checks, judging, counts, resume."""

import json
import math

import pytest

from steepwalk.errors import ConfigError
from steepwalk.experiments import robustness as rb
from steepwalk.experiments import sweep as sw
from steepwalk.experiments.sweep_plot import wilson_interval


def _fake_run(scenario, out_dir=None, **kwargs):
    """An instant run_scenario: torque noise >= 2 Nm makes seed 1 fall, seed 2 raise."""
    seed, noise = scenario.nuisance.seed, scenario.nuisance.torque_noise_nm
    if noise >= 2.0 and seed == 2:
        raise RuntimeError("a bug in the controller")
    outcome, reason = (
        ("fell", "t=0.12s: trunk dropped 0.100 m, tilted 31.5 deg")
        if noise >= 2.0 and seed == 1
        else (
            "timeout",
            "",
        )
    )
    return {f: 0.0 for f in sw.SUMMARY_FIELDS} | {
        "scenario": scenario.name,
        "outcome": outcome,
        "outcome_reason": reason,
        "distance_m": 0.3 + 1e-3 * seed,  # every seed a different run
        "config": scenario.to_dict(),
    }


CAMPAIGN = rb.campaign_from_dict(
    {"conditions": {"none": {}, "noisy": {"nuisance.torque_noise_nm": 2.0}}}
)


@pytest.mark.parametrize(
    ("k", "n", "lo", "hi"),
    [(0, 10, 0.0, 0.278), (10, 10, 0.722, 1.0), (5, 10, 0.237, 0.763), (38, 40, 0.835, 0.986)],
)
def test_wilson_interval_matches_known_values(k, n, lo, hi):
    """The Wilson 95 % interval of k/n equals the tabulated bounds to 3 decimals."""
    got = wilson_interval(k, n)
    assert round(got[0], 3) == lo and round(got[1], 3) == hi


def test_the_shipped_default_campaign_loads_and_validates():
    """configs/campaigns/default.toml has the eleven conditions, each a valid run."""
    c = rb.load_campaign(rb.DEFAULT_CAMPAIGN)
    names = [x.name for x in c.conditions]
    assert names[0] == "none" and "combined" in names and len(names) == 11
    assert {"com_error", "com_identified"} <= set(names)
    assert (
        "nuisance.push_force_n=0.0,80.0,0.0"
        in dict((x.name, x) for x in c.conditions)["push"].overrides
    )
    specs = rb.condition_specs("groove50", c, seeds=3)
    assert [s.seeds for _, s in specs] == [3] * 11


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"conditions": {"a": {}}, "seedz": 3}, "unknown key(s) seedz"),
        ({}, "needs a [conditions] table"),
        ({"conditions": {}}, "needs a [conditions] table"),
        ({"conditions": {"a": 2.0}}, "[conditions.a] must be a table"),
        ({"conditions": {"a b": {}}}, "may use only letters"),
        ({"conditions": {"a": {"torque_noise_nm": 2.0}}}, "must be section.key"),
        ({"conditions": {"a": {"nuisanse.x": 1}}}, "unknown section 'nuisanse'"),
        ({"conditions": {"a": {"nuisance.seed": 1}}}, "set by --seeds N"),
        ({"conditions": {"a": {"nuisance.push_force_n": [{}]}}}, "[conditions.a]"),
    ],
)
def test_a_bad_campaign_table_is_refused_with_a_message(data, message):
    """Every malformed campaign gets a ConfigError naming what is wrong."""
    with pytest.raises(ConfigError) as exc:
        rb.campaign_from_dict(data)
    assert message in str(exc.value)


def test_an_unknown_key_or_bad_value_names_its_condition(tmp_path):
    """A condition's invalid override fails before any run, naming the condition and the key."""
    bad = rb.campaign_from_dict({"conditions": {"odd": {"nuisance.torque_noise_nmm": 2}}})
    with pytest.raises(ConfigError, match="condition 'odd': unknown key nuisance.torque_noise_nmm"):
        rb.run_campaign("stand50", bad, tmp_path, seeds=2, workers=0, run_fn=None)
    neg = rb.campaign_from_dict({"conditions": {"neg": {"nuisance.torque_noise_nm": -1}}})
    with pytest.raises(ConfigError, match="condition 'neg': nuisance.torque_noise_nm = -1"):
        rb.condition_specs("stand50", neg, seeds=2)
    assert not (tmp_path / rb.JSON_FILE).exists()


def test_a_malformed_or_missing_file_names_the_file(tmp_path):
    """load_campaign names the file for malformed TOML and for a missing file."""
    p = tmp_path / "c.toml"
    p.write_text("[conditions\n")
    with pytest.raises(ConfigError, match="c.toml.*malformed TOML"):
        rb.load_campaign(p)
    with pytest.raises(ConfigError, match="no such file"):
        rb.load_campaign(tmp_path / "none.toml")


def test_a_condition_is_the_sweep_of_its_overrides_times_the_seeds():
    """A condition's run ids are those of `steepwalk sweep --set <overrides> --seeds N`."""
    (_, spec), (_, noisy) = rb.condition_specs(
        "stand50", CAMPAIGN, seeds=3, fixed=["gait.stability_margin_m=0.1"]
    )
    same = sw.make_spec(
        "stand50", seeds=3, fixed=["gait.stability_margin_m=0.1", "nuisance.torque_noise_nm=2.0"]
    )
    assert [r.run_id for r in sw.expand(noisy)] == [r.run_id for r in sw.expand(same)]
    assert len(sw.expand(spec)) == 3
    with pytest.raises(ConfigError, match="unknown key gait.d;") as exc:
        rb.condition_specs("stand50", CAMPAIGN, seeds=3, fixed=["gait.d=0.1"])
    assert "condition" not in str(exc.value)


def test_a_reason_class_drops_the_time_and_the_numbers():
    """Failures of one kind at different times and sizes fall into one class."""
    a = rb.reason_class("slipped", "t=83.10s: a stance foot moved 0.051 m")
    b = rb.reason_class("slipped", "t=7.00s: a stance foot moved 1.2e-01 m")
    assert a == b == "slipped: a stance foot moved # m"
    assert rb.reason_class("timeout", "") == "timeout: no reason given"


def test_judging_a_record():
    """completed succeeds; a sim-time timeout only when shortened; error and wall limit apart."""

    def rec(outcome, failed=False):
        return {"summary": {"outcome": outcome}, "failed": failed}

    assert rb.judge(rec("completed"), shortened=False) == "success"
    assert rb.judge(rec("timeout"), shortened=False) == "failure"
    assert rb.judge(rec("timeout"), shortened=True) == "success"
    assert rb.judge(rec("fell"), shortened=True) == "failure"
    assert rb.judge(rec("slipped"), shortened=True) == "failure"
    assert rb.judge(rec("error", True), shortened=True) == "defect"
    assert rb.judge(rec("timeout", True), shortened=True) == "wall_timeout"


def test_a_shortened_run_short_of_the_reference_distance_stalled():
    """With a progress criterion a timeout short of the distance fails, one past it succeeds."""

    def rec(outcome, distance_m):
        return {"summary": {"outcome": outcome, "distance_m": distance_m}, "failed": False}

    assert rb.judge(rec("timeout", 0.05), shortened=True, min_distance_m=0.2) == "failure"
    assert rb.judge(rec("timeout", 0.25), shortened=True, min_distance_m=0.2) == "success"
    assert rb.judge(rec("completed", 0.05), shortened=True, min_distance_m=0.2) == "success"
    assert rb.failure_outcome(rec("timeout", 0.05), shortened=True) == rb.STALLED
    assert rb.failure_outcome(rec("timeout", 0.05), shortened=False) == "timeout"
    records = [rec("timeout", d) for d in (0.30, 0.10, 0.20)] + [rec("error", 9.0)]
    assert rb.reference_distance_m(records) == pytest.approx(0.20)


def _walking_run(scenario, out_dir=None, **kwargs):
    """An instant run: the nuisance-free runs walk 0.30 m, torque noise makes seed 1 stall."""
    stalls = scenario.nuisance.torque_noise_nm > 0.0 and scenario.nuisance.seed == 1
    return {f: 0.0 for f in sw.SUMMARY_FIELDS} | {
        "scenario": scenario.name,
        "outcome": "timeout",
        "outcome_reason": "",
        "distance_m": 0.05 if stalls else 0.30,
        "config": scenario.to_dict(),
    }


def test_a_campaign_counts_a_stall_as_a_failure(tmp_path):
    """The reference condition sets the distance; a noisy run that walks 0.05 m of it stalled."""
    res = rb.run_campaign(
        "stand50", CAMPAIGN, tmp_path, seeds=2, duration_s=0.2, workers=0,
        run_fn=_walking_run, progress=False,
    )  # fmt: skip
    none, noisy = res.report["conditions"]
    assert res.report["reference"] == "none" and res.report["min_distance_m"] == pytest.approx(0.24)
    assert (none["successes"], noisy["successes"], noisy["failures"]) == (2, 1, 1)
    assert noisy["failures_by_outcome"] == {rb.STALLED: 1}
    assert noisy["failed_runs"][0]["reason"] == "walked 0.050 m of the 0.240 m needed"
    assert "a stall is a failure" in res.report["success_rule"]


def test_campaign_reference_and_min_progress_are_checked():
    """A reference that is no condition and a min_progress outside (0, 1] are rejected."""
    conds = {"none": {}, "noisy": {"nuisance.torque_noise_nm": 2.0}}
    with pytest.raises(ConfigError, match="reference = 'calm' is not a condition"):
        rb.campaign_from_dict({"conditions": conds, "reference": "calm"})
    with pytest.raises(ConfigError, match=r"min_progress = 1.5 is invalid: must be a number in"):
        rb.campaign_from_dict({"conditions": conds, "min_progress": 1.5})
    no_ref = rb.campaign_from_dict({"conditions": {"noisy": conds["noisy"]}})
    assert no_ref.reference is None and CAMPAIGN.reference == "none"


def test_counts_defects_apart_and_a_second_call_runs_nothing(tmp_path):
    """Failures by reason, a raising run as a defect outside the rate; resuming runs nothing."""
    res = rb.run_campaign(
        "stand50",
        CAMPAIGN,
        tmp_path,
        seeds=3,
        duration_s=0.2,
        workers=0,
        run_fn=_fake_run,
        progress=False,
    )
    assert res.ran == 6
    none, noisy = res.report["conditions"]
    assert (none["successes"], none["judged"], none["software_defects"]) == (3, 3, 0)
    assert (noisy["runs"], noisy["successes"], noisy["failures"]) == (3, 1, 1)
    assert noisy["judged"] == 2 and noisy["success_rate"] == 0.5
    assert noisy["software_defects"] == 1 and noisy["defects"][0]["seed"] == 2
    assert noisy["failures_by_reason"] == {"fell: trunk dropped # m, tilted # deg": 1}
    assert noisy["failed_runs"][0]["seed"] == 1
    assert noisy["wilson95"] == pytest.approx(list(wilson_interval(1, 2)))
    assert "shortened duration of 0.2 s" in res.report["success_rule"]
    on_disk = json.loads((tmp_path / rb.JSON_FILE).read_text())
    assert on_disk["conditions"][1]["software_defects"] == 1
    assert "| noisy |" in (tmp_path / rb.MD_FILE).read_text()

    def must_not_run(*a, **k):
        raise AssertionError("a recorded run ran again")

    again = rb.run_campaign(
        "stand50",
        CAMPAIGN,
        tmp_path,
        seeds=3,
        duration_s=0.2,
        workers=0,
        run_fn=must_not_run,
        progress=False,
    )
    assert again.ran == 0 and again.report["conditions"] == res.report["conditions"]


def test_a_ci_sized_campaign_end_to_end(tmp_path):
    """Real 0.2 s stand50 runs, 2 seeds: the three files, every run judged, all successes."""
    one = rb.campaign_from_dict({"conditions": {"torque_noise": {"nuisance.torque_noise_nm": 2}}})
    res = rb.run_campaign(
        "stand50", one, tmp_path, seeds=2, duration_s=0.2, workers=0, progress=False
    )
    for name in (rb.JSON_FILE, rb.MD_FILE, rb.FIGURE_FILE):
        assert (tmp_path / name).stat().st_size > 0
    (row,) = json.loads((tmp_path / rb.JSON_FILE).read_text())["conditions"]
    assert (row["runs"], row["judged"], row["successes"], row["software_defects"]) == (2, 2, 2, 0)
    lo, hi = row["wilson95"]
    assert math.isclose(hi, 1.0) and 0.3 < lo < 0.4
    assert len(sw.load_results(tmp_path / rb.CONDITIONS_DIR / "torque_noise")) == 2
    assert res.ran == 2


def _same_every_seed(scenario, out_dir=None, **kwargs):
    """An instant run on which the seed acts only with torque noise (then seed 2 falls)."""
    noisy = scenario.nuisance.torque_noise_nm > 0.0
    seed = scenario.nuisance.seed if noisy else 0
    fell = noisy and seed == 2
    return {f: 0.0 for f in sw.SUMMARY_FIELDS} | {
        "scenario": scenario.name,
        "outcome": "fell" if fell else "timeout",
        "outcome_reason": "t=0.10s: trunk dropped 0.100 m, tilted 3.0 deg" if fell else "",
        "distance_m": 0.3 + 1e-3 * seed,
        "wall_time_s": 0.1 + scenario.nuisance.seed,  # timings differ between any two runs
        "realtime_factor": 1.0 + scenario.nuisance.seed,
    }


def test_a_condition_whose_seeds_run_the_same_runs_once(tmp_path):
    """Seeds 0 and 1 equal but for timings: one run, flagged, not a rate; else every seed."""
    res = rb.run_campaign(
        "stand50", CAMPAIGN, tmp_path, seeds=5, duration_s=0.2, workers=0,
        run_fn=_same_every_seed, progress=False,
    )  # fmt: skip
    none, noisy = res.report["conditions"]
    assert none["deterministic"] and (none["runs"], none["judged"], none["successes"]) == (1, 1, 1)
    assert not noisy["deterministic"] and (noisy["runs"], noisy["failures"]) == (5, 1)
    assert res.ran == 2 + 5  # the none condition's two probe seeds, then the noisy one's five
    assert len(sw.load_results(tmp_path / rb.CONDITIONS_DIR / "none")) == 2
    assert "(deterministic: seeds 0 and 1 ran the same)" in (tmp_path / rb.MD_FILE).read_text()

    def must_not_run(*a, **k):
        raise AssertionError("a recorded run ran again")

    again = rb.run_campaign(
        "stand50", CAMPAIGN, tmp_path, seeds=5, duration_s=0.2, workers=0,
        run_fn=must_not_run, progress=False,
    )  # fmt: skip
    assert again.ran == 0 and again.report["conditions"] == res.report["conditions"]


def test_same_run_ignores_the_clock_only():
    """Two records are the same run when only wall-clock fields differ; failed ones never."""
    a = {"summary": {"distance_m": 0.3, "wall_time_s": 1.0, "qp_solve_us": {"median": 9.0}}}
    b = {"summary": {"distance_m": 0.3, "wall_time_s": 2.0, "qp_solve_us": {"median": 8.0}}}
    assert rb.same_run(a, b)
    assert not rb.same_run(a, {"summary": {**b["summary"], "distance_m": 0.3000000001}})
    assert not rb.same_run(a, {**b, "failed": True})

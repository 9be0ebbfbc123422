"""Running the plan: one mode per data directory, what is done is not run again."""

import json

import pytest

from steepwalk.experiments.config import ConfigError
from steepwalk.experiments.report.data import MANIFEST
from steepwalk.experiments.report.plan import make_plan
from steepwalk.experiments.report.run import (
    check_manifest,
    is_done,
    recorded_mode,
    run_experiment,
    run_plan,
)


def test_the_report_refuses_to_mix_quick_and_full_runs(tmp_path):
    """One data directory holds one mode: a quick report in a full one's directory fails."""
    (tmp_path / MANIFEST).write_text(json.dumps({"quick": False, "duration_s": None}))
    with pytest.raises(ConfigError, match="another --data"):
        check_manifest(tmp_path, True, None)


def test_the_manifest_is_written_when_the_mode_agrees(tmp_path):
    """A new (or agreeing) data directory gets its report.json with the mode."""
    data_dir = tmp_path / "new"
    check_manifest(data_dir, True, 20.0)
    check_manifest(data_dir, True, 20.0)
    assert json.loads((data_dir / MANIFEST).read_text()) == {"quick": True, "duration_s": 20.0}


def test_the_recorded_mode_completes_what_was_not_given(tmp_path):
    """--from: the manifest's quick flag and time limit apply unless the caller gave them."""
    (tmp_path / MANIFEST).write_text(json.dumps({"quick": True, "duration_s": 2.0}))
    assert recorded_mode(tmp_path, False, None) == (True, 2.0)
    assert recorded_mode(tmp_path, False, 5.0) == (True, 5.0)
    assert recorded_mode(tmp_path / "none", False, None) == (False, None)


def test_an_interrupted_run_is_not_done(tmp_path):
    """A run is done when its summary exists, unless the user interrupted it."""
    exp = make_plan(quick=True)["groove50"]
    assert not is_done(exp, tmp_path)
    (tmp_path / "groove50").mkdir()
    summary = tmp_path / "groove50" / "summary.json"
    summary.write_text(json.dumps({"outcome": "timeout", "outcome_reason": ""}))
    assert is_done(exp, tmp_path)
    summary.write_text(
        json.dumps({"outcome": "timeout", "outcome_reason": "interrupted by the user"})
    )
    assert not is_done(exp, tmp_path)


def test_a_run_without_its_identified_com_cannot_start(tmp_path):
    """The identified-CoM walk needs the identify_com item's com.json first."""
    with pytest.raises(ConfigError, match="run the identify_com item first"):
        run_experiment(make_plan(quick=True)["com_identified"], tmp_path)


def test_the_plan_skips_what_is_done_and_reports_what_cannot_run(tmp_path, capsys):
    """Done experiments are not run again; one that cannot run is skipped, the report written."""
    plan = make_plan(quick=True)
    (tmp_path / "bench").mkdir()
    bench = {"qp": [{"name": "solve_grf daqp", "median_us": 41.5, "p99_us": 62.3, "n": 3}]}
    (tmp_path / "bench" / "bench.json").write_text(json.dumps(bench))
    out = tmp_path / "doc" / "reproduction.md"
    data = run_plan(plan, ["bench", "com_identified"], tmp_path, out, "steepwalk report")
    err = capsys.readouterr().err
    assert f"[report] bench: already in {tmp_path / 'bench'}" in err
    assert "[report] com_identified skipped:" in err
    assert data.bench == bench and set(data.sources) == {"bench"}
    assert "42 us" in out.read_text()

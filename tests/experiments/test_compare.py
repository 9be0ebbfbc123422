"""The controller comparison: rows from sweep records, the table, resume, and a real compare."""

import json
import time
from pathlib import Path

import pytest

from steepwalk import cli
from steepwalk.experiments import compare as cmp
from steepwalk.experiments.config import ConfigError


def _record(kind: str, outcome: str, sim_time_s: float = 5.0) -> dict:
    return {
        "run_id": kind,
        "overrides": {"controller.kind": kind},
        "summary": {
            "controller": kind,
            "outcome": outcome,
            "outcome_reason": f"t={sim_time_s:.2f}s: a stance foot moved 0.03 m"
            if outcome == "slipped"
            else "",
            "sim_time_s": sim_time_s,
            "max_stance_slip_m": 0.0123,
            "max_base_tilt_deg": 4.56,
            "distance_m": 0.25,
            "steps_completed": 3,
        },
    }


def fake_run(scenario, out_dir=None, **kwargs):
    """Instant stand-in for run_scenario: the baselines slip at 2.5 s, the WBC times out."""
    kind = scenario.controller.kind
    slipped = kind != "wbc"
    summary = {
        "scenario": scenario.name,
        "controller": kind,
        "outcome": "slipped" if slipped else "timeout",
        "outcome_reason": "t=2.50s: a stance foot moved 0.030 m" if slipped else "",
        "sim_time_s": 2.5 if slipped else scenario.task.duration_s,
        "max_stance_slip_m": 0.03 if slipped else 0.001,
        "max_base_tilt_deg": 12.0 if slipped else 1.0,
        "distance_m": 0.0,
        "steps_completed": 0,
    }
    fake_run.calls += 1
    if out_dir is not None:
        (Path(out_dir) / "summary.json").write_text(json.dumps(summary))
    return summary


fake_run.calls = 0


def test_rows_follow_the_controller_order_with_time_to_failure_from_sim_time():
    """Rows come in CONTROLLERS order; fell/slipped runs get sim_time_s, others none."""
    recs = [
        _record("pd_gravity", "fell", 7.25),
        _record("wbc", "completed", 400.0),
        _record("joint_pd", "slipped", 3.5),
        _record("wbc_flat", "timeout", 15.0),
    ]
    rows = cmp.compare_rows(recs)
    assert [r["controller"] for r in rows] == list(cmp.CONTROLLERS)
    ttf = {r["controller"]: r["time_to_failure_s"] for r in rows}
    assert ttf == {"wbc": None, "joint_pd": 3.5, "wbc_flat": None, "pd_gravity": 7.25}


def test_table_has_units_and_marks_missing_controllers():
    """Cells carry their units; a controller without a record reads 'not run yet'."""
    rows = cmp.compare_rows([_record("joint_pd", "slipped", 3.5)])
    table = cmp.compare_table(rows)
    lines = [t for t in table.splitlines() if t.startswith("| ") and "---" not in t][1:]
    assert len(lines) == 4
    jp = next(t for t in lines if t.startswith("| joint_pd"))
    for text in ("slipped", "3.50 s", "12.30 mm", "4.6 deg", "0.250 m", "| 3 |"):
        assert text in jp
    assert sum("not run yet" in t for t in lines) == 3


def test_run_compare_writes_both_files_and_resumes(tmp_path):
    """compare.md and compare.json hold 4 rows; a second call runs nothing again."""
    fake_run.calls = 0
    rows = cmp.run_compare("stand50", tmp_path, duration_s=2.0, run_fn=fake_run, progress=False)
    assert fake_run.calls == 4
    assert [r["outcome"] for r in rows] == ["timeout", "slipped", "slipped", "slipped"]
    data = json.loads((tmp_path / "compare.json").read_text())
    assert len(data["rows"]) == 4 and data["duration_s"] == 2.0
    assert "2.50 s" in (tmp_path / "compare.md").read_text()
    cmp.run_compare("stand50", tmp_path, duration_s=2.0, run_fn=fake_run, progress=False)
    assert fake_run.calls == 4


def test_another_duration_in_the_same_directory_does_not_mix_rows(tmp_path):
    """Rows are those of the spec just run, not earlier runs of another duration."""
    cmp.run_compare("stand50", tmp_path, duration_s=2.0, run_fn=fake_run, progress=False)
    rows = cmp.run_compare("stand50", tmp_path, duration_s=3.0, run_fn=fake_run, progress=False)
    assert rows[0]["sim_time_s"] == 3.0


def test_sweeping_controller_kind_twice_is_refused(tmp_path):
    """A --set controller.kind would fight the comparison's own grid."""
    with pytest.raises(ConfigError, match="controller.kind"):
        cmp.run_compare("stand50", tmp_path, fixed=["controller.kind=wbc"], run_fn=fake_run)


@pytest.mark.slow
def test_compare_stand50_makes_the_four_row_table(tmp_path, capsys):
    """`steepwalk compare stand50 --duration 0.3`: a 4-row table of real runs in <= 40 s."""
    t0 = time.perf_counter()
    out = tmp_path / "cmp"
    assert cli.main(["compare", "stand50", "--duration", "0.3", "--out", str(out), "-q"]) == 0
    assert time.perf_counter() - t0 <= 40.0
    md = (out / "compare.md").read_text()
    body = [t for t in md.splitlines() if t.startswith("| ") and "---" not in t][1:]
    assert [t.split("|")[1].strip() for t in body] == list(cmp.CONTROLLERS)
    rows = json.loads((out / "compare.json").read_text())["rows"]
    assert all(r["outcome"] in ("timeout", "completed", "fell", "slipped") for r in rows)
    assert all(abs(r["sim_time_s"] - 0.3) < 1e-6 or r["time_to_failure_s"] for r in rows)
    assert "joint_pd" in capsys.readouterr().out

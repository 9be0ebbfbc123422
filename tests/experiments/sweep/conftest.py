"""Stand-ins shared by the sweep tests: an instant run and the lines of results.jsonl."""

import json
from pathlib import Path

import pytest

from steepwalk.experiments import sweep as sw


def _fake_run(scenario, out_dir=None, **kwargs):
    """A stand-in for run_scenario: instant, writes a summary, outcome from the slope."""
    outcome = "completed" if scenario.terrain.theta_deg < 45 else "slipped"
    summary = {f: 0.0 for f in sw.SUMMARY_FIELDS} | {
        "scenario": scenario.name,
        "outcome": outcome,
        "outcome_reason": "",
        "max_stance_slip_m": 0.001 * scenario.nuisance.seed,
        "config": scenario.to_dict(),
    }
    if out_dir is not None:
        (Path(out_dir) / "summary.json").write_text(json.dumps(summary))
    return summary


def _lines(out: Path) -> list[dict]:
    """Every line of ``out/results.jsonl``, parsed (none skipped, unlike load_results)."""
    return [json.loads(t) for t in (out / sw.RESULTS_FILE).read_text().splitlines() if t.strip()]


@pytest.fixture
def fake_run():
    """The instant stand-in for run_scenario."""
    return _fake_run


@pytest.fixture
def lines():
    """The parser of results.jsonl's lines."""
    return _lines

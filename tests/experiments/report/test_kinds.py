"""The kinds of experiment: one registry says how each runs, is done and is read back."""

import json

import pytest

from steepwalk.experiments.report.data import ReportData
from steepwalk.experiments.report.kinds import KINDS, kind_of
from steepwalk.experiments.report.plan import make_plan


def test_every_planned_kind_is_registered_under_its_command():
    """Each experiment's kind is a registered kind whose name is the steepwalk command."""
    kinds = {e.kind for e in make_plan(False).values()}
    assert kinds == set(KINDS)
    for name, kind in KINDS.items():
        assert kind.name == name and kind.output and kind.field


def test_an_unknown_kind_names_the_valid_ones():
    """kind_of refuses a name outside the registry and lists the registered kinds."""
    with pytest.raises(ValueError, match="valid kinds are run, sweep, compare, identify-com"):
        kind_of("walk")


def test_only_sweeps_and_comparisons_resume():
    """Sweeps and comparisons run again over what exists; the others are skipped when done."""
    assert {n for n, k in KINDS.items() if k.resumes} == {"sweep", "compare"}


def test_done_means_the_output_file_exists(tmp_path):
    """A kind is done when its output file is there; a sweep is never done (it resumes)."""
    for name in ("compare", "identify-com", "estimate-friction", "bench"):
        kind = kind_of(name)
        assert not kind.is_done(tmp_path)
        (tmp_path / kind.output).write_text("{}")
        assert kind.is_done(tmp_path)
    (tmp_path / "results.jsonl").write_text("")
    assert not kind_of("sweep").is_done(tmp_path)


def test_a_result_found_outside_the_layout_must_show_its_kind():
    """In the layout the file name suffices; elsewhere the content must be of the kind."""
    cases = {
        "identify-com": ({"com_in_base_m": [0, 0, 0]}, {"other": 1}),
        "estimate-friction": ([{"mu_true": 0.5}], []),
        "bench": ({"qp": [{}]}, {"qp": []}),
        "compare": ({"rows": [{}]}, {"rows": []}),
        "run": ({"outcome": "completed"}, {"scenario": "x"}),
    }
    for name, (good, bad) in cases.items():
        kind = kind_of(name)
        assert kind.accepts(good, in_layout=False), name
        assert not kind.accepts(bad, in_layout=False), name
    for name in ("identify-com", "estimate-friction", "bench"):
        assert kind_of(name).accepts(None, in_layout=True)
    assert not kind_of("run").accepts(None, in_layout=True)


def test_results_are_stored_where_the_report_reads_them():
    """Runs and sweeps by key, the single experiments in their own field; compare its rows."""
    data = ReportData()
    kind_of("run").store(data, "groove50", {"outcome": "completed"})
    kind_of("sweep").store(data, "mu_sweep", [{"summary": {}}])
    compare = kind_of("compare")
    compare.store(data, "compare", compare.result({"rows": [{"controller": "wbc"}]}))
    kind_of("bench").store(data, "bench", {"qp": []})
    assert data.runs == {"groove50": {"outcome": "completed"}}
    assert data.sweeps == {"mu_sweep": [{"summary": {}}]}
    assert data.compare == [{"controller": "wbc"}] and data.bench == {"qp": []}


def test_a_sweep_reads_the_records_of_its_directory(tmp_path):
    """The sweep kind reads results.jsonl's records; the JSON kinds read their file."""
    rec = {"run_id": "a", "overrides": {"controller.mu": "0.5"}, "summary": {"outcome": "fell"}}
    (tmp_path / "results.jsonl").write_text(json.dumps(rec) + "\n")
    assert kind_of("sweep").read(tmp_path / "results.jsonl")[0]["run_id"] == "a"
    (tmp_path / "com.json").write_text(json.dumps({"com_in_base_m": [1, 2, 3]}))
    assert kind_of("identify-com").read(tmp_path / "com.json") == {"com_in_base_m": [1, 2, 3]}

"""Collection: the data directory's layout, and results found by content anywhere else."""

import json

from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.report.collect import classify_summary, collect_results
from steepwalk.experiments.report.data import MANIFEST
from steepwalk.experiments.report.plan import (
    CAD_COM_ERROR,
    CONTROLLER_MUS,
    PAPER_CONTROLLER,
    make_plan,
)
from steepwalk.experiments.report.render import render_report
from steepwalk.experiments.report.text import NOT_RUN
from tests.experiments.report.synthetic import claims_table, full_data

PLAN = make_plan(quick=False)


def test_summaries_are_classified_by_their_configuration():
    """A summary is the planned run whose scenario and overrides it equals, time limit aside."""
    g = load_scenario("groove50").to_dict()
    assert classify_summary({"config": g}, PLAN) == "groove50"
    off = load_scenario("groove50", list(CAD_COM_ERROR)).to_dict()
    assert classify_summary({"config": off}, PLAN) == "com_offset"
    ident = load_scenario(
        "groove50", ["controller.com_offset_x_m=0.0001", "controller.com_offset_y_m=-0.0002"]
    ).to_dict()
    assert classify_summary({"config": ident}, PLAN) == "com_identified"
    paper60 = load_scenario("groove60", list(PAPER_CONTROLLER)).to_dict()
    assert classify_summary({"config": paper60}, PLAN) == "groove60"
    assert classify_summary({"config": load_scenario("groove60").to_dict()}, PLAN) is None
    other = load_scenario("groove50", ["gait.stability_margin_m=0.15"]).to_dict()
    assert classify_summary({"config": other}, PLAN) is None
    shorter = load_scenario("groove50", ["task.duration_s=30"]).to_dict()
    assert classify_summary({"config": shorter}, PLAN) == "groove50"


def test_collect_reads_the_layout_and_any_tree(tmp_path):
    """The data layout is read directly; elsewhere files are found by content."""
    d = full_data()
    (tmp_path / "groove50").mkdir()
    (tmp_path / "groove50" / "summary.json").write_text(json.dumps(d.runs["groove50"]))
    other = tmp_path / "old" / "somewhere"
    other.mkdir(parents=True)
    (other / "summary.json").write_text(json.dumps(d.runs["com_offset"]
                                                   | {"config": load_scenario(
                                                       "groove50", list(CAD_COM_ERROR)
                                                   ).to_dict()}))  # fmt: skip
    sw = tmp_path / "my-sweep"
    sw.mkdir()
    (sw / "sweep.json").write_text(json.dumps({"swept_keys": ["controller.mu"]}))
    (sw / "results.jsonl").write_text("\n".join(json.dumps(r) for r in d.sweeps["mu_sweep"]))
    (tmp_path / "f").mkdir()
    (tmp_path / "f" / "friction.json").write_text(json.dumps(d.friction))
    (tmp_path / MANIFEST).write_text(json.dumps({"quick": True, "duration_s": None}))
    data, run_dirs = collect_results(tmp_path, PLAN)
    assert data.quick is True
    assert set(data.runs) == {"groove50", "com_offset"}
    assert run_dirs["com_offset"] == other
    assert len(data.sweeps["mu_sweep"]) == len(CONTROLLER_MUS)
    assert data.friction == d.friction
    assert data.compare is None and data.bench is None
    md = render_report(data, PLAN, data_dir=str(tmp_path))
    rows = claims_table(md)
    assert rows["7"][3] == NOT_RUN and rows["1"][3] != NOT_RUN

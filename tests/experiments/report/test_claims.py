"""The claims table: one row per claim of the paper, with ours, the command and the notes."""

from steepwalk.experiments.report.claims import CLAIMS, Row, claim_rows
from steepwalk.experiments.report.data import ReportData
from steepwalk.experiments.report.figures import REPORT_FIGURES
from steepwalk.experiments.report.plan import make_plan
from steepwalk.experiments.report.render import render_report
from steepwalk.experiments.report.text import NOT_RUN, QUICK_MARK
from tests.experiments.report.synthetic import ITEM_IDS, claims_table, full_data, summary

PLAN = make_plan(quick=False)


def test_every_item_is_present_with_measured_numbers_and_units():
    """Full synthetic data: one row per claim, none 'not run yet', numbers with units."""
    md = render_report(full_data(), PLAN, figures=REPORT_FIGURES)
    rows = claims_table(md)
    assert list(rows) == ITEM_IDS
    assert all(NOT_RUN not in r[3] for r in rows.values())
    assert "2.500 m" in rows["1"][3] and "412.3 s" in rows["1"][3] and "0.8 mm" in rows["1"][3]
    assert "4.2 mm" in rows["2"][3] and "12.3 N" in rows["2"][3] and "0.81 deg" in rows["2"][3]
    assert rows["3"][3] == "23.4 %"
    assert "fell at 8.60 s" in rows["4"][3] and "HFE, HAA" in rows["4"][3]
    assert "LH_HFE, RF_HAA" in rows["4"][3]
    assert "with limits survived up to 55 deg, first failure 60 deg" in rows["4"][3]
    assert "[-15, +18] deg" in rows["5a"][3]
    assert "failed with 0.8, 0.9, 1" in rows["5b"][3]
    assert "0.61 mm" in rows["6b"][3] and "3.5 mm" in rows["6b"][3]
    assert "joint_pd slipped at 3.25 s" in rows["7"][3]
    assert "estimated 0.508" in rows["8"][3] and "1.6 %" in rows["8"][3]
    assert "42 us" in rows["t"][3] and "63 us" in rows["t"][3] and "644 us" in rows["t"][3]
    for fig in REPORT_FIGURES:
        assert f"figures/{fig}.png" in md
    assert QUICK_MARK not in md


def test_agreement_and_disagreement_notes():
    """Agreeing rows carry no 'disagrees'; a baseline that did not fail is flagged."""
    d = full_data()
    rows = claims_table(render_report(d, PLAN))
    for item in ("1", "4", "6a", "6c", "7"):
        assert "disagrees" not in rows[item][5], item
    assert "18 deg" in rows["5a"][5]  # the band [-15, +18] is narrower than the paper's
    assert "[-20, +20] deg" in rows["5c"][3] and "more than the paper" in rows["5c"][5]
    d.compare[1] = dict(d.compare[1], outcome="completed", time_to_failure_s=None)
    d.runs["groove50"] = summary("fell")
    rows = claims_table(render_report(d, PLAN))
    assert "disagrees: joint_pd did not slip or fall" in rows["7"][5]
    assert "disagrees: did not walk the 2.5 m" in rows["1"][5]


def test_quick_results_are_marked_and_timeouts_are_not_disagreements():
    """--quick: the header and each row say so; a run cut by its time limit decides nothing."""
    d = full_data(quick=True)
    d.runs["groove50"] = summary("timeout", distance_m=0.2, sim_time_s=30.0)
    md = render_report(d, make_plan(quick=True))
    assert f"**{QUICK_MARK}.**" in md
    rows = claims_table(md)
    assert all(QUICK_MARK in r[5] for r in rows.values())
    assert "disagrees" not in rows["1"][5] and "not decided" in rows["1"][5]
    assert "--duration 30" in rows["1"][4] and "--duration 15" in rows["7"][4]


def test_a_whole_walk_among_quick_runs_is_reported_as_such():
    """A completed groove50 walk longer than the quick limit: its own command, no quick mark."""
    d = full_data(quick=True)
    d.runs["groove50"] = summary("completed", distance_m=2.56, sim_time_s=800.0)
    rows = claims_table(render_report(d, make_plan(quick=True)))
    for item in ("1", "2", "3"):
        assert "--duration" not in rows[item][4]
        assert QUICK_MARK not in rows[item][5] and "whole walk" in rows[item][5]
    assert QUICK_MARK in rows["7"][5]


def test_a_shortened_com_error_run_that_walked_a_cycle_disagrees():
    """The paper fell within half a cycle: four steps without a fall decide the claim."""
    d = full_data(quick=True)
    d.runs["com_offset"] = summary("timeout", steps_completed=9, sim_time_s=100.0)
    rows = claims_table(render_report(d, make_plan(quick=True), figures=()))
    assert "disagrees: did not fall in 9 steps" in rows["6a"][5]
    d.runs["com_offset"] = summary("timeout", steps_completed=1, sim_time_s=15.0)
    rows = claims_table(render_report(d, make_plan(quick=True), figures=()))
    assert "not decided by the shortened run" in rows["6a"][5]
    d.runs["com_offset"] = summary("fell", steps_completed=86, sim_time_s=962.5)
    rows = claims_table(render_report(d, make_plan(quick=True), figures=()))
    assert "after 86 steps, not 2" in rows["6a"][5] and "disagrees" not in rows["6a"][5]


def test_one_function_per_claim_in_the_tables_order():
    """CLAIMS gives one Row each, items in the table's order, each with its command."""
    rows = claim_rows(full_data(), PLAN, "runs/report")
    assert len(rows) == len(CLAIMS) and all(isinstance(r, Row) for r in rows)
    assert [r.item for r in rows] == ITEM_IDS
    assert all(r.command.startswith("`steepwalk ") for r in rows)


def test_without_data_every_claim_is_not_run_and_the_paper_column_stays():
    """No data: ours reads not run yet, the paper's figures are still shown."""
    rows = {r.item: r for r in claim_rows(ReportData(), PLAN, "runs/report")}
    assert all(r.ours == NOT_RUN for r in rows.values())
    assert rows["1"].paper == "completed, 2.5 m" and rows["3"].paper == "about 18 %"
    assert rows["5a"].paper == rows["5c"].paper == "tolerated up to 18 deg"
    assert rows["4"].paper.startswith("with limits 60 deg fails (HFE and HAA saturate)")
    assert rows["t"].paper == "6.34 ms; 9.82 ms with torque limits; budget 7.52 ms at 133 Hz"


def test_sixty_degree_runs_come_from_the_theta_sweep_when_not_run_apart():
    """Without the groove60 pair the torque-limit claim reads the sweep's 60 deg runs."""
    d = full_data()
    d.runs.pop("groove60")
    d.runs.pop("groove60_nolimits")
    row = claim_rows(d, PLAN, "runs/report")[3]
    assert row.item == "4" and "60 deg runs from the theta sweep" in row.note
    assert "with limits: fell at 8.60 s" in row.ours

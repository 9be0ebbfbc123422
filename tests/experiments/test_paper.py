"""The paper's numbers: consistent with each other, and the ones the report and bench print."""

from steepwalk.experiments import paper
from steepwalk.experiments.bench import format_table
from steepwalk.experiments.report.data import ReportData
from steepwalk.experiments.report.plan import make_plan
from steepwalk.experiments.report.render import render_report


def test_the_budget_is_one_period_of_the_control_rate():
    """7.52 ms is one cycle at 133 Hz; the torque rows made the QP slower than the budget."""
    assert round(1e3 / paper.PAPER_CONTROL_RATE_HZ, 2) == paper.PAPER_BUDGET_MS
    assert paper.PAPER_QP_MS < paper.PAPER_BUDGET_MS < paper.PAPER_QP_TORQUE_ROWS_MS


def test_the_com_error_is_the_cad_offsets_norm():
    """The report's CAD CoM offsets (2.0, 1.8 cm) are the paper's 2.7 cm in xy."""
    from steepwalk.experiments.report.plan import CAD_COM_ERROR

    x, y = (float(o.split("=")[1]) for o in CAD_COM_ERROR)
    assert abs((x * x + y * y) ** 0.5 - paper.PAPER_COM_ERROR_M) < 5e-4


def test_bench_and_report_quote_the_same_timings():
    """The bench table and the report's timing row show the paper's QP times from one place."""
    row = {"name": "solve_grf daqp + 12 torque rows", "median_us": 60.0, "p99_us": 80.0, "n": 3}
    table = format_table([row])
    md = render_report(ReportData(), make_plan(False))
    for value in (paper.PAPER_QP_MS, paper.PAPER_QP_TORQUE_ROWS_MS):
        assert f"{value}" in table and f"{value} ms" in md
    assert f"budget {paper.PAPER_BUDGET_MS} ms at {paper.PAPER_CONTROL_RATE_HZ} Hz" in md

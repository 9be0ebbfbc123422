"""sweep-plot: Wilson intervals, cell aggregation, the feasibility PNG and the markdown table."""

import json

import pytest

from steepwalk import cli
from steepwalk.experiments.sweep import SPEC_FILE
from steepwalk.experiments.sweep_plot import (
    cell_rows,
    friction_margin,
    slip_margin_m,
    sweep_plot,
    wilson_interval,
)


def test_wilson_interval_matches_known_values():
    lo, hi = wilson_interval(8, 10)
    assert lo == pytest.approx(0.490, abs=5e-3) and hi == pytest.approx(0.943, abs=5e-3)
    lo, hi = wilson_interval(0, 5)
    assert lo == 0.0 and hi == pytest.approx(0.434, abs=5e-3)
    assert wilson_interval(10, 10)[1] == pytest.approx(1.0)
    with pytest.raises(ValueError):
        wilson_interval(3, 2)


def test_wilson_interval_holds_the_proportion_and_ends_exactly_at_0_and_1():
    """lo <= k/n <= hi for every k and n up to 60; no success: lo is 0, all: hi is 1, exactly.

    (At 0/10 rounding once left the lower end at 1e-17, above the proportion, and the
    robustness figure's error bars failed on the negative length.)
    """
    for n in range(1, 61):
        for k in range(n + 1):
            lo, hi = wilson_interval(k, n)
            assert 0.0 <= lo <= k / n <= hi <= 1.0
        assert wilson_interval(0, n)[0] == 0.0 and wilson_interval(n, n)[1] == 1.0


def _record(theta, limits, seed, outcome, slip, ratio=0.3):
    return {
        "run_id": f"{theta}-{limits}-{seed}",
        "scenario": "groove50",
        "overrides": {"terrain.theta_deg": theta, "robot.torque_limits": limits},
        "seed": seed,
        "controller_mu": 0.5,
        "failed": outcome == "error",
        "summary": {
            "outcome": outcome,
            "max_stance_slip_m": None if outcome == "error" else slip,
            "max_tangential_ratio": None if outcome == "error" else ratio,
        },
    }


@pytest.fixture
def sweep_dir(tmp_path):
    """A synthetic 3 x 2 grid with 10 seeds per cell; (40, on) succeeds 8 times out of 10."""
    recs = []
    for theta in ("30", "40", "50"):
        for limits in ("on", "off"):
            for seed in range(10):
                if theta == "30":
                    outcome = "completed"
                elif theta == "40":
                    outcome = "completed" if seed < 8 else "slipped"
                else:
                    outcome = "fell" if limits == "on" else ("error" if seed == 0 else "slipped")
                recs.append(_record(theta, limits, seed, outcome, 0.001 * (seed + 1), 0.3))
    recs[-1]["summary"]["max_tangential_ratio"] = 0.62
    lines = [json.dumps(r) for r in recs]
    lines.insert(3, '{"run_id": "truncat')  # a line cut short by a kill is skipped
    (tmp_path / "results.jsonl").write_text("\n".join(lines) + "\n")
    swept = ["terrain.theta_deg", "robot.torque_limits"]
    (tmp_path / SPEC_FILE).write_text(json.dumps({"swept_keys": swept}))
    return tmp_path


def test_cells_aggregate_the_seeds(sweep_dir):
    from steepwalk.experiments.sweep import load_results

    recs = load_results(sweep_dir)
    assert len(recs) == 60
    rows = cell_rows(recs, "terrain.theta_deg", "robot.torque_limits")
    cell = {(r["x"], r["y"]): r for r in rows}
    assert len(cell) == 6
    c = cell[("40", "on")]
    assert (c["n"], c["successes"], c["majority"]) == (10, 8, "completed")
    assert c["ci95"] == pytest.approx(wilson_interval(8, 10))
    assert c["min_margin"] == pytest.approx(0.05 - 0.010)  # the worst seed slipped 10 mm
    assert cell[("50", "off")]["outcomes"] == {"error": 1, "slipped": 9}
    assert cell[("50", "off")]["min_margin"] == pytest.approx(0.05 - 0.010)
    assert [r["x"] for r in rows[:3]] == ["30", "40", "50"]  # numeric order


def test_margins():
    rec = _record("30", "on", 0, "completed", 0.012, 0.41)
    assert slip_margin_m(rec) == pytest.approx(0.038)
    assert friction_margin(rec) == pytest.approx(0.09)
    assert slip_margin_m(_record("30", "on", 0, "error", 0, 0)) is None


def test_sweep_plot_writes_the_png_and_the_table(sweep_dir, capsys):
    png, md, table = sweep_plot(sweep_dir)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 5000
    assert md.read_text() == table
    row = next(line for line in table.splitlines() if line.startswith("| 40 | on |"))
    assert "| 10 | 8 | 0.80 | [0.49, 0.94] | 40.0 |" in row
    assert "Wilson" in table
    png, _, table = sweep_plot(sweep_dir, x="robot.torque_limits", y="terrain.theta_deg")
    assert "| off | 50 |" in table or "| on | 50 |" in table
    _, _, table = sweep_plot(sweep_dir, margin="friction")
    assert "| 50 | off | 10 | 0 | 0.00 | [0.00, 0.28] | -0.120 |" in table
    assert cli.main(["sweep-plot", str(sweep_dir)]) == 0
    assert "[0.49, 0.94]" in capsys.readouterr().out
    assert cli.main(["sweep-plot", str(sweep_dir), "--x", "terrain.mu"]) == 2
    assert "was not swept" in capsys.readouterr().err


def test_a_one_key_single_seed_sweep_has_no_ci_column(tmp_path):
    recs = [_record(t, "on", 0, "completed", 0.002) for t in ("30", "40")]
    for r in recs:
        del r["overrides"]["robot.torque_limits"]
    (tmp_path / "results.jsonl").write_text("".join(json.dumps(r) + "\n" for r in recs))
    png, _, table = sweep_plot(tmp_path)
    assert png.is_file() and "Wilson" not in table and "| 30 | 1 | 1 | 1.00 | 48.0 |" in table

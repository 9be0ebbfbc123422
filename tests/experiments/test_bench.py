"""Tests of the QP benchmark (structure only: no timing assertions)."""

from __future__ import annotations

from steepwalk.experiments.bench import (
    TERRAIN_BENCH,
    format_table,
    qp_bench_rows,
    terrain_bench_rows,
)


def test_qp_bench_rows_structure():
    """Each row has a name, a positive median <= p99 and the repeat count."""
    rows = qp_bench_rows(repeats=5)
    names = [r["name"] for r in rows]
    assert "solve_grf daqp" in names and "solve_grf quadprog + 12 torque rows" in names
    assert any(name.startswith("GrfQp step") for name in names)
    for r in rows:
        assert set(r) == {"name", "median_us", "p99_us", "n"}
        assert 0 < r["median_us"] <= r["p99_us"] and r["n"] == 5


def test_format_table_shows_paper_numbers():
    """The table lists every row beside the paper's 6.34 ms and 9.82 ms."""
    rows = qp_bench_rows(repeats=3)
    text = format_table(rows)
    assert "6.34" in text and "9.82" in text
    for r in rows:
        assert r["name"] in text


def test_cycle_bench_rows_cover_the_whole_controller_cycle():
    """The closed-loop rows time estimation, planner, WBC, whole cycle, loop's cycle, sim."""
    from steepwalk.experiments.bench import cycle_bench_rows

    rows = cycle_bench_rows(repeats=20)
    names = " ".join(r["name"] for r in rows)
    for part in ("estimator", "planner", "whole-body controller", "whole controller cycle"):
        assert part in names
    by_name = {r["name"].split(" (")[0]: r for r in rows}
    loop = by_name["observe + estimate + plan + control"]  # the summary's wbc_cycle_us
    assert loop["median_us"] >= by_name["whole controller cycle"]["median_us"]
    for r in rows:
        assert 0 < r["median_us"] <= r["p99_us"] and r["n"] == 20


def test_terrain_bench_rows_time_each_terrain():
    """One row per terrain of TERRAIN_BENCH, each with a positive median and its count."""
    rows = terrain_bench_rows(repeats=50)
    assert [r["name"].split(": ", 1)[1] for r in rows] == [name for name, _ in TERRAIN_BENCH]
    assert all(r["median_us"] > 0 and r["n"] == 50 for r in rows)

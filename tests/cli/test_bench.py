"""`steepwalk bench`: bad flags are refused by name before anything is timed; --loop's output."""

import re

import pytest

from steepwalk.cli import main
from steepwalk.experiments import bench


@pytest.mark.parametrize("repeats", ["0", "-3"])
def test_repeats_below_one_is_refused(cli_error, must_not_run, repeats):
    """--repeats 0 (an IndexError before) and -3 (a NumPy message before) name the flag."""
    must_not_run(bench, "run_bench")
    assert (
        cli_error(["bench", "--repeats", repeats])
        == f"--repeats {repeats} is invalid: must be >= 1"
    )


def test_repeats_must_be_an_integer(argparse_error):
    """A non-integer is argparse's error, which names the flag."""
    assert "argument --repeats: invalid int value: '2.5'" in argparse_error(
        ["bench", "--repeats", "2.5"]
    )


def test_valid_repeats_reach_the_bench(monkeypatch, capsys):
    """--repeats 1 is the smallest run; the tables are printed."""
    seen = []
    monkeypatch.setattr(bench, "run_bench", lambda repeats: seen.append(repeats) or "TABLES")
    assert main(["bench", "--repeats", "1"]) == 0
    assert seen == [1] and capsys.readouterr().out == "TABLES\n"


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--duration", "0"], "--duration 0.0 is invalid: must be > 0 s"),
        (["--loop", "--duration", "-1"], "--duration -1.0 is invalid: must be > 0 s"),
        (["--loop", "--duration", "nan"], "--duration nan is invalid: must be > 0 s"),
        (["--duration", "5"], "--duration needs --loop (it sets up the loop benchmark's run)"),
        (
            ["--set", "controller.rate_hz=133"],
            "--set needs --loop (it sets up the loop benchmark's run)",
        ),
        (
            ["--loop", "--repeats", "10"],
            "--repeats is for the QP tables; --loop times a run (--duration)",
        ),
    ],
)
def test_bad_loop_flags_are_refused(cli_error, must_not_run, argv, message):
    """--duration not > 0, --duration/--set without --loop and --repeats with it name the flag."""
    from steepwalk.experiments import loop_bench

    must_not_run(bench, "run_bench")
    must_not_run(loop_bench, "run_loop_bench")
    assert cli_error(["bench", *argv]) == message


def test_a_bad_set_is_refused_before_the_loop_runs(cli_error, must_not_run):
    """--loop --set with an unknown key fails with the scenario's message, before any run."""
    from steepwalk.experiments import loop_bench

    must_not_run(loop_bench, "run_loop_bench")
    assert "controller.rate" in cli_error(["bench", "--loop", "--set", "controller.rate=133"])


def test_loop_defaults_reach_the_benchmark(monkeypatch, capsys):
    """--loop alone runs 60 s with no overrides; --duration and --set are passed through."""
    from steepwalk.experiments import loop_bench

    seen = []
    monkeypatch.setattr(loop_bench, "run_loop_bench", lambda **kw: seen.append(kw) or "B")
    monkeypatch.setattr(loop_bench, "format_loop_bench", lambda b: "TABLE")
    assert main(["bench", "--loop"]) == 0
    assert main(["bench", "--loop", "--duration", "2", "--set", "controller.rate_hz=133"]) == 0
    assert seen == [
        {"duration_s": 60.0, "overrides": []},
        {"duration_s": 2.0, "overrides": ["controller.rate_hz=133"]},
    ]
    assert capsys.readouterr().out == "TABLE\nTABLE\n"


@pytest.mark.slow
def test_a_ci_sized_loop_bench_prints_the_table_and_the_contract_line(capsys):
    """bench --loop --duration 1: every phase's row, mj_step alone, and the parseable last line."""
    assert main(["bench", "--loop", "--duration", "1"]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    for phase in ("physics", "observation", "estimation", "planning", "control", "metrics"):
        assert any(line.strip().startswith(phase) for line in out), phase
    assert any(line.strip().startswith("logging") for line in out)
    assert any(line.startswith("mj_step alone") for line in out)
    m = re.fullmatch(r"loop: RTF (\d+\.\d\d) at 1 kHz, (\d+\.\d) x physics", out[-1])
    assert m is not None, out[-1]
    assert float(m.group(1)) > 0 and float(m.group(2)) > 1

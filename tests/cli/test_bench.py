"""`steepwalk bench`: --repeats below 1 is refused by name, before anything is timed."""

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

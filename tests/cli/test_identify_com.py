"""`steepwalk identify-com`: every argument is checked by name before the poses are run."""

import pytest

from steepwalk.experiments import com_experiment


@pytest.fixture
def no_run(must_not_run):
    """No identification may start."""
    must_not_run(com_experiment, "run_identify_com")


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--hold", "0.3"], "--hold 0.3 is invalid: must be > 0.5 s (the settling time)"),
        (["--quick", "--hold", "-1"], "--hold -1.0 is invalid: must be > 0.4 s (the settling"),
        (["--forgetting", "0"], "--forgetting 0.0 is invalid: must be in (0, 1]"),
        (["--forgetting", "1.5"], "--forgetting 1.5 is invalid: must be in (0, 1]"),
        (["--max-condition", "0.5"], "--max-condition 0.5 is invalid: must be >= 1"),
    ],
)
def test_each_flag_is_checked_by_name(cli_error, no_run, extra, message):
    """A hold not longer than the settling, a forgetting outside (0, 1], a condition below 1."""
    assert cli_error(["identify-com", *extra]).startswith(message)


def test_scenario_set_and_out_are_checked(cli_error, no_run, tmp_path):
    """An unknown scenario, a bad --set and an --out that is a file are refused."""
    assert cli_error(["identify-com", "nosuch"]).startswith("unknown scenario 'nosuch'")
    msg = cli_error(["identify-com", "--set", "controller.mu=0"])
    assert msg.startswith("controller.mu = 0.0 is invalid")
    f = tmp_path / "f"
    f.write_text("")
    assert cli_error(["identify-com", "--out", str(f)]).startswith(f"--out {f} is a file")

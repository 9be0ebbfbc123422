"""`steepwalk estimate-friction`: --mu-true, --rate and --out are checked by name."""

import pytest

from steepwalk.cli.estimate_friction import parse_mus
from steepwalk.experiments import friction_experiment


@pytest.fixture
def no_run(must_not_run):
    """No push may start."""
    must_not_run(friction_experiment, "run_estimate_friction")


def test_mu_true_is_a_list_of_positive_numbers(argparse_error, no_run):
    """Not numbers, or a number not > 0: argparse's error naming --mu-true, exit 2."""
    assert parse_mus("0.4, 0.6,") == [0.4, 0.6]
    err = argparse_error(["estimate-friction", "--mu-true", "0.4,a"])
    assert "argument --mu-true: --mu-true '0.4,a': comma-separated numbers" in err
    err = argparse_error(["estimate-friction", "--mu-true", "0.4,-1"])
    assert "argument --mu-true: --mu-true '0.4,-1': need positive numbers" in err


def test_rate_and_out(cli_error, no_run, tmp_path):
    """A --rate that is not > 0 N/s and an --out that is a file are refused by name."""
    assert (
        cli_error(["estimate-friction", "--rate", "0"]) == "--rate 0.0 is invalid: must be > 0 N/s"
    )
    f = tmp_path / "f"
    f.write_text("")
    assert cli_error(["estimate-friction", "--out", str(f)]).startswith(f"--out {f} is a file")


def test_scenario_and_set_are_checked(cli_error, no_run):
    """An unknown scenario and a bad --set fail with the configuration's message."""
    assert cli_error(["estimate-friction", "nosuch"]).startswith("unknown scenario 'nosuch'")
    msg = cli_error(["estimate-friction", "--set", "terrain.mu=0"])
    assert msg.startswith("terrain.mu = 0.0 is invalid")

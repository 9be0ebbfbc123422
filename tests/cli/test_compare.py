"""`steepwalk compare`: every argument is checked by name before the four runs."""

import pytest

from steepwalk.experiments import compare


@pytest.fixture
def no_run(must_not_run):
    """No comparison may start."""
    must_not_run(compare, "run_compare")


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--workers", "-1"], "--workers -1 is invalid: must be >= 0"),
        (["--duration", "0"], "--duration 0.0 is invalid: must be > 0 s"),
    ],
)
def test_each_flag_is_checked_by_name(cli_error, no_run, extra, message):
    """A negative --workers or a --duration that is not > 0 names the flag."""
    assert cli_error(["compare", "stand50", *extra]) == message


def test_out_must_not_be_a_file(cli_error, no_run, tmp_path):
    """--out naming an existing file is refused."""
    f = tmp_path / "f"
    f.write_text("")
    assert cli_error(["compare", "stand50", "--out", str(f)]).startswith(f"--out {f} is a file")


def test_a_bad_scenario_or_set_fails_before_any_run(cli_error, tmp_path, monkeypatch):
    """The sweep underneath validates the scenario and --set before running anything."""
    monkeypatch.chdir(tmp_path)
    assert cli_error(["compare", "nosuch"]).startswith("unknown scenario 'nosuch'")
    msg = cli_error(["compare", "stand50", "--set", "terrain.mu=-1"])
    assert msg.startswith("terrain.mu = -1.0 is invalid")
    assert not list(tmp_path.rglob("results.jsonl"))

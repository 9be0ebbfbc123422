"""`steepwalk sweep`: every argument is checked by name before any run or directory."""

import sys

import pytest

from steepwalk.cli import sweep as sweep_cli


@pytest.fixture
def no_run(must_not_run):
    """No sweep may start."""
    must_not_run(sweep_cli, "run_sweep")


def test_a_bad_value_in_any_run_fails_before_the_sweep(cli_error, tmp_path, monkeypatch):
    """The override sets of every run are validated first: exit 2, no directory made."""
    monkeypatch.chdir(tmp_path)
    msg = cli_error(["sweep", "stand50", "--grid", "terrain.theta_deg=30,90", "--workers", "0"])
    assert msg.startswith("terrain.theta_deg = 90.0 is invalid")
    assert not (tmp_path / "sweeps").exists()


def test_without_ray_the_command_says_how_to_install_it(tmp_path, monkeypatch, capsys):
    """Ray missing and --workers not 0: exit 2 with the install hint."""
    from steepwalk import cli

    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    argv = ["sweep", "stand50", "--grid", "terrain.theta_deg=30,40", "--out", str(tmp_path)]
    assert cli.main(argv) == 2
    assert "steepwalk[cluster]" in capsys.readouterr().err


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--workers", "-1"], "--workers -1 is invalid: must be >= 0"),
        (["--sample-seed", "-2"], "--sample-seed -2 is invalid: must be >= 0"),
        (["--run-timeout", "0"], "--run-timeout 0.0 is invalid: must be > 0 s"),
        (["--duration", "-5"], "--duration -5.0 is invalid: must be > 0 s"),
        (["--seeds", "0"], "--seeds 0 is invalid: must be >= 1"),
        (["--samples", "3"], "--samples needs at least one --random key=lo:hi"),
        (["--random", "terrain.mu=1:2"], "--random needs --samples N (N >= 1)"),
        (["--set", "nuisance.seed=3"], "--set 'nuisance.seed=3': sweep seeds with --seeds K"),
    ],
)
def test_each_flag_is_checked_by_name(cli_error, no_run, extra, message):
    """Each bad flag fails with a message that names it."""
    argv = ["sweep", "stand50", "--grid", "terrain.theta_deg=30,40", *extra]
    assert cli_error(argv).startswith(message)


def test_grid_and_nothing_to_sweep(cli_error, no_run):
    """A malformed --grid and a sweep of nothing are named."""
    bad = cli_error(["sweep", "stand50", "--grid", "terrain.theta_deg"])
    assert bad == "--grid 'terrain.theta_deg' is not of the form section.key=v1,v2,..."
    assert cli_error(["sweep", "stand50"]).startswith("nothing to sweep")


def test_out_must_not_be_a_file(cli_error, no_run, tmp_path):
    """--out naming an existing file is refused (it is the sweep's directory)."""
    f = tmp_path / "f"
    f.write_text("")
    argv = ["sweep", "stand50", "--grid", "terrain.theta_deg=30,40", "--out", str(f)]
    assert cli_error(argv).startswith(f"--out {f} is a file")


def test_record_writes_a_rerun_recording_beside_every_stored_run(tmp_path, capsys):
    """--record: after a 2-run in-process sweep, each runs/<id>/ holds a run.rrd (from its log)."""
    pytest.importorskip("rerun", reason="rerun-sdk is the optional extra [viz]")
    from steepwalk.cli import main

    out = tmp_path / "sw"
    argv = ["sweep", "stand50", "--grid", "controller.mu=0.4,0.5", "--duration", "0.2"]
    argv += ["--workers", "0", "--out", str(out), "-q", "--record"]
    assert main(argv) == 0
    assert "rerun recordings: 2 written" in capsys.readouterr().out
    run_dirs = sorted((out / "runs").glob("*"))
    assert len(run_dirs) == 2 and all((d / "run.rrd").stat().st_size > 0 for d in run_dirs)


def test_record_without_the_extra_is_refused_before_the_sweep(cli_error, no_run, monkeypatch):
    """Without rerun-sdk, --record exits 2 with the install hint and runs nothing."""
    monkeypatch.setitem(sys.modules, "rerun", None)
    msg = cli_error(["sweep", "stand50", "--grid", "controller.mu=0.4,0.5", "--record"])
    assert "--record" in msg

"""`steepwalk robustness`: every argument is checked by name before any run; the output."""

import json
import sys

import pytest

from steepwalk.cli import robustness as rb_cli
from steepwalk.experiments import robustness as rb


@pytest.fixture
def no_run(must_not_run):
    """No campaign may start."""
    must_not_run(rb_cli, "run_campaign")


@pytest.fixture
def campaign(tmp_path):
    """A one-condition campaign file."""
    p = tmp_path / "c.toml"
    p.write_text('[conditions]\nnoisy = {"nuisance.torque_noise_nm" = 2.0}\n')
    return str(p)


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--seeds", "0"], "--seeds 0 is invalid: must be >= 1"),
        (["--workers", "-1"], "--workers -1 is invalid: must be >= 0"),
        (["--duration", "0"], "--duration 0.0 is invalid: must be > 0 s"),
        (["--run-timeout", "-1"], "--run-timeout -1.0 is invalid: must be > 0 s"),
        (["--address", " "], "--address ' ' is invalid"),
        (["--set", "nuisance.seed=3"], "--set 'nuisance.seed=3': sweep seeds with --seeds K"),
        (["--set", "gait.nope=1"], "unknown key gait.nope"),
        (["--campaign", "/no/such.toml"], "--campaign '/no/such.toml': no such file"),
    ],
)
def test_each_flag_is_checked_by_name(cli_error, no_run, campaign, extra, message):
    """Each bad flag fails with exit 2 and a message that names it, before any run."""
    argv = ["robustness", "stand50", "--campaign", campaign, "--seeds", "2", *extra]
    assert cli_error(argv).startswith(message)


def test_a_bad_campaign_file_and_out_are_named(cli_error, no_run, tmp_path):
    """An unknown top-level key names the file and the key; --out that is a file is refused."""
    bad = tmp_path / "bad.toml"
    bad.write_text("seeds = 3\n[conditions]\na = {}\n")
    assert "unknown key(s) seeds" in cli_error(["robustness", "stand50", "--campaign", str(bad)])
    f = tmp_path / "f"
    f.write_text("")
    assert cli_error(["robustness", "stand50", "--out", str(f)]).startswith(f"--out {f} is a file")


def test_without_ray_the_command_says_how_to_install_it(tmp_path, monkeypatch, capsys, campaign):
    """Ray missing and --workers not 0: exit 2 with the install hint."""
    from steepwalk import cli

    monkeypatch.setitem(sys.modules, "ray", None)
    argv = ["robustness", "stand50", "--campaign", campaign, "--seeds", "2", "--out", str(tmp_path)]
    assert cli.main(argv) == 2
    assert "steepwalk[cluster]" in capsys.readouterr().err


def test_the_command_prints_the_table_and_writes_the_files(tmp_path, campaign, capsys):
    """0.2 s of stand50, 2 seeds in-process: the table is printed, the three files exist."""
    from steepwalk import cli

    out = tmp_path / "o"
    argv = ["robustness", "stand50", "--campaign", campaign, "--seeds", "2", "--duration", "0.2"]
    assert cli.main([*argv, "--workers", "0", "--out", str(out), "-q"]) == 0
    text = capsys.readouterr().out
    assert "| noisy | `nuisance.torque_noise_nm=2.0` | 2 | 2 / 2 |" in text
    assert "neither fell nor slipped" in text
    assert json.loads((out / rb.JSON_FILE).read_text())["seeds"] == 2
    assert (out / rb.FIGURE_FILE).is_file()


def test_record_writes_a_rerun_recording_beside_every_campaign_run(tmp_path, campaign, capsys):
    """--record: each condition's runs/<id>/ holds a run.rrd after a 2-seed in-process campaign."""
    pytest.importorskip("rerun", reason="rerun-sdk is the optional extra [viz]")
    from steepwalk import cli

    out = tmp_path / "o"
    argv = ["robustness", "stand50", "--campaign", campaign, "--seeds", "2", "--duration", "0.2"]
    assert cli.main([*argv, "--workers", "0", "--out", str(out), "-q", "--record"]) == 0
    assert "rerun recordings: 2 written" in capsys.readouterr().out
    run_dirs = sorted((out / rb.CONDITIONS_DIR / "noisy" / "runs").glob("*"))
    assert len(run_dirs) == 2 and all((d / "run.rrd").stat().st_size > 0 for d in run_dirs)


def test_record_without_the_extra_is_refused_before_the_campaign(
    cli_error, no_run, campaign, monkeypatch
):
    """Without rerun-sdk, --record exits 2 with the install hint and runs nothing."""
    monkeypatch.setitem(sys.modules, "rerun", None)
    assert "--record" in cli_error(["robustness", "stand50", "--campaign", campaign, "--record"])

"""`steepwalk sweep-plot`: the directory and the axes are checked by name before plotting."""

import json

import pytest

from steepwalk.cli import sweep_plot as sweep_plot_cli


@pytest.fixture
def no_plot(must_not_run):
    """Nothing may be plotted."""
    must_not_run(sweep_plot_cli, "sweep_plot")


def test_dir_must_be_a_sweep_directory(cli_error, no_plot, tmp_path):
    """A missing DIR, a file, and a directory without results.jsonl are each explained."""
    msg = cli_error(["sweep-plot", str(tmp_path / "nowhere")])
    assert msg.startswith(f"DIR {tmp_path / 'nowhere'}: no such directory")
    f = tmp_path / "f"
    f.write_text("")
    assert cli_error(["sweep-plot", str(f)]).startswith(f"DIR {f} is a file, not a directory")
    assert cli_error(["sweep-plot", str(tmp_path)]) == (
        f"DIR {tmp_path} holds no results.jsonl "
        "(expected a `steepwalk sweep` directory, which holds results.jsonl)"
    )


def test_the_axes_must_differ(cli_error, no_plot, tmp_path):
    """--x and --y naming the same key is refused."""
    (tmp_path / "results.jsonl").write_text("")
    argv = ["sweep-plot", str(tmp_path), "--x", "terrain.mu", "--y", "terrain.mu"]
    assert cli_error(argv) == "--y 'terrain.mu' is invalid: must differ from --x"


def test_an_axis_that_was_not_swept_is_named(tmp_path, capsys):
    """--x of a key the sweep did not vary: exit 2, the swept keys listed."""
    from steepwalk.cli import main

    rec = {"run_id": "a", "overrides": {"terrain.theta_deg": "30"}, "seed": 0}
    rec["summary"] = {"outcome": "completed", "max_stance_slip_m": 0.001}
    (tmp_path / "results.jsonl").write_text(json.dumps(rec) + "\n")
    (tmp_path / "sweep.json").write_text(json.dumps({"swept_keys": ["terrain.theta_deg"]}))
    assert main(["sweep-plot", str(tmp_path), "--x", "terrain.mu"]) == 2
    err = capsys.readouterr().err
    assert "--x 'terrain.mu' was not swept; swept keys: terrain.theta_deg" in err


def test_margin_is_one_of_the_choices(argparse_error, tmp_path):
    """--margin outside its choices is argparse's error, which names the flag."""
    err = argparse_error(["sweep-plot", str(tmp_path), "--margin", "tilt"])
    assert "argument --margin: invalid choice: 'tilt'" in err

"""`steepwalk export RUN_DIR --mcap/--rrd`: files written, and clean errors."""

import sys

import pytest

from steepwalk.cli import main
from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.runner import run_scenario


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """1 s of stand50, without plots."""
    out = tmp_path_factory.mktemp("cli-export")
    run_scenario(load_scenario("stand50"), out_dir=out, duration_s=1.0, progress=False, plots=False)
    return out


def test_export_writes_mcap_and_rrd(run_dir, capsys):
    """--mcap --rrd writes both files beside the log and names them."""
    pytest.importorskip("foxglove", reason="foxglove-sdk is the optional extra [viz]")
    pytest.importorskip("rerun", reason="rerun-sdk is the optional extra [viz]")
    assert main(["export", str(run_dir), "--mcap", "--rrd"]) == 0
    out = capsys.readouterr().out
    for name in ("run.mcap", "run.rrd"):
        assert (run_dir / name).stat().st_size > 0 and name in out


def test_export_needs_a_format(run_dir, capsys):
    """Without --mcap or --rrd it exits 2 and says what to choose."""
    assert main(["export", str(run_dir)]) == 2
    assert "choose what to write: --mcap and/or --rrd" in capsys.readouterr().err


def test_export_without_the_extra_says_how_to_install_it(run_dir, monkeypatch, capsys):
    """Without foxglove-sdk, --mcap exits 2 with the install hint and writes nothing."""
    monkeypatch.setitem(sys.modules, "foxglove", None)
    (run_dir / "run.mcap").unlink(missing_ok=True)
    assert main(["export", str(run_dir), "--mcap"]) == 2
    assert "pip install -e '.[viz]'" in capsys.readouterr().err
    assert not (run_dir / "run.mcap").exists()


def test_export_rejects_a_directory_that_is_no_run(tmp_path, capsys):
    """A directory without summary.json exits 2 naming the file."""
    pytest.importorskip("foxglove", reason="foxglove-sdk is the optional extra [viz]")
    assert main(["export", str(tmp_path), "--mcap"]) == 2
    assert "summary.json not found" in capsys.readouterr().err

"""`steepwalk replay RUN_DIR`: the page, its message, and bad input."""

import pytest

from steepwalk.cli import main
from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.runner import run_scenario


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """1 s of stand50, without plots."""
    out = tmp_path_factory.mktemp("cli-replay")
    run_scenario(load_scenario("stand50"), out_dir=out, duration_s=1.0, progress=False, plots=False)
    return out


def test_replay_writes_the_page_and_says_how_to_open_it(run_dir, capsys):
    """Exit 0, RUN_DIR/replay.html written, its file:// URL printed."""
    assert main(["replay", str(run_dir)]) == 0
    out = capsys.readouterr().out
    assert (run_dir / "replay.html").is_file()
    assert "every log row (10 ms), 100 frames" in out and (run_dir / "replay.html").as_uri() in out


def test_replay_decimates_to_max_frames(run_dir, tmp_path, capsys):
    """--max-frames 30 keeps 1 row in 4 and says so; --out picks the file."""
    page = tmp_path / "page.html"
    assert main(["replay", str(run_dir), "--max-frames", "30", "--out", str(page)]) == 0
    assert page.is_file() and "decimated in time: 1 log row in 4" in capsys.readouterr().out


def test_replay_rejects_bad_input(tmp_path, run_dir, capsys):
    """A directory that is no run, or --max-frames 0, exits 2 with a message."""
    assert main(["replay", str(tmp_path)]) == 2
    assert "summary.json not found" in capsys.readouterr().err
    assert main(["replay", str(run_dir), "--max-frames", "0"]) == 2
    assert "--max-frames 0 is invalid: must be >= 1" in capsys.readouterr().err

"""`steepwalk identify-foot`: the run directory, --min-force and --out are checked by name."""

import pytest


def test_a_missing_run_names_the_file_it_needs(cli_error, tmp_path):
    """RUN_DIR without log.npz: the missing file and what to give instead."""
    msg = cli_error(["identify-foot", str(tmp_path / "nowhere")])
    assert msg == f"{tmp_path / 'nowhere' / 'log.npz'} not found: give a `steepwalk run` directory"


@pytest.fixture
def run_dir(tmp_path):
    """A directory with the two files of a run (empty: the checks come before reading them)."""
    for name in ("log.npz", "summary.json"):
        (tmp_path / name).write_text("")
    return tmp_path


def test_min_force_must_not_be_negative(cli_error, run_dir):
    """--min-force below 0 N names the flag."""
    msg = cli_error(["identify-foot", str(run_dir), "--min-force", "-1"])
    assert msg == "--min-force -1.0: must be >= 0 N"


def test_out_must_be_a_file_in_an_existing_directory(cli_error, run_dir):
    """--out that is a directory, or in a missing directory, is refused before the fit."""
    assert cli_error(["identify-foot", str(run_dir), "--out", str(run_dir)]) == (
        f"--out {run_dir} is a directory; give a file name"
    )
    out = run_dir / "missing" / "fit.json"
    assert cli_error(["identify-foot", str(run_dir), "--out", str(out)]) == (
        f"--out {out}: the directory {out.parent} does not exist"
    )


def test_min_force_must_be_a_number(argparse_error, run_dir):
    """A --min-force that is not a number is argparse's error, which names the flag."""
    err = argparse_error(["identify-foot", str(run_dir), "--min-force", "x"])
    assert "argument --min-force: invalid float value: 'x'" in err

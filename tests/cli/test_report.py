"""``steepwalk report``: its flags and their messages (exit code 2 for bad input)."""

import json

from steepwalk import cli
from steepwalk.experiments.report.data import MANIFEST
from tests.experiments.report.synthetic import full_data


def test_the_report_refuses_to_mix_quick_and_full_runs(tmp_path):
    """A quick report in a full one's data directory (or an unknown item) exits with 2."""
    (tmp_path / MANIFEST).write_text(json.dumps({"quick": False, "duration_s": None}))
    code = cli.main(["report", "--data", str(tmp_path), "--quick", "--items", "nope"])
    assert code == 2


def test_bad_arguments_are_named_in_the_message(tmp_path, capsys):
    """--items, --duration, --workers and --from: each error names its flag and what is valid."""
    for argv, text in (
        (["--items", "groove50,nope"], "--items 'groove50,nope': unknown nope; valid: groove50,"),
        (["--duration", "0"], "--duration 0.0 is invalid: must be > 0 s"),
        (["--workers", "-1"], "--workers -1 is invalid: must be >= 0"),
        (["--from", str(tmp_path / "none")], f"--from {tmp_path / 'none'}: not a directory"),
    ):
        assert cli.main(["report", *argv]) == 2
        assert text in capsys.readouterr().err


def test_from_renders_the_data_found_and_runs_nothing(tmp_path, capsys):
    """--from DIR writes the markdown and its figures directory from what DIR holds."""
    data = tmp_path / "data"
    (data / "friction").mkdir(parents=True)
    (data / "friction" / "friction.json").write_text(json.dumps(full_data().friction))
    out = tmp_path / "doc" / "reproduction.md"
    assert cli.main(["report", "--from", str(data), "--out", str(out)]) == 0
    assert "true 0.50: estimated 0.508" in out.read_text()
    assert (out.parent / "figures").is_dir()
    assert "(1 of 13 experiments found)" in capsys.readouterr().out

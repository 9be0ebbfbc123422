"""The collected data and the readers of their files."""

from steepwalk.experiments.report.data import ReportData, read_json


def test_read_json_gives_none_for_a_missing_or_broken_file(tmp_path):
    """A missing file or one that is not JSON reads as None, a JSON file as its content."""
    assert read_json(tmp_path / "none.json") is None
    (tmp_path / "bad.json").write_text("not json")
    assert read_json(tmp_path / "bad.json") is None
    (tmp_path / "ok.json").write_text('{"a": [1, 2]}')
    assert read_json(tmp_path / "ok.json") == {"a": [1, 2]}


def test_empty_data_have_nothing_but_their_mode():
    """A fresh ReportData holds no result and no source (every claim then reads not run yet)."""
    d = ReportData(quick=True)
    assert d.quick and not (d.runs or d.sweeps or d.tracking or d.sources)
    assert d.compare is d.identify_com is d.friction is d.bench is None

"""The argument checks: each message names the flag, the value and what is valid."""

import math

import pytest

from steepwalk.cli import checks
from steepwalk.experiments.config import ConfigError


@pytest.mark.parametrize("value", [0.0, -1.0, math.inf, math.nan])
def test_positive_refuses_zero_negative_and_non_finite(value):
    """A duration must be a finite number > 0; the message says so with its unit."""
    with pytest.raises(ConfigError, match=rf"^--duration {value} is invalid: must be > 0 s$"):
        checks.positive("--duration", value, "s")
    checks.positive("--duration", 0.1, "s")
    checks.positive("--duration", None, "s")  # not given


def test_at_least_gives_the_bound():
    """Counts below their bound are refused; the bound is printed without decimals."""
    with pytest.raises(ConfigError, match=r"^--repeats 0 is invalid: must be >= 1$"):
        checks.at_least("--repeats", 0, 1)
    with pytest.raises(ConfigError, match=r"^--workers -3 is invalid: must be >= 0$"):
        checks.at_least("--workers", -3, 0)
    checks.at_least("--repeats", 1, 1)
    checks.at_least("--repeats", None, 1)


def test_in_range_open_and_closed_lower_bound():
    """(0, 1] refuses 0 and 1.5 and takes 1; [0, 1] takes 0."""
    for v in (0.0, 1.5, math.nan):
        with pytest.raises(ConfigError, match=r"must be in \(0, 1\]"):
            checks.in_range("--forgetting", v, 0.0, 1.0)
    checks.in_range("--forgetting", 1.0, 0.0, 1.0)
    checks.in_range("--x", 0.0, 0.0, 1.0, lo_open=False)


def test_paths_that_must_exist(tmp_path):
    """Missing paths, and a file for a directory or the reverse, are named with what is expected."""
    f = tmp_path / "f.json"
    f.write_text("{}")
    with pytest.raises(ConfigError, match=r"^DIR .*nowhere: no such directory \(expected a sweep"):
        checks.existing_dir("DIR", tmp_path / "nowhere", "a sweep directory")
    with pytest.raises(ConfigError, match=r"is a file, not a directory"):
        checks.existing_dir("DIR", f, "a sweep directory")
    with pytest.raises(ConfigError, match=r"^--com-file .*nowhere: no such file \(expected com"):
        checks.existing_file("--com-file", tmp_path / "nowhere", "com.json")
    with pytest.raises(ConfigError, match=r"is a directory, not a file"):
        checks.existing_file("--com-file", tmp_path, "com.json")
    checks.existing_dir("DIR", tmp_path, "")
    checks.existing_file("--com-file", f, "")


def test_output_paths(tmp_path):
    """An output directory may be missing but not a file; an output file needs its directory."""
    f = tmp_path / "f"
    f.write_text("")
    checks.output_dir("--out", tmp_path / "new")
    with pytest.raises(ConfigError, match=r"^--out .* is a file; give a directory"):
        checks.output_dir("--out", f)
    checks.output_file("--out", tmp_path / "fit.json")
    with pytest.raises(ConfigError, match=r"is a directory; give a file name"):
        checks.output_file("--out", tmp_path)
    with pytest.raises(ConfigError, match=r"the directory .*missing does not exist"):
        checks.output_file("--out", tmp_path / "missing" / "fit.json")

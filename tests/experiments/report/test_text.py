"""Numbers as text: units, n/a, no negative zero."""

from steepwalk.experiments.report.text import fmt


def test_fmt_gives_units_and_na():
    """Values carry units, missing ones read n/a, no negative zero."""
    assert fmt(0.0123, ".1f", "mm", 1e3) == "12.3 mm"
    assert fmt(None, ".1f", "s") == "n/a"
    assert fmt(float("nan"), ".1f", "s") == "n/a"
    assert fmt(-1e-5, ".3f", "m") == "0.000 m"

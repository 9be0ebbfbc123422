"""`steepwalk list`: one line per scenario, the file paths with -v."""

from steepwalk.cli import main
from steepwalk.experiments.config import available_scenarios


def test_lists_every_scenario_with_its_description(capsys):
    """Every scenario under configs/ is listed; -v adds its path."""
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    names = [line.split()[0] for line in out.splitlines()]
    assert names == list(available_scenarios())
    assert main(["list", "-v"]) == 0
    assert str(available_scenarios()["groove50"]) in capsys.readouterr().out

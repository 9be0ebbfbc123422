"""`steepwalk list`: one line per scenario, then one per robot; the file paths with -v."""

from steepwalk.cli import main
from steepwalk.experiments.config import available_scenarios
from steepwalk.robot.description import ROBOT_NAMES


def test_lists_every_scenario_with_its_description(capsys):
    """Every scenario under configs/ is listed; -v adds its path."""
    assert main(["list"]) == 0
    scenarios, robots = capsys.readouterr().out.split("\n\n")
    names = [line.split()[0] for line in scenarios.splitlines()]
    assert names == list(available_scenarios())
    assert main(["list", "-v"]) == 0
    assert str(available_scenarios()["groove50"]) in capsys.readouterr().out


def test_lists_every_robot_after_the_scenarios(capsys):
    """The robots' section names every valid robot.name with its mass and torque limits."""
    assert main(["list"]) == 0
    robots = capsys.readouterr().out.split("\n\n")[1].splitlines()
    assert robots[0].startswith("robots (--set robot.name=NAME")
    assert [line.split()[0] for line in robots[1:]] == list(ROBOT_NAMES)
    assert "go2" in robots[2] and "16.1 kg" in robots[2] and "23.7-45.43 Nm" in robots[2]

"""Every command the report prints parses with the real ``steepwalk`` parser.

The report builds its commands from the plan (:meth:`Experiment.command`) while the CLI
defines the flags; the report may not import the CLI (the layer above), so this test holds
the two together: every command of the plan, in both modes, and every ``steepwalk ...``
command in the committed docs/reproduction.md must parse. Abbreviations are refused, so a
renamed flag (``--duration`` -> ``--duration-s``) fails here instead of parsing as a prefix.
"""

import argparse
import contextlib
import io
import re
import shlex
from pathlib import Path

import pytest

from steepwalk.cli import build_parser
from steepwalk.experiments.report.data import ReportData
from steepwalk.experiments.report.figures import REPORT_FIGURES
from steepwalk.experiments.report.plan import make_plan
from steepwalk.experiments.report.render import render_report
from tests.experiments.report.synthetic import full_data

REPRODUCTION_MD = Path(__file__).resolve().parents[3] / "docs" / "reproduction.md"


def _refuse_abbreviations(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """The parser and its subcommands' parsers, set to accept only whole option names."""
    parser.allow_abbrev = False
    for action in parser._actions:
        choices = getattr(action, "choices", None)
        if isinstance(choices, dict):
            for sub in choices.values():
                _refuse_abbreviations(sub)
    return parser


def parse_command(command: str, parser: argparse.ArgumentParser | None = None):
    """Parse a ``steepwalk ...`` command line; fail with argparse's message if it does not."""
    argv = shlex.split(command)
    assert argv[0] == "steepwalk", command
    parser = _refuse_abbreviations(parser or build_parser())
    errors = io.StringIO()
    with contextlib.redirect_stderr(errors):
        try:
            return parser.parse_args(argv[1:])
        except SystemExit:
            pass
    raise AssertionError(f"{command!r} does not parse: {errors.getvalue().strip()}")


def documented_commands(markdown: str) -> list[str]:
    """The ``steepwalk ...`` commands of a markdown text: in backticks or code blocks."""
    inline = re.findall(r"`(steepwalk [^`\n]+)`", markdown)
    blocks = re.findall(r"^```[^\n]*\n(.*?)^```", markdown, flags=re.M | re.S)
    fenced = [ln.strip() for b in blocks for ln in b.splitlines()]
    return inline + [ln for ln in fenced if ln.startswith("steepwalk ")]


def _plan_commands() -> list[str]:
    return [
        e.command("runs/report")
        for quick in (False, True)
        for duration in (None, 20.0)
        for e in make_plan(quick, duration).values()
    ]


@pytest.mark.parametrize("command", _plan_commands())
def test_every_planned_command_parses(command):
    """Each experiment's command, quick and full, with and without --duration, parses."""
    args = parse_command(command)
    assert args.command == shlex.split(command)[1]


def test_every_command_in_the_committed_report_parses():
    """docs/reproduction.md: every steepwalk command it shows parses with the real parser."""
    commands = documented_commands(REPRODUCTION_MD.read_text())
    assert len(commands) >= 13, "the report shows at least one command per experiment"
    kinds = set()
    for command in commands:
        kinds.add(parse_command(command).command)
    assert {"run", "sweep", "compare", "identify-com", "estimate-friction", "bench"} <= kinds


def test_every_command_in_a_fresh_rendering_parses():
    """The markdown rendered now (data or none, quick or full) shows only parsing commands."""
    for quick in (False, True):
        plan = make_plan(quick)
        for data in (full_data(quick), ReportData(quick=quick)):
            md = render_report(data, plan, REPORT_FIGURES, data_dir="runs/report")
            commands = documented_commands(md)
            assert len(commands) >= 13
            for command in commands:
                parse_command(command)


def test_a_renamed_flag_fails_the_check():
    """A flag the parser does not define fails, whole or as a prefix of the renamed one."""
    for command in _plan_commands():
        for flag in {t for t in shlex.split(command) if t.startswith("--")}:
            with pytest.raises(AssertionError, match="does not parse"):
                parse_command(re.sub(rf"{flag}(?=\s|$)", f"{flag}-renamed", command, count=1))
    renamed = argparse.ArgumentParser(prog="steepwalk")
    run = renamed.add_subparsers(dest="command").add_parser("run")
    run.add_argument("scenario")
    run.add_argument("--duration-s", type=float)
    parse_command("steepwalk run groove50 --duration-s 30", renamed)
    with pytest.raises(AssertionError, match="unrecognized arguments: --duration"):
        parse_command("steepwalk run groove50 --duration 30", renamed)


def test_commands_are_found_inline_and_in_code_blocks():
    """The extraction reads backticked commands and the lines of fenced blocks."""
    md = "run `steepwalk bench --repeats 3` then\n```\nsteepwalk list\n  other\n```\n"
    assert documented_commands(md) == ["steepwalk bench --repeats 3", "steepwalk list"]

"""The command line's package (steepwalk/cli/__init__.py): the commands, main's exit codes."""

import argparse
import ast
import subprocess
import sys
from pathlib import Path

import steepwalk
from steepwalk.cli import COMMANDS, build_parser, main

PACKAGE = Path(steepwalk.__file__).parent
#: Modules outside steepwalk/cli/ allowed to import argparse: none.
ARGPARSE_ALLOWED: set[str] = set()


def _subcommands() -> list[str]:
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    return list(sub.choices)


def test_the_commands_in_their_order():
    """`steepwalk --help` lists the fourteen commands in the order of the README."""
    assert _subcommands() == [
        "list",
        "run",
        "bench",
        "sweep",
        "robustness",
        "sweep-plot",
        "identify-com",
        "identify-foot",
        "estimate-friction",
        "compare",
        "feasibility",
        "report",
        "replay",
        "export",
    ]


def test_every_command_module_registers_one_handler():
    """Each module of COMMANDS adds exactly one subparser, whose func is a callable."""
    for module in COMMANDS:
        sub = argparse.ArgumentParser().add_subparsers()  # a fresh one: what the module adds
        module.register(sub)
        assert len(sub.choices) == 1, module.__name__
        (parser,) = sub.choices.values()
        assert callable(parser.get_default("func")), module.__name__


def test_no_argparse_outside_the_cli_package():
    """Only steepwalk/cli/ imports argparse: commands are defined in one place."""
    offenders = []
    for path in PACKAGE.rglob("*.py"):
        rel = path.relative_to(PACKAGE).as_posix()
        if rel.startswith("cli/") or rel in ARGPARSE_ALLOWED:
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = [node.module or ""]
            if any(n.split(".")[0] == "argparse" for n in names):
                offenders.append(rel)
    assert offenders == []


def test_bad_input_returns_2_with_the_message(capsys):
    """A bad value is reported as `steepwalk: error: ...` with exit code 2, no traceback."""
    assert main(["run", "nosuchscenario"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("steepwalk: error: unknown scenario 'nosuchscenario'")
    assert "Traceback" not in err


def test_importing_the_cli_does_not_import_mujoco():
    """mujoco loads only when a command needs it, so `run --viewer` can choose its GL backend."""
    code = "import sys, steepwalk.cli; sys.exit('mujoco' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], timeout=120).returncode == 0


def test_python_dash_m_runs_the_command():
    """`python -m steepwalk.cli` is the `steepwalk` command."""
    proc = subprocess.run(
        [sys.executable, "-m", "steepwalk.cli", "list"], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0 and "groove50" in proc.stdout

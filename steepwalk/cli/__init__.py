"""The ``steepwalk`` command line: one module per command, each with ``register(subparsers)``.

Commands (module):
    list                 the scenarios under configs/ with their descriptions (list_scenarios)
    run SCENARIO         one simulation: summary.json, log.npz, plots, optionally a video (run)
    bench                timing of the GRF QP and the controller cycle; --loop: the loop (bench)
    sweep SCENARIO       parameter sweeps on Ray (or in-process), resumable (sweep)
    robustness SCENARIO  success rates with 95 % intervals under a campaign's nuisances,
                         over seeds, on the sweep machinery (robustness)
    sweep-plot DIR       feasibility map and success rates of a sweep (sweep_plot)
    identify-com         CoM identification from static poses, section 5.2 (identify_com)
    identify-foot RUN    the feet's sink per unit load, fitted from a run (identify_foot)
    estimate-friction    friction estimation by pushing until a foot slips, section 5.1
                         (estimate_friction)
    compare SCENARIO     the QP controller against the paper's three baselines (compare)
    feasibility SCENARIO static feasibility: the feasible CoM region, predicted theta_max
                         (feasibility)
    report               the paper's experiments and docs/reproduction.md (report)
    replay RUN           a self-contained 3D replay page of a run, replay.html (replay)
    export RUN           a run as run.mcap (Foxglove) and/or run.rrd (rerun) (export)

Each module's ``register`` adds its subparser with ``func=<handler>``; a handler first checks
every argument (:mod:`steepwalk.cli.checks`: a message naming the flag, before anything runs),
then calls the library. Bad input (a :class:`~steepwalk.experiments.config.ConfigError`, a
missing file, ...) ends with ``steepwalk: error: <message>`` and exit code 2. This package is
the only place that knows argparse; library modules are imported inside the handlers, so that
``steepwalk run --viewer`` can choose mujoco's OpenGL backend before mujoco is imported.
"""

from __future__ import annotations

import argparse
import sys

from steepwalk.cli import (
    bench,
    compare,
    estimate_friction,
    feasibility,
    identify_com,
    identify_foot,
    list_scenarios,
    robustness,
    run,
    sweep,
    sweep_plot,
)
from steepwalk.cli import export as export_cli
from steepwalk.cli import replay as replay_cli
from steepwalk.cli import report as report_cli

#: The command modules, in the order ``steepwalk --help`` lists them.
COMMANDS = (
    list_scenarios,
    run,
    bench,
    sweep,
    robustness,
    sweep_plot,
    identify_com,
    identify_foot,
    estimate_friction,
    compare,
    feasibility,
    report_cli,
    replay_cli,
    export_cli,
)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``steepwalk`` command."""
    p = argparse.ArgumentParser(
        prog="steepwalk",
        description="Quasi-static quadruped walking on high-slope terrain (Focchi et al. 2017).",
    )
    sub = p.add_subparsers(dest="command", required=True)
    for module in COMMANDS:
        module.register(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``steepwalk`` command.

    Returns:
        The command's exit code: 0 on success, 1 when a run did not complete, 2 on bad input
        (argparse's own errors exit with 2 too).
    """
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except (ValueError, FileNotFoundError) as exc:  # ConfigError, a missing file, ...: bad input
        print(f"steepwalk: error: {exc}", file=sys.stderr)
        return 2


__all__ = ["COMMANDS", "build_parser", "main"]

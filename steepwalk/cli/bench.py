"""``steepwalk bench``: timing of the GRF QP, of the whole controller cycle and of the planner."""

from __future__ import annotations

import argparse

from steepwalk.cli import checks


def register(subparsers) -> None:
    """Add the ``bench`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser("bench", help="time the QP and the controller cycle")
    s.add_argument("--repeats", type=int, default=2000, help="timed repetitions per row")
    s.set_defaults(func=handle)


def check(args: argparse.Namespace) -> None:
    """Reject bad arguments before anything runs.

    Raises:
        ConfigError: ``--repeats`` below 1 (a median of no samples does not exist).
    """
    checks.at_least("--repeats", args.repeats, 1)


def handle(args: argparse.Namespace) -> int:
    """Print the timing tables of :func:`~steepwalk.experiments.bench.run_bench`."""
    check(args)
    from steepwalk.experiments.bench import run_bench

    print(run_bench(repeats=args.repeats))
    return 0

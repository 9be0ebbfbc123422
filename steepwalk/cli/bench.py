"""``steepwalk bench``: timing of the GRF QP, of the controller cycle, of the planner; the loop.

``steepwalk bench`` prints the QP, controller-cycle and planner tables
(:mod:`steepwalk.experiments.bench`). ``steepwalk bench --loop`` instead runs ``--duration``
simulated seconds of ``groove50`` (with ``--set`` overrides) through the runner's loop and
prints where each simulated millisecond's wall time goes, ``mj_step`` alone on the same model
and state, and last the line ``loop: RTF <x> at <rate>, <y> x physics``
(:mod:`steepwalk.experiments.loop_bench`).
"""

from __future__ import annotations

import argparse

from steepwalk.cli import checks
from steepwalk.experiments.config import ConfigError

REPEATS_DEFAULT = 2000
LOOP_DURATION_DEFAULT_S = 60.0


def register(subparsers) -> None:
    """Add the ``bench`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser("bench", help="time the QP and the controller cycle (or the loop)")
    s.add_argument(
        "--repeats",
        type=int,
        help=f"timed repetitions per row (default {REPEATS_DEFAULT}; not with --loop)",
    )
    s.add_argument(
        "--loop",
        action="store_true",
        help="time the closed loop of groove50 phase by phase, and mj_step alone",
    )
    s.add_argument(
        "--duration",
        type=float,
        help=f"with --loop: simulated time, s (default {LOOP_DURATION_DEFAULT_S:g})",
    )
    s.add_argument(
        "--set",
        action="append",
        metavar="SECTION.KEY=VALUE",
        help="with --loop: override a value of groove50 (repeatable)",
    )
    s.set_defaults(func=handle)


def check(args: argparse.Namespace) -> None:
    """Reject bad arguments before anything runs.

    ``--set`` is checked by :func:`~steepwalk.experiments.config.load_scenario`, also before
    anything runs.

    Raises:
        ConfigError: ``--repeats`` below 1 (a median of no samples does not exist), a
            ``--duration`` that is not > 0, ``--duration`` or ``--set`` without ``--loop``, or
            ``--repeats`` with it.
    """
    checks.at_least("--repeats", args.repeats, 1)
    checks.positive("--duration", args.duration, "s")
    if args.loop:
        if args.repeats is not None:
            raise ConfigError("--repeats is for the QP tables; --loop times a run (--duration)")
        return
    for flag, value in (("--duration", args.duration), ("--set", args.set)):
        if value is not None:
            raise ConfigError(f"{flag} needs --loop (it sets up the loop benchmark's run)")


def handle(args: argparse.Namespace) -> int:
    """Print the timing tables, or with ``--loop`` the loop's breakdown."""
    check(args)
    if args.loop:
        from steepwalk.experiments.config import load_scenario
        from steepwalk.experiments.loop_bench import format_loop_bench, run_loop_bench

        overrides = list(args.set or [])
        load_scenario("groove50", overrides)  # a bad --set fails here, before the run
        duration = LOOP_DURATION_DEFAULT_S if args.duration is None else args.duration
        print(format_loop_bench(run_loop_bench(duration_s=duration, overrides=overrides)))
        return 0
    from steepwalk.experiments.bench import run_bench

    repeats = REPEATS_DEFAULT if args.repeats is None else args.repeats
    print(run_bench(repeats=repeats))
    return 0

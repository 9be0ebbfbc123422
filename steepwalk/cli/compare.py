"""``steepwalk compare SCENARIO``: the QP controller against the paper's three baselines.

The library is :mod:`steepwalk.experiments.compare`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from steepwalk.cli import checks


def register(subparsers) -> None:
    """Add the ``compare`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser(
        "compare",
        help="the QP controller against the paper's three baselines",
        description="Run the scenario with controller.kind = wbc, joint_pd, wbc_flat and "
        "pd_gravity (paper section 4.2.4) and tabulate outcome, time to slip or fall, largest "
        "slip and tilt, distance and steps. Rerunning the same command resumes.",
    )
    s.add_argument("scenario", help="a name from `steepwalk list`, or a .toml path")
    s.add_argument("--duration", type=float, help="simulated time limit of each run, s")
    s.add_argument("--out", help="output directory (default runs/compare-<scenario>/)")
    s.add_argument(
        "--workers",
        type=int,
        default=0,
        help="0 (default): one run after the other in this process; N: N Ray tasks at once",
    )
    s.add_argument(
        "--set", action="append", metavar="SECTION.KEY=VALUE", help="fixed override (repeatable)"
    )
    s.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    s.set_defaults(func=handle)


def check(args: argparse.Namespace) -> None:
    """Reject bad arguments before anything runs.

    The scenario and ``--set`` are checked with every run's overrides by the sweep underneath,
    also before anything runs.

    Raises:
        ConfigError: a negative ``--workers``, a ``--duration`` that is not > 0, or an
            ``--out`` that is a file.
    """
    checks.at_least("--workers", args.workers, 0)
    checks.positive("--duration", args.duration, "s")
    checks.output_dir("--out", args.out)


def handle(args: argparse.Namespace) -> int:
    """Run the four controllers (resuming) and print the comparison table."""
    check(args)
    from steepwalk.experiments.compare import COMPARE_JSON, COMPARE_MD, compare_table, run_compare

    out = Path(args.out) if args.out else Path("runs") / f"compare-{Path(args.scenario).stem}"
    rows = run_compare(
        args.scenario,
        out,
        duration_s=args.duration,
        workers=args.workers,
        fixed=list(args.set or []),
        progress=not args.quiet,
    )
    print(compare_table(rows), end="")
    print(f"outputs in {out}/ ({COMPARE_MD}, {COMPARE_JSON}, results.jsonl, runs/)")
    return 0

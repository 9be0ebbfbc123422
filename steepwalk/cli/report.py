"""``steepwalk report``: run the paper's experiments and write docs/reproduction.md.

The command's flags and their validation; the work is :mod:`steepwalk.experiments.report`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from steepwalk.experiments.config import ConfigError
from steepwalk.experiments.report import (
    ITEMS,
    check_manifest,
    make_plan,
    run_plan,
    write_report,
)
from steepwalk.experiments.report.run import recorded_mode


def _parse_items(text: str | None) -> list[str]:
    """The ``--items`` list (every item when absent); an unknown item is an error."""
    if not text:
        return list(ITEMS)
    items = [t.strip() for t in text.split(",") if t.strip()]
    bad = [t for t in items if t not in ITEMS]
    if bad:
        raise ConfigError(f"--items {text!r}: unknown {', '.join(bad)}; valid: {', '.join(ITEMS)}")
    return items


def handle(args: argparse.Namespace) -> int:
    """Run the chosen experiments (none with ``--from``) and write the report."""
    if args.duration is not None and not args.duration > 0:
        raise ConfigError(f"--duration {args.duration} is invalid: must be > 0 s")
    if args.workers < 0:
        raise ConfigError(f"--workers {args.workers} is invalid: must be >= 0")
    items = _parse_items(args.items)
    quick, duration = args.quick, args.duration
    if args.from_dir:  # the commands shown are those that made the data found there
        quick, duration = recorded_mode(Path(args.from_dir), quick, duration)
    plan = make_plan(quick, duration)
    out = Path(args.out)
    generated_by = "steepwalk " + " ".join(sys.argv[1:]) if sys.argv[1:] else "steepwalk report"
    if args.from_dir:
        root = Path(args.from_dir)
        if not root.is_dir():
            raise ConfigError(f"--from {root}: not a directory")
        data = write_report(root, out, plan, True if quick else None, generated_by)
    else:
        data_dir = Path(args.data or ("runs/report-quick" if args.quick else "runs/report"))
        check_manifest(data_dir, args.quick, args.duration)
        data = run_plan(
            plan, items, data_dir, out, generated_by, args.workers, progress=not args.quiet
        )
    have = len(data.sources)
    print(f"wrote {out} and {out.parent / 'figures'}/ ({have} of {len(plan)} experiments found)")
    return 0


def register(subparsers) -> None:
    """Add the ``report`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser(
        "report",
        help="run the paper's experiments and write docs/reproduction.md",
        description="Run every experiment of the paper (or --items, or none with --from) and "
        "write docs/reproduction.md with its figures: one row per claim, the paper's figure, "
        "ours and the command that reproduces it. The full report takes hours; --quick "
        "shortens every run (and says so in the report).",
    )
    s.add_argument("--from", dest="from_dir", help="read earlier runs under DIR, run nothing")
    s.add_argument("--out", default="docs/reproduction.md", help="the markdown to write")
    s.add_argument("--quick", action="store_true", help="short runs (marked as such)")
    s.add_argument("--data", help="data directory (default runs/report/ or runs/report-quick/)")
    s.add_argument(
        "--duration", type=float, help="simulated time limit of every run, sweep run and compare"
    )
    s.add_argument("--items", help=f"comma-separated subset to run: {', '.join(ITEMS)}")
    s.add_argument(
        "--workers", type=int, default=0, help="sweeps: 0 in-process (default), N Ray tasks"
    )
    s.add_argument("-q", "--quiet", action="store_true", help="no progress bars")
    s.set_defaults(func=handle)


__all__ = ["register"]

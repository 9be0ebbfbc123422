"""``steepwalk sweep-plot DIR``: feasibility map and success rates of a sweep.

The library is :mod:`steepwalk.experiments.sweep_plot`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from steepwalk.cli import checks
from steepwalk.experiments.config import ConfigError
from steepwalk.experiments.sweep import RESULTS_FILE
from steepwalk.experiments.sweep_plot import MARGINS, sweep_plot


def register(subparsers) -> None:
    """Add the ``sweep-plot`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser(
        "sweep-plot",
        help="feasibility map and success rates of a sweep",
        description="Feasibility map (PNG) and success-rate table (markdown, Wilson 95% CIs) "
        "of a sweep directory. See docs/sweeps.md.",
    )
    s.add_argument("dir", help="the sweep directory (holds results.jsonl)")
    s.add_argument("--x", help="swept key on the x axis (default: the first swept key)")
    s.add_argument("--y", help="swept key on the y axis (default: the second swept key)")
    s.add_argument(
        "--margin",
        choices=sorted(MARGINS),
        default="slip",
        help="number in each cell: slip (50 mm - max stance slip, default) or friction "
        "(controller mu - max |ft|/fn)",
    )
    s.set_defaults(func=handle)


def check(args: argparse.Namespace) -> None:
    """Reject bad arguments before anything is read.

    That ``--x`` and ``--y`` were swept is checked against the data by
    :func:`~steepwalk.experiments.sweep_plot.sweep_plot`.

    Raises:
        ConfigError: ``DIR`` is not a directory holding ``results.jsonl``, or ``--x`` and
            ``--y`` name the same key.
    """
    what = f"a `steepwalk sweep` directory, which holds {RESULTS_FILE}"
    checks.existing_dir("DIR", args.dir, what)
    if not (Path(args.dir) / RESULTS_FILE).is_file():
        raise ConfigError(f"DIR {args.dir} holds no {RESULTS_FILE} (expected {what})")
    if args.x is not None and args.x == args.y:
        raise ConfigError(f"--y {args.y!r} is invalid: must differ from --x")


def handle(args: argparse.Namespace) -> int:
    """Write the PNG and the markdown table, print the table; 2 on a key that was not swept."""
    check(args)
    try:
        png, md, table = sweep_plot(args.dir, args.x, args.y, args.margin)
    except ValueError as exc:
        print(f"steepwalk: error: {exc}", file=sys.stderr)
        return 2
    print(table)
    print(f"wrote {png} and {md}")
    return 0

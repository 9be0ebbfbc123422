"""``steepwalk export RUN_DIR --mcap``: a run as MCAP (Foxglove) or rerun files.

The libraries are :mod:`steepwalk.viz.mcap_export` and :mod:`steepwalk.viz.rerun_recording`
(the extra ``[viz]``; docs/replay.md).
"""

from __future__ import annotations

import argparse

from steepwalk.cli import checks
from steepwalk.errors import ConfigError


def register(subparsers) -> None:
    """Add the ``export`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser(
        "export",
        help="write a run as run.mcap (Foxglove) and/or run.rrd (rerun)",
        description="Write a finished run's scene (robot, terrain, forces, friction pyramids, "
        "CoM, gait state) and its plots' time series, at the log's rate, for Foxglove "
        "(RUN_DIR/run.mcap) or rerun (RUN_DIR/run.rrd). Needs the extra [viz]. "
        "See docs/replay.md.",
    )
    s.add_argument("run_dir", help="a run directory (holds summary.json and log.npz)")
    s.add_argument("--mcap", action="store_true", help="write RUN_DIR/run.mcap")
    s.add_argument("--rrd", action="store_true", help="write RUN_DIR/run.rrd")
    s.set_defaults(func=handle)


def check(args: argparse.Namespace) -> None:
    """Reject bad arguments before anything is written.

    Raises:
        ConfigError: neither ``--mcap`` nor ``--rrd``, ``RUN_DIR`` not a directory, or the
            extra a chosen format needs is not installed.
    """
    if not (args.mcap or args.rrd):
        raise ConfigError("export: choose what to write: --mcap and/or --rrd")
    checks.existing_dir("RUN_DIR", args.run_dir, "a `steepwalk run` output directory")
    try:  # fail before writing anything when an extra is missing
        if args.mcap:
            from steepwalk.viz.mcap_export import import_foxglove

            import_foxglove()
        if args.rrd:
            from steepwalk.viz.rerun_recording import import_rerun

            import_rerun()
    except ImportError as exc:
        raise ConfigError(str(exc)) from exc


def handle(args: argparse.Namespace) -> int:
    """Write the chosen files and print their sizes."""
    check(args)
    from steepwalk.viz.mcap_export import write_mcap
    from steepwalk.viz.rerun_recording import write_rrd

    writers = ([write_mcap] if args.mcap else []) + ([write_rrd] if args.rrd else [])
    for write in writers:
        path = write(args.run_dir)
        print(f"wrote {path} ({path.stat().st_size / 1e6:.1f} MB)")
    return 0

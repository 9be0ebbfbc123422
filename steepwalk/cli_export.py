"""``steepwalk export RUN_DIR --mcap``: a run as MCAP or rerun files (the lead moves it to cli/)."""

from __future__ import annotations

import argparse


def _cmd_export(args: argparse.Namespace) -> int:
    if not (args.mcap or args.rrd):
        raise ValueError("export: choose what to write: --mcap and/or --rrd")
    writers = []
    try:  # fail before writing anything when an extra is missing
        if args.mcap:
            from steepwalk.viz.mcap_export import import_foxglove, write_mcap

            import_foxglove()
            writers.append(write_mcap)
        if args.rrd:
            from steepwalk.viz.rerun_recording import import_rerun, write_rrd

            import_rerun()
            writers.append(write_rrd)
    except ImportError as exc:
        raise ValueError(str(exc)) from exc
    for write in writers:
        path = write(args.run_dir)
        print(f"wrote {path} ({path.stat().st_size / 1e6:.1f} MB)")
    return 0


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
    s.set_defaults(func=_cmd_export)

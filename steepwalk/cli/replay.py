"""``steepwalk replay RUN_DIR``: write the run's ``replay.html``, a self-contained 3D replay.

The library is :mod:`steepwalk.viz.replay_html` (docs/replay.md).
"""

from __future__ import annotations

import argparse

from steepwalk.cli import checks


def register(subparsers) -> None:
    """Add the ``replay`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser(
        "replay",
        help="write RUN_DIR/replay.html, a self-contained 3D replay of a run",
        description="Write one self-contained HTML page (no network, no server) that plays a "
        "run in a browser: the robot's meshes, the terrain, each stance foot's measured force and "
        "friction pyramids, the CoM and its target, the gait state, a time slider. "
        "See docs/replay.md.",
    )
    s.add_argument("run_dir", help="a run directory (holds summary.json and log.npz)")
    s.add_argument("--out", help="the page to write (default RUN_DIR/replay.html)")
    s.add_argument(
        "--max-frames",
        type=int,
        help="most frames in the page; longer logs keep every k-th row (default 30000)",
    )
    s.set_defaults(func=handle)


def check(args: argparse.Namespace) -> None:
    """Reject bad arguments before anything is read.

    Raises:
        ConfigError: ``RUN_DIR`` is not a directory, ``--max-frames`` below 1, or ``--out`` a
            directory or in a directory that does not exist.
    """
    checks.existing_dir("RUN_DIR", args.run_dir, "a `steepwalk run` output directory")
    checks.at_least("--max-frames", args.max_frames, 1)
    checks.output_file("--out", args.out)


def handle(args: argparse.Namespace) -> int:
    """Write the page and print how to open it."""
    check(args)
    from steepwalk.viz.replay_html import MAX_FRAMES, write_replay

    max_frames = MAX_FRAMES if args.max_frames is None else args.max_frames
    page = write_replay(args.run_dir, out=args.out, max_frames=max_frames)
    print(f"wrote {page.path} ({page.size_bytes / 1e6:.1f} MB; {page.note})")
    print(f"open it in a browser (offline, no server): {page.path.resolve().as_uri()}")
    return 0

"""``steepwalk replay RUN_DIR``: write the run's ``replay.html`` (the lead moves it to cli/)."""

from __future__ import annotations

import argparse


def _cmd_replay(args: argparse.Namespace) -> int:
    from steepwalk.viz.replay_html import MAX_FRAMES, write_replay

    max_frames = MAX_FRAMES if args.max_frames is None else args.max_frames
    if max_frames < 1:
        raise ValueError(f"--max-frames {max_frames} is invalid: must be an integer >= 1")
    page = write_replay(args.run_dir, out=args.out, max_frames=max_frames)
    print(f"wrote {page.path} ({page.size_bytes / 1e6:.1f} MB; {page.note})")
    print(f"open it in a browser (offline, no server): {page.path.resolve().as_uri()}")
    return 0


def register(subparsers) -> None:
    """Add the ``replay`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser(
        "replay",
        help="write RUN_DIR/replay.html, a self-contained 3D replay of a run",
        description="Write one self-contained HTML page (no network, no server) that plays a "
        "run in a browser: HyQ's meshes, the terrain, each stance foot's measured force and "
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
    s.set_defaults(func=_cmd_replay)

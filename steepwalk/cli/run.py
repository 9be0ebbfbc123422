"""``steepwalk run SCENARIO``: one simulation, its summary, log, plots and optionally a video.

With ``--viewer`` MuJoCo's interactive viewer shows the run as it is simulated (contact forces
drawn as arrows). The viewer draws with GLFW on the X display, while the Makefile exports
``MUJOCO_GL=egl`` for headless videos; since mujoco reads ``MUJOCO_GL`` once, when it is first
imported, :func:`handle` sets ``MUJOCO_GL=glfw`` for a viewer run before anything imports it.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from steepwalk.cli import checks
from steepwalk.experiments.config import ConfigError, load_scenario


def register(subparsers) -> None:
    """Add the ``run`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser("run", help="run one scenario")
    s.add_argument("scenario", help="a name from `steepwalk list`, or a .toml path")
    s.add_argument(
        "--set", action="append", metavar="SECTION.KEY=VALUE", help="override a value (repeatable)"
    )
    s.add_argument("--out", help="output directory (default runs/<scenario>-<timestamp>/)")
    s.add_argument("--duration", type=float, help="simulated time limit, s (overrides the task)")
    s.add_argument("--video", action="store_true", help="render an MP4 headless")
    s.add_argument("--viewer", action="store_true", help="open MuJoCo's viewer (needs a display)")
    s.add_argument("--com-file", help="identified CoM (from `steepwalk identify-com`) to use")
    s.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    s.add_argument("--record", action="store_true", help="also write run.rrd for rerun ([viz])")
    s.set_defaults(func=handle)


def check(args: argparse.Namespace) -> None:
    """Reject bad arguments before anything runs.

    The scenario and ``--set`` are checked by :func:`~steepwalk.experiments.config.load_scenario`.

    Raises:
        ConfigError: a ``--duration`` that is not > 0, an ``--out`` that is a file, a
            ``--com-file`` that does not exist, ``--viewer`` without a display, or
            ``--record`` without the extra ``[viz]`` (before the run, not after it).
    """
    checks.positive("--duration", args.duration, "s")
    checks.output_dir("--out", args.out)
    checks.existing_file("--com-file", args.com_file, "the com.json of `steepwalk identify-com`")
    if args.viewer:
        from steepwalk.sim.viewer import display_problem

        problem = display_problem()
        if problem is not None:
            raise ConfigError(
                f"--viewer needs a display: {problem} (--video renders an MP4 without one)"
            )
    checks.record_extra(args.record)


def com_file_overrides(path: str | Path) -> list[str]:
    """The ``--set`` overrides of an identified CoM file (``--com-file``).

    Raises:
        ConfigError: the file is not JSON or not of the form ``steepwalk identify-com`` writes;
            the message names ``--com-file``, the file and what is expected.
    """
    from steepwalk.identification.com import com_overrides_from_file

    try:
        return com_overrides_from_file(Path(path))
    except ValueError as exc:
        raise ConfigError(f"--com-file {exc}") from None


def handle(args: argparse.Namespace) -> int:
    """Run the scenario, print a one-line verdict; exit code 0 if it completed, else 1."""
    check(args)
    overrides = list(args.set or [])
    if args.com_file:
        overrides = com_file_overrides(args.com_file) + overrides
    scenario = load_scenario(args.scenario, overrides)
    if args.viewer:  # before mujoco is imported: the viewer needs GLFW, not EGL
        os.environ["MUJOCO_GL"] = "glfw"
    from steepwalk.experiments.runner import default_out_dir, run_scenario

    out = Path(args.out) if args.out else default_out_dir(scenario.name)
    summary = run_scenario(
        scenario,
        out_dir=out,
        duration_s=args.duration,
        video=args.video,
        viewer=args.viewer,
        progress=not args.quiet,
    )
    print(
        f"{scenario.name}: {summary['outcome']}  distance {summary['distance_m']:.3f} m  "
        f"max slip {1e3 * summary['max_stance_slip_m']:.2f} mm  "
        f"max |ft|/fn {summary['max_tangential_ratio']:.3f}  "
        f"feedback ratio {summary['feedback_ratio']:.3f}  "
        f"RTF {summary['realtime_factor']:.2f}"
    )
    print(
        f"outputs in {out}/ (summary.json, log.npz, plots" + (", video.mp4)" if args.video else ")")
    )
    if args.record:
        from steepwalk.viz.rerun_recording import write_rrd

        print(f"rerun recording: {write_rrd(out)}")
    return 0 if summary["outcome"] in ("completed",) else 1

"""The ``steepwalk`` command line.

Commands:
    list                 the scenarios under configs/ with their descriptions
    run SCENARIO         one simulation: summary.json, log.npz, plots, optionally a video
    bench                timing of the GRF QP and of the whole controller cycle
    sweep SCENARIO       parameter sweeps on Ray (or in-process), resumable
    sweep-plot DIR       feasibility map and success rates of a sweep
    identify-com         CoM identification from static poses (section 5.2)
    identify-foot RUN    the feet's sink per unit load, fitted from a run (odometry's compliance)
    estimate-friction    friction estimation by pushing until a foot slips (section 5.1)
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from steepwalk import cli_export, cli_replay
from steepwalk.experiments import compare, report, sweep, sweep_plot
from steepwalk.experiments.config import ConfigError, available_scenarios, load_scenario
from steepwalk.identification import com_experiment, foot_compliance, friction_experiment


def _cmd_list(args: argparse.Namespace) -> int:
    for name, path in available_scenarios().items():
        try:
            desc = load_scenario(name).description
        except ConfigError as exc:  # pragma: no cover - a broken file still gets listed
            desc = f"(invalid: {exc})"
        print(f"{name:22s} {desc}")
        if args.verbose:
            print(f"{'':22s} {path}")
    return 0


def _cmd_run(args: argparse.Namespace) -> int:
    from steepwalk.experiments.runner import default_out_dir, run_scenario

    overrides = list(args.set or [])
    if args.com_file:
        from steepwalk.identification.com import com_overrides_from_file

        overrides = com_overrides_from_file(Path(args.com_file)) + overrides
    scenario = load_scenario(args.scenario, overrides)
    if args.duration is not None and args.duration <= 0:
        raise ConfigError(f"--duration {args.duration} is invalid: must be > 0 s")
    out = Path(args.out) if args.out else default_out_dir(scenario.name)
    if args.record:  # a missing extra fails before the run, not after it
        from steepwalk.viz.rerun_recording import require_rerun

        require_rerun()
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


def _cmd_bench(args: argparse.Namespace) -> int:
    from steepwalk.experiments.bench import run_bench

    print(run_bench(repeats=args.repeats))
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``steepwalk`` command."""
    p = argparse.ArgumentParser(
        prog="steepwalk",
        description="Quasi-static quadruped walking on high-slope terrain (Focchi et al. 2017).",
    )
    sub = p.add_subparsers(dest="command", required=True)

    s = sub.add_parser("list", help="list the scenarios")
    s.add_argument("-v", "--verbose", action="store_true", help="also print the file paths")
    s.set_defaults(func=_cmd_list)

    s = sub.add_parser("run", help="run one scenario")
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
    s.set_defaults(func=_cmd_run)

    s = sub.add_parser("bench", help="time the QP and the controller cycle")
    s.add_argument("--repeats", type=int, default=2000, help="timed repetitions per row")
    s.set_defaults(func=_cmd_bench)
    modules = (sweep, sweep_plot, com_experiment, foot_compliance, friction_experiment, compare)
    for module in (*modules, report):
        module.register(sub)
    cli_replay.register(sub)
    cli_export.register(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``steepwalk`` command."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except (ValueError, FileNotFoundError) as exc:  # ConfigError, a missing file, ...: bad input
        print(f"steepwalk: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

"""``steepwalk sweep SCENARIO``: parameter sweeps on Ray (or in-process), resumable.

The library is :mod:`steepwalk.experiments.sweep`; docs/sweeps.md describes the outputs.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from steepwalk.cli import checks
from steepwalk.experiments.sweep import (
    RESULTS_FILE,
    RUNS_DIR,
    RayUnavailableError,
    default_sweep_dir,
    load_results,
    make_spec,
    run_sweep,
)


def register(subparsers) -> None:
    """Add the ``sweep`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser(
        "sweep",
        help="run a parameter sweep (Ray)",
        description="Run a scenario over a grid or random samples of overrides, times seeds, "
        "as Ray tasks; rerunning the same command resumes. See docs/sweeps.md.",
    )
    s.add_argument("scenario", help="a name from `steepwalk list`, or a .toml path")
    s.add_argument(
        "--grid",
        action="append",
        metavar="SECTION.KEY=V1,V2,...",
        help="swept values (repeatable: cartesian product); ';' separates list values",
    )
    s.add_argument(
        "--random",
        action="append",
        metavar="SECTION.KEY=LO:HI",
        help="uniform random values in [LO, HI] (repeatable; needs --samples)",
    )
    s.add_argument("--samples", type=int, help="number of random samples")
    s.add_argument("--sample-seed", type=int, default=0, help="seed of the random samples")
    s.add_argument(
        "--seeds", type=int, default=1, help="seeds per parameter set (nuisance.seed = 0..K-1)"
    )
    s.add_argument(
        "--set", action="append", metavar="SECTION.KEY=VALUE", help="fixed override (repeatable)"
    )
    s.add_argument("--address", help="Ray cluster address to join (default: a local instance)")
    s.add_argument(
        "--workers",
        type=int,
        help="runs at once (default: all CPUs of the Ray cluster); 0 runs in-process without Ray",
    )
    s.add_argument("--out", help="sweep directory (default sweeps/<scenario>-<spec hash>/)")
    s.add_argument("--duration", type=float, help="simulated time limit of each run, s")
    s.add_argument("--run-timeout", type=float, help="wall-time limit of each run, s")
    s.add_argument(
        "--retry-failed",
        action="store_true",
        help="run again the runs that crashed or hit --run-timeout",
    )
    s.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    s.add_argument(
        "--record",
        action="store_true",
        help="also write each run's rerun recording, runs/<id>/run.rrd ([viz])",
    )
    s.set_defaults(func=handle)


def check(args: argparse.Namespace) -> None:
    """Reject bad arguments before anything runs.

    ``--grid``, ``--random``, ``--samples``, ``--seeds``, ``--set`` and ``--duration`` are
    checked by :func:`~steepwalk.experiments.sweep.make_spec` and every run's overrides by
    :func:`~steepwalk.experiments.sweep.run_sweep`, also before anything runs.

    Raises:
        ConfigError: a negative ``--workers`` or ``--sample-seed``, a ``--run-timeout`` that is
            not > 0, an ``--out`` that is a file, or ``--record`` without the extra ``[viz]``.
    """
    checks.at_least("--workers", args.workers, 0)
    checks.at_least("--sample-seed", args.sample_seed, 0)
    checks.positive("--run-timeout", args.run_timeout, "s")
    checks.output_dir("--out", args.out)
    checks.record_extra(getattr(args, "record", False))


def handle(args: argparse.Namespace) -> int:
    """Run (or resume) the sweep and print its outcome counts.

    Returns:
        0 when the sweep ran to its end, 2 without Ray when Ray was asked for, 130 when
        interrupted (the same command resumes).
    """
    check(args)
    spec = make_spec(
        args.scenario,
        grid=args.grid or [],
        random=args.random or [],
        samples=args.samples,
        seeds=args.seeds,
        fixed=args.set or [],
        duration_s=args.duration,
        sample_seed=args.sample_seed,
    )
    out = Path(args.out) if args.out else default_sweep_dir(spec)
    try:
        res = run_sweep(
            spec,
            out,
            workers=args.workers,
            address=args.address,
            run_timeout_s=args.run_timeout,
            progress=not args.quiet,
            retry_failed=args.retry_failed,
        )
    except RayUnavailableError as exc:
        print(f"steepwalk: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        n = len(load_results(out))
        print(
            f"\nsweep interrupted: {n} runs recorded in {out / RESULTS_FILE}; "
            "run the same command again to resume",
            file=sys.stderr,
        )
        return 130
    counts: dict[str, int] = {}
    for r in load_results(out):
        o = r["summary"]["outcome"]
        counts[o] = counts.get(o, 0) + 1
    print(
        f"sweep of {res.n_runs} runs ({res.skipped} already done, {len(res.records)} run now, "
        f"{res.failed} failed) in {res.wall_time_s:.1f} s wall time"
    )
    print("outcomes: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    print(f"results in {out / RESULTS_FILE}; plot with: steepwalk sweep-plot {out}")
    if args.record:
        from steepwalk.viz.rerun_recording import record_runs

        print(f"rerun recordings: {record_runs(out / RUNS_DIR)} written under {out / RUNS_DIR}/")
    return 0

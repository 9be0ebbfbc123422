"""``steepwalk robustness SCENARIO``: a Monte-Carlo campaign, success rates per condition.

The library is :mod:`steepwalk.experiments.robustness` (the sweep machinery underneath);
docs/robustness.md describes the campaign file and the outputs.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from steepwalk.cli import checks
from steepwalk.experiments.robustness import (
    CONDITIONS_DIR,
    DEFAULT_CAMPAIGN,
    FIGURE_FILE,
    JSON_FILE,
    MD_FILE,
    condition_specs,
    default_campaign_dir,
    load_campaign,
    run_campaign,
)
from steepwalk.experiments.sweep import RUNS_DIR, RayUnavailableError

DEFAULT_SEEDS = 40


def register(subparsers) -> None:
    """Add the ``robustness`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser(
        "robustness",
        help="success rates of a scenario under nuisances, over seeds (Ray)",
        description="Run a scenario under each condition of a campaign file, over seeds, as "
        "sweep runs (resumable); write per condition the success rate with its Wilson 95 % "
        "interval, the failures by outcome and reason, the software defects apart, and a "
        "figure. See docs/robustness.md.",
    )
    s.add_argument("scenario", help="a name from `steepwalk list`, or a .toml path")
    s.add_argument(
        "--campaign",
        metavar="FILE",
        default=str(DEFAULT_CAMPAIGN),
        help="campaign TOML with [conditions.<name>] tables of overrides "
        "(default configs/campaigns/default.toml)",
    )
    s.add_argument(
        "--seeds",
        type=int,
        default=DEFAULT_SEEDS,
        help=f"runs per condition, nuisance.seed = 0..N-1 (default {DEFAULT_SEEDS})",
    )
    s.add_argument(
        "--set",
        action="append",
        metavar="SECTION.KEY=VALUE",
        help="fixed override of every run (repeatable), e.g. controller.estimator=fused",
    )
    s.add_argument(
        "--duration",
        type=float,
        help=(
            "simulated time limit of each run, s (then success = neither fell nor slipped, and "
            "walked the campaign's min_progress of its reference condition's median distance)"
        ),
    )
    s.add_argument(
        "--workers",
        type=int,
        help="runs at once (default: all CPUs of the Ray cluster); 0 runs in-process without Ray",
    )
    s.add_argument("--address", help="Ray cluster address to join (default: a local instance)")
    s.add_argument("--out", help="campaign directory (default robustness/<scenario>-<hash>/)")
    s.add_argument("--run-timeout", type=float, help="wall-time limit of each run, s")
    s.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    s.add_argument(
        "--record",
        action="store_true",
        help="also write each run's rerun recording, conditions/<name>/runs/<id>/run.rrd ([viz])",
    )
    s.set_defaults(func=handle)


def check(args: argparse.Namespace) -> None:
    """Reject bad arguments before anything runs.

    ``--campaign`` is read and checked by :func:`~steepwalk.experiments.robustness.load_campaign`,
    ``--seeds``, ``--set``, ``--duration`` and every run's overrides by
    :func:`~steepwalk.experiments.robustness.condition_specs` (also before anything runs).

    Raises:
        ConfigError: ``--seeds`` < 1, a negative ``--workers``, a ``--duration`` or
            ``--run-timeout`` that is not > 0, an ``--out`` that is a file, an empty
            ``--address``, ``--record`` without the extra ``[viz]``.
    """
    checks.at_least("--seeds", args.seeds, 1)
    checks.at_least("--workers", args.workers, 0)
    checks.positive("--duration", args.duration, "s")
    checks.positive("--run-timeout", args.run_timeout, "s")
    checks.output_dir("--out", args.out)
    if args.address is not None and not args.address.strip():
        checks.fail(
            "--address", repr(args.address), "must be a Ray address, e.g. auto or host:6379"
        )
    checks.record_extra(getattr(args, "record", False))


def handle(args: argparse.Namespace) -> int:
    """Run (or resume) the campaign and print its table.

    Returns:
        0 when the campaign ran to its end, 2 without Ray when Ray was asked for, 130 when
        interrupted (the same command resumes).
    """
    check(args)
    campaign = load_campaign(args.campaign)
    fixed = args.set or []
    condition_specs(args.scenario, campaign, args.seeds, fixed, args.duration)  # before any run
    out = (
        Path(args.out)
        if args.out
        else default_campaign_dir(args.scenario, campaign, args.seeds, fixed, args.duration)
    )
    try:
        res = run_campaign(
            args.scenario,
            campaign,
            out,
            seeds=args.seeds,
            fixed=fixed,
            duration_s=args.duration,
            workers=args.workers,
            address=args.address,
            run_timeout_s=args.run_timeout,
            progress=not args.quiet,
        )
    except RayUnavailableError as exc:
        print(f"steepwalk: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(
            f"\ncampaign interrupted: the runs so far are in {out / CONDITIONS_DIR}/*/; "
            "run the same command again to resume",
            file=sys.stderr,
        )
        return 130
    print((out / MD_FILE).read_text(), end="")
    if getattr(args, "record", False):
        from steepwalk.viz.rerun_recording import record_runs

        n = sum(record_runs(d / RUNS_DIR) for d in sorted((out / CONDITIONS_DIR).glob("*")))
        print(f"rerun recordings: {n} written under {out / CONDITIONS_DIR}/*/{RUNS_DIR}/")
    n_conds = len(res.report["conditions"])
    print(
        f"\n{n_conds} conditions x {args.seeds} seeds: {res.ran} runs now, the rest already "
        f"recorded; {out / JSON_FILE}, {out / MD_FILE}, {out / FIGURE_FILE}"
    )
    return 0

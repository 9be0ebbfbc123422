"""``steepwalk identify-com [SCENARIO]``: CoM identification from static poses (section 5.2).

The closed-loop procedure is :mod:`steepwalk.experiments.com_experiment`, the regression
:mod:`steepwalk.identification.com`.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

from steepwalk.cli import checks
from steepwalk.experiments.config import load_scenario


def register(subparsers) -> None:
    """Add the ``identify-com`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser(
        "identify-com",
        help="identify the CoM from static poses (paper sec. 5.2)",
        description="Hold the robot in a set of static poses, estimate the foot forces from "
        "the joint torques and identify the CoM in the base frame (eq. 17). See "
        "docs/identification.md.",
    )
    s.add_argument("scenario", nargs="?", default="stand50", help="scenario (default stand50)")
    s.add_argument(
        "--set", action="append", metavar="SECTION.KEY=VALUE", help="override a value (repeatable)"
    )
    s.add_argument("--out", help="output directory (default runs/identify-com-<scenario>/)")
    s.add_argument("--quick", action="store_true", help="3 short poses (CI-sized)")
    s.add_argument("--hold", type=float, help="hold time of each pose, s")
    s.add_argument("--forgetting", type=float, default=0.99, help="RLS forgetting per sample")
    s.add_argument(
        "--max-condition",
        type=float,
        default=30.0,
        help="3D condition number above which z is not identified (held at the model's)",
    )
    s.set_defaults(func=handle)


def _base_schedule(quick: bool):
    """The pose schedule of ``--quick`` or the default one, before ``--hold``."""
    from steepwalk.experiments.com_experiment import QUICK_SCHEDULE, PoseSchedule

    return QUICK_SCHEDULE if quick else PoseSchedule()


def check(args: argparse.Namespace) -> None:
    """Reject bad arguments before anything runs.

    The scenario and ``--set`` are checked by :func:`~steepwalk.experiments.config.load_scenario`.

    Raises:
        ConfigError: a ``--hold`` not longer than the settling time of a pose, a
            ``--forgetting`` outside (0, 1], a ``--max-condition`` below 1 (no condition
            number is), or an ``--out`` that is a file.
    """
    if args.hold is not None:
        settle_s = _base_schedule(args.quick).settle_s
        if not args.hold > settle_s:
            checks.fail("--hold", args.hold, f"must be > {settle_s:g} s (the settling time)")
    checks.in_range("--forgetting", args.forgetting, 0.0, 1.0)
    checks.at_least("--max-condition", args.max_condition, 1.0)
    checks.output_dir("--out", args.out)


def handle(args: argparse.Namespace) -> int:
    """Run the poses, identify the CoM, print it beside the truth and the model's."""
    check(args)
    from steepwalk.experiments.com_experiment import run_identify_com

    scenario = load_scenario(args.scenario, list(args.set or []))
    out = Path(args.out) if args.out else Path("runs") / f"identify-com-{scenario.name}"
    schedule = _base_schedule(args.quick)
    if args.hold is not None:
        schedule = replace(schedule, hold_s=args.hold)
    r = run_identify_com(scenario, out, schedule, args.forgetting, args.max_condition)
    mm = [f"{1e3 * v:+.1f}" for v in r["com_in_base_m"]]
    tr = [f"{1e3 * v:+.1f}" for v in r["true_com_in_base_m"]]
    md = [f"{1e3 * v:+.1f}" for v in r["model_com_in_base_m"]]
    print(
        f"identified CoM in base [mm]: {mm}  (z {'identified' if r['z_observable'] else 'fixed'})"
    )
    print(f"true (URDF, nominal) [mm]:   {tr}")
    print(f"controller's model [mm]:     {md}")
    print(
        f"error xy {1e3 * r['error_xy_m']:.1f} mm; RLS spread over poses x/y "
        f"{1e3 * r['rls_spread_xy_m'][0]:.1f}/{1e3 * r['rls_spread_xy_m'][1]:.1f} mm; "
        f"3D condition number {r['condition_number_3d']:.3g}; {r['n_samples']} samples, "
        f"{r['n_poses']} poses"
    )
    print(f"outputs in {out}/ (com.json, com_rls.png); use with `steepwalk run --com-file`")
    return 0

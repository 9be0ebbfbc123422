"""``steepwalk feasibility SCENARIO``: static feasibility, the CoM region and theta_max.

The library is :mod:`steepwalk.experiments.feasibility` (its posture:
:mod:`steepwalk.experiments.posture`).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from steepwalk.cli import checks


def register(subparsers) -> None:
    """Add the ``feasibility`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser(
        "feasibility",
        help="static feasibility: the feasible CoM region and the predicted theta_max",
        description="For the scenario's robot and terrain (--set robot.name=..., "
        "terrain.kind=...), the CoM positions where each support of the walk holds still "
        "inside the controller's friction pyramids and the torque limits, and, over --theta, "
        "the largest terrain angle where every support does (with gait.posture=min_torque "
        "the posture is optimised at each angle). Static only: the simulated limit can only "
        "be lower.",
    )
    s.add_argument("scenario", help="a name from `steepwalk list`, or a .toml path")
    s.add_argument(
        "--theta",
        default="",
        help="terrain angles to predict over, deg, comma-separated (default: the scenario's)",
    )
    s.add_argument(
        "--region-step", type=float, default=0.025, help="CoM grid spacing, m (default 0.025)"
    )
    s.add_argument("--no-region", action="store_true", help="skip the CoM region")
    s.add_argument("--out", help="also write the result as JSON to this file")
    s.add_argument(
        "--set", action="append", metavar="SECTION.KEY=VALUE", help="fixed override (repeatable)"
    )
    s.set_defaults(func=handle)


def _thetas(text: str) -> list[float]:
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        checks.fail("--theta", text, "comma-separated angles in degrees, e.g. 50,55,60")
    for v in values:
        checks.in_range("--theta", v, 0.0, 89.0, lo_open=False)
    return values


def check(args: argparse.Namespace) -> None:
    """Reject bad arguments before anything runs.

    Raises:
        ConfigError: a bad scenario or ``--set`` (naming the key), ``--theta`` not angles in
            [0, 89] deg, ``--region-step`` not in (0, 0.2] m, ``--out`` not writable.
    """
    from steepwalk.experiments.config import load_scenario

    args.scenario_obj = load_scenario(args.scenario, args.set or [])
    args.thetas = _thetas(args.theta) or [args.scenario_obj.terrain.theta_deg]
    checks.in_range("--region-step", args.region_step, 0.0, 0.2)
    checks.output_file("--out", args.out)


def handle(args: argparse.Namespace) -> int:
    """Predict, print the tables, write ``--out``."""
    check(args)
    from steepwalk.experiments.feasibility import com_regions, predicted_theta_max, theta_results

    scenario = args.scenario_obj
    out: dict = {"scenario": scenario.name, "overrides": args.set or []}
    results = theta_results(scenario, args.thetas)
    print("| theta deg | worst support's peak torque ratio | feasible | posture |")
    print("|---|---|---|---|")
    for r in results:
        posture = ", ".join(f"{k} {v:.3f}" for k, v in r.posture.items())
        ratio = f"{r.ratio:.3f}" if r.ratio < 10.0 else "no equilibrium in the cones"
        print(f"| {r.theta_deg:g} | {ratio} | {'yes' if r.feasible else 'no'} | {posture} |")
    top = predicted_theta_max(results)
    print(f"predicted theta_max: {'none of those asked' if top is None else f'{top:g} deg'}")
    out["theta"] = [
        {"theta_deg": r.theta_deg, "ratio": r.ratio, "feasible": r.feasible, "posture": r.posture}
        for r in results
    ]
    out["predicted_theta_max_deg"] = top
    if not args.no_region:
        regions = com_regions(scenario, step_m=args.region_step)
        print("\n| support | feasible CoM positions | x range m | y range m |")
        print("|---|---|---|---|")
        out["regions"] = []
        for reg in regions:
            ok = reg.feasible
            iy, ix = ok.nonzero()
            xr = f"{reg.x_m[ix].min():.3f} .. {reg.x_m[ix].max():.3f}" if ix.size else "-"
            yr = f"{reg.y_m[iy].min():.3f} .. {reg.y_m[iy].max():.3f}" if iy.size else "-"
            print(f"| {reg.support} | {int(ok.sum())} of {ok.size} | {xr} | {yr} |")
            out["regions"].append(
                {
                    "support": reg.support,
                    "x_m": reg.x_m.tolist(),
                    "y_m": reg.y_m.tolist(),
                    "feasible": ok.tolist(),
                }  # fmt: skip
            )
    if args.out:
        Path(args.out).write_text(json.dumps(out, indent=1) + "\n")
    return 0

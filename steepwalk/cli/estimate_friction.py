"""``steepwalk estimate-friction [SCENARIO]``: push the feet apart until one slips (section 5.1).

The closed-loop procedure is :mod:`steepwalk.experiments.friction_experiment`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from steepwalk.cli import checks
from steepwalk.experiments.config import load_scenario


def parse_mus(text: str) -> list[float]:
    """The ``--mu-true`` list: comma-separated positive friction coefficients.

    Raises:
        argparse.ArgumentTypeError: text that is not numbers, or a number that is not > 0
            (argparse prints it after the flag's name and exits with code 2).
    """
    try:
        mus = [float(v) for v in text.split(",") if v.strip()]
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"--mu-true {text!r}: comma-separated numbers") from exc
    if not mus or any(not m > 0 for m in mus):
        raise argparse.ArgumentTypeError(f"--mu-true {text!r}: need positive numbers")
    return mus


def register(subparsers) -> None:
    """Add the ``estimate-friction`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser(
        "estimate-friction",
        help="estimate mu by pushing the feet apart until one slips (paper sec. 5.1)",
        description="On flat ground, push each pair of feet apart with a growing internal "
        "force until a foot slips; mu = |f_t|/f_n just before. See docs/identification.md.",
    )
    s.add_argument("scenario", nargs="?", default="flat", help="scenario (default flat)")
    s.add_argument(
        "--mu-true",
        type=parse_mus,
        default=[0.4, 0.6, 0.8, 1.0],
        help="true friction coefficients to test, comma-separated (default 0.4,0.6,0.8,1.0)",
    )
    s.add_argument(
        "--set", action="append", metavar="SECTION.KEY=VALUE", help="override a value (repeatable)"
    )
    s.add_argument("--rate", type=float, default=100.0, help="growth rate of the push, N/s")
    s.add_argument("--out", help="output directory (default runs/estimate-friction/)")
    s.set_defaults(func=handle)


def check(args: argparse.Namespace) -> None:
    """Reject bad arguments before anything runs.

    ``--mu-true`` is parsed by :func:`parse_mus`; the scenario and ``--set`` are checked by
    :func:`~steepwalk.experiments.config.load_scenario`.

    Raises:
        ConfigError: a ``--rate`` that is not > 0, or an ``--out`` that is a file.
    """
    checks.positive("--rate", args.rate, "N/s")
    checks.output_dir("--out", args.out)


def handle(args: argparse.Namespace) -> int:
    """Push until a foot slips for every true mu; exit code 1 if one gave no estimate."""
    check(args)
    from steepwalk.experiments.friction_experiment import (
        PushSchedule,
        friction_table,
        run_estimate_friction,
    )

    scenario = load_scenario(
        args.scenario, ["terrain.kind=flat", "terrain.theta_deg=0"] + list(args.set or [])
    )
    schedule = PushSchedule(rate_n_s=args.rate)
    out = Path(args.out) if args.out else Path("runs") / "estimate-friction"
    rows = run_estimate_friction(scenario, args.mu_true, out, schedule)
    print(friction_table(rows), end="")
    print(f"outputs in {out}/ (friction.json, friction.md)")
    return 0 if all(r["mu_est"] is not None for r in rows) else 1

"""``steepwalk identify-foot RUN_DIR``: the feet's sink per unit load, fitted from a run.

The library is :mod:`steepwalk.experiments.foot_calibration` (the fit itself:
:mod:`steepwalk.identification.foot_compliance`).
"""

from __future__ import annotations

import argparse
import json
from dataclasses import asdict
from pathlib import Path

from steepwalk.cli import checks


def register(subparsers) -> None:
    """Add the ``identify-foot`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser(
        "identify-foot",
        help="fit the feet's sink per unit load from a run (a bench calibration)",
        description="Fit penetration = offset + compliance * normal force over the loaded "
        "stance feet of a finished run (simulator truth: a calibration of the hardware). The "
        "result is what controller.foot_compliance_mm_per_kn wants.",
    )
    s.add_argument("run_dir", help="a `steepwalk run` output directory")
    s.add_argument(
        "--min-force", type=float, default=30.0, help="leave out lighter contacts, N (default 30)"
    )
    s.add_argument("--out", help="also write the fit as JSON to this file")
    s.set_defaults(func=handle)


def check(args: argparse.Namespace) -> None:
    """Reject bad arguments before anything is read.

    ``RUN_DIR`` (its ``log.npz`` and ``summary.json``) and ``--min-force`` (>= 0 N) are checked
    by :func:`~steepwalk.experiments.foot_calibration.foot_compliance_from_run` before it
    reads anything, with messages naming the missing file or the flag.

    Raises:
        ConfigError: ``--out`` is a directory or in a directory that does not exist.
    """
    checks.output_file("--out", args.out)


def handle(args: argparse.Namespace) -> int:
    """Fit the compliance, print it and the ``--set`` that uses it; write ``--out``."""
    check(args)
    from steepwalk.experiments.foot_calibration import foot_compliance_from_run

    fit = foot_compliance_from_run(args.run_dir, args.min_force)
    print(
        f"foot compliance {fit.compliance_mm_per_kn:.2f} mm/kN (offset {fit.offset_mm:.2f} mm, "
        f"residual RMS {fit.rms_residual_mm:.3f} mm, {fit.n_samples} samples at "
        f"{fit.force_range_n[0]:.0f}-{fit.force_range_n[1]:.0f} N)"
    )
    print(f"use it: --set controller.foot_compliance_mm_per_kn={fit.compliance_mm_per_kn:.2f}")
    if args.out:
        Path(args.out).write_text(json.dumps(asdict(fit), indent=2) + "\n")
    return 0

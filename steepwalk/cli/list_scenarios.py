"""``steepwalk list``: the scenarios under ``configs/`` with their descriptions, then the robots.

The robots are those ``--set robot.name=...`` may name (``robot.description.ROBOTS``), each with
its mass, leg length and torque limits as read from its URDF.
"""

from __future__ import annotations

import argparse

from steepwalk.experiments.config import ConfigError, available_scenarios, load_scenario
from steepwalk.robot.description import ROBOT_NAMES, robot_description


def register(subparsers) -> None:
    """Add the ``list`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser("list", help="list the scenarios and the robots")
    s.add_argument("-v", "--verbose", action="store_true", help="also print the file paths")
    s.set_defaults(func=handle)


def handle(args: argparse.Namespace) -> int:
    """Print one line per scenario (name, description), then one per robot; paths with -v."""
    for name, path in available_scenarios().items():
        try:
            desc = load_scenario(name).description
        except ConfigError as exc:  # pragma: no cover - a broken file still gets listed
            desc = f"(invalid: {exc})"
        print(f"{name:22s} {desc}")
        if args.verbose:
            print(f"{'':22s} {path}")
    print()
    print("robots (--set robot.name=NAME; the default is hyq):")
    for name in ROBOT_NAMES:
        d = robot_description(name)
        lo, hi = float(d.torque_limit_nm.min()), float(d.torque_limit_nm.max())
        limits = f"{lo:g} Nm" if lo == hi else f"{lo:g}-{hi:g} Nm"
        print(
            f"{name:22s} {d.title}: {d.mass_kg:.1f} kg, leg {d.leg_length_m:.3f} m, "
            f"joint torque limits {limits} (URDF)"
        )
        if args.verbose:
            print(f"{'':22s} {d.urdf_path}")
    return 0

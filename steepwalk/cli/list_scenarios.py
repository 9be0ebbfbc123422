"""``steepwalk list``: the scenarios under ``configs/`` with their descriptions."""

from __future__ import annotations

import argparse

from steepwalk.experiments.config import ConfigError, available_scenarios, load_scenario


def register(subparsers) -> None:
    """Add the ``list`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser("list", help="list the scenarios")
    s.add_argument("-v", "--verbose", action="store_true", help="also print the file paths")
    s.set_defaults(func=handle)


def handle(args: argparse.Namespace) -> int:
    """Print one line per scenario (name, description), and its path with ``--verbose``."""
    for name, path in available_scenarios().items():
        try:
            desc = load_scenario(name).description
        except ConfigError as exc:  # pragma: no cover - a broken file still gets listed
            desc = f"(invalid: {exc})"
        print(f"{name:22s} {desc}")
        if args.verbose:
            print(f"{'':22s} {path}")
    return 0

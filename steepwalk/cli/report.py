"""``steepwalk report``: the paper's experiments and docs/reproduction.md.

A stand-in: the command is still defined by :mod:`steepwalk.experiments.report` (being
restructured into a package, whose own ``cli/report.py`` replaces this module).
"""

from __future__ import annotations


def register(subparsers) -> None:
    """Add the ``report`` command to the ``steepwalk`` parser's subparsers."""
    from steepwalk.experiments import report

    report.register(subparsers)

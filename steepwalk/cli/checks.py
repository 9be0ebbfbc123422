"""Checks of command-line arguments, run before a command does anything.

Every check raises :class:`~steepwalk.experiments.config.ConfigError` with a message that names
the flag (or the positional argument), the value given and what would be valid, e.g.
``--repeats 0 is invalid: must be >= 1``. :func:`steepwalk.cli.main` prints it and returns 2,
like any other bad input. A flag left at None (not given) passes every check.
"""

from __future__ import annotations

import math
from pathlib import Path

from steepwalk.experiments.config import ConfigError


def fail(flag: str, value: object, valid: str) -> None:
    """Raise the standard message ``<flag> <value> is invalid: <valid>``.

    Raises:
        ConfigError: always.
    """
    raise ConfigError(f"{flag} {value} is invalid: {valid}")


def positive(flag: str, value: float | None, unit: str) -> None:
    """A finite number > 0 (a duration, a rate, ...), in ``unit`` (named in the message).

    Raises:
        ConfigError: ``value`` is zero, negative, infinite or NaN.
    """
    if value is not None and not (math.isfinite(value) and value > 0):
        fail(flag, value, f"must be > 0 {unit}".rstrip())


def at_least(flag: str, value: float | None, lo: float, unit: str = "") -> None:
    """A finite number >= ``lo`` (a count, a force threshold, ...).

    Raises:
        ConfigError: ``value`` is below ``lo``, infinite or NaN.
    """
    if value is not None and not (math.isfinite(value) and value >= lo):
        fail(flag, value, f"must be >= {lo:g} {unit}".rstrip())


def in_range(flag: str, value: float | None, lo: float, hi: float, lo_open: bool = True) -> None:
    """A number in ``(lo, hi]`` (or ``[lo, hi]`` with ``lo_open=False``).

    Raises:
        ConfigError: ``value`` is outside the interval or NaN.
    """
    if value is None:
        return
    above = value > lo if lo_open else value >= lo
    if not (above and value <= hi):
        fail(flag, value, f"must be in {'(' if lo_open else '['}{lo:g}, {hi:g}]")


def existing_dir(flag: str, path: str | Path | None, what: str) -> None:
    """A directory that must exist (``what`` says which one is expected).

    Raises:
        ConfigError: ``path`` does not exist or is not a directory.
    """
    if path is None:
        return
    p = Path(path)
    if not p.exists():
        raise ConfigError(f"{flag} {p}: no such directory (expected {what})")
    if not p.is_dir():
        raise ConfigError(f"{flag} {p} is a file, not a directory (expected {what})")


def existing_file(flag: str, path: str | Path | None, what: str) -> None:
    """A file that must exist (``what`` says which one is expected).

    Raises:
        ConfigError: ``path`` does not exist or is a directory.
    """
    if path is None:
        return
    p = Path(path)
    if not p.exists():
        raise ConfigError(f"{flag} {p}: no such file (expected {what})")
    if p.is_dir():
        raise ConfigError(f"{flag} {p} is a directory, not a file (expected {what})")


def output_dir(flag: str, path: str | Path | None) -> None:
    """A directory to write into: it may be missing (it is created), but not be a file.

    Raises:
        ConfigError: ``path`` is an existing file.
    """
    if path is not None and Path(path).exists() and not Path(path).is_dir():
        raise ConfigError(f"{flag} {path} is a file; give a directory (created if missing)")


def output_file(flag: str, path: str | Path | None) -> None:
    """A file to write: not a directory, in a directory that exists.

    Raises:
        ConfigError: ``path`` is a directory, or its parent directory does not exist.
    """
    if path is None:
        return
    p = Path(path)
    if p.is_dir():
        raise ConfigError(f"{flag} {p} is a directory; give a file name")
    if not p.parent.is_dir():
        raise ConfigError(f"{flag} {p}: the directory {p.parent} does not exist")


def record_extra(record: bool) -> None:
    """``--record`` needs ``rerun-sdk`` (the extra ``[viz]``): the install hint if it is missing."""
    if not record:
        return
    from steepwalk.viz.rerun_recording import require_rerun

    try:
        require_rerun()
    except ValueError as exc:  # the install hint, already naming --record
        raise ConfigError(str(exc)) from exc


__all__ = [
    "at_least",
    "existing_dir",
    "existing_file",
    "fail",
    "in_range",
    "output_dir",
    "output_file",
    "positive",
    "record_extra",
]

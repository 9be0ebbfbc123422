"""Checks shared by every layer's frozen config dataclass (``__post_init__``).

Each check raises :class:`~steepwalk.errors.ConfigError` with the one message format of the
scenario files, ``{key} = {value!r} is invalid: {what is valid}``, where ``key`` is the public
``section.key`` of the TOML files and ``--set``: a config class passes its own section's prefix
(``"gait."``, ``"controller."``, ...). The messages are a contract (tests assert them).
"""

from __future__ import annotations

import math
import typing
from typing import Any

from steepwalk.errors import ConfigError


def fail(key: str, value: Any, valid: str) -> typing.NoReturn:
    """Raise the :class:`ConfigError` of ``key = value``, saying what would be ``valid``."""
    raise ConfigError.invalid(key, value, valid)


def check_range(
    key: str,
    value: float,
    lo: float | None = None,
    hi: float | None = None,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
) -> None:
    """Require a finite ``value`` in [lo, hi] (a bound None is infinite; ``*_open`` excludes it)."""
    ok = math.isfinite(value)
    if lo is not None:
        ok = ok and (value > lo if lo_open else value >= lo)
    if hi is not None:
        ok = ok and (value < hi if hi_open else value <= hi)
    if not ok:
        lo_s = "-inf" if lo is None else f"{lo:g}"
        hi_s = "inf" if hi is None else f"{hi:g}"
        br = ("(" if lo_open or lo is None else "[") + f"{lo_s}, {hi_s}"
        br += ")" if hi_open or hi is None else "]"
        fail(key, value, f"must be a finite number in {br}")


def check_choice(key: str, value: str, choices: tuple[str, ...]) -> None:
    """Require ``value`` to be one of ``choices``."""
    if value not in choices:
        fail(key, value, f"must be one of {', '.join(repr(c) for c in choices)}")


def check_positive_vector(
    key: str, value: tuple[float, ...], n: int, allow_zero: bool = False
) -> None:
    """Require ``n`` finite entries, each > 0 (or >= 0 with ``allow_zero``)."""
    if len(value) != n:
        fail(key, value, f"must have {n} entries")
    for v in value:
        if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
            fail(key, value, "entries must be finite and " + (">= 0" if allow_zero else "> 0"))


__all__ = ["check_choice", "check_positive_vector", "check_range", "fail"]

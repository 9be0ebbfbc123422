"""Numbers and summaries as the report's text: units, ``n/a``, one-line cells."""

from __future__ import annotations

import math
from typing import Any

from steepwalk.experiments.report.outcomes import joint_types, saturated_joints

NOT_RUN = "not run yet"
"""What a claim or section without data reads (followed by its command)."""
QUICK_MARK = "quick: not the paper's full experiment"
"""The mark of every row, figure and header made from ``--quick`` runs."""


def fmt(value: float | None, spec: str, unit: str, scale: float = 1.0) -> str:
    """``value * scale`` with ``spec`` and its unit; ``n/a`` for a missing value."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    text = format(scale * float(value), spec)
    if text.startswith("-") and text.lstrip("-").strip("0.") == "":
        text = text[1:]  # no "-0.000"
    return f"{text} {unit}" if unit else text


def clean(text: str) -> str:
    """One line with its pipes escaped (a table cell)."""
    return " ".join(str(text).replace("|", "\\|").split())


def outcome_text(s: dict[str, Any]) -> str:
    """The outcome of a summary, with the time of a fall or slip."""
    out = s.get("outcome") or "n/a"
    if out in ("fell", "slipped") and s.get("sim_time_s") is not None:
        out += f" at {s['sim_time_s']:.2f} s"
    return out


def walk_text(s: dict[str, Any]) -> str:
    """A walk in one line: outcome, distance, time, steps, largest slip and tilt."""
    return (
        f"{outcome_text(s)}: {fmt(s.get('distance_m'), '.3f', 'm')} in "
        f"{fmt(s.get('sim_time_s'), '.1f', 's')} simulated, {s.get('steps_completed', 'n/a')} "
        f"steps; largest stance slip {fmt(s.get('max_stance_slip_m'), '.1f', 'mm', 1e3)}, "
        f"largest tilt {fmt(s.get('max_base_tilt_deg'), '.1f', 'deg')}"
    )


def sat_text(s: dict[str, Any]) -> str:
    """The joints that saturated in a run (types, names, share of cycles)."""
    names = saturated_joints(s.get("saturated_joint_cycles"))
    if not names:
        return "no joint saturated"
    return (
        f"saturated {', '.join(joint_types(names))} ({', '.join(names)}; "
        f"{fmt(s.get('torque_saturation_fraction'), '.1f', '%', 100)} of cycles)"
    )


__all__ = ["NOT_RUN", "QUICK_MARK", "clean", "fmt", "outcome_text", "sat_text", "walk_text"]

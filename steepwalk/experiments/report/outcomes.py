"""What a run's summary says about a claim: survived or not, the tolerated band, saturated joints.

Summaries are the ``summary.json`` dicts of :mod:`steepwalk.experiments.runner`; sweep rows are
``(swept value, summary)`` pairs sorted by value.
"""

from __future__ import annotations

from typing import Any

from steepwalk.robot.legs import JOINT_NAMES

STALL_FRACTION = 0.5
"""A shortened run that covered less than this fraction of its sweep's farthest run stalled."""


def survived(s: dict[str, Any], quick: bool, reach_m: float | None = None) -> bool:
    """A run that walked: completed, or in quick mode cut by its time limit while walking.

    Args:
        s: the run's summary (``outcome``, ``distance_m``).
        quick: shortened runs; a ``timeout`` may then count.
        reach_m: the distance of the farthest run it is compared with (a sweep's), m; a
            timed-out run that covered less than :data:`STALL_FRACTION` of it stalled and did
            not survive.
    """
    outcome = s.get("outcome")
    if outcome == "completed":
        return True
    if not (quick and outcome == "timeout"):
        return False
    return not stalled(s, reach_m)


def stalled(s: dict[str, Any], reach_m: float | None) -> bool:
    """A timed-out run that covered less than :data:`STALL_FRACTION` of ``reach_m`` (m)."""
    if s.get("outcome") != "timeout" or reach_m is None or reach_m <= 0.0:
        return False
    return (s.get("distance_m") or 0.0) < STALL_FRACTION * reach_m


def sweep_reach(rows: list[tuple[Any, dict[str, Any]]]) -> float | None:
    """The distance of the farthest run among ``(value, summary)`` rows, m (None if none)."""
    d = [s["distance_m"] for _, s in rows if s.get("distance_m") is not None]
    return max(d) if d else None


def tolerated_range(
    rows: list[tuple[float, dict[str, Any]]], quick: bool
) -> tuple[float, float] | None:
    """The widest interval of swept values around 0 in which every run survived (and walked).

    Returns:
        ``(lo, hi)`` (lo <= 0 <= hi), or None if there is no run at 0 or it failed.
    """
    values = [v for v, _ in rows]
    reach = sweep_reach(rows)
    ok = {v: survived(s, quick, reach) for v, s in rows}
    if 0.0 not in ok or not ok[0.0]:
        return None
    i0 = values.index(0.0)
    lo = hi = 0.0
    for v in reversed(values[:i0]):
        if not ok[v]:
            break
        lo = v
    for v in values[i0 + 1 :]:
        if not ok[v]:
            break
        hi = v
    return lo, hi


def saturated_joints(cycles: list[int] | None) -> list[str]:
    """Names of the joints that saturated (``saturated_joint_cycles`` > 0), most cycles first."""
    if not cycles:
        return []
    pairs = [(int(c), n) for c, n in zip(cycles, JOINT_NAMES, strict=True) if c and c > 0]
    return [n for _, n in sorted(pairs, key=lambda p: -p[0])]


def joint_types(names: list[str]) -> list[str]:
    """The joint types (HAA, HFE, KFE) among joint names, in order of first appearance."""
    out: list[str] = []
    for n in names:
        t = n.split("_", 1)[1]
        if t not in out:
            out.append(t)
    return out


def shortened(s: dict[str, Any]) -> str:
    """A note when a single run stopped at a time limit shorter than its scenario's, else ""."""
    limit = (s.get("config") or {}).get("task", {}).get("duration_s")
    t = s.get("sim_time_s")
    if s.get("outcome") == "timeout" and limit is not None and t is not None and t < limit - 1e-6:
        return f"run cut at {t:g} s of the scenario's {limit:g} s"
    return ""


def by_value(records: list[dict[str, Any]], key: str) -> list[tuple[float, dict[str, Any]]]:
    """``(value of the override key, summary)`` of the sweep records that set it, by value."""
    rows = [(float(r["overrides"][key]), r["summary"]) for r in records
            if key in r.get("overrides", {})]  # fmt: skip
    return sorted(rows, key=lambda p: p[0])


def theta_rows(records: list[dict[str, Any]]) -> list[tuple[tuple[float, str], dict[str, Any]]]:
    """``((theta in deg, torque limits "on"/"off"), summary)`` of the theta sweep, sorted."""
    out = []
    for r in records:
        ov = r.get("overrides", {})
        if "terrain.theta_deg" in ov:
            key = (float(ov["terrain.theta_deg"]), ov.get("robot.torque_limits", "on"))
            out.append((key, r["summary"]))
    return sorted(out, key=lambda p: p[0])


__all__ = [
    "STALL_FRACTION",
    "by_value",
    "joint_types",
    "saturated_joints",
    "shortened",
    "stalled",
    "survived",
    "sweep_reach",
    "theta_rows",
    "tolerated_range",
]

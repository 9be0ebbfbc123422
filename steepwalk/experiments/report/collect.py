"""Collection: what exists on disk, read into a :class:`ReportData`.

:func:`collect_results` looks first for the data directory's layout (``DIR/<key>/``, the file
of each experiment's kind) and otherwise anywhere under ``DIR``: a ``summary.json`` whose
configuration equals a planned run's (scenario file plus that run's overrides; the time limit
may differ, :func:`classify_summary`), a sweep (``results.jsonl`` with ``sweep.json``) over the
same keys, and ``compare.json``, ``com.json``, ``friction.json``, ``bench.json`` files whose
content is of their kind. Newer files win.
"""

from __future__ import annotations

import json
import math
from collections.abc import Collection
from pathlib import Path
from typing import Any

from steepwalk.experiments.config import ConfigError
from steepwalk.experiments.report.data import MANIFEST, ReportData, load_records, read_json
from steepwalk.experiments.report.kinds import ExperimentKind, kind_of
from steepwalk.experiments.report.plan import Plan


def _flat(d: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """A nested dict as ``{"section.key": value}``."""
    out: dict[str, Any] = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


_IGNORED_KEYS = {"name", "description", "task.duration_s"}
"""Keys of a scenario that do not make two runs different experiments."""


def config_matches(config: dict[str, Any], expected: dict[str, Any], free: Collection[str]) -> bool:
    """True when two scenario dicts agree on every key but the time limit and ``free`` keys."""
    a = _flat(json.loads(json.dumps(config, default=list)))
    b = _flat(json.loads(json.dumps(expected, default=list)))
    keys = (set(a) | set(b)) - _IGNORED_KEYS - set(free)
    return all(a.get(k) == b.get(k) for k in keys)


def classify_summary(summary: dict[str, Any], plan: Plan) -> str | None:
    """The planned run a ``summary.json`` is an instance of, or None.

    The configuration must equal the planned run's scenario with its overrides (the time limit
    aside). A run with the controller's CoM offset set from an identified ``com.json`` counts as
    ``com_identified`` when the offset is under 1 cm and not zero.
    """
    from steepwalk.experiments.config import load_scenario

    cfg = summary.get("config")
    if not isinstance(cfg, dict):
        return None
    offsets = ("controller.com_offset_x_m", "controller.com_offset_y_m")
    for key, exp in plan.items():
        if not kind_of(exp.kind).matched_by_config:
            continue
        try:
            expected = load_scenario(exp.scenario, list(exp.overrides)).to_dict()
        except ConfigError:
            continue
        if exp.com_file_of:
            c = cfg.get("controller", {})
            off = math.hypot(c.get("com_offset_x_m", 0.0), c.get("com_offset_y_m", 0.0))
            if 0.0 < off < 0.01 and config_matches(cfg, expected, offsets):
                return key
        elif config_matches(cfg, expected, ()):
            return key
    return None


_SWEEP_KEYS = {
    "theta_sweep": {"terrain.theta_deg", "robot.torque_limits"},
    "slope_error_sweep": {"controller.slope_error_deg"},
    "normal_error_sweep": {"controller.normal_error_deg"},
    "mu_sweep": {"controller.mu"},
    "compare": {"controller.kind"},
}
"""Experiment key -> the override keys its sweep varies (how a sweep found elsewhere is named)."""


def _sweep_key(sweep_dir: Path) -> str | None:
    """The experiment a sweep directory holds, by the keys it sweeps (None: none of ours)."""
    spec = read_json(sweep_dir / "sweep.json") or {}
    keys = set(spec.get("swept_keys") or [])
    if not keys:
        recs = load_records(sweep_dir)
        keys = set().union(*(r.get("overrides", {}).keys() for r in recs)) if recs else set()
    for key, want in _SWEEP_KEYS.items():
        if keys == want:
            return key
    return None


def log_tracking(log_path: Path) -> dict[str, float]:
    """LF force and trunk orientation tracking errors of a run's ``log.npz`` (see ReportData)."""
    import numpy as np

    from steepwalk.experiments.run_log import load_log
    from steepwalk.robot.legs import LEGS

    try:
        log, _ = load_log(log_path)
    except (OSError, KeyError, ValueError):
        return {}
    out: dict[str, float] = {}
    i = LEGS.index("LF")
    if {"f_des_in_world", "f_meas_in_world", "stance_true"} <= set(log):
        m = log["stance_true"][:, i] > 0.5
        if m.any():
            e = log["f_des_in_world"][m, i] - log["f_meas_in_world"][m, i]
            out["lf_force_rms_n"] = float(np.sqrt(np.mean(np.sum(e**2, axis=1))))
    if {"rpy_des_rad", "rpy_true_rad"} <= set(log) and len(log["rpy_des_rad"]):
        d = log["rpy_des_rad"] - log["rpy_true_rad"]
        d = (d + np.pi) % (2 * np.pi) - np.pi
        out["orientation_rms_deg"] = float(np.degrees(np.sqrt(np.mean(np.sum(d**2, axis=1)))))
    return out


def _take(
    data: ReportData, kind: ExperimentKind, key: str, path: Path, value: Any, in_layout: bool
) -> bool:
    """Store ``value`` read from ``path`` as experiment ``key``'s result if its kind accepts it."""
    if not kind.accepts(value, in_layout):
        return False
    kind.store(data, key, kind.result(value))
    data.sources[key] = str(path)
    return True


def _read_layout(data: ReportData, root: Path, plan: Plan) -> None:
    """The data directory's own layout: ``root/<key>/<the kind's output file>``."""
    for key, exp in plan.items():
        kind = kind_of(exp.kind)
        path = root / key / kind.output
        if path.is_file():
            _take(data, kind, key, path, kind.read(path), in_layout=True)


def _take_found(data: ReportData, plan: Plan, missing: list[str], path: Path) -> None:
    """A result file found outside the layout: the missing experiment it belongs to, if any."""
    candidates = [k for k in missing if kind_of(plan[k].kind).output == path.name]
    if not candidates:
        return
    kind = kind_of(plan[candidates[0]].kind)
    value = kind.read(path)
    if kind.matched_by_config:
        key = classify_summary(value, plan) if isinstance(value, dict) else None
    else:
        key = candidates[0]
    if key in candidates and _take(data, kind, key, path, value, in_layout=False):
        missing.remove(key)


def _search_tree(data: ReportData, root: Path, plan: Plan, missing: list[str]) -> None:
    """Anywhere under ``root``: result files (newest first) and sweep directories."""
    sweep_dirs = {p.parent for p in root.rglob("results.jsonl")}
    for p in sorted(root.rglob("*.json"), key=lambda p: -p.stat().st_mtime):
        if not any(s in p.parents for s in sweep_dirs):  # a sweep's own runs are not ours
            _take_found(data, plan, missing, p)
    for d in sorted(sweep_dirs):
        key = _sweep_key(d)
        if key is None or key not in missing:
            continue
        recs = load_records(d)
        if not recs:
            continue
        kind = kind_of(plan[key].kind)
        kind.store(data, key, kind.from_records(recs))
        data.sources[key] = str(d / "results.jsonl")
        missing.remove(key)


def collect_results(
    root: Path | str, plan: Plan, quick: bool | None = None
) -> tuple[ReportData, dict[str, Path]]:
    """Read what exists under ``root`` into a :class:`ReportData`.

    Args:
        root: the data directory of ``steepwalk report``, or any tree of earlier outputs.
        plan: the experiments to look for.
        quick: whether the data are quick runs; None reads it from ``root/report.json``
            (False when absent).

    Returns:
        The data, and the directories of the single runs and of the CoM identification found
        (for their figures).
    """
    root = Path(root)
    manifest = read_json(root / MANIFEST) or {}
    data = ReportData(quick=bool(manifest.get("quick", False)) if quick is None else quick)
    _read_layout(data, root, plan)
    missing = [k for k in plan if k not in data.sources]
    if missing and root.is_dir():
        _search_tree(data, root, plan, missing)
    run_dirs = {
        key: Path(source).parent
        for key, source in data.sources.items()
        if kind_of(plan[key].kind).keeps_dir
    }
    if "groove50" in run_dirs and (run_dirs["groove50"] / "log.npz").is_file():
        data.tracking = log_tracking(run_dirs["groove50"] / "log.npz")
    return data, run_dirs


__all__ = ["classify_summary", "collect_results", "config_matches", "log_tracking"]

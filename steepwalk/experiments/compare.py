"""``steepwalk compare``: the paper's controller against its three baselines (section 4.2.4).

One scenario, four runs that differ only in ``controller.kind``:

* ``wbc``: the paper's whole-body controller (GRF QP, eqs. 7-11);
* ``joint_pd``: baseline 1, high-gain joint PD (K = 500 Nm/rad, D = 6 Nms/rad);
* ``wbc_flat``: baseline 2, the same WBC told theta = 0 (contact normals assumed vertical);
* ``pd_gravity``: baseline 3, low-gain PD (K = 150, D = 3) plus floating-base gravity
  compensation, eq. (15).

The four runs are a sweep (:func:`~steepwalk.experiments.sweep.run_sweep`) with a grid over
``controller.kind``: ``results.jsonl`` in the output directory makes a rerun of the same command
resume, and ``--workers N`` runs them as Ray tasks. The default, ``--workers 0``, runs them one
after the other in this process (no Ray needed; on a 2-core machine busy with other simulations
that is also the faster choice).

Outputs in ``DIR`` (default ``runs/compare-<scenario>/``): ``compare.md`` (the table),
``compare.json`` (``{"scenario", "duration_s", "rows": [...]}``, one row per controller with the
keys of :func:`compare_rows`), and the sweep's own ``sweep.json``, ``results.jsonl`` and
``runs/<run-id>/{summary.json, log.npz}``.

The time to slip or fall is the simulated time at which the run ended, ``sim_time_s``, when
its outcome is ``fell`` or ``slipped`` (the runner stops at the first failure); otherwise
there is none.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from steepwalk.experiments.config import ConfigError
from steepwalk.experiments.sweep import expand, load_results, make_spec, run_sweep

CONTROLLERS: tuple[str, ...] = ("wbc", "joint_pd", "wbc_flat", "pd_gravity")
"""The values of ``controller.kind`` compared, the paper's controller first."""

CONTROLLER_LABELS: dict[str, str] = {
    "wbc": "the paper's QP controller",
    "joint_pd": "baseline 1: joint PD, K 500 Nm/rad, D 6 Nms/rad",
    "wbc_flat": "baseline 2: the QP controller told theta = 0",
    "pd_gravity": "baseline 3: PD, K 150, D 3, + gravity compensation, eq. 15",
}
"""One-line description of each controller, for tables."""

FAILURE_OUTCOMES: tuple[str, ...] = ("fell", "slipped")
"""Outcomes that end a run early; their ``sim_time_s`` is the time to failure."""

COMPARE_JSON = "compare.json"
COMPARE_MD = "compare.md"


def time_to_failure_s(summary: dict[str, Any]) -> float | None:
    """Simulated time at which the run slipped or fell, s; None if it did neither."""
    if summary.get("outcome") in FAILURE_OUTCOMES and summary.get("sim_time_s") is not None:
        return float(summary["sim_time_s"])
    return None


def compare_rows(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per controller, in :data:`CONTROLLERS` order, from sweep records.

    Args:
        records: ``results.jsonl`` records (each with ``overrides`` and ``summary``); a
            controller without a record gets a row with ``outcome`` None.

    Returns:
        Rows with ``controller``, ``label``, ``outcome``, ``outcome_reason``,
        ``time_to_failure_s`` (s or None), ``max_stance_slip_m`` (m), ``max_base_tilt_deg``
        (deg), ``distance_m`` (m), ``steps_completed``, ``sim_time_s`` (s), ``run_id``.
    """
    by_kind: dict[str, dict[str, Any]] = {}
    for rec in records:
        kind = rec.get("overrides", {}).get("controller.kind") or rec.get("summary", {}).get(
            "controller"
        )
        if kind in CONTROLLERS:
            by_kind[kind] = rec
    rows = []
    for kind in CONTROLLERS:
        rec = by_kind.get(kind)
        s = rec["summary"] if rec else {}
        rows.append(
            {
                "controller": kind,
                "label": CONTROLLER_LABELS[kind],
                "outcome": s.get("outcome"),
                "outcome_reason": s.get("outcome_reason") or "",
                "time_to_failure_s": time_to_failure_s(s),
                "max_stance_slip_m": s.get("max_stance_slip_m"),
                "max_base_tilt_deg": s.get("max_base_tilt_deg"),
                "distance_m": s.get("distance_m"),
                "steps_completed": s.get("steps_completed"),
                "sim_time_s": s.get("sim_time_s"),
                "run_id": rec.get("run_id") if rec else None,
            }
        )
    return rows


def _num(value: float | None, fmt: str, unit: str, scale: float = 1.0) -> str:
    if value is None:
        return "-"
    return f"{format(scale * float(value), fmt)} {unit}"


def compare_table(rows: list[dict[str, Any]]) -> str:
    """The rows as a markdown table (units in every cell)."""
    lines = [
        "| controller | what | outcome | time to slip/fall | largest stance slip | largest tilt "
        "| distance | steps |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        ttf = r["time_to_failure_s"]
        ttf_s = _num(ttf, ".2f", "s") if ttf is not None else ("-" if r["outcome"] else "")
        steps = "-" if r["steps_completed"] is None else str(r["steps_completed"])
        lines.append(
            f"| {r['controller']} | {r['label']} | {r['outcome'] or 'not run yet'} | {ttf_s} | "
            f"{_num(r['max_stance_slip_m'], '.2f', 'mm', 1e3)} | "
            f"{_num(r['max_base_tilt_deg'], '.1f', 'deg')} | "
            f"{_num(r['distance_m'], '.3f', 'm')} | {steps} |"
        )
    return "\n".join(lines) + "\n"


def compare_markdown(rows: list[dict[str, Any]], scenario: str, duration_s: float | None) -> str:
    """``compare.md``: a title, what was run, the table and the failure reasons."""
    dur = "the scenario's own time limit" if duration_s is None else f"{duration_s:g} s simulated"
    out = [
        f"# Controller comparison: {scenario}",
        "",
        f"Each controller ran `{scenario}` for {dur} (paper section 4.2.4). The time to slip or "
        "fall is the simulated time at which the run stopped on that failure.",
        "",
        compare_table(rows),
    ]
    reasons = [f"- {r['controller']}: {r['outcome_reason']}" for r in rows if r["outcome_reason"]]
    if reasons:
        out += ["Failure reasons:", "", *reasons, ""]
    return "\n".join(out)


def run_compare(
    scenario: str,
    out_dir: Path | str,
    duration_s: float | None = None,
    workers: int = 0,
    fixed: list[str] | tuple[str, ...] = (),
    progress: bool = True,
    run_fn=None,
) -> list[dict[str, Any]]:
    """Run the four controllers on ``scenario``; write ``compare.md`` and ``compare.json``.

    Args:
        scenario: scenario name or ``.toml`` path.
        out_dir: output directory (the sweep's directory too).
        duration_s: simulated time limit of each run, s (None: the scenario's).
        workers: ``0`` in this process; ``N`` at most N Ray tasks at once.
        fixed: extra ``section.key=value`` overrides applied to every run.
        progress: show the sweep's progress bar.
        run_fn: replaces ``run_scenario`` (tests).

    Returns:
        The rows of :func:`compare_rows`.

    Raises:
        ConfigError: a bad scenario, override or duration.
    """
    for t in fixed:
        if t.split("=", 1)[0].strip() == "controller.kind":
            raise ConfigError(f"--set {t!r}: compare sweeps controller.kind itself")
    spec = make_spec(
        scenario,
        grid=["controller.kind=" + ",".join(CONTROLLERS)],
        fixed=list(fixed),
        duration_s=duration_s,
    )
    out_dir = Path(out_dir)
    run_sweep(spec, out_dir, workers=workers, progress=progress, run_fn=run_fn)
    # Only this spec's runs: the directory may also hold runs of another duration.
    ids = {r.run_id for r in expand(spec)}
    records = [r for r in load_results(out_dir) if r["run_id"] in ids]
    rows = compare_rows(records)
    (out_dir / COMPARE_JSON).write_text(
        json.dumps(
            {"scenario": scenario, "duration_s": duration_s, "fixed": list(fixed), "rows": rows},
            indent=2,
        )
    )
    (out_dir / COMPARE_MD).write_text(compare_markdown(rows, scenario, duration_s))
    return rows


__all__ = [
    "CONTROLLERS",
    "CONTROLLER_LABELS",
    "compare_markdown",
    "compare_rows",
    "compare_table",
    "run_compare",
    "time_to_failure_s",
]

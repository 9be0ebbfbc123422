"""What the report shows, as read from disk: :class:`ReportData`, and the readers of its files."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

MANIFEST = "report.json"
"""File in a data directory recording the mode it was made in: ``{"quick", "duration_s"}``."""


@dataclass
class ReportData:
    """Everything the report shows, as read from disk (the input of the rendering).

    Attributes:
        quick: the data come from ``--quick`` runs.
        runs: experiment key -> the run's ``summary.json`` dict (``groove50``, ``groove60``,
            ``groove60_nolimits``, ``com_offset``, ``com_identified``).
        sweeps: experiment key -> ``results.jsonl`` records (``theta_sweep``,
            ``slope_error_sweep``, ``normal_error_sweep``, ``mu_sweep``), each with
            ``overrides`` and ``summary``.
        compare: rows of :func:`steepwalk.experiments.compare.compare_rows`, or None.
        identify_com: ``com.json`` of ``identify-com``, or None.
        friction: rows of ``friction.json`` of ``estimate-friction``, or None.
        bench: ``{"qp": rows, "cycle": rows, "repeats": n}`` (rows of
            :func:`~steepwalk.experiments.bench.qp_bench_rows` and ``cycle_bench_rows``), or None.
        tracking: measures of the groove50 log: ``lf_force_rms_n`` (LF desired vs measured
            contact force in stance, N), ``orientation_rms_deg`` (trunk roll/pitch/yaw error,
            deg).
        sources: experiment key -> where its data were read (for the provenance list).
    """

    quick: bool = False
    runs: dict[str, dict[str, Any]] = field(default_factory=dict)
    sweeps: dict[str, list[dict[str, Any]]] = field(default_factory=dict)
    compare: list[dict[str, Any]] | None = None
    identify_com: dict[str, Any] | None = None
    friction: list[dict[str, Any]] | None = None
    bench: dict[str, Any] | None = None
    tracking: dict[str, float] = field(default_factory=dict)
    sources: dict[str, str] = field(default_factory=dict)


def read_json(path: Path) -> Any:
    """The JSON content of ``path``, or None when it is missing or not JSON."""
    try:
        return json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None


def load_records(sweep_dir: Path) -> list[dict[str, Any]]:
    """The records of a sweep directory's ``results.jsonl`` (empty when there are none)."""
    from steepwalk.experiments.sweep import load_results

    return load_results(sweep_dir)


__all__ = ["MANIFEST", "ReportData", "load_records", "read_json"]

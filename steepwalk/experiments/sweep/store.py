"""The sweep directory on disk: ``sweep.json``, ``results.jsonl`` and ``runs/<run-id>/``.

``results.jsonl`` holds one JSON object per finished run, appended (flushed and fsynced) as soon
as the run finishes; resuming reads it back (:func:`load_results`) and skips the run ids found.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from steepwalk.experiments.sweep.spec import Run, SweepSpec

RESULTS_FILE = "results.jsonl"
SPEC_FILE = "sweep.json"
RUNS_DIR = "runs"


def _json_default(o: Any) -> Any:
    if hasattr(o, "item"):
        return o.item()
    if hasattr(o, "tolist"):
        return o.tolist()
    if isinstance(o, tuple | set):
        return list(o)
    return str(o)


def load_results(path: Path | str) -> list[dict[str, Any]]:
    """Records of ``results.jsonl``, the last one per run id, in file order.

    Lines that do not parse (a line cut short when a sweep was killed mid-write) are skipped.
    """
    path = Path(path)
    if path.is_dir():
        path = path / RESULTS_FILE
    if not path.is_file():
        return []
    by_id: dict[str, dict[str, Any]] = {}
    for line in path.read_text().splitlines():
        line = line.strip()
        if not line:
            continue
        try:
            rec = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(rec, dict) and "run_id" in rec:
            by_id.pop(rec["run_id"], None)
            by_id[rec["run_id"]] = rec
    return list(by_id.values())


class ResultsWriter:
    """Appends records to ``results.jsonl``, one line each, flushed and fsynced at once."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        needs_newline = False
        if self.path.is_file() and self.path.stat().st_size > 0:
            with self.path.open("rb") as f:
                f.seek(-1, os.SEEK_END)
                needs_newline = f.read(1) != b"\n"
        self._f = self.path.open("a", encoding="utf-8")
        if needs_newline:  # a line cut short by a kill: end it so the next record stands alone
            self._f.write("\n")

    def append(self, record: dict[str, Any]) -> None:
        """Write one record as a line and push it to the disk."""
        self._f.write(json.dumps(record, default=_json_default) + "\n")
        self._f.flush()
        os.fsync(self._f.fileno())

    def close(self) -> None:
        """Close the file."""
        self._f.close()


def store_files(out_dir: Path, run: Run, files: dict[str, bytes]) -> None:
    """Write a run's output files (name -> bytes) into ``out_dir/runs/<run-id>/``."""
    d = out_dir / RUNS_DIR / run.run_id
    d.mkdir(parents=True, exist_ok=True)
    for name, data in files.items():
        (d / name).write_bytes(data)


def write_spec(out_dir: Path, spec: SweepSpec, runs: list[Run], extra: dict[str, Any]) -> None:
    """Write ``sweep.json`` atomically: the spec, the swept keys, ``extra`` and every run."""
    data = {"spec": spec.to_dict(), "swept_keys": spec.swept_keys, **extra}
    data["runs"] = [{"run_id": r.run_id, "overrides": r.overrides, "seed": r.seed} for r in runs]
    tmp = out_dir / (SPEC_FILE + ".tmp")
    tmp.write_text(json.dumps(data, indent=2, default=_json_default))
    os.replace(tmp, out_dir / SPEC_FILE)


__all__ = [
    "RESULTS_FILE",
    "RUNS_DIR",
    "SPEC_FILE",
    "ResultsWriter",
    "load_results",
    "store_files",
    "write_spec",
]

"""The sweep itself: expand and validate the spec, skip what is done, run the rest, record it.

Runs execute as Ray tasks (:mod:`~steepwalk.experiments.sweep.ray_pool`) or, with
``workers=0``, one after the other in this process (no Ray needed); every finished run is
recorded at once (:mod:`~steepwalk.experiments.sweep.store`), so an interrupted sweep resumes
where it stopped.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from steepwalk.experiments.config import ConfigError
from steepwalk.experiments.sweep.one_run import RunFn, execute_run
from steepwalk.experiments.sweep.ray_pool import import_ray, run_on_ray
from steepwalk.experiments.sweep.spec import Run, SweepSpec, expand, validate
from steepwalk.experiments.sweep.store import (
    RESULTS_FILE,
    ResultsWriter,
    load_results,
    store_files,
    write_spec,
)


@dataclass
class SweepResult:
    """What :func:`run_sweep` did.

    Attributes:
        out_dir: the sweep directory.
        n_runs: runs in the spec.
        skipped: runs already in ``results.jsonl`` (not run again).
        records: records of the runs executed this time.
        wall_time_s: wall time of this invocation, s (validation and Ray start-up included).
    """

    out_dir: Path
    n_runs: int
    skipped: int
    records: list[dict[str, Any]]
    wall_time_s: float

    @property
    def failed(self) -> int:
        """Runs of this invocation that crashed or exceeded their wall-time limit."""
        return sum(bool(r.get("failed")) for r in self.records)


class _Recorder:
    """Stores each finished run (files, ``results.jsonl`` line) and advances the progress bar."""

    def __init__(self, out_dir: Path, n_todo: int, progress: bool) -> None:
        from tqdm import tqdm

        self.out_dir = out_dir
        self.records: list[dict[str, Any]] = []
        self.failed = 0
        self.bar = tqdm(total=n_todo, unit="run", disable=not progress, dynamic_ncols=True)
        self.writer = ResultsWriter(out_dir / RESULTS_FILE)
        self.bar.set_postfix_str(f"done 0, failed 0, remaining {n_todo}")

    def finish(self, run: Run, record: dict[str, Any], files: dict[str, bytes]) -> None:
        """Record one finished run (its files first, then its line)."""
        if files:
            store_files(self.out_dir, run, files)
        self.writer.append(record)
        self.records.append(record)
        self.failed += bool(record.get("failed"))
        left = self.bar.total - self.bar.n - 1
        self.bar.set_postfix_str(
            f"done {len(self.records)}, failed {self.failed}, remaining {left}", refresh=False
        )
        self.bar.update(1)

    def close(self) -> None:
        """Close the bar and the results file."""
        self.bar.close()
        self.writer.close()


def _check_execution(workers: int | None, run_timeout_s: float | None) -> None:
    if workers is not None and workers < 0:
        raise ConfigError(f"--workers {workers} is invalid: must be >= 0")
    if run_timeout_s is not None and not run_timeout_s > 0:
        raise ConfigError(f"--run-timeout {run_timeout_s} is invalid: must be > 0 s")


def _runs_to_do(
    out_dir: Path, spec: SweepSpec, runs: list[Run], run_timeout_s: float | None, retry: bool
) -> list[Run]:
    """Create the sweep directory, (re)write ``sweep.json``; the runs not yet recorded."""
    out_dir.mkdir(parents=True, exist_ok=True)
    previous = load_results(out_dir / RESULTS_FILE)
    done_ids = {r["run_id"] for r in previous if not (retry and r.get("failed"))}
    todo = [r for r in runs if r.run_id not in done_ids]
    write_spec(out_dir, spec, runs, {"run_timeout_s": run_timeout_s, "command": " ".join(sys.argv)})
    return todo


def run_sweep(
    spec: SweepSpec,
    out_dir: Path | str,
    workers: int | None = None,
    address: str | None = None,
    run_timeout_s: float | None = None,
    run_fn: RunFn | None = None,
    progress: bool = True,
    retry_failed: bool = False,
) -> SweepResult:
    """Expand, validate and execute a sweep; resume from ``out_dir/results.jsonl``.

    Args:
        spec: what to sweep.
        out_dir: the sweep directory (created).
        workers: ``0`` runs in this process without Ray; ``N`` runs at most N runs at once;
            None runs as many at once as the Ray cluster has CPUs.
        address: Ray cluster to join (``ray.init(address=...)``); None starts a local instance
            with ``os.cpu_count()`` CPUs (an instance already initialised in this process is
            reused).
        run_timeout_s: wall-time limit per run, s (None: no limit).
        run_fn: replaces ``run_scenario`` (tests); same signature.
        progress: show the progress bar on stderr.
        retry_failed: run again the runs recorded as failed (crashed or over their wall-time
            limit).

    Raises:
        ConfigError: an invalid spec or override set (before anything runs).
        RayUnavailableError: ``workers != 0`` and Ray is not installed.
    """
    t0 = time.perf_counter()
    _check_execution(workers, run_timeout_s)
    runs = expand(spec)
    validate(runs)
    ray = import_ray() if workers != 0 else None
    out_dir = Path(out_dir)
    todo = _runs_to_do(out_dir, spec, runs, run_timeout_s, retry_failed)
    skipped = len(runs) - len(todo)
    if skipped and progress:
        print(f"{skipped} of {len(runs)} runs already in {out_dir / RESULTS_FILE}", file=sys.stderr)
    recorder = _Recorder(out_dir, len(todo), progress)
    try:
        if ray is None:
            for run in todo:
                record, files = execute_run(run, run_timeout_s, run_fn)
                recorder.finish(run, record, files)
        else:
            run_on_ray(ray, todo, workers, address, run_timeout_s, run_fn, recorder.finish)
    finally:
        recorder.close()
    return SweepResult(out_dir, len(runs), skipped, recorder.records, time.perf_counter() - t0)


__all__ = ["SweepResult", "run_sweep"]

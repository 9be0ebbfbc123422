"""Parameter sweeps: many :func:`~steepwalk.experiments.runner.run_scenario` runs, on Ray.

A sweep spec expands into runs::

    grid combinations (cartesian product of every ``--grid key=v1,v2,...``)
      x random samples (``--samples N`` uniform draws of every ``--random key=lo:hi``, seeded)
      x seeds (``--seeds K``: ``nuisance.seed`` = 0 .. K-1)

Each run is one ``run_scenario`` call with ``--set`` overrides, then the run's swept values, then
``nuisance.seed``. Every run's override set is validated with
:func:`~steepwalk.experiments.config.load_scenario` before anything is launched, so a bad key or
value fails at once with the :class:`~steepwalk.experiments.config.ConfigError` message.

Runs execute as Ray tasks (one CPU each) on a local Ray instance, or on an existing cluster with
``address``; ``workers=0`` runs them one after the other in this process (no Ray needed).

Outputs in the sweep directory ``DIR``:

* ``sweep.json``: the spec and the list of runs (id, swept overrides, seed).
* ``results.jsonl``: one JSON object per finished run, appended (flushed and fsynced) as soon as
  the run finishes: ``run_id``, ``scenario``, ``overrides`` (swept key -> value string), ``seed``,
  ``fixed_overrides``, ``controller_mu``, ``terrain_mu``, ``host``, ``finished_at`` and
  ``summary`` (the run's summary without its ``config`` entry; a run that crashed or exceeded
  its wall-time limit has outcome ``error`` or ``timeout`` and the message in
  ``outcome_reason``).
* ``runs/<run-id>/summary.json`` and ``log.npz`` of each run that got as far as writing them.

A run id is a stable hash of the scenario name, the full override list and the seed, so running
the same command again skips every run already in ``results.jsonl``: an interrupted sweep
resumes where it stopped.
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import itertools
import json
import math
import os
import signal
import socket
import sys
import tempfile
import time
import traceback
import typing
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from steepwalk.errors import SweepError
from steepwalk.experiments.config import SECTIONS, ConfigError, load_scenario, parse_override
from steepwalk.experiments.metrics import SUMMARY_FIELDS as CONTRACT_FIELDS

SEED_KEY = "nuisance.seed"
RESULTS_FILE = "results.jsonl"
SPEC_FILE = "sweep.json"
RUNS_DIR = "runs"
RUN_FILES = ("summary.json", "log.npz")
INSTALL_HINT = (
    "sweeps on Ray need the optional extra: pip install 'steepwalk[cluster]' "
    "(or pip install 'ray[default]>=2.9,<3'); --workers 0 runs the sweep in-process without Ray"
)
#: The summary fields every record has, also for runs that never produced a summary.
SUMMARY_FIELDS = (*CONTRACT_FIELDS, "outcome_reason")

RunFn = Callable[..., dict]


# -- spec -----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SweepSpec:
    """What to sweep.

    Attributes:
        scenario: scenario name or ``.toml`` path.
        grid: ``(key, values)`` pairs; the runs take the cartesian product of the values.
        random: ``(key, lo, hi)`` triples; each of ``samples`` draws is uniform in ``[lo, hi]``.
        samples: number of random draws (only with ``random``).
        sample_seed: seed of the random draws (the same seed gives the same samples).
        seeds: number of seeds per parameter set; run ``i`` sets ``nuisance.seed = i``.
        fixed: ``section.key=value`` overrides applied to every run (``--set``).
        duration_s: simulated time limit of every run, s (becomes ``task.duration_s``).
    """

    scenario: str
    grid: tuple[tuple[str, tuple[str, ...]], ...] = ()
    random: tuple[tuple[str, float, float], ...] = ()
    samples: int = 0
    sample_seed: int = 0
    seeds: int = 1
    fixed: tuple[str, ...] = ()
    duration_s: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (for ``sweep.json``)."""
        return {
            "scenario": self.scenario,
            "grid": {k: list(v) for k, v in self.grid},
            "random": {k: [lo, hi] for k, lo, hi in self.random},
            "samples": self.samples,
            "sample_seed": self.sample_seed,
            "seeds": self.seeds,
            "fixed": list(self.fixed),
            "duration_s": self.duration_s,
        }

    @property
    def swept_keys(self) -> list[str]:
        """The keys that vary between runs, grid keys first (the seed excluded)."""
        return [k for k, _ in self.grid] + [k for k, _, _ in self.random]


@dataclass(frozen=True)
class Run:
    """One run of a sweep.

    Attributes:
        run_id: stable hash of the scenario, all overrides and the seed.
        scenario: scenario name or path.
        overrides: swept key -> value string.
        seed: the run's ``nuisance.seed``.
        fixed: overrides common to every run of the sweep (``--set`` and ``--duration``).
    """

    run_id: str
    scenario: str
    overrides: dict[str, str] = field(default_factory=dict)
    seed: int = 0
    fixed: tuple[str, ...] = ()

    @property
    def override_list(self) -> list[str]:
        """Every override of this run, in the order ``load_scenario`` applies them."""
        swept = [f"{k}={v}" for k, v in self.overrides.items()]
        return [*self.fixed, *swept, f"{SEED_KEY}={self.seed}"]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (picklable for Ray, listed in ``sweep.json``)."""
        return {
            "run_id": self.run_id,
            "scenario": self.scenario,
            "overrides": dict(self.overrides),
            "seed": self.seed,
            "fixed": list(self.fixed),
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Run:
        """Inverse of :meth:`to_dict`."""
        return cls(d["run_id"], d["scenario"], dict(d["overrides"]), d["seed"], tuple(d["fixed"]))


def _check_key(text: str, option: str) -> str:
    key = text.split("=", 1)[0].strip()
    section, name, _ = parse_override(f"{key}=x")
    full = f"{section}.{name}"
    if full == SEED_KEY:
        raise ConfigError(f"{option} {text!r}: sweep seeds with --seeds K, not {SEED_KEY}")
    return full


def parse_grid(text: str) -> tuple[str, tuple[str, ...]]:
    """Parse ``key=v1,v2,...`` (``;`` separates the values of a list-valued key instead).

    Raises:
        ConfigError: malformed text, an unknown section, no values, or repeated values.
    """
    if "=" not in text:
        raise ConfigError(f"--grid {text!r} is not of the form section.key=v1,v2,...")
    key = _check_key(text, "--grid")
    raw = text.split("=", 1)[1]
    sep = ";" if ";" in raw else ","
    values = tuple(v.strip() for v in raw.split(sep) if v.strip())
    if not values:
        raise ConfigError(f"--grid {text!r} lists no values")
    if len(set(values)) != len(values):
        raise ConfigError(f"--grid {text!r} repeats a value")
    return key, values


def parse_random(text: str) -> tuple[str, float, float]:
    """Parse ``key=lo:hi`` (finite bounds, ``lo <= hi``).

    Raises:
        ConfigError: malformed text, an unknown section or bad bounds.
    """
    if "=" not in text:
        raise ConfigError(f"--random {text!r} is not of the form section.key=lo:hi")
    key = _check_key(text, "--random")
    parts = text.split("=", 1)[1].split(":")
    try:
        lo, hi = (float(p) for p in parts)
    except ValueError:
        raise ConfigError(
            f"--random {text!r}: the range must be lo:hi with two numbers, e.g. 30:60"
        ) from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
        raise ConfigError(f"--random {text!r}: the bounds must be finite with lo <= hi")
    return key, lo, hi


def make_spec(
    scenario: str,
    grid: list[str] | tuple[str, ...] = (),
    random: list[str] | tuple[str, ...] = (),
    samples: int | None = None,
    seeds: int = 1,
    fixed: list[str] | tuple[str, ...] = (),
    duration_s: float | None = None,
    sample_seed: int = 0,
) -> SweepSpec:
    """Build a :class:`SweepSpec` from command-line strings, checking their form.

    Raises:
        ConfigError: malformed options, a key swept twice, ``--samples`` without ``--random``
            (or the reverse), ``seeds < 1``, or nothing to sweep.
    """
    g = tuple(parse_grid(t) for t in grid)
    r = tuple(parse_random(t) for t in random)
    keys = [k for k, _ in g] + [k for k, _, _ in r]
    dup = sorted({k for k in keys if keys.count(k) > 1})
    if dup:
        raise ConfigError(f"key(s) swept more than once: {', '.join(dup)}")
    if r and not samples:
        raise ConfigError("--random needs --samples N (N >= 1)")
    if samples and not r:
        raise ConfigError("--samples needs at least one --random key=lo:hi")
    if samples is not None and samples < 0:
        raise ConfigError(f"--samples {samples} is invalid: must be >= 1")
    if seeds < 1:
        raise ConfigError(f"--seeds {seeds} is invalid: must be >= 1")
    if not g and not r and seeds == 1:
        raise ConfigError("nothing to sweep: give --grid, --random with --samples, or --seeds K")
    if duration_s is not None and not (math.isfinite(duration_s) and duration_s > 0):
        raise ConfigError(f"--duration {duration_s} is invalid: must be > 0 s")
    for t in fixed:
        if parse_override(t)[0:2] == tuple(SEED_KEY.split(".")):
            raise ConfigError(f"--set {t!r}: sweep seeds with --seeds K, not {SEED_KEY}")
    return SweepSpec(
        scenario=scenario,
        grid=g,
        random=r,
        samples=int(samples or 0),
        sample_seed=int(sample_seed),
        seeds=int(seeds),
        fixed=tuple(fixed),
        duration_s=duration_s,
    )


def run_id(scenario: str, overrides: list[str], seed: int) -> str:
    """Stable 12-hex-digit id of a run: a hash of the scenario, its overrides and its seed.

    The override order does not matter (the strings are sorted); whitespace around ``=`` does not.
    """
    norm = sorted("=".join(p.strip() for p in o.split("=", 1)) for o in overrides)
    text = json.dumps({"scenario": scenario, "overrides": norm, "seed": int(seed)}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def _is_int_key(key: str) -> bool:
    section, name = key.split(".", 1)
    cls = SECTIONS.get(section)
    if cls is None:
        return False
    return typing.get_type_hints(cls).get(name) is int


def _random_draws(spec: SweepSpec) -> list[dict[str, str]]:
    if not spec.random:
        return [{}]
    import numpy as np

    rng = np.random.default_rng(spec.sample_seed)
    draws = []
    for _ in range(spec.samples):
        d = {}
        for key, lo, hi in spec.random:
            v = float(rng.uniform(lo, hi))
            d[key] = str(int(round(v))) if _is_int_key(key) else format(v, ".6g")
        draws.append(d)
    return draws


def expand(spec: SweepSpec) -> list[Run]:
    """Every run of ``spec``: grid product x random draws x seeds, in a stable order."""
    fixed = tuple(spec.fixed)
    if spec.duration_s is not None:
        fixed = (*fixed, f"task.duration_s={spec.duration_s:g}")
    grid_keys = [k for k, _ in spec.grid]
    combos = list(itertools.product(*(v for _, v in spec.grid)))
    runs = []
    for combo in combos:
        for draw in _random_draws(spec):
            overrides = dict(zip(grid_keys, combo, strict=True)) | draw
            for seed in range(spec.seeds):
                r = Run("", spec.scenario, overrides, seed, fixed)
                rid = run_id(spec.scenario, r.override_list, seed)
                runs.append(dataclasses.replace(r, run_id=rid))
    return runs


def validate(runs: list[Run]) -> None:
    """Load every run's scenario with its overrides, so a bad key fails before any run.

    Raises:
        ConfigError: the first invalid run's message, as ``load_scenario`` raised it.
    """
    seen: dict[tuple[str, ...], None] = {}
    for r in runs:
        key = tuple(r.override_list)
        if key in seen:
            continue
        seen[key] = None
        load_scenario(r.scenario, r.override_list)


# -- one run --------------------------------------------------------------------------------------
class _RunTimeout(KeyboardInterrupt):
    """Raised by the wall-time alarm; a KeyboardInterrupt so the runner still writes a summary."""


def _failure_summary(run: Run, outcome: str, message: str, wall_s: float) -> dict[str, Any]:
    s: dict[str, Any] = dict.fromkeys(SUMMARY_FIELDS)
    s.update(scenario=run.scenario, outcome=outcome, outcome_reason=message, wall_time_s=wall_s)
    return s


def execute_run(
    run: dict[str, Any] | Run,
    run_timeout_s: float | None = None,
    run_fn: RunFn | None = None,
) -> tuple[dict[str, Any], dict[str, bytes]]:
    """Run one sweep run here; return its record and its output files (name -> bytes).

    The run writes into a temporary directory (on whichever machine executes it) whose files
    are returned, so the sweep's driver can store them without a shared file system. A wall-time
    limit (``run_timeout_s``) interrupts the run with an alarm; the runner then still returns the
    summary of what happened, with outcome ``timeout``. Any exception gives outcome ``error``
    with the traceback. Only a user's Ctrl-C (in-process sweeps) propagates.
    """
    if run_fn is None:
        from steepwalk.experiments.runner import run_scenario

        run_fn = run_scenario
    run = Run.from_dict(run) if isinstance(run, dict) else run
    fired = False
    failed = False
    use_alarm = run_timeout_s is not None and run_timeout_s > 0 and hasattr(signal, "setitimer")

    def _alarm(signum, frame):  # noqa: ARG001
        nonlocal fired
        fired = True
        raise _RunTimeout

    files: dict[str, bytes] = {}
    wall0 = time.perf_counter()
    old_handler = None
    if use_alarm:
        old_handler = signal.signal(signal.SIGALRM, _alarm)
        signal.setitimer(signal.ITIMER_REAL, float(run_timeout_s))
    try:
        with tempfile.TemporaryDirectory(prefix="steepwalk-run-") as tmp:
            scenario = load_scenario(run.scenario, run.override_list)
            summary = run_fn(
                scenario, out_dir=Path(tmp), video=False, viewer=False, progress=False, plots=False
            )
            if use_alarm:
                signal.setitimer(signal.ITIMER_REAL, 0)
            for name in RUN_FILES:
                p = Path(tmp) / name
                if p.is_file():
                    files[name] = p.read_bytes()
        summary = dict(summary)
        if fired:
            failed = True
            summary["outcome"] = "timeout"
            summary["outcome_reason"] = f"run exceeded the wall-time limit of {run_timeout_s:g} s"
        elif summary.get("outcome_reason") == "interrupted by the user":
            raise KeyboardInterrupt
    except _RunTimeout:
        msg = f"run exceeded the wall-time limit of {run_timeout_s:g} s"
        summary = _failure_summary(run, "timeout", msg, time.perf_counter() - wall0)
        failed = True
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # noqa: BLE001 - a crashed run is data, the sweep goes on
        msg = f"{type(exc).__name__}: {exc}"
        summary = _failure_summary(run, "error", msg, time.perf_counter() - wall0)
        summary["traceback"] = traceback.format_exc()
        failed = True
    finally:
        if use_alarm:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, old_handler)
    failed = failed or summary.get("outcome") == "error"
    return make_record(run, summary, failed), files


def make_record(run: Run, summary: dict[str, Any], failed: bool = False) -> dict[str, Any]:
    """The ``results.jsonl`` line of a finished run: the summary without ``config``.

    ``failed`` marks a run that crashed (outcome ``error``) or exceeded its wall-time limit
    (outcome ``timeout``), as opposed to a simulation that reached its simulated time limit.
    """
    summary = dict(summary)
    config = summary.pop("config", None) or {}
    if "summary.json" in summary:  # pragma: no cover - defensive
        summary.pop("summary.json")
    return {
        "run_id": run.run_id,
        "scenario": run.scenario,
        "overrides": dict(run.overrides),
        "seed": run.seed,
        "fixed_overrides": list(run.fixed),
        "controller_mu": config.get("controller", {}).get("mu"),
        "terrain_mu": config.get("terrain", {}).get("mu"),
        "host": socket.gethostname(),
        "finished_at": datetime.now(timezone.utc).isoformat(timespec="seconds"),  # noqa: UP017
        "failed": bool(failed),
        "summary": summary,
    }


def _ray_task(run: dict, run_timeout_s: float | None, run_fn: RunFn | None):
    return execute_run(run, run_timeout_s, run_fn)


# -- results --------------------------------------------------------------------------------------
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


def _store_files(out_dir: Path, run: Run, files: dict[str, bytes]) -> None:
    d = out_dir / RUNS_DIR / run.run_id
    d.mkdir(parents=True, exist_ok=True)
    for name, data in files.items():
        (d / name).write_bytes(data)


def _write_spec(out_dir: Path, spec: SweepSpec, runs: list[Run], extra: dict[str, Any]) -> None:
    data = {"spec": spec.to_dict(), "swept_keys": spec.swept_keys, **extra}
    data["runs"] = [{"run_id": r.run_id, "overrides": r.overrides, "seed": r.seed} for r in runs]
    tmp = out_dir / (SPEC_FILE + ".tmp")
    tmp.write_text(json.dumps(data, indent=2, default=_json_default))
    os.replace(tmp, out_dir / SPEC_FILE)


# -- the sweep ------------------------------------------------------------------------------------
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


def _import_ray():
    try:
        import ray
    except ImportError as exc:
        raise RayUnavailableError(INSTALL_HINT) from exc
    return ray


class RayUnavailableError(SweepError, RuntimeError):
    """Ray is not installed but the sweep was asked to use it."""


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
    if workers is not None and workers < 0:
        raise ConfigError(f"--workers {workers} is invalid: must be >= 0")
    if run_timeout_s is not None and not run_timeout_s > 0:
        raise ConfigError(f"--run-timeout {run_timeout_s} is invalid: must be > 0 s")
    runs = expand(spec)
    validate(runs)
    ray = _import_ray() if workers != 0 else None

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    previous = load_results(out_dir / RESULTS_FILE)
    done_ids = {r["run_id"] for r in previous if not (retry_failed and r.get("failed"))}
    todo = [r for r in runs if r.run_id not in done_ids]
    skipped = len(runs) - len(todo)
    _write_spec(
        out_dir,
        spec,
        runs,
        {"run_timeout_s": run_timeout_s, "command": " ".join(sys.argv)},
    )

    from tqdm import tqdm

    if skipped and progress:
        print(f"{skipped} of {len(runs)} runs already in {out_dir / RESULTS_FILE}", file=sys.stderr)
    bar = tqdm(total=len(todo), unit="run", disable=not progress, dynamic_ncols=True)
    writer = ResultsWriter(out_dir / RESULTS_FILE)
    records: list[dict[str, Any]] = []
    failed = 0

    def finish(run: Run, record: dict[str, Any], files: dict[str, bytes]) -> None:
        nonlocal failed
        if files:
            _store_files(out_dir, run, files)
        writer.append(record)
        records.append(record)
        failed += bool(record.get("failed"))
        left = bar.total - bar.n - 1
        bar.set_postfix_str(
            f"done {len(records)}, failed {failed}, remaining {left}", refresh=False
        )
        bar.update(1)

    bar.set_postfix_str(f"done 0, failed 0, remaining {len(todo)}")
    try:
        if ray is None:
            for run in todo:
                record, files = execute_run(run, run_timeout_s, run_fn)
                finish(run, record, files)
        else:
            _run_on_ray(ray, todo, workers, address, run_timeout_s, run_fn, finish)
    finally:
        bar.close()
        writer.close()
    return SweepResult(out_dir, len(runs), skipped, records, time.perf_counter() - t0)


def _run_on_ray(ray, todo, workers, address, run_timeout_s, run_fn, finish) -> None:
    started_here = False
    if not ray.is_initialized():
        kwargs: dict[str, Any] = {
            "include_dashboard": False,
            "logging_level": "ERROR",
            "log_to_driver": False,
            "configure_logging": True,
        }
        if address:
            ray.init(address=address, **kwargs)
        else:
            ray.init(num_cpus=os.cpu_count(), **kwargs)
        started_here = True
    try:
        cap = workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
        task = ray.remote(num_cpus=1, max_retries=0)(_ray_task)
        # Hard limit for a run that ignores the in-task alarm (stuck in C code): measured from
        # submission, so generous (a task may wait for a worker process to start).
        hard_s = None if run_timeout_s is None else 2.0 * run_timeout_s + 60.0
        pending = deque(todo)
        inflight: dict[Any, tuple[Run, float]] = {}
        try:
            while pending or inflight:
                while pending and len(inflight) < cap:
                    run = pending.popleft()
                    ref = task.remote(run.to_dict(), run_timeout_s, run_fn)
                    inflight[ref] = (run, time.monotonic())
                ready, _ = ray.wait(list(inflight), num_returns=1, timeout=1.0)
                for ref in ready:
                    run, t_sub = inflight.pop(ref)
                    try:
                        record, files = ray.get(ref)
                    except Exception as exc:  # noqa: BLE001 - a lost worker is a failed run
                        msg = f"Ray task failed: {type(exc).__name__}: {exc}"
                        s = _failure_summary(run, "error", msg, time.monotonic() - t_sub)
                        record, files = make_record(run, s, failed=True), {}
                    finish(run, record, files)
                if hard_s is not None:
                    now = time.monotonic()
                    for ref, (run, t_sub) in list(inflight.items()):
                        if now - t_sub > hard_s:
                            ray.cancel(ref, force=True)
                            del inflight[ref]
                            msg = (
                                f"run killed after {now - t_sub:.0f} s (limit {run_timeout_s:g} s)"
                            )
                            finish(
                                run,
                                make_record(run, _failure_summary(run, "timeout", msg, 0), True),
                                {},
                            )
        finally:
            for ref in inflight:
                ray.cancel(ref, force=True)
    finally:
        if started_here:
            ray.shutdown()


# -- command line ---------------------------------------------------------------------------------
def default_sweep_dir(spec: SweepSpec) -> Path:
    """``sweeps/<scenario>-<hash of the spec>/``: the same command resumes the same directory."""
    name = Path(spec.scenario).stem
    h = hashlib.sha256(json.dumps(spec.to_dict(), sort_keys=True).encode()).hexdigest()[:8]
    return Path("sweeps") / f"{name}-{h}"


def _cmd_sweep(args: argparse.Namespace) -> int:
    spec = make_spec(
        args.scenario,
        grid=args.grid or [],
        random=args.random or [],
        samples=args.samples,
        seeds=args.seeds,
        fixed=args.set or [],
        duration_s=args.duration,
        sample_seed=args.sample_seed,
    )
    out = Path(args.out) if args.out else default_sweep_dir(spec)
    try:
        res = run_sweep(
            spec,
            out,
            workers=args.workers,
            address=args.address,
            run_timeout_s=args.run_timeout,
            progress=not args.quiet,
            retry_failed=args.retry_failed,
        )
    except RayUnavailableError as exc:
        print(f"steepwalk: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        n = len(load_results(out))
        print(
            f"\nsweep interrupted: {n} runs recorded in {out / RESULTS_FILE}; "
            "run the same command again to resume",
            file=sys.stderr,
        )
        return 130
    counts: dict[str, int] = {}
    for r in load_results(out):
        o = r["summary"]["outcome"]
        counts[o] = counts.get(o, 0) + 1
    print(
        f"sweep of {res.n_runs} runs ({res.skipped} already done, {len(res.records)} run now, "
        f"{res.failed} failed) in {res.wall_time_s:.1f} s wall time"
    )
    print("outcomes: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    print(f"results in {out / RESULTS_FILE}; plot with: steepwalk sweep-plot {out}")
    return 0


def register(subparsers) -> None:
    """Add the ``sweep`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser(
        "sweep",
        help="run a parameter sweep (Ray)",
        description="Run a scenario over a grid or random samples of overrides, times seeds, "
        "as Ray tasks; rerunning the same command resumes. See docs/sweeps.md.",
    )
    s.add_argument("scenario", help="a name from `steepwalk list`, or a .toml path")
    s.add_argument(
        "--grid",
        action="append",
        metavar="SECTION.KEY=V1,V2,...",
        help="swept values (repeatable: cartesian product); ';' separates list values",
    )
    s.add_argument(
        "--random",
        action="append",
        metavar="SECTION.KEY=LO:HI",
        help="uniform random values in [LO, HI] (repeatable; needs --samples)",
    )
    s.add_argument("--samples", type=int, help="number of random samples")
    s.add_argument("--sample-seed", type=int, default=0, help="seed of the random samples")
    s.add_argument(
        "--seeds", type=int, default=1, help="seeds per parameter set (nuisance.seed = 0..K-1)"
    )
    s.add_argument(
        "--set", action="append", metavar="SECTION.KEY=VALUE", help="fixed override (repeatable)"
    )
    s.add_argument("--address", help="Ray cluster address to join (default: a local instance)")
    s.add_argument(
        "--workers",
        type=int,
        help="runs at once (default: all CPUs of the Ray cluster); 0 runs in-process without Ray",
    )
    s.add_argument("--out", help="sweep directory (default sweeps/<scenario>-<spec hash>/)")
    s.add_argument("--duration", type=float, help="simulated time limit of each run, s")
    s.add_argument("--run-timeout", type=float, help="wall-time limit of each run, s")
    s.add_argument(
        "--retry-failed",
        action="store_true",
        help="run again the runs that crashed or hit --run-timeout",
    )
    s.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    s.set_defaults(func=_cmd_sweep)


__all__ = [
    "Run",
    "RayUnavailableError",
    "ResultsWriter",
    "SweepResult",
    "SweepSpec",
    "default_sweep_dir",
    "execute_run",
    "expand",
    "load_results",
    "make_record",
    "make_spec",
    "parse_grid",
    "parse_random",
    "register",
    "run_id",
    "run_sweep",
    "validate",
]

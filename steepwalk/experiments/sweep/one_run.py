"""One run of a sweep, executed where it is scheduled: its record and its output files.

A run writes into a temporary directory (on whichever machine executes it) whose files are
returned as bytes, so the sweep's driver can store them without a shared file system. A crashed
run or one over its wall-time limit is data (outcome ``error`` or ``timeout``, the message in
``outcome_reason``), not an exception: the sweep goes on.
"""

from __future__ import annotations

import signal
import socket
import tempfile
import time
import traceback
from collections.abc import Callable
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.metrics import SUMMARY_FIELDS as CONTRACT_FIELDS
from steepwalk.experiments.sweep.spec import Run

RUN_FILES = ("summary.json", "log.npz", "terrain_belief.npz")  # the last with touch only
#: The summary fields every record has, also for runs that never produced a summary.
SUMMARY_FIELDS = (*CONTRACT_FIELDS, "outcome_reason")

RunFn = Callable[..., dict]


class _RunTimeout(KeyboardInterrupt):
    """Raised by the wall-time alarm; a KeyboardInterrupt so the runner still writes a summary."""


def failure_summary(run: Run, outcome: str, message: str, wall_s: float) -> dict[str, Any]:
    """The summary of a run that produced none: every field None but the outcome and why.

    Args:
        run: the run.
        outcome: ``error`` or ``timeout``.
        message: what happened (``outcome_reason``).
        wall_s: wall time spent on the run, s.
    """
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
        summary = failure_summary(run, "timeout", msg, time.perf_counter() - wall0)
        failed = True
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # noqa: BLE001 - a crashed run is data, the sweep goes on
        msg = f"{type(exc).__name__}: {exc}"
        summary = failure_summary(run, "error", msg, time.perf_counter() - wall0)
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


__all__ = ["RUN_FILES", "SUMMARY_FIELDS", "RunFn", "execute_run", "failure_summary", "make_record"]

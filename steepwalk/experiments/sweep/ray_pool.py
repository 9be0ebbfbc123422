"""Runs of a sweep as Ray tasks (one CPU each), on a local instance or a cluster.

Ray is an optional extra (``steepwalk[cluster]``): it is imported only when a sweep asks for it,
and its absence is a :class:`RayUnavailableError` that says how to install it.
"""

from __future__ import annotations

import os
import time
from collections import deque
from typing import Any

from steepwalk.errors import SweepError
from steepwalk.experiments.sweep.one_run import RunFn, execute_run, failure_summary, make_record
from steepwalk.experiments.sweep.spec import Run

INSTALL_HINT = (
    "sweeps on Ray need the optional extra: pip install 'steepwalk[cluster]' "
    "(or pip install 'ray[default]>=2.9,<3'); --workers 0 runs the sweep in-process without Ray"
)


LOST_WORKER_RETRIES = 2
"""Resubmissions of a run whose worker process or node died under it (SIGKILL, OOM, a lost node):
the run is not at fault, and nothing of it was kept (its files travel back with its result)."""


class RayUnavailableError(SweepError, RuntimeError):
    """Ray is not installed but the sweep was asked to use it."""


def import_ray():
    """The ``ray`` module.

    Raises:
        RayUnavailableError: Ray is not installed (the message says how to install it).
    """
    try:
        import ray
    except ImportError as exc:
        raise RayUnavailableError(INSTALL_HINT) from exc
    return ray


def _ray_task(run: dict, run_timeout_s: float | None, run_fn: RunFn | None):
    return execute_run(run, run_timeout_s, run_fn)


def _result(ray, ref, run: Run, t_sub: float, lost: tuple, losses: dict[str, int]):
    """A finished task's ``(record, files)``; None when its worker died and it runs again.

    A run whose worker died (``lost``) is resubmitted up to :data:`LOST_WORKER_RETRIES` times
    (``losses`` counts them per run id); then, or on any other task error, it is a failed run.
    """
    try:
        return ray.get(ref)
    except lost as exc:
        if losses.get(run.run_id, 0) < LOST_WORKER_RETRIES:
            losses[run.run_id] = losses.get(run.run_id, 0) + 1
            return None
        error = exc
    except Exception as exc:  # noqa: BLE001 - any other task error: a failed run
        error = exc
    msg = f"Ray task failed: {type(error).__name__}: {error}"
    s = failure_summary(run, "error", msg, time.monotonic() - t_sub)
    return make_record(run, s, failed=True), {}


def run_on_ray(ray, todo, workers, address, run_timeout_s, run_fn, finish) -> None:
    """Run ``todo`` as Ray tasks, at most ``workers`` at once; ``finish`` each as it ends.

    Ray is initialised here (on ``address``, or a local instance with every CPU) unless it
    already is, and shut down again if it was started here. A run whose worker died under it
    (``WorkerCrashedError``, ``NodeDiedError``) is submitted again, up to
    :data:`LOST_WORKER_RETRIES` times, then recorded as a failed run; any other task error is a
    failed run at once. Each run is finished (recorded) exactly once. A run that ignores its
    in-task alarm is cancelled after twice its wall-time limit plus 60 s.

    Args:
        ray: the ``ray`` module (:func:`import_ray`).
        todo: the runs, in submission order.
        workers: runs at once; None: as many as the cluster has CPUs.
        address: Ray cluster to join; None starts a local instance.
        run_timeout_s: wall-time limit per run, s (None: no limit).
        run_fn: replaces ``run_scenario`` (tests).
        finish: called with ``(run, record, files)`` for every finished run.
    """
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
        lost = (ray.exceptions.WorkerCrashedError, ray.exceptions.NodeDiedError)
        losses: dict[str, int] = {}  # run id -> resubmissions after a lost worker
        try:
            while pending or inflight:
                while pending and len(inflight) < cap:
                    run = pending.popleft()
                    ref = task.remote(run.to_dict(), run_timeout_s, run_fn)
                    inflight[ref] = (run, time.monotonic())
                ready, _ = ray.wait(list(inflight), num_returns=1, timeout=1.0)
                for ref in ready:
                    run, t_sub = inflight.pop(ref)
                    result = _result(ray, ref, run, t_sub, lost, losses)
                    if result is None:
                        pending.appendleft(run)  # its worker died: run it again, next
                    else:
                        finish(run, *result)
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
                                make_record(run, failure_summary(run, "timeout", msg, 0), True),
                                {},
                            )
        finally:
            for ref in inflight:
                ray.cancel(ref, force=True)
    finally:
        if started_here:
            ray.shutdown()


__all__ = ["INSTALL_HINT", "LOST_WORKER_RETRIES", "RayUnavailableError", "import_ray", "run_on_ray"]

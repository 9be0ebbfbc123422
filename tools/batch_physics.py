"""Does stepping several runs' physics in one process beat one process per core? (issue 13).

MuJoCo's ``mujoco.batch.Batch`` (MuJoCo >= 3.17) steps many simulations of one model on a
thread pool with the GIL released; a sweep could run its runs in one process, the controllers in
Python one after the other, the physics of all of them in one ``Batch.step``. This measures the
two halves of that idea on groove50, in one process each, on this machine:

1. **Physics alone** in the walking state (after 3.5 s of groove50: 3 s standing, then
   walking; the last torques held, the state restored every 100 steps): ``mj_step`` on one
   ``MjData`` after the other, against ``Batch.step`` of ``nsim`` simulations on 1 and 2
   threads (``ctrl`` written and ``sensordata`` read every step, as a loop would), us per
   simulation step.
2. **The whole loop**: ``--runs`` groove50 loops of ``--duration`` s (the runner's stack,
   stepped by :class:`~steepwalk.experiments.closed_loop.ClosedLoop`), (a) one after the other
   in this process, (b) in as many threads of this process (MuJoCo releases the GIL in
   ``mj_step``, so one run's physics overlaps another run's Python: the most a lock-step
   ``Batch`` loop could overlap, since it waits for every simulation before the controllers
   run), (c) in as many processes. Simulated seconds per wall second of the loops (stacks
   built before the clock starts), each mode ``--reps`` times in rotating order, with the
   machine's load and the hypervisor's steal share (the host is shared).

Usage::

    python tools/batch_physics.py --duration 10 --runs 2 --reps 2
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import threading
import time

import mujoco
import numpy as np

TICKS_PER_S = os.sysconf("SC_CLK_TCK")


def cpu_ticks() -> list[int]:
    """The machine's cumulative CPU ticks: user nice system idle iowait irq softirq steal."""
    with open("/proc/stat") as f:
        return [int(v) for v in f.readline().split()[1:9]]


def walking_state(seconds: float = 3.5):
    """The model and data of groove50 after ``seconds`` of the closed loop (backend kept)."""
    from steepwalk.experiments.config import load_scenario
    from steepwalk.experiments.runner import run_timed

    run, _ = run_timed(load_scenario("groove50", []), seconds)
    return run.stack.backend.model, run.stack.backend.data


def time_sequential(m, d0, nsim: int, steps: int) -> float:
    """us per simulation step: ``mj_step`` on ``nsim`` MjData one after the other."""
    datas = [mujoco.MjData(m) for _ in range(nsim)]
    ctrl = np.array(d0.ctrl)
    t = 0.0
    for k in range(steps):
        if k % 100 == 0:
            for d in datas:
                mujoco.mj_copyData(d, m, d0)
        t0 = time.perf_counter_ns()
        for d in datas:
            d.ctrl[:] = ctrl
            mujoco.mj_step(m, d)
            _ = d.sensordata[0]
        t += time.perf_counter_ns() - t0
    return t * 1e-3 / (steps * nsim)


def time_batch(m, d0, nsim: int, nthread: int, steps: int) -> float:
    """us per simulation step: ``Batch.step`` of ``nsim`` simulations on ``nthread`` threads."""
    from mujoco.batch import Batch

    batch = Batch(m, nsim=nsim, nthread=nthread)
    fields = ("qpos", "qvel", "qacc_warmstart", "ctrl", "time")
    rows = {f: batch.bind(f) for f in fields}
    sensors = batch.bind("sensordata")
    ctrl = np.array(d0.ctrl)
    t = 0.0
    for k in range(steps):
        if k % 100 == 0:
            for f in fields:
                rows[f][:] = np.asarray(getattr(d0, f))
        t0 = time.perf_counter_ns()
        rows["ctrl"][:] = ctrl
        batch.step()
        _ = sensors[0, 0]
        t += time.perf_counter_ns() - t0
    return t * 1e-3 / (steps * nsim)


def _loop(duration_s: float, barrier) -> tuple[float, float]:
    """Build a groove50 stack, wait at ``barrier``, step it; the loop's start and end, s.

    :class:`~steepwalk.experiments.closed_loop.ClosedLoop` steps the runner's stack (control,
    physics, ground truth and metrics; no log rows, about 1 % of the loop).
    """
    from steepwalk.experiments.closed_loop import ClosedLoop
    from steepwalk.experiments.config import load_scenario

    loop = ClosedLoop(load_scenario("groove50", []))
    loop.step()  # the first call compiles or loads numba's kernels
    if barrier is not None:
        barrier.wait()
    t0 = time.perf_counter()
    for _ in range(int(round(duration_s * 1000))):
        loop.step()
    return t0, time.perf_counter()


def _loop_in_process(args) -> tuple[float, float]:
    return _loop(*args)


def whole_loop(mode: str, runs: int, duration_s: float) -> dict:
    """``runs`` loops in ``mode`` (serial, threads, processes): wall time of the loops only.

    Threads and processes build their stacks first and start stepping together (a barrier);
    the wall time is from the first start to the last end (``perf_counter`` is the system's
    monotonic clock, shared by processes). Serial sums the loops' times.
    """
    c0 = cpu_ticks()
    if mode == "serial":
        spans = [_loop(duration_s, None) for _ in range(runs)]
        wall = sum(t1 - t0 for t0, t1 in spans)
    elif mode == "threads":
        barrier = threading.Barrier(runs)
        spans = [None] * runs

        def work(i: int) -> None:
            spans[i] = _loop(duration_s, barrier)

        threads = [threading.Thread(target=work, args=(i,)) for i in range(runs)]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        wall = max(t1 for _, t1 in spans) - min(t0 for t0, _ in spans)
    else:
        ctx = mp.get_context("spawn")
        with ctx.Manager() as manager:
            barrier = manager.Barrier(runs)
            with ctx.Pool(runs) as pool:
                spans = pool.map(_loop_in_process, [(duration_s, barrier)] * runs)
        wall = max(t1 for _, t1 in spans) - min(t0 for t0, _ in spans)
    dt = [b - a for a, b in zip(c0, cpu_ticks(), strict=True)]
    total = sum(dt) or 1
    return {
        "mode": mode,
        "runs": runs,
        "duration_s": duration_s,
        "loops_wall_s": round(wall, 2),
        "sim_s_per_wall_s": round(runs * duration_s / wall, 2),
        "busy_share": round((dt[0] + dt[1] + dt[2]) / total, 2),
        "steal_share": round(dt[7] / total, 2),
        "load1": round(os.getloadavg()[0], 2),
    }


def main(argv: list[str] | None = None) -> int:
    """Print the physics table, then one JSON line per whole-loop trial."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=10.0, help="simulated s per run (10)")
    ap.add_argument("--runs", type=int, default=2, help="runs per trial (2: the cores here)")
    ap.add_argument("--reps", type=int, default=2, help="rounds of the three modes (2)")
    ap.add_argument("--steps", type=int, default=2000, help="physics steps timed per row (2000)")
    args = ap.parse_args(argv)
    m, d0 = walking_state()
    print(f"physics alone, groove50 walking state ({d0.ncon} contacts), us per simulation step")
    print(f"  {'nsim':>4s} {'mj_step loop':>13s} {'Batch 1 thread':>15s} {'Batch 2 threads':>16s}")
    for nsim in (1, 2, 4, 8):
        seq = time_sequential(m, d0, nsim, args.steps)
        b1 = time_batch(m, d0, nsim, 1, args.steps)
        b2 = time_batch(m, d0, nsim, 2, args.steps)
        print(f"  {nsim:4d} {seq:13.1f} {b1:15.1f} {b2:16.1f}")
    modes = ("serial", "threads", "processes")
    for rep in range(args.reps):
        for k in range(len(modes)):
            mode = modes[(k + rep) % len(modes)]
            print(json.dumps(whole_loop(mode, args.runs, args.duration)), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

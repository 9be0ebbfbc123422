"""Measure what two cores give a sweep: Ray, in-process, and two plain processes, interleaved.

The same groove50 runs (a 2 x 2 grid: theta 30 and 40 deg, torque limits on and off) are swept
three ways, in rotating order, ``--reps`` times:

* ``ray``: ``steepwalk sweep`` on a local Ray instance (2 workers);
* ``serial``: ``steepwalk sweep --workers 0`` (one run after the other, in-process);
* ``two-procs``: two ``--workers 0`` sweeps side by side, one per theta (what two cores give
  without any scheduler: the ceiling Ray is measured against).

For each trial it prints one JSON line: the wall time, the CPU time all processes got (user +
nice + system, from ``/proc/stat``) and the share of time the hypervisor took from this VM's
CPUs (``steal``). On a shared host the steal share changes minute by minute and slows every mode
that keeps both CPUs busy, so compare trials with similar steal.

Usage::

    python tools/sweep_speedup.py --duration 40 --reps 3 > speedup.jsonl
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

TICKS_PER_S = os.sysconf("SC_CLK_TCK")


def cpu_ticks() -> list[int]:
    """The machine's cumulative CPU ticks: user nice system idle iowait irq softirq steal."""
    with open("/proc/stat") as f:
        return [int(v) for v in f.readline().split()[1:9]]


def sweep_cmd(steepwalk: str, theta: str, duration: str, out: Path, workers: int | None):
    """One ``steepwalk sweep`` command over ``theta`` x torque limits on/off, into ``out``."""
    cmd = [steepwalk, "sweep", "groove50", "--grid", f"terrain.theta_deg={theta}",
           "--grid", "robot.torque_limits=on,off", "--duration", duration,
           "--out", str(out), "-q"]  # fmt: skip
    return cmd + ([] if workers is None else ["--workers", str(workers)])


def main(argv: list[str] | None = None) -> int:
    """Run the interleaved trials and print one JSON line per trial."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", default="40", help="simulated seconds per run (default 40)")
    ap.add_argument("--reps", type=int, default=3, help="rounds of the three modes (default 3)")
    ap.add_argument("--steepwalk", default=shutil.which("steepwalk") or "steepwalk")
    args = ap.parse_args(argv)
    if args.reps < 1:
        ap.error(f"--reps {args.reps}: must be >= 1")
    tmp = Path(tempfile.mkdtemp(prefix="sweep-speedup-"))
    sw, d = args.steepwalk, args.duration
    modes = {
        "ray": lambda: [sweep_cmd(sw, "30,40", d, tmp / "ray", None)],
        "serial": lambda: [sweep_cmd(sw, "30,40", d, tmp / "serial", 0)],
        "two-procs": lambda: [sweep_cmd(sw, "30", d, tmp / "p1", 0),
                              sweep_cmd(sw, "40", d, tmp / "p2", 0)],
    }  # fmt: skip
    names = list(modes)
    for rep in range(args.reps):
        for name in names[rep % 3 :] + names[: rep % 3]:
            cmds = modes[name]()
            for c in cmds:  # a fresh sweep directory: nothing to resume
                shutil.rmtree(c[c.index("--out") + 1], ignore_errors=True)
            a, t0 = cpu_ticks(), time.perf_counter()
            procs = [subprocess.Popen(c, stdout=subprocess.DEVNULL) for c in cmds]
            codes = [p.wait() for p in procs]
            wall = time.perf_counter() - t0
            dt = [y - x for x, y in zip(a, cpu_ticks(), strict=True)]
            total = sum(dt) or 1
            row = {
                "rep": rep,
                "mode": name,
                "wall_s": round(wall, 1),
                "cpu_s": round((dt[0] + dt[1] + dt[2]) / TICKS_PER_S, 1),
                "steal": round(dt[7] / total, 3),
                "idle": round(dt[3] / total, 3),
                "exit_codes": codes,
                "at": time.strftime("%Y-%m-%dT%H:%M:%S"),
            }
            print(json.dumps(row), flush=True)
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Where a run's leg odometry drifts: by gait state, in jumps, and how far the stance feet move.

Reads a ``steepwalk run`` directory's ``log.npz`` and prints, for the estimated minus the true
base position (x, y, z, mm):

* the error at the end of the run;
* its change summed over the cycles of each gait state (move_com, unload, swing, load, ...),
  and the part of it made of jumps (single logged steps above 0.2 mm, when the stance set
  changes);
* the mean displacement of each foot centre over its odometry stances (planned stance and an
  estimated force above 30 N, close to the estimator's contact detection), true positions: the
  motion the paper's odometry assumes to be zero.

Usage::

    python tools/odometry_drift.py runs/flat-...
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from steepwalk.experiments.run_log import load_log
from steepwalk.planning.gait import State
from steepwalk.robot.legs import LEGS

JUMP_M = 2e-4
STATES = list(State)  # the log's gait_state is an index into State


def main(argv: list[str] | None = None) -> int:
    """Print the drift breakdown of one run directory."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--threshold", type=float, default=30.0, help="contact threshold, N")
    args = ap.parse_args(argv)
    log, _ = load_log(args.run_dir / "log.npz")
    err = (log["p_base_est_in_world"] - log["p_base_true_in_world"]).astype(float)
    mm = lambda v: np.array2string(1e3 * np.asarray(v), precision=1, suppress_small=True)  # noqa: E731
    print(f"{args.run_dir}: {log['time_s'][-1]:.1f} s, error at the end {mm(err[-1])} mm")
    d_err, state = np.diff(err, axis=0), log["gait_state"][1:].astype(int)
    jump = np.abs(d_err).max(axis=1) > JUMP_M
    for s in np.unique(state):
        m = state == s
        print(
            f"  {STATES[s].value:9s} {m.sum():6d} samples: change {mm(d_err[m].sum(0))} mm,"
            f" of it in {int((m & jump).sum())} jumps {mm(d_err[m & jump].sum(0))} mm"
        )
    stance = log["stance_planned"].astype(bool)
    f_est = log["f_est_in_world"]
    normal_load = np.linalg.norm(f_est, axis=2) > args.threshold
    feet = log["p_feet_true_in_world"].astype(float)
    for leg, name in enumerate(LEGS):
        s = (stance[:, leg] & normal_load[:, leg]).astype(int)
        on, off = np.flatnonzero(np.diff(s) == 1) + 1, np.flatnonzero(np.diff(s) == -1)
        off = off[off > on[0]] if on.size else off
        n = min(on.size, off.size)
        if n == 0:
            print(f"  {name}: no complete stance")
            continue
        moved = feet[off[:n], leg] - feet[on[:n], leg]
        print(f"  {name}: {n} stances, foot centre moved {mm(moved.mean(0))} mm on average")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

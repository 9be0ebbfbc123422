"""Slip detection measured against the simulator's truth in a run's log (docs/ice.md).

    python tools/ice_metrics.py RUN_DIR [--patch FROM TO] [--figure PNG]

From ``log.npz`` (one row every 10 ms): the true slip episodes (a planned stance foot whose
true sliding speed stays above ``--true-speed`` m/s, default 0.01, for at least two rows) and
the detections (``slip_detected``). Prints, per foot and in all:
* each true episode's detection delay (first detected row at or after its start, minus its
  start; missed when nothing is detected within 0.5 s);
* false positives: detection episodes during which (within +-50 ms) the true speed never
  exceeded 5 mm/s, their count and rate per minute of stance, and the fraction of stance rows
  flagged falsely;
* the friction estimates (``mu_estimate``) of the detections, split on / off the patch.
``--figure`` draws the true and estimated speeds, the detections and the friction the QP
assumed, per foot, around the patch (or over the whole run).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

LEGS = ("LF", "LH", "RF", "RH")


def episodes(flags: np.ndarray) -> list[tuple[int, int]]:
    """(start, end) row indices (end exclusive) of the runs of True in a 1-D bool array."""
    f = np.concatenate([[False], flags, [False]]).astype(int)
    d = np.diff(f)
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1), strict=True))


def measure(run: Path, patch: tuple[float, float] | None, true_speed: float) -> dict:
    """The numbers the module docstring lists, as a dict."""
    log = np.load(run / "log.npz", allow_pickle=True)
    t = log["time_s"]
    dt = float(np.median(np.diff(t)))
    det = log["slip_detected"] > 0.5
    v_true = log["slip_speed_true_m_s"]
    stance = log["stance_planned"] > 0.5
    x = log["p_feet_true_in_world"][:, :, 0]
    mu_est = log["mu_estimate"]
    out = {"run": str(run), "sim_time_s": float(t[-1]), "legs": {}}
    delays, missed, fp, stance_rows, fp_rows, mus_on, mus_off = [], 0, 0, 0, 0, [], []
    for i, leg in enumerate(LEGS):
        leg_delays = []
        truth = stance[:, i] & (v_true[:, i] > true_speed)
        for a, b in episodes(truth):
            if b - a < 2:
                continue
            hits = np.flatnonzero(det[a : a + int(round(0.5 / dt)), i])
            if hits.size:
                leg_delays.append(float(hits[0] * dt))
            else:
                missed += 1
        n_fp = 0
        w = int(round(0.05 / dt))
        for a, b in episodes(det[:, i]):
            lo, hi = max(0, a - w), min(len(t), b + w)
            if np.max(v_true[lo:hi, i]) <= 0.005:
                n_fp += 1
                fp_rows += b - a
            ok = np.isfinite(mu_est[a:b, i])
            if ok.any():
                on = patch is not None and patch[0] <= x[a, i] < patch[1]
                (mus_on if on else mus_off).append(float(mu_est[a:b, i][ok][-1]))
        fp += n_fp
        stance_rows += int(stance[:, i].sum())
        delays += leg_delays
        out["legs"][leg] = {"delays_s": leg_delays, "false_positives": n_fp}
    stance_min = stance_rows * dt / 60.0
    out.update(
        true_episodes=len(delays) + missed,
        detected=len(delays),
        missed=missed,
        delay_median_s=float(np.median(delays)) if delays else None,
        delay_max_s=float(np.max(delays)) if delays else None,
        false_positives=fp,
        stance_minutes=stance_min,
        false_positives_per_stance_minute=fp / stance_min if stance_min else None,
        false_positive_row_fraction=fp_rows / stance_rows if stance_rows else None,
        mu_estimates_on_patch=mus_on,
        mu_estimates_off_patch=mus_off,
    )
    return out


def figure(run: Path, png: Path, patch: tuple[float, float] | None) -> None:
    """Per foot: true and estimated sliding speed, detections, the QP's assumed mu."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    log = np.load(run / "log.npz", allow_pickle=True)
    t, x = log["time_s"], log["p_feet_true_in_world"][:, :, 0]
    sel = np.ones_like(t, dtype=bool)
    if patch is not None:
        near = np.any((x > patch[0] - 0.1) & (x < patch[1] + 0.1), axis=1)
        if near.any():
            sel = (t >= t[near][0] - 5.0) & (t <= t[near][-1] + 5.0)
    fig, axes = plt.subplots(4, 2, figsize=(13, 9), sharex=True)
    for i, leg in enumerate(LEGS):
        a, b = axes[i]
        a.plot(t[sel], log["slip_speed_true_m_s"][sel, i], "k", lw=0.8, label="true sliding speed")
        a.plot(t[sel], log["slip_speed_est_m_s"][sel, i], "C0", lw=0.8, label="estimated (S1)")
        d = log["slip_detected"][sel, i] > 0.5
        a.fill_between(t[sel], 0, d * 0.3, color="C3", alpha=0.3, step="mid", label="detected")
        a.set_ylim(0, 0.3)
        a.set_ylabel(f"{leg}  m/s")
        b.plot(
            t[sel],
            log["mu_assumed"][sel, i],
            "C2",
            label="mu of the belief (the QP's with recovery on)",
        )
        b.plot(t[sel], log["mu_estimate"][sel, i], "C1.", ms=3, label="estimate of a slip")
        b.plot(t[sel], log["force_ratio_est"][sel, i], "0.6", lw=0.5, label="|f_t|/f_n (estimated)")
        b.set_ylim(0, 0.8)
        if i == 0:
            a.legend(loc="upper left", fontsize=7)
            b.legend(loc="upper left", fontsize=7)
    axes[-1][0].set_xlabel("time (s)")
    axes[-1][1].set_xlabel("time (s)")
    summary = json.loads((run / "summary.json").read_text())
    fig.suptitle(f"{run.name}: {summary['outcome']}, {summary['distance_m']:.3f} m")
    fig.tight_layout()
    fig.savefig(png, dpi=110)


def main() -> None:
    """Command line: print the measurement as JSON, optionally draw the figure."""
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("run", type=Path)
    p.add_argument("--patch", type=float, nargs=2, default=None, metavar=("FROM", "TO"))
    p.add_argument("--true-speed", type=float, default=0.01)
    p.add_argument("--figure", type=Path, default=None)
    a = p.parse_args()
    patch = tuple(a.patch) if a.patch else None
    print(json.dumps(measure(a.run, patch, a.true_speed), indent=1))
    if a.figure:
        figure(a.run, a.figure, patch)


if __name__ == "__main__":
    main()

"""The theta frontier of whole-walk sweeps: distance, slip and saturation against the groove angle.

Reads the ``results.jsonl`` of one or more ``steepwalk sweep SCENARIO --grid
terrain.theta_deg=...`` directories (one per controller) and draws, against ``theta``, the
distance walked (filled marker: completed; open: fell, slipped or timed out), the largest stance
slip and the fraction of torque-saturated cycles; dashed lines mark a predicted theta_max per
controller when given. Prints the table (markdown) and each sweep's theta_max: the largest angle
up to which every swept angle completed.

Usage::

    python tools/plot_theta_frontier.py OUT.png "label=SWEEP_DIR" [...] [--predicted label=DEG ...]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from steepwalk.experiments.sweep import load_results  # noqa: E402
from steepwalk.robot.legs import JOINT_NAMES  # noqa: E402


def _records(sweep_dir: Path) -> list[dict]:
    """``(theta, summary)`` of each finished run, by angle."""
    rows = [
        (float(r["overrides"]["terrain.theta_deg"]), r["summary"])
        for r in load_results(sweep_dir)
        if not r.get("failed")
    ]
    return sorted(rows, key=lambda row: row[0])


def _most_saturated(summary: dict) -> str:
    """The joint with the most saturated cycles and their count, or a dash."""
    cycles = summary.get("saturated_joint_cycles") or []
    if not cycles or max(cycles) == 0:
        return "-"
    j = max(range(len(cycles)), key=cycles.__getitem__)
    return f"{JOINT_NAMES[j]} ({cycles[j]})"


def theta_max(rows: list) -> float | None:
    """The largest angle up to which every swept angle completed (None: the first did not)."""
    best = None
    for theta, s in rows:
        if s["outcome"] != "completed":
            break
        best = theta
    return best


def main() -> None:
    """Parse the arguments, print the table, write the figure."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("sweeps", nargs="+", help="label=SWEEP_DIR")
    ap.add_argument("--predicted", action="append", default=[], help="label=DEG")
    args = ap.parse_args()
    predicted = dict(p.split("=", 1) for p in args.predicted)
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    print("| controller | theta deg | outcome | distance m | sim s | slip mm | tilt deg | "
          "saturation % | most saturated joint | reason |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|---|---|")
    for k, spec in enumerate(args.sweeps):
        label, path = spec.split("=", 1)
        rows = _records(Path(path))
        color = f"C{k}"
        th = [t for t, _ in rows]
        done = [s["outcome"] == "completed" for _, s in rows]
        series = (
            [s["distance_m"] for _, s in rows],
            [1e3 * s["max_stance_slip_m"] for _, s in rows],
            [100.0 * s["torque_saturation_fraction"] for _, s in rows],
        )
        for ax, ys in zip(axes, series, strict=True):
            ax.plot(th, ys, "-", color=color, lw=1)
            for t, y, ok in zip(th, ys, done, strict=True):
                ax.plot(t, y, "o", color=color, mfc=color if ok else "white")
        axes[0].plot([], [], "o-", color=color, label=f"{label} (theta_max {theta_max(rows)})")
        if label in predicted:
            for ax in axes:
                ax.axvline(float(predicted[label]), color=color, ls="--", lw=1)
        for t, s in rows:
            reason = (s.get("outcome_reason") or "").replace("|", "/")
            print(
                f"| {label} | {t:g} | {s['outcome']} | {s['distance_m']:.3f} | "
                f"{s['sim_time_s']:.1f} | {1e3 * s['max_stance_slip_m']:.2f} | "
                f"{s['max_base_tilt_deg']:.2f} | {100 * s['torque_saturation_fraction']:.2f} | "
                f"{_most_saturated(s)} | {reason} |"
            )
        print(f"\n{label}: theta_max {theta_max(rows)} deg\n")
    axes[0].set_ylabel("distance walked, m")
    axes[1].set_ylabel("largest stance slip, mm")
    axes[1].set_yscale("log")
    axes[2].set_ylabel("saturated cycles, %")
    axes[2].set_xlabel("groove wall angle theta, deg")
    title = "filled: completed; dashed: static prediction"
    axes[0].legend(fontsize=8, title=title, title_fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

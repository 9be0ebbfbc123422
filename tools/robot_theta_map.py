"""The robots' groove-angle map: one whole walk per robot and angle, from sweep directories.

Usage::

    python tools/robot_theta_map.py OUT.png SWEEP_DIR [SWEEP_DIR ...] [--runs RUN_DIR ...]

Each ``SWEEP_DIR`` is a ``steepwalk sweep groove50 --grid terrain.theta_deg=... --set
robot.name=NAME`` directory (its ``results.jsonl``); each ``--runs`` directory a single
``steepwalk run`` (its ``summary.json``). Prints a markdown table (robot x angle: outcome, slip,
saturation, peak torque over the limit) and draws the map (docs/robots.md).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from steepwalk.experiments.metrics import CLEAN_SLIP_M  # noqa: E402
from steepwalk.experiments.sweep import load_results  # noqa: E402
from steepwalk.robot.description import ROBOT_NAMES, robot_description  # noqa: E402


def _cell(summary: dict, run_dir: Path | None) -> dict:
    cfg = summary["config"]
    robot = cfg["robot"].get("name") or "hyq"
    peak = None
    log = None if run_dir is None else run_dir / "log.npz"
    if log is not None and log.is_file():
        tau = np.abs(np.load(log)["tau_cmd_nm"]).max(axis=0)
        peak = float((tau / robot_description(robot).torque_limit_nm).max())
    ok = summary["outcome"] == "completed" and summary["max_stance_slip_m"] <= CLEAN_SLIP_M
    return {
        "robot": robot,
        "theta_deg": float(cfg["terrain"]["theta_deg"]),
        "outcome": summary["outcome"],
        "walked": ok,
        "slip_mm": 1e3 * summary["max_stance_slip_m"],
        "saturation": summary["torque_saturation_fraction"],
        "peak_ratio": peak,
        "sim_s": summary["sim_time_s"],
        "reason": summary.get("outcome_reason") or "",
    }


def collect(sweeps: list[Path], runs: list[Path]) -> list[dict]:
    """One cell per (robot, angle): the sweeps' records and the single runs' summaries."""
    cells = {}
    for d in sweeps:
        for rec in load_results(d):
            run_dir = d / "runs" / rec["run_id"]
            c = _cell(json.loads((run_dir / "summary.json").read_text()), run_dir)
            cells[c["robot"], c["theta_deg"]] = c
    for d in runs:
        c = _cell(json.loads((d / "summary.json").read_text()), d)
        cells[c["robot"], c["theta_deg"]] = c
    return sorted(cells.values(), key=lambda c: (ROBOT_NAMES.index(c["robot"]), c["theta_deg"]))


def table(cells: list[dict]) -> str:
    """Markdown: one row per cell."""
    head = "| robot | theta deg | outcome | walked | max slip mm | saturation | peak |tau|/limit |"
    rows = [head.replace("|tau|", "\\|tau\\|") + " sim s |", "|---|---|---|---|---|---|---|---|"]
    for c in cells:
        peak = "-" if c["peak_ratio"] is None else f"{c['peak_ratio']:.2f}"
        walked = "yes" if c["walked"] else "no"
        rows.append(
            f"| {c['robot']} | {c['theta_deg']:g} | {c['outcome']} | {walked}"
            f" | {c['slip_mm']:.2f} | {c['saturation']:.3f} | {peak} | {c['sim_s']:.1f} |"
        )
    return "\n".join(rows)


def plot(cells: list[dict], path: Path) -> None:
    """The map: robots down, angles across; green walked, red not; slip in each cell."""
    robots = [r for r in ROBOT_NAMES if any(c["robot"] == r for c in cells)]
    thetas = sorted({c["theta_deg"] for c in cells})
    fig, ax = plt.subplots(figsize=(1.1 * len(thetas) + 2.0, 0.6 * len(robots) + 1.4))
    for c in cells:
        x, y = thetas.index(c["theta_deg"]), robots.index(c["robot"])
        colour = "#4caf50" if c["walked"] else "#e57373"
        ax.add_patch(plt.Rectangle((x - 0.45, y - 0.4), 0.9, 0.8, color=colour))
        ax.text(
            x, y, f"{c['outcome']}\n{c['slip_mm']:.1f} mm", ha="center", va="center", fontsize=7
        )
    ax.set_xticks(range(len(thetas)), [f"{t:g}" for t in thetas])
    ax.set_yticks(range(len(robots)), robots)
    ax.set_xlim(-0.6, len(thetas) - 0.4)
    ax.set_ylim(len(robots) - 0.5, -0.5)
    ax.set_xlabel("groove wall inclination theta, deg (own URDF torque limits, whole walks)")
    ax.set_title("walked (green): completed with stance slip <= 5 mm; one run per cell")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:
    """Parse the arguments, print the table, draw the map."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out", type=Path)
    p.add_argument("sweeps", type=Path, nargs="*")
    p.add_argument("--runs", type=Path, nargs="*", default=[])
    a = p.parse_args()
    cells = collect(a.sweeps, a.runs)
    print(table(cells))
    plot(cells, a.out)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()

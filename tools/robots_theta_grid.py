"""Each robot's steepest groove from the whole-walk sweep, with and without torque limits.

Usage::

    python tools/robots_theta_grid.py OUT.png --limits SWEEP_DIR --nolimits SWEEP_DIR [--static]

Each ``SWEEP_DIR`` is a ``steepwalk sweep groove50 --grid terrain.theta_deg=30,...,70 --grid
robot.name=hyq,...`` directory (its ``results.jsonl`` and ``runs/<id>/``), the second made with
``--set robot.torque_limits=off``. Prints, as Markdown (docs/robots.md):

* per robot and angle, with the limits: the outcome, whether it **walked** (outcome
  ``completed`` with the stance feet sliding at most 5 mm), the largest slip, the fraction of
  saturated cycles, the peak ``|tau| / limit`` over the log with its joint, and the first joint
  to saturate (the first logged row, 10 ms apart, where a commanded torque is at its limit);
  the same without limits (peak over the URDF limit, which the run did not apply);
* per robot: ``theta_max`` with and without limits (the largest angle of the grid up to which
  every angle walked), the first-saturating joint at the smallest angle that saturated, and,
  with ``--static``, the static prediction of :mod:`steepwalk.experiments.static_limits`
  (three feet, the controller's mu 0.5).

The figure: the two maps (robots down, angles across) and theta_max per robot.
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

CONTROLLER_MU = 0.5
"""The controller's friction coefficient, the static prediction's cones."""


def _joint_names(robot: str) -> list[str]:
    d = robot_description(robot)
    return [f"{leg}_{j}" for leg in d.legs for j in d.joints_per_leg]


def _cell(summary: dict, run_dir: Path) -> dict:
    """One run's row: outcome, slip, saturation, peak and first-saturating joint."""
    cfg = summary["config"]
    robot = cfg["robot"].get("name") or "hyq"
    limit = robot_description(robot).torque_limit_nm
    names = _joint_names(robot)
    tau = np.abs(np.load(run_dir / "log.npz")["tau_cmd_nm"])
    ratio = tau / limit
    peaks = ratio.max(axis=0)
    peak_j = int(np.argmax(peaks))
    n_at_limit = int((peaks >= 1.0 - 1e-9).sum())
    at_limit = ratio >= 1.0 - 1e-9
    first = None
    if cfg["robot"].get("torque_limits", "on") == "on" and at_limit.any():
        row = int(np.flatnonzero(at_limit.any(axis=1))[0])
        first = names[int(np.argmax(ratio[row]))]
    return {
        "robot": robot,
        "theta_deg": float(cfg["terrain"]["theta_deg"]),
        "outcome": summary["outcome"],
        "walked": summary["outcome"] == "completed"
        and summary["max_stance_slip_m"] <= CLEAN_SLIP_M,
        "slip_mm": 1e3 * summary["max_stance_slip_m"],
        "saturation": summary["torque_saturation_fraction"],
        "peak_ratio": float(ratio[:, peak_j].max()),
        # Several joints at their limits: how many (the first to get there is first_saturated).
        "peak_joint": names[peak_j] if n_at_limit <= 1 else f"{n_at_limit} joints",
        "first_saturated": first,
        "distance_m": summary["distance_m"],
        "sim_s": summary["sim_time_s"],
    }


def collect(sweep: Path) -> dict[tuple[str, float], dict]:
    """(robot, angle) -> cell, from a sweep directory."""
    cells = {}
    for rec in load_results(sweep):
        run_dir = sweep / "runs" / rec["run_id"]
        c = _cell(json.loads((run_dir / "summary.json").read_text()), run_dir)
        cells[c["robot"], c["theta_deg"]] = c
    return cells


def theta_max(cells: dict, robot: str) -> float | None:
    """The largest angle up to which every angle of the grid walked (None: not the first)."""
    best = None
    for theta in sorted(t for r, t in cells if r == robot):
        if not cells[robot, theta]["walked"]:
            break
        best = theta
    return best


def first_saturating_joint(cells: dict, robot: str) -> str:
    """The first joint to saturate at the smallest angle where any did ('-': none did)."""
    for theta in sorted(t for r, t in cells if r == robot):
        joint = cells[robot, theta]["first_saturated"]
        if joint is not None:
            return f"{joint} at {theta:g} deg"
    return "-"


def cell_table(limits: dict, nolimits: dict) -> str:
    """Markdown: one row per robot and angle, both sweeps side by side."""
    rows = [
        "| robot | theta deg | limits: outcome | walked | slip mm | saturated"
        " | peak \\|tau\\|/limit | first saturated | no limits: outcome | walked | slip mm"
        " | peak \\|tau\\|/limit |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for key in sorted(set(limits) | set(nolimits), key=lambda k: (ROBOT_NAMES.index(k[0]), k[1])):
        a, b = limits.get(key), nolimits.get(key)
        left = (
            " - | - | - | - | - | - |"
            if a is None
            else f" {a['outcome']} | {'yes' if a['walked'] else 'no'} | {a['slip_mm']:.2f}"
            f" | {a['saturation']:.3f} | {a['peak_ratio']:.2f} ({a['peak_joint']})"
            f" | {a['first_saturated'] or '-'} |"
        )
        right = (
            " - | - | - | - |"
            if b is None
            else f" {b['outcome']} | {'yes' if b['walked'] else 'no'} | {b['slip_mm']:.2f}"
            f" | {b['peak_ratio']:.2f} ({b['peak_joint']}) |"
        )
        rows.append(f"| {key[0]} | {key[1]:g} |" + left + right)
    return "\n".join(rows)


def _grid_text(theta: float | None, grid: list[float]) -> str:
    if theta is None:
        return f"< {grid[0]:g}"
    return f">= {theta:g}" if theta == grid[-1] else f"{theta:g}"


def summary_table(limits: dict, nolimits: dict, static: dict | None) -> tuple[str, dict]:
    """Markdown: theta_max per robot both ways (and the static prediction); the values."""
    head = "| robot | theta_max, limits | theta_max, no limits | first saturating joint |"
    rows = [head + (" static prediction (mu 0.5) |" if static else ""), "|---|---|---|---|"]
    rows[1] += "---|" if static else ""
    values = {}
    for robot in [r for r in ROBOT_NAMES if any(k[0] == r for k in limits)]:
        grid = sorted(t for r, t in limits if r == robot)
        tl, tn = theta_max(limits, robot), theta_max(nolimits, robot)
        values[robot] = (tl, tn, None if static is None else static[robot])
        row = f"| {robot} | {_grid_text(tl, grid)} | {_grid_text(tn, grid)}"
        row += f" | {first_saturating_joint(limits, robot)} |"
        if static:
            row += f" {_grid_text(static[robot], grid)} |"
        rows.append(row)
    return "\n".join(rows), values


def static_prediction(grid: list[float]) -> dict[str, float | None]:
    """Each robot's predicted theta_max on the grid (three feet, cones at the controller's mu)."""
    from steepwalk.experiments.static_limits import predicted_theta_max, static_ratio

    return {
        robot: predicted_theta_max([static_ratio(robot, t, CONTROLLER_MU) for t in grid])
        for robot in ROBOT_NAMES
    }


def plot(limits: dict, nolimits: dict, values: dict, path: Path) -> None:
    """Two maps (limits, no limits) and theta_max per robot."""
    robots = [r for r in ROBOT_NAMES if r in values]
    thetas = sorted({t for _, t in limits} | {t for _, t in nolimits})
    fig, axes = plt.subplots(1, 3, figsize=(17, 0.55 * len(robots) + 2.2))
    for ax, cells, title in (
        (axes[0], limits, "own URDF torque limits"),
        (axes[1], nolimits, "no torque limits"),
    ):
        for (robot, theta), c in cells.items():
            x, y = thetas.index(theta), robots.index(robot)
            colour = "#4caf50" if c["walked"] else "#e57373"
            ax.add_patch(plt.Rectangle((x - 0.45, y - 0.4), 0.9, 0.8, color=colour))
            text = f"{c['outcome'][:5]}\n{c['peak_ratio']:.2f}"
            ax.text(x, y, text, ha="center", va="center", fontsize=6.5)
        ax.set_xticks(range(len(thetas)), [f"{t:g}" for t in thetas])
        ax.set_yticks(range(len(robots)), robots)
        ax.set_xlim(-0.6, len(thetas) - 0.4)
        ax.set_ylim(len(robots) - 0.5, -0.5)
        ax.set_xlabel("wall inclination theta, deg")
        ax.set_title(f"{title}: walked (green); peak |tau|/limit", fontsize=9)
    ax = axes[2]
    y = np.arange(len(robots))
    for k, (label, colour) in enumerate(
        (("limits", "#1976d2"), ("no limits", "#90caf9"), ("static, mu 0.5", "#ffb74d"))
    ):
        vals = [values[r][k] for r in robots]
        if all(v is None for v in vals) and k == 2:
            continue
        shown = [thetas[0] - 5 if v is None else v for v in vals]
        ax.barh(y + (k - 1) * 0.27, np.array(shown) - (thetas[0] - 5), 0.25,
                left=thetas[0] - 5, color=colour, label=label)  # fmt: skip
    ax.set_yticks(y, robots)
    ax.set_ylim(len(robots) - 0.5, -0.5)
    ax.set_xlim(thetas[0] - 5, thetas[-1] + 2)
    ax.set_xlabel(f"theta_max, deg (the grid ends at {thetas[-1]:g}: a bar there is '>=')")
    ax.set_title("steepest groove walked, whole walks, one run per cell", fontsize=9)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:
    """Parse the arguments, print the tables, draw the figure."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out", type=Path)
    p.add_argument("--limits", type=Path, required=True)
    p.add_argument("--nolimits", type=Path, required=True)
    p.add_argument("--static", action="store_true", help="add the static prediction")
    a = p.parse_args()
    limits, nolimits = collect(a.limits), collect(a.nolimits)
    grid = sorted({t for _, t in limits})
    static = static_prediction(grid) if a.static else None
    print(cell_table(limits, nolimits))
    text, values = summary_table(limits, nolimits, static)
    print()
    print(text)
    plot(limits, nolimits, values, a.out)
    print(f"\nwrote {a.out}")


if __name__ == "__main__":
    main()

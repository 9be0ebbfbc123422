"""The ice-patch map: patch friction x patch length, recovery off and on (docs/ice.md).

Usage::

    python tools/patch_map.py OUT.png SWEEP_DIR

``SWEEP_DIR`` is a ``steepwalk sweep groove50 --grid terrain.patch_mu=... --grid
terrain.patch_to_m=... --grid controller.slip_recovery=off,on --set terrain.patch_from_m=A``
directory. Prints a Markdown table (one row per patch, recovery off and on side by side:
outcome, distance, largest stance slip, saturated cycles, QP best efforts) and draws two maps
(recovery off, on), green where the whole walk completed with at most 5 mm of stance slip,
yellow where it completed sliding more, red where it did not complete.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from steepwalk.experiments.metrics import CLEAN_SLIP_M  # noqa: E402
from steepwalk.experiments.sweep import load_results  # noqa: E402


def collect(sweep: Path) -> dict[tuple[float, float, str], dict]:
    """(patch mu, patch length m, recovery) -> the run's summary."""
    cells = {}
    for rec in load_results(sweep):
        s = json.loads((sweep / "runs" / rec["run_id"] / "summary.json").read_text())
        t = s["config"]["terrain"]
        length = round(t["patch_to_m"] - t["patch_from_m"], 6)
        cells[float(t["patch_mu"]), length, s["config"]["controller"]["slip_recovery"]] = s
    return cells


def _colour(s: dict) -> str:
    if s["outcome"] != "completed":
        return "#e57373"
    return "#4caf50" if s["max_stance_slip_m"] <= CLEAN_SLIP_M else "#fff176"


def _text(s: dict) -> str:
    return (
        f"{s['outcome']} at {s['sim_time_s']:.0f} s, {s['distance_m']:.3f} m,"
        f" slip {1e3 * s['max_stance_slip_m']:.1f} mm,"
        f" sat. {100 * s['torque_saturation_fraction']:.2f} %,"
        f" {s['qp_counts']['best_effort']} best efforts"
    )


def table(cells: dict) -> str:
    """Markdown: one row per patch, recovery off and on."""
    rows = ["| patch mu | length m | recovery off | recovery on |", "|---|---|---|---|"]
    for mu, length in sorted({(m, n) for m, n, _ in cells}):
        off, on = cells.get((mu, length, "off")), cells.get((mu, length, "on"))
        rows.append(
            f"| {mu:g} | {length:g} | {'-' if off is None else _text(off)}"
            f" | {'-' if on is None else _text(on)} |"
        )
    return "\n".join(rows)


def plot(cells: dict, path: Path) -> None:
    """Two maps, patch mu across and patch length down."""
    mus = sorted({m for m, _, _ in cells})
    lengths = sorted({n for _, n, _ in cells})
    fig, axes = plt.subplots(1, 2, figsize=(2.0 * len(mus) + 2, 1.1 * len(lengths) + 1.6))
    for ax, recovery in zip(axes, ("off", "on"), strict=True):
        for (mu, length, rec), s in cells.items():
            if rec != recovery:
                continue
            x, y = mus.index(mu), lengths.index(length)
            ax.add_patch(plt.Rectangle((x - 0.45, y - 0.4), 0.9, 0.8, color=_colour(s)))
            label = (
                f"{s['outcome']}\n{s['distance_m']:.2f} m\n{1e3 * s['max_stance_slip_m']:.1f} mm"
            )
            ax.text(x, y, label, ha="center", va="center", fontsize=7)
        ax.set_xticks(range(len(mus)), [f"{m:g}" for m in mus])
        ax.set_yticks(range(len(lengths)), [f"{n:g}" for n in lengths])
        ax.set_xlim(-0.6, len(mus) - 0.4)
        ax.set_ylim(len(lengths) - 0.5, -0.5)
        ax.set_xlabel("patch friction (true mu; the controller assumes 0.5)")
        ax.set_ylabel("patch length along the walk, m")
        ax.set_title(f"recovery {recovery}: distance, largest stance slip", fontsize=9)
    title = "groove50, 150 Nm limits, whole walks: green clean, yellow slid > 5 mm, red failed"
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:
    """Parse the arguments, print the table, draw the maps."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out", type=Path)
    p.add_argument("sweep", type=Path)
    a = p.parse_args()
    cells = collect(a.sweep)
    print(table(cells))
    plot(cells, a.out)
    print(f"\nwrote {a.out}")


if __name__ == "__main__":
    main()

r"""The shaped grooves' frontier: distance walked and largest slip against roughness and divergence.

Reads sweeps' ``results.jsonl`` (a sweep directory or the file itself, e.g. the records in
``docs/data/terrain-shapes/``) and draws two panels, roughness and divergence, with one series
per ``LABEL=PATH[,PATH...]`` argument: each run's distance along the axis (a filled marker for
``completed``, an open one for anything else) and, on the right axis, its largest stance slip.
A run's swept value is its override of ``terrain.roughness_m`` (in cm) or
``terrain.divergence_deg``; a file of runs without that override (the scenario's own walks,
``models-*.results.jsonl``) contributes its ``controller.terrain_model = touch`` run at the
value given after a colon (``PATH:1.5``).

Usage::

    python tools/plot_shape_frontier.py OUT.png \
        --roughness "shipped=A/results.jsonl,models-irregular.results.jsonl:1.5" "paper=B" \
        --divergence "shipped=C,models-diverging.results.jsonl:2" "paper=D"
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

KEYS = {"roughness": ("terrain.roughness_m", 100.0, "RMS roughness (cm)"),
        "divergence": ("terrain.divergence_deg", 1.0, "divergence per wall (deg)")}  # fmt: skip


def _runs(spec: str, key: str, scale: float) -> list[tuple[float, dict]]:
    """``(swept value, summary)`` of every run of one ``PATH[,PATH...]`` series."""
    out = []
    for item in spec.split(","):
        path, _, fixed = item.partition(":")
        p = Path(path)
        p = p / "results.jsonl" if p.is_dir() else p
        for line in p.read_text().splitlines():
            r = json.loads(line)
            s, ov = r.get("summary"), r["overrides"]
            if not s:
                continue
            if key in ov:
                out.append((float(ov[key]) * scale, s))
            elif fixed and ov.get("controller.terrain_model", "touch") == "touch":
                out.append((float(fixed), s))
    return sorted(out, key=lambda x: x[0])


def main() -> None:
    """Parse the arguments, draw the two panels, write the figure."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--roughness", nargs="+", default=[], metavar="LABEL=PATHS")
    ap.add_argument("--divergence", nargs="+", default=[], metavar="LABEL=PATHS")
    args = ap.parse_args()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, name in zip(axes, ("roughness", "divergence"), strict=True):
        key, scale, xlabel = KEYS[name]
        slip_ax = ax.twinx()
        for k, spec in enumerate(getattr(args, name)):
            label, _, paths = spec.partition("=")
            runs = _runs(paths, key, scale)
            colour = f"C{k}"
            x = [v for v, _ in runs]
            ax.plot(x, [s["distance_m"] for _, s in runs], "-", color=colour, alpha=0.5)
            for v, s in runs:
                done = s["outcome"] == "completed"
                ax.plot(v, s["distance_m"], "o", color=colour, mfc=colour if done else "none")
            slip_ax.plot(
                x, [1e3 * s["max_stance_slip_m"] for _, s in runs], "x--", color=colour,
                alpha=0.7, label=f"{label}: slip",
            )  # fmt: skip
            ax.plot([], [], "o-", color=colour, label=f"{label}: distance")
        ax.axhline(2.5, color="grey", lw=0.8, ls=":")
        slip_ax.set_yscale("log")
        slip_ax.set_ylabel("largest stance slip (mm, x)")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("distance along the axis (m; open: did not complete)")
        ax.set_title(f"{name}: whole walks, 150 Nm limits")
        lines = ax.get_legend_handles_labels()
        more = slip_ax.get_legend_handles_labels()
        ax.legend(lines[0] + more[0], lines[1] + more[1], fontsize=7, loc="lower left")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

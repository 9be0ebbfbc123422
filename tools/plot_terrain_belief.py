"""Estimated vs true wall normals along a walk learnt by touch (docs/terrain.md's figure).

Reads the ``terrain_belief.npz`` of one or more runs with ``controller.terrain_model=touch``
(every touchdown's plane fit, the fit after the later refits, and the true normal there) and
plots, per wall, the inclination of each normal (its angle from the vertical, deg) against
the touchdown's x: the prior's (``summary.json``'s told inclination), the fit at the
touchdown, the fit at the end of the run and the truth; and the angle between estimate and
truth with the fit's conditioning.

Usage::

    python tools/plot_terrain_belief.py RUN_DIR [RUN_DIR ...] --out docs/figures/terrain_touch.png
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _inclination_deg(n: np.ndarray) -> np.ndarray:
    """Angle of each normal (n, 3) from the vertical, deg."""
    return np.degrees(np.arccos(np.clip(n[:, 2] / np.linalg.norm(n, axis=1), -1.0, 1.0)))


def _angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    cos = np.einsum("ij,ij->i", a, b) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def main() -> None:
    """Plot the runs given on the command line."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", type=Path)
    ap.add_argument("--out", type=Path, default=Path("terrain_touch.png"))
    args = ap.parse_args()
    fig, axes = plt.subplots(
        2, len(args.runs), figsize=(5.5 * len(args.runs), 6.5), squeeze=False, sharex=True
    )
    for col, run in enumerate(args.runs):
        b = np.load(run / "terrain_belief.npz")
        cfg = json.loads((run / "summary.json").read_text())["config"]
        theta = cfg["terrain"]["theta_deg"]
        err = cfg["controller"]["slope_error_deg"]
        p = b["p_touch_in_world"]
        ax, ax2 = axes[0, col], axes[1, col]
        for side, marker in ((1.0, "o"), (-1.0, "s")):
            k = np.sign(p[:, 1]) == side
            name = "left" if side > 0 else "right"
            ax.plot(p[k, 0], _inclination_deg(b["normal"][k]), marker, ms=5, mfc="none",
                    label=f"{name} wall: fit at touchdown")  # fmt: skip
            ax.plot(p[k, 0], _inclination_deg(b["normal_final"][k]), marker, ms=3,
                    label=f"{name} wall: fit at the end")  # fmt: skip
            ax2.plot(p[k, 0], _angle_deg(b["normal_final"][k], b["normal_true"][k]), marker,
                     ms=4, label=f"{name} wall")  # fmt: skip
        ax.axhline(theta, color="k", lw=1, label=f"true {theta:g} deg")
        ax.axhline(theta + err, color="r", lw=1, ls="--", label=f"prior {theta + err:g} deg")
        ax.set_title(f"{run.name}: prior error {err:+g} deg")
        ax.set_ylabel("wall inclination of the normal, deg")
        ax.legend(fontsize=7)
        ax2.set_xlabel("touchdown x, m (as estimated)")
        ax2.set_ylabel("estimate vs true normal, deg")
        ax2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

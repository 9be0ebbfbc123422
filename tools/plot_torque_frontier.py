"""The figure of docs/torque-frontier.md: peak |tau| / tau_max along the 60 deg walk, per run.

Reads the ``torque_trace.npz`` that ``tools/phase_torque_jumps.py`` writes beside each run and
draws, per 10 ms, the largest ratio of any joint's torque to its limit, with the run's outcome.

Usage::

    python tools/plot_torque_frontier.py OUT.png LABEL=RUN_DIR [LABEL=RUN_DIR ...]
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main() -> None:
    """Parse ``OUT.png LABEL=RUN_DIR ...`` and draw the figure."""
    out, runs = Path(sys.argv[1]), [a.split("=", 1) for a in sys.argv[2:]]
    fig, ax = plt.subplots(figsize=(9, 3.6))
    for label, run in runs:
        trace = np.load(Path(run) / "torque_trace.npz")
        summary = json.loads((Path(run) / "summary.json").read_text())
        text = f"{label}: {summary['outcome']} at {summary['sim_time_s']:.1f} s, "
        text += f"{summary['distance_m']:.2f} m"
        ax.plot(trace["time_s"], trace["peak_ratio"], lw=0.6, label=text)
    ax.axhline(1.0, color="k", lw=0.8, ls="--")
    ax.set_xlabel("simulated time, s")
    ax.set_ylabel("max_j |tau_j| / tau_max_j")
    ax.set_ylim(0.0, 1.1)
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title("Peak joint torque along the 60 deg groove walk (150 Nm limits)")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()

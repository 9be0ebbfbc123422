"""A small sweep from Python, in this process (no Ray): the friction the controller assumes.

Two short runs of ``stand50`` (HyQ standing in the 50 deg groove, true mu 1.0) with the
controller told ``controller.mu`` = 0.3 and 0.5, each standing (``task.kind=stand``, so a run
that stands to its end is ``completed``) for 2 simulated seconds: the QP uses the friction it
is told, up to ``|f_t|/f_n`` near the assumed mu. The sweep
directory holds ``sweep.json``, ``results.jsonl`` (one record per run, appended as each
finishes) and ``runs/<run-id>/`` with each run's ``summary.json`` and ``log.npz``; running
the same sweep again into the same directory skips the runs already recorded.

Run: ``.venv/bin/python examples/small_sweep.py [SWEEP_DIR]`` (a temporary directory by
default; about 10-20 s of wall time).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from steepwalk.api import load_results, make_spec, run_sweep


def main(out_dir: Path) -> int:
    """Run the sweep into ``out_dir`` and print each run's outcome."""
    spec = make_spec(
        "stand50", grid=["controller.mu=0.3,0.5"], fixed=["task.kind=stand"], duration_s=2.0
    )
    result = run_sweep(spec, out_dir, workers=0, progress=False)  # workers=0: in-process
    print(
        f"{result.n_runs} runs ({result.skipped} skipped, {result.failed} failed) in "
        f"{result.wall_time_s:.1f} s, results in {out_dir}"
    )
    records = load_results(out_dir / "results.jsonl")
    for rec in sorted(records, key=lambda r: r["overrides"]["controller.mu"]):
        s = rec["summary"]
        print(
            f"  controller.mu={rec['overrides']['controller.mu']}: {s['outcome']}, "
            f"{s['sim_time_s']:.1f} s simulated, max |f_t|/f_n {s['max_tangential_ratio']:.3f}, "
            f"slip {1e3 * s['max_stance_slip_m']:.2f} mm, qp median "
            f"{s['qp_solve_us']['median']:.0f} us"
        )
    return 0 if len(records) == result.n_runs and not result.failed else 1


if __name__ == "__main__":
    if len(sys.argv) > 1:
        sys.exit(main(Path(sys.argv[1])))
    with tempfile.TemporaryDirectory(prefix="steepwalk-sweep-") as tmp:
        sys.exit(main(Path(tmp)))

"""Print the posture ``gait.posture = "min_torque"`` gives a scenario, and its torque ratios.

Usage::

    python tools/optimise_posture.py groove60 [--set section.key=value ...]
"""

from __future__ import annotations

import argparse
import json
import time

from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.posture import scenario_posture


def main() -> None:
    """Parse the arguments, optimise, print the result as JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("--set", action="append", default=[], dest="overrides")
    args = ap.parse_args()
    t0 = time.perf_counter()
    r = scenario_posture(load_scenario(args.scenario, args.overrides))
    out = {
        "scenario": args.scenario,
        "overrides": args.overrides,
        "values": {k: round(v, 4) for k, v in r.values.items()},
        "peak_ratio": round(r.ratio, 4),
        "peak_ratio_per_support": {
            s: round(v, 4)
            for s, v in zip(("4 feet", "no LF", "no LH", "no RF", "no RH"), r.ratios, strict=True)
        },
        "peak_ratio_given_posture": round(r.start_ratio, 4),
        "slsqp": {"iterations": r.iterations, "success": r.success, "message": r.message},
        "wall_s": round(time.perf_counter() - t0, 2),
    }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()

"""Compare two run directories, as the project's run comparison does, minus the ice work's keys.

    python tools/compare_runs_new_keys.py BASELINE_RUN NEW_RUN

Ignored: the wall-time fields, the ``terrain.patch_*`` and ``controller.slip_*`` keys of
``summary.json``'s config, and the slip log arrays of docs/ice.md (and their ``units``
entries). Everything else must be equal; prints IDENTICAL or what differs.
"""

import json
import sys

import numpy as np

NEW_CFG = {"patch_mu", "patch_from_m", "patch_to_m"}
NEW_LOG = {
    "slip_detected",
    "slip_speed_est_m_s",
    "force_ratio_est",
    "mu_estimate",
    "mu_assumed",
    "slip_speed_true_m_s",
}
WALL = {"wall_time_s", "realtime_factor", "qp_solve_us", "wbc_cycle_us"}


def strip(d):
    """The summary without the wall-time fields and the new config keys."""
    if isinstance(d, dict):
        return {
            k: strip(v)
            for k, v in d.items()
            if k not in WALL
            and not k.endswith("_us")
            and "wall" not in k
            and k not in NEW_CFG
            and not k.startswith("slip_")
        }
    return d


def main() -> int:
    """Compare ``sys.argv[1]`` with ``sys.argv[2]``; 0 when identical."""
    a, b = sys.argv[1:3]
    sa, sb = (strip(json.load(open(f"{x}/summary.json"))) for x in (a, b))
    ok = sa == sb
    if not ok:
        print("summary differs:", [k for k in sa if sa.get(k) != sb.get(k)])
    la, lb = (np.load(f"{x}/log.npz", allow_pickle=True) for x in (a, b))
    kb = set(lb.files) - NEW_LOG
    if set(la.files) != kb:
        ok = False
        print("log keys differ:", set(la.files) ^ kb)
    for k in sorted(set(la.files) & kb):
        va, vb = la[k], lb[k]
        if k == "units":
            ua, ub = json.loads(va.item()), json.loads(vb.item())
            same = ua == {kk: v for kk, v in ub.items() if kk not in NEW_LOG}
        else:
            same = np.array_equal(va, vb)
        if not same:
            ok = False
            print("  log array differs:", k)
    print("IDENTICAL" if ok else "DIFFERENT", f"({len(la.files)} log arrays compared)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

"""The largest per-cycle change of the joint torques at every gait-phase change of a run.

Runs a scenario as ``steepwalk run`` does (its summary, log and plots are written to ``--out``),
recording at every control period (1 ms) the twelve torques sent to the joints and the gait
state. Writes ``torque_jumps.json`` beside the summary:

* ``by_transition``: for each kind of phase change (``MOVE_COM->UNLOAD``, ``UNLOAD->SWING``,
  ``SWING->LOAD``, ``SEARCH->LOAD``, ``LOAD->MOVE_COM``), how many occurred and the largest
  ``max_j |tau_j(k) - tau_j(k-1)|``, Nm, within ``--window-ms`` of one of them (with the time,
  s, and the joint);
* ``elsewhere_nm``: the same largest change over the periods outside every window;
* ``by_state``: the largest change within each gait state (with its time and joint);
* ``peak_ratio``: the largest ``max_j |tau_j| / tau_max_j`` of the run;

and ``torque_trace.npz``: per 10 ms, the time, the largest ``|tau_j| / tau_max_j`` in it and
the largest per-cycle change in it, Nm, and the gait state (the figure of
docs/torque-frontier.md).

Usage::

    python tools/phase_torque_jumps.py groove60 --duration 100 --out runs/x [--set k=v ...]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

import steepwalk.experiments.runner as runner
from steepwalk.experiments.config import load_scenario
from steepwalk.robot.legs import JOINT_NAMES


class _Recorder:
    """Wraps a stack's ``control`` to keep each period's torques and gait state."""

    def __init__(self, n_steps: int) -> None:
        self.tau = np.zeros((n_steps, 12))
        self.state = np.zeros(n_steps, dtype=np.int16)
        self.k = 0
        self.names: dict[int, str] = {}
        self.codes: dict = {}

    def wrap(self, stack):
        control = stack.control

        def recorded():
            est, ref, tau = control()
            if self.k < self.tau.shape[0]:
                self.tau[self.k] = tau
                code = self.codes.setdefault(ref.state, len(self.codes))
                self.names[code] = ref.state.name
                self.state[self.k] = code
            self.k += 1
            return est, ref, tau

        stack.control = recorded
        return stack


def jumps(tau: np.ndarray, state: np.ndarray, names: dict, window: int, limit: np.ndarray):
    """The per-cycle torque changes near each kind of phase change and elsewhere.

    Args:
        tau: (n, 12) torques sent at each period, Nm.
        state: (n,) gait-state codes per period.
        names: state code -> state name.
        window: half width of the window around a phase change, periods.
        limit: (12,) the joints' torque limits, Nm (inf: none).

    Returns:
        The ``torque_jumps.json`` dict (see the module docstring).
    """
    d = np.abs(np.diff(tau, axis=0))  # d[k] = |tau(k+1) - tau(k)|
    dmax = d.max(axis=1)
    change = np.flatnonzero(state[1:] != state[:-1]) + 1
    near = np.zeros(dmax.size, dtype=bool)
    out: dict[str, dict] = {}
    for k in change:
        kind = f"{names[int(state[k - 1])]}->{names[int(state[k])]}"
        lo, hi = max(0, k - 1 - window), min(dmax.size, k + window)
        near[lo:hi] = True
        i = lo + int(np.argmax(dmax[lo:hi]))
        entry = out.setdefault(kind, {"count": 0, "max_nm": 0.0})
        entry["count"] += 1
        if dmax[i] >= entry["max_nm"]:
            entry.update(max_nm=float(dmax[i]), t_s=round((i + 1) * 1e-3, 3),
                         joint=JOINT_NAMES[int(np.argmax(d[i]))])  # fmt: skip
    within: dict[str, dict] = {}
    for code, name in names.items():
        mask = state[1:] == code  # the change into period k+1, counted in k+1's state
        if mask.any():
            i = int(np.flatnonzero(mask)[np.argmax(dmax[mask])])
            within[name] = {"max_nm": float(dmax[i]), "t_s": round((i + 1) * 1e-3, 3),
                            "joint": JOINT_NAMES[int(np.argmax(d[i]))]}  # fmt: skip
    far = dmax[~near]
    finite = np.isfinite(limit)
    ratio = np.abs(tau[:, finite]) / limit[finite] if finite.any() else np.zeros((len(tau), 1))
    return {
        "window_ms": window,
        "by_transition": out,
        "elsewhere_nm": float(far.max()) if far.size else 0.0,
        "by_state": within,
        "peak_ratio": float(ratio.max()) if ratio.size else 0.0,
    }


def main() -> None:
    """Parse the arguments, run, write the jumps and the trace."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("--set", action="append", default=[], dest="overrides")
    ap.add_argument("--duration", type=float, default=None, help="simulated s (default: task's)")
    ap.add_argument("--window-ms", type=int, default=50)
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args()
    scenario = load_scenario(args.scenario, args.overrides)
    duration = args.duration if args.duration is not None else scenario.task.duration_s
    rec = _Recorder(int(round(duration / runner.CONTROL_PERIOD_S)) + 1)
    build = runner.build_stack
    runner.build_stack = lambda sc: rec.wrap(build(sc))
    summary = runner.run_scenario(scenario, args.out, duration_s=duration, progress=False)
    n = min(rec.k, rec.tau.shape[0])
    tau, state = rec.tau[:n], rec.state[:n]
    # The ratio to the actuators' limits, even when the simulation ignores them.
    limit = np.asarray(scenario.robot.limits_nm(), dtype=float)
    result = jumps(tau, state, rec.names, args.window_ms, limit)
    result.update(scenario=args.scenario, overrides=args.overrides, duration_s=duration,
                  outcome=summary.get("outcome"), distance_m=summary.get("distance_m"))  # fmt: skip
    (args.out / "torque_jumps.json").write_text(json.dumps(result, indent=2) + "\n")
    m = n // 10 * 10
    ratio = np.abs(tau[:m]) / limit
    np.savez_compressed(
        args.out / "torque_trace.npz",
        time_s=np.arange(m // 10) * 0.01,
        peak_ratio=ratio.reshape(-1, 10, 12).max(axis=(1, 2)),
        max_jump_nm=np.r_[0.0, np.abs(np.diff(tau[:m], axis=0)).max(axis=1)]
        .reshape(-1, 10)
        .max(axis=1),
        state=state[:m:10],
        state_names=json.dumps(rec.names),
    )
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()

"""Where the closed loop's controller cycle goes: ``perf_counter_ns`` probes around its parts.

Builds a scenario's stack as ``steepwalk run`` does, runs the closed loop for ``--warm`` seconds
(3 s of groove50: the first move-CoM), then times ``--cycles`` cycles: the loop's own parts
(observe, estimate, plan, the slip monitor, control: together the summary's ``wbc_cycle_us``)
and, by wrapping them, the planner's (``_fill``, ``legs.solve``, ``legs.com_b``, ...) and the
whole-body controller's (the stance kernel, the QP's build, DAQP's update and solve, the result, the
torque kernels). Each wrapper adds about 0.1 us to what it wraps. Prints the median, mean and
99th percentile of each, us.

Usage::

    python tools/cycle_probe.py [scenario] [--set section.key=value ...]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import steepwalk.control.wbc as wbc_module
from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.runner import build_stack


def _probe(samples: dict, active: list, obj, name: str, label: str) -> None:
    """Wrap ``obj.name`` so that each call's wall time is added to ``samples[label]``, ns."""
    fn = getattr(obj, name)
    clock = time.perf_counter_ns

    def timed(*args, **kwargs):
        t0 = clock()
        out = fn(*args, **kwargs)
        if active[0]:
            samples.setdefault(label, []).append(clock() - t0)
        return out

    setattr(obj, name, timed)


def main() -> None:
    """Parse the arguments, run the loop with the probes, print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", default="groove50")
    ap.add_argument("--set", action="append", default=[], dest="overrides")
    ap.add_argument("--warm", type=float, default=3.0, help="seconds run before timing")
    ap.add_argument("--cycles", type=int, default=3000, help="cycles timed")
    args = ap.parse_args()
    stack = build_stack(load_scenario(args.scenario, args.overrides))
    samples: dict[str, list[int]] = {}
    active = [False]
    ctrl, planner, backend = stack.controller, stack.task.planner, stack.backend
    for obj, name, label in (
        (planner.machine.__class__, "update", "plan: state machine"),
        (planner, "_fill", "plan: fill"),
        (planner.legs, "com_b", "plan: fill: CoM in the base (cached)"),
        (planner.legs, "solve", "plan: fill: legs: IK, J, M, rates, CoM drift"),
        (planner, "_spline_references", "plan: fill: CoM and f_max splines"),
        (planner, "_swing_reference", "plan: fill: swing reference"),
        (planner, "_apply_blend", "plan: landed leg's blend"),
        (planner, "_feet_normals", "plan: fill: normals"),
        (ctrl, "_solve_forces", "control: wrench, QP, eq. (11)"),
        (wbc_module, "_stance_kernel", "control: stance kernel"),
        (ctrl.qp, "solve", "control: GrfQp.solve"),
        (ctrl.qp, "_build", "control: GrfQp.solve: build"),
        (ctrl.qp.solver, "solve", "control: GrfQp.solve: DAQP update + solve"),
        (ctrl.qp, "_finish", "control: GrfQp.solve: status, residual"),
        (wbc_module, "_post_qp_kernel", "control: eq. (11) kernel"),
        (wbc_module, "_joint_torque_kernel", "control: eq. (12) kernel"),
    ):
        _probe(samples, active, obj, name, label)
    parts = ("observe", "estimate", "plan", "slip monitor", "control", "cycle (wbc_cycle_us)")
    loop = {p: [] for p in parts}
    clock = time.perf_counter_ns
    warm = int(round(args.warm / 1e-3))
    for k in range(warm + args.cycles):
        active[0] = k >= warm
        t0 = clock()
        obs = backend.observe()
        t1 = clock()
        est = stack.estimate(obs)
        t2 = clock()
        ref = stack.task.update(obs.time_s, est)
        t3a = clock()
        stack.slip.update(est, ref.stance, ref.normals_in_world)
        t3 = clock()
        tau = ctrl.update(est, ref)
        t4 = clock()
        backend.step(tau)
        stack.judge(ref)
        if active[0]:
            dts = (t1 - t0, t2 - t1, t3a - t2, t3 - t3a, t4 - t3, t4 - t0)
            for p, dt in zip(parts, dts, strict=True):
                loop[p].append(dt)
    backend.close()
    print(f"{'part':44s} {'median us':>10s} {'mean us':>9s} {'p99 us':>9s} {'n':>6s}")
    for label, ns in list(loop.items()) + sorted(samples.items()):
        a = np.asarray(ns, dtype=float) * 1e-3
        print(
            f"{label:44s} {np.median(a):10.1f} {a.mean():9.1f} {np.percentile(a, 99):9.1f} "
            f"{a.size:6d}"
        )
    print(f"gait state at the end: {stack.task.reference.state.name}")


if __name__ == "__main__":
    main()

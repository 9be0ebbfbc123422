"""The backend's and the GRF QP's per-call costs at a walking state of groove50.

Runs ``walk_s`` (default 3.5 s) of groove50 through the runner's loop (3 s standing, then
walking), then, in the same process and on that state, times each call ``repeats`` times
(median, us): the QP as the controller calls it with the foot positions moving by 1 um every
call (so ``H`` is rebuilt and DAQP refactors it, as in walking) and with the same data (only
``g`` uploaded), DAQP's update-and-solve alone through :class:`DaqpSolver`, DAQP's own solve
time (the C solver's ``solve_time``) and its Python wrapper's update and solve, the controller's
whole force step (``WholeBodyController._solve_forces``); ``mj_step2`` + ``mj_step1`` (the
physics inside ``backend.step``), the whole ``backend.step``, its contact-force sum and sensor
reading, the ground truth, and the state estimator. The MuJoCo state is restored after each
stepping measurement.

It reads private members (the controller's stance data, the QP's workspaces, the backend's
``_contact_forces`` and ``_measure``), so it can time code before and after a change: run it
from a ``git archive`` of each commit with ``PYTHONPATH`` pointing there, alternately.

Usage::

    python tools/step_overhead.py [repeats] [walk_s]
"""

from __future__ import annotations

import sys
import time

import mujoco
import numpy as np

from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.runner import run_timed


def _median_us(fn, repeats: int) -> float:
    clock = time.perf_counter_ns
    samples = np.empty(repeats)
    for i in range(repeats):
        t0 = clock()
        fn()
        samples[i] = clock() - t0
    return float(np.median(samples)) * 1e-3


def main(repeats: int = 4000, walk_s: float = 3.5) -> None:
    """Print the medians, us, one line per call."""
    run, _ = run_timed(load_scenario("groove50", []), walk_s)
    stack = run.stack
    backend, ctrl = stack.backend, stack.controller
    m, d = backend.model, backend.data
    obs = backend.observe()
    est = stack.estimate(obs)
    ref = stack.task.reference
    qp = ctrl.qp
    legs, key = ctrl._stance_feet(ref.stance)
    data = ctrl._stance_data[legs.size]
    W = ctrl._regulariser(data)
    args = (data.p_feet_rel_com, data.normals, ctrl.pd.wrench, ctrl.cfg.mu, ctrl.cfg.f_min_n)
    p0 = data.p_feet_rel_com.copy()
    p1 = p0 + 1e-6
    flip = [False]

    def moving():
        flip[0] = not flip[0]
        data.p_feet_rel_com[...] = p1 if flip[0] else p0
        qp.solve(*args, data.f_max_n, W=W, stance=key)

    rows = {"GrfQp.solve, feet moving (H rebuilt)": _median_us(moving, repeats)}
    data.p_feet_rel_com[...] = p0
    rows["GrfQp.solve, same data"] = _median_us(
        lambda: qp.solve(*args, data.f_max_n, W=W, stance=key), repeats
    )
    ws = qp._workspaces[(legs.size, False)]
    sol = ws.last_solution
    rows["DaqpSolver.solve, g only"] = _median_us(lambda: qp.solver.solve(ws.problem, sol), repeats)
    entry = qp.solver._models[id(ws.problem)]
    model = entry[0] if isinstance(entry, tuple) else entry.model
    inside = np.empty(repeats)
    for i in range(repeats):
        inside[i] = model.solve()[3]["solve_time"]
    rows["  of which DAQP's C solve (its solve_time)"] = float(np.median(inside)) * 1e6
    rows["daqp.Model.update(f=g) + Model.solve"] = _median_us(
        lambda: (model.update(f=ws.g), model.solve()), repeats
    )
    rows["WholeBodyController._solve_forces"] = _median_us(
        lambda: ctrl._solve_forces(est, ref), repeats
    )
    saved = mujoco.MjData(m)
    mujoco.mj_copyData(saved, m, d)
    tau = d.ctrl.copy()
    rows["mj_step2 + mj_step1"] = _median_us(
        lambda: (mujoco.mj_step2(m, d), mujoco.mj_step1(m, d)), repeats
    )
    mujoco.mj_copyData(d, m, saved)
    rows["backend.step"] = _median_us(lambda: backend.step(tau), repeats)
    mujoco.mj_copyData(d, m, saved)
    mujoco.mj_step2(m, d)
    mujoco.mj_step1(m, d)
    rows["backend._contact_forces"] = _median_us(backend._contact_forces, repeats)
    rows["backend._measure"] = _median_us(backend._measure, repeats)
    rows["backend.ground_truth"] = _median_us(backend.ground_truth, repeats)
    rows["state estimate"] = _median_us(lambda: stack.estimate(obs), repeats)
    for name, us in rows.items():
        print(f"{name:40s} {us:7.2f} us")
    print(f"contacts {d.ncon}, stance feet {legs.size}, {repeats} calls each")


if __name__ == "__main__":
    main(
        int(sys.argv[1]) if len(sys.argv) > 1 else 4000,
        float(sys.argv[2]) if len(sys.argv) > 2 else 3.5,
    )

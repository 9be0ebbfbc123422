"""What the DAQP call costs by itself, beside the controller's whole QP step.

On the QP of ``steepwalk bench`` (the 50 deg groove stance, four feet, eq. 10's pyramids), after
a warm-up, times ``repeats`` calls each of: ``daqp.Model.update`` of ``f`` alone and of ``H``
and ``f`` (uploading ``H`` refactors it: a moving CoM), ``Model.solve`` (warm, from the last
working set), the two together, the stateless ``daqp.solve`` (set-up and solve every call), and
the controller's whole :meth:`~steepwalk.control.grf_qp.GrfQp.solve` (build, solve, status and
residual). Prints medians, us.

Usage::

    python tools/daqp_overhead.py [repeats]
"""

from __future__ import annotations

import sys
import time

import daqp
import numpy as np

from steepwalk.control.grf_qp import GrfQp
from steepwalk.control.qp_solvers import DaqpSolver
from steepwalk.experiments.bench import GROOVE_N, GROOVE_P, _wrenches


def _median_us(fn, repeats: int) -> float:
    clock = time.perf_counter_ns
    samples = np.empty(repeats)
    for k in range(repeats):
        t0 = clock()
        fn(k)
        samples[k] = clock() - t0
    return float(np.median(samples)) * 1e-3


def main() -> None:
    """Build the bench's QP, time the calls, print the table."""
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 3000
    b = _wrenches(repeats + 100)
    qp = GrfQp(solver=DaqpSolver())
    for k in range(100):
        qp.solve(GROOVE_P, GROOVE_N, b[k], 0.5, 10.0, 8500.0)
    problem = qp.workspace(4, False).problem
    H, g, C, upper, lower = problem.H, problem.g, problem.C, problem.upper, problem.lower
    model = daqp.Model()
    model.setup(H, g, C, upper, lower)
    model.solve()
    rows = {
        "Model.update(f)": lambda k: model.update(f=g),
        "Model.update(H, f) (refactors H)": lambda k: model.update(H=H, f=g),
        "Model.solve (warm)": lambda k: model.solve(),
        "Model.update(f) + solve": lambda k: (model.update(f=g), model.solve()),
        "Model.update(H, f) + solve": lambda k: (model.update(H=H, f=g), model.solve()),
        "daqp.solve (stateless: set-up + solve)": lambda k: daqp.solve(H, g, C, upper, lower),
        "GrfQp.solve (build, DAQP, status, residual)": lambda k: qp.solve(
            GROOVE_P, GROOVE_N, b[k], 0.5, 10.0, 8500.0
        ),
    }
    print(f"{'call':46s} {'median us':>10s}   ({repeats} calls each)")
    for name, fn in rows.items():
        print(f"{name:46s} {_median_us(fn, repeats):10.2f}")


if __name__ == "__main__":
    main()

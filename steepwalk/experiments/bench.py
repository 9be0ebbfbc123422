"""Timing of the GRF QP beside the paper's 6.34 ms and 9.82 ms.

The paper's QP (12 variables, 20 inequalities) took 6.34 ms with OOQP on a 1 GHz PC104, and
9.82 ms with 12 more rows for joint-torque limits.

Every row times one call over ``repeats`` repetitions after a warm-up, with
``time.perf_counter_ns``, on the 50 deg groove stance of the 86.8 kg example-robot-data HyQ
(feet at x = +-0.37, y = +-0.33, 0.6 m below the CoM; mu = 0.5, f_min = 10 N, f_max = 8500 N)
with a slowly varying desired wrench, as in a control loop. Rows are dicts
``{name, median_us, p99_us, n}``; :func:`format_table` prints them beside the paper's numbers.

The whole-controller-cycle row and the ``steepwalk bench`` command live elsewhere and call
:func:`qp_bench_rows`.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from steepwalk.control.grf_qp import GrfQp, solve_grf
from steepwalk.control.qp_solvers import DaqpSolver

PAPER_QP_MS = 6.34
"""Paper: QP with 12 variables and 20 inequalities, OOQP on a 1 GHz PC104, ms."""

PAPER_QP_TORQUE_ROWS_MS = 9.82
"""Paper: the same QP with 12 more rows for joint-torque limits, ms."""

MASS_KG = 86.8
_S50, _C50 = np.sin(np.radians(50.0)), np.cos(np.radians(50.0))
GROOVE_P = np.array([[0.37, 0.33, -0.6], [-0.37, 0.33, -0.6], [0.37, -0.33, -0.6],
                     [-0.37, -0.33, -0.6]])  # fmt: skip
GROOVE_N = np.array([[0, -_S50, _C50], [0, -_S50, _C50], [0, _S50, _C50], [0, _S50, _C50]])
# HyQ-like leg Jacobians at a standing pose (foot ~0.6 m below the hip), for the torque rows.
_J_LEG = np.array([[0.0, -0.6, -0.3], [0.6, 0.0, 0.0], [0.0, 0.15, 0.1]])
GROOVE_J = np.stack([_J_LEG, _J_LEG, _J_LEG, _J_LEG])
TAU_MAX_NM = 150.0


def _wrenches(k: int) -> np.ndarray:
    """(k, 6) slowly varying desired wrenches around the gravity wrench (a control loop)."""
    t = np.arange(k) * 1e-3
    b = np.zeros((k, 6))
    b[:, 0] = 40.0 * np.sin(2 * np.pi * 0.25 * t)
    b[:, 1] = 30.0 * np.cos(2 * np.pi * 0.2 * t)
    b[:, 2] = MASS_KG * 9.81 + 20.0 * np.sin(2 * np.pi * 0.5 * t)
    b[:, 3] = 5.0 * np.sin(2 * np.pi * 0.3 * t)
    b[:, 4] = 5.0 * np.cos(2 * np.pi * 0.3 * t)
    return b


def time_call(fn: Callable[[int], object], repeats: int, warmup: int = 200) -> dict[str, float]:
    """Median and 99th percentile of ``fn(k)``, microseconds, over ``repeats`` calls."""
    for k in range(warmup):
        fn(k)
    samples = np.empty(repeats)
    clock = time.perf_counter_ns
    for k in range(repeats):
        t0 = clock()
        fn(k)
        samples[k] = clock() - t0
    samples *= 1e-3
    return {"median_us": float(np.median(samples)), "p99_us": float(np.percentile(samples, 99)),
            "n": repeats}  # fmt: skip


def qp_bench_rows(repeats: int = 2000) -> list[dict]:
    """Time the GRF QP: stateless solve_grf (DAQP, quadprog; +- torque rows), controller step.

    Args:
        repeats: timed repetitions per row (after a warm-up of min(200, repeats) calls).

    Returns:
        Rows ``{name, median_us, p99_us, n}``.
    """
    warm = min(200, repeats)
    b = _wrenches(repeats + warm)
    p, n = GROOVE_P, GROOVE_N
    rows = []
    for solver in ("daqp", "quadprog"):
        for torque in (False, True):
            kw = {"J_legs": GROOVE_J, "tau_max": TAU_MAX_NM} if torque else {}

            def call(k, solver=solver, kw=kw):
                return solve_grf(p, n, b[k], 0.5, 10.0, 8500.0, solver=solver, **kw)

            name = f"solve_grf {solver}" + (" + 12 torque rows" if torque else "")
            rows.append({"name": name, **time_call(call, repeats, warm)})
    for mode in ("model", "sense", "dual", "primal", "none"):
        for torque in (False, True):
            qp = GrfQp(solver=DaqpSolver(warm_start_mode=mode))
            kw = {"J_legs": GROOVE_J, "tau_max": TAU_MAX_NM} if torque else {}

            def step(k, qp=qp, kw=kw):
                return qp.solve(p, n, b[k], 0.5, 10.0, 8500.0, **kw)

            suffix = " + 12 torque rows" if torque else ""
            name = f"GrfQp step daqp warm={mode}" + suffix
            rows.append({"name": name, **time_call(step, repeats, warm)})
    return rows


def format_table(rows: list[dict]) -> str:
    """The rows as a text table beside the paper's 6.34 ms and 9.82 ms (ratio = paper / ours)."""
    lines = [
        f"{'benchmark':48s} {'median us':>10s} {'p99 us':>10s} {'n':>6s} {'paper ms':>9s} "
        f"{'x faster':>9s}",
        "-" * 97,
    ]
    for r in rows:
        paper = PAPER_QP_TORQUE_ROWS_MS if "torque" in r["name"] else PAPER_QP_MS
        ratio = paper * 1e3 / r["median_us"] if r["median_us"] > 0 else float("inf")
        lines.append(
            f"{r['name']:48s} {r['median_us']:10.1f} {r['p99_us']:10.1f} {r['n']:6d} "
            f"{paper:9.2f} {ratio:9.0f}"
        )
    lines.append(
        "paper: OOQP on a 1 GHz PC104, 12 variables, 20 inequalities (6.34 ms) and with 12 "
        "torque-limit rows (9.82 ms)"
    )
    return "\n".join(lines)


__all__ = ["PAPER_QP_MS", "PAPER_QP_TORQUE_ROWS_MS", "format_table", "qp_bench_rows", "time_call"]

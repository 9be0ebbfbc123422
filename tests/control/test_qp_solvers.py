"""Tests of the QP solver interface (DAQP and quadprog)."""

from __future__ import annotations

import numpy as np
import pytest

from steepwalk.control.qp_solvers import (
    DaqpSolver,
    QpProblem,
    QuadprogSolver,
    make_solver,
)


def random_problem(seed: int, n: int = 12, m: int = 20) -> QpProblem:
    rng = np.random.default_rng(seed)
    M = rng.standard_normal((n, n))
    H = M @ M.T + np.eye(n)
    g = 5 * rng.standard_normal(n)
    C = rng.standard_normal((m, n))
    lower = -rng.uniform(0.1, 1.0, m)
    upper = rng.uniform(0.1, 1.0, m)
    lower[::3] = -np.inf
    upper[1::3] = np.inf
    return QpProblem(H, g, C, lower, upper)


def kkt_check(p: QpProblem, x: np.ndarray, lam: np.ndarray, tol: float = 1e-6) -> None:
    Cx = p.C @ x
    assert np.all(Cx <= p.upper + tol) and np.all(Cx >= p.lower - tol)
    np.testing.assert_allclose(p.H @ x + p.g + p.C.T @ lam, 0, atol=1e-6)
    assert np.all(np.abs(Cx[lam > 1e-9] - p.upper[lam > 1e-9]) < tol)
    assert np.all(np.abs(Cx[lam < -1e-9] - p.lower[lam < -1e-9]) < tol)


@pytest.mark.parametrize("seed", range(10))
def test_solvers_agree_and_satisfy_kkt(seed):
    """DAQP and quadprog return the same KKT point of a random two-sided QP."""
    p = random_problem(seed)
    a = DaqpSolver().solve(p)
    b = QuadprogSolver().solve(p)
    assert a.found and b.found
    np.testing.assert_allclose(a.x, b.x, rtol=1e-6, atol=1e-9 * np.abs(b.x).max())
    kkt_check(p, a.x, a.duals)
    kkt_check(p, b.x, b.duals)


def test_equality_rows():
    """Rows with lower == upper are met with equality by both solvers."""
    p = random_problem(3)
    p.lower[4] = p.upper[4] = 0.25
    for solver in (DaqpSolver(), QuadprogSolver()):
        sol = solver.solve(p)
        assert sol.found
        assert p.C[4] @ sol.x == pytest.approx(0.25, abs=1e-8)


def test_infeasible_is_data_not_exception():
    """An infeasible problem gives found=False and a reason from both solvers."""
    H, g = np.eye(2), np.zeros(2)
    C = np.array([[1.0, 0.0], [1.0, 0.0]])
    p = QpProblem(H, g, C, np.array([1.0, -np.inf]), np.array([np.inf, 0.0]))
    for solver in (DaqpSolver(), QuadprogSolver()):
        sol = solver.solve(p)
        assert not sol.found and sol.x is None and sol.status


def test_non_positive_definite_is_data_for_quadprog():
    """An indefinite H makes quadprog raise internally; the exception does not leak."""
    p = QpProblem(-np.eye(2), np.zeros(2), np.zeros((0, 2)), np.zeros(0), np.zeros(0))
    sol = QuadprogSolver().solve(p)
    assert not sol.found and "quadprog" in sol.status


@pytest.mark.parametrize("mode", ["model", "sense", "dual", "primal", "none"])
def test_warm_start_same_solution_fewer_iterations(mode):
    """Warm-starting DAQP from a nearby problem's solution gives the same x in few iterations."""
    p = random_problem(7)
    solver = DaqpSolver(warm_start_mode=mode)
    first = solver.solve(p, warm_start=None)
    first = solver.solve(p, warm_start=first)  # model mode: sets up its persistent workspace
    p.g += 1e-3  # a controller rewrites its problem in place
    cold = DaqpSolver(warm_start_mode="none").solve(p)
    warm = solver.solve(p, warm_start=first)
    assert warm.found
    np.testing.assert_allclose(warm.x, cold.x, rtol=1e-9, atol=1e-12)
    if mode != "none" and cold.iterations > 1:
        assert warm.iterations < cold.iterations


def test_model_mode_uploads_rewritten_C():
    """The persistent DAQP workspace sees an in-place change of C once C_revision changes."""
    p = random_problem(5)
    solver = DaqpSolver(warm_start_mode="model")
    sol = solver.solve(p, warm_start=solver.solve(p))
    sol = solver.solve(p, warm_start=sol)
    p.C[:] = random_problem(6).C
    p.C_revision += 1
    warm = solver.solve(p, warm_start=sol)
    cold = QuadprogSolver().solve(p)
    np.testing.assert_allclose(warm.x, cold.x, rtol=1e-6, atol=1e-9)


def test_problem_check_names_array():
    """QpProblem.check names the array with the wrong shape."""
    p = random_problem(0)
    bad = QpProblem(p.H[:3], p.g, p.C, p.lower, p.upper)
    with pytest.raises(ValueError, match="H must have shape"):
        bad.check()
    bad = QpProblem(p.H, p.g, p.C, p.lower[:3], p.upper)
    with pytest.raises(ValueError, match="lower must have shape"):
        bad.check()


def test_make_solver_names():
    """make_solver knows daqp and quadprog and names them when given anything else."""
    assert make_solver("daqp").name == "daqp"
    assert make_solver("quadprog").name == "quadprog"
    with pytest.raises(ValueError, match="daqp, quadprog"):
        make_solver("osqp")
    with pytest.raises(ValueError, match="warm_start_mode"):
        DaqpSolver(warm_start_mode="hot")


def test_model_mode_uploads_H_and_bounds_by_revision():
    """With H/bounds revisions, the persistent workspace re-uploads them exactly when bumped."""
    p = random_problem(9)
    p.H_revision, p.bounds_revision = 0, 0
    solver = DaqpSolver(warm_start_mode="model")
    sol = solver.solve(p, warm_start=solver.solve(p))
    rng = np.random.default_rng(1)
    for k in range(6):
        if k % 2 == 0:
            M = rng.standard_normal((12, 12))
            p.H[:] = M @ M.T + np.eye(12)
            p.H_revision += 1
        else:
            p.upper[:] = rng.uniform(0.1, 1.0, 20)
            p.upper[1::3] = np.inf
            p.bounds_revision += 1
        p.g[:] = 5 * rng.standard_normal(12)
        sol = solver.solve(p, warm_start=sol)
        cold = QuadprogSolver().solve(p)
        assert sol.found
        np.testing.assert_allclose(sol.x, cold.x, rtol=1e-6, atol=1e-9)


def test_model_mode_without_revisions_uploads_everything():
    """The default revisions (None) upload H and the bounds on every solve, as before."""
    p = random_problem(11)
    assert p.H_revision is None and p.bounds_revision is None
    solver = DaqpSolver(warm_start_mode="model")
    sol = solver.solve(p, warm_start=solver.solve(p))
    p.H[:] = p.H + 3 * np.eye(12)
    p.lower[:] = p.lower * 0.5
    sol = solver.solve(p, warm_start=sol)
    cold = QuadprogSolver().solve(p)
    np.testing.assert_allclose(sol.x, cold.x, rtol=1e-6, atol=1e-9)

"""Tests of the GRF QP, eq. (7)-(10): physics of the returned forces, solvers, fallbacks."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from steepwalk.control.friction import pyramid_violation
from steepwalk.control.grf_qp import GrfQp, GrfStatus, solve_grf
from steepwalk.control.qp_solvers import QpSolution, QpSolver
from tests.control.reference_grf import reference_build
from tests.statics import rnea_torques

MASS_KG = 86.8  # the example-robot-data HyQ (READING.md), not the paper's 75 kg
G = 9.81
S50, C50 = np.sin(np.radians(50)), np.cos(np.radians(50))
# Feet at x = +-0.37, y = +-0.33, 0.6 m below the CoM, in LF, LH, RF, RH order.
P_GROOVE = np.array([[0.37, 0.33, -0.6], [-0.37, 0.33, -0.6], [0.37, -0.33, -0.6],
                     [-0.37, -0.33, -0.6]])  # fmt: skip
# y > 0 feet stand on the left wall, whose normal points to -y (into the groove).
N_GROOVE = np.array([[0, -S50, C50], [0, -S50, C50], [0, S50, C50], [0, S50, C50]])
B_GRAVITY = np.array([0, 0, MASS_KG * G, 0, 0, 0])


def moment_arms(p):
    return np.array([[[0, -q[2], q[1]], [q[2], 0, -q[0]], [-q[1], q[0], 0]] for q in p])


def wrench_of(p, f):
    return np.concatenate([f.sum(axis=0), np.cross(p, f).sum(axis=0)])


def random_stance(rng, c):
    p = np.column_stack(
        [rng.uniform(-0.45, 0.45, c), rng.uniform(-0.4, 0.4, c), rng.uniform(-0.7, -0.4, c)]
    )
    n = rng.standard_normal((c, 3)) * 0.5
    n[:, 2] = 1.0
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    return p, n


def test_groove_equilibrium():
    """Gravity wrench in the 50 deg groove: sum f = m g e_z and sum p x f = 0 (alpha ~ 3e-4 N/N)."""
    res = solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10.0, 8500.0)
    assert res.status == GrfStatus.OPTIMAL == "optimal"
    w = wrench_of(P_GROOVE, res.forces)
    np.testing.assert_allclose(res.wrench, w, atol=1e-9)
    # alpha = 0.01, W = I: the regulariser shaves about alpha / (S_f c) = 5e-4 of the weight.
    assert abs(w[2] - MASS_KG * G) < 1e-3 * MASS_KG * G
    np.testing.assert_allclose(w[:2], 0, atol=1e-6)
    np.testing.assert_allclose(w[3:], 0, atol=1e-6)
    assert np.all(pyramid_violation(res.forces, N_GROOVE, 0.5, 10.0, 8500.0) < 1e-6)


def test_alpha_influence_is_linear_and_small():
    """The wrench residual is the regulariser's alone: proportional to alpha, ~0 as alpha -> 0."""
    r = [solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10, 8500, alpha=a).residual for a in
         (1e-2, 1e-3, 1e-6)]  # fmt: skip
    assert abs(r[0][2]) == pytest.approx(10 * abs(r[1][2]), rel=0.05)
    assert abs(r[2][2]) < 1e-4  # N, for 851 N of weight
    assert abs(r[0][2]) < 0.3  # N: the alpha = 0.01 of Table 1 costs 0.03 % of the weight


@pytest.mark.parametrize("seed", range(20))
def test_forces_inside_pyramids_random(seed):
    """Every force is inside its pyramid and normal bounds for random stances and wrenches."""
    rng = np.random.default_rng(seed)
    c = int(rng.integers(1, 5))
    p, n = random_stance(rng, c)
    mu = rng.uniform(0.2, 1.0, c)
    fmin = rng.uniform(0, 20, c)
    fmax = fmin + rng.uniform(50, 800, c)
    b = np.concatenate([rng.normal(0, 150, 3) + [0, 0, 800], rng.normal(0, 40, 3)])
    res = solve_grf(p, n, b, mu, fmin, fmax)
    assert res.status in ("optimal", "best_effort")
    assert np.all(pyramid_violation(res.forces, n, mu, fmin, fmax) < 1e-5)


def test_reachable_wrench_exact_with_small_alpha():
    """Af = b to 1e-6 relative for reachable random wrenches as alpha -> 0."""
    rng = np.random.default_rng(3)
    for _ in range(10):
        p, n = random_stance(rng, 4)
        f_true = 200 * n + rng.normal(0, 20, (4, 3))  # well inside mu = 1
        b = wrench_of(p, f_true)
        res = solve_grf(p, n, b, 1.0, 0.0, 1e4, alpha=1e-9)
        assert res.status == "optimal"
        np.testing.assert_allclose(res.wrench, b, atol=1e-6 * np.abs(b).max())


@pytest.mark.parametrize("seed", range(10))
def test_daqp_and_quadprog_agree(seed):
    """DAQP and quadprog give the same forces to 1e-6 relative, with and without torque rows."""
    rng = np.random.default_rng(100 + seed)
    p, n = random_stance(rng, 4)
    b = np.concatenate([rng.normal(0, 100, 3) + [0, 0, 850], rng.normal(0, 30, 3)])
    J = rng.normal(0, 0.3, (4, 3, 3))
    for kw in ({}, {"J_legs": J, "tau_max": 80.0}):
        a = solve_grf(p, n, b, 0.6, 10, 800, solver="daqp", **kw)
        q = solve_grf(p, n, b, 0.6, 10, 800, solver="quadprog", **kw)
        scale = np.abs(q.forces).max()
        np.testing.assert_allclose(a.forces, q.forces, rtol=0, atol=1e-6 * scale)
        assert a.status == q.status


def test_unreachable_sideways_force_is_best_effort():
    """A big sideways force with small mu is a flagged best effort that still obeys the pyramid."""
    p, n = P_GROOVE[:], np.tile([0, 0, 1.0], (4, 1))
    b = np.array([600.0, 0, MASS_KG * G, 0, 0, 0])
    res = solve_grf(p, n, b, 0.1, 10, 8500)
    assert res.status == GrfStatus.BEST_EFFORT
    assert np.all(pyramid_violation(res.forces, n, 0.1, 10, 8500) < 1e-6)
    assert res.residual_norm_s > 100


def test_unreachable_tiny_fmax_is_best_effort():
    """f_max far below the weight: best effort, every normal force at its f_max."""
    res = solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 0.0, 20.0)
    assert res.status == "best_effort"
    fn = np.einsum("ij,ij->i", res.forces, N_GROOVE)
    np.testing.assert_allclose(fn, 20.0, atol=1e-6)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"p_feet_rel_com": np.zeros((4, 2))}, "p_feet_rel_com"),
        ({"p_feet_rel_com": np.zeros((0, 3)), "normals": np.zeros((0, 3))}, "p_feet_rel_com"),
        ({"normals": N_GROOVE[:3]}, "normals"),
        ({"normals": 2 * N_GROOVE}, "normals must be unit"),
        ({"normals": np.where(N_GROOVE > 0.7, np.nan, N_GROOVE)}, "normals must be unit"),
        ({"p_feet_rel_com": np.where(P_GROOVE > 0.3, np.inf, P_GROOVE)}, "must be finite"),
        ({"alpha": float("nan")}, "alpha"),
        ({"alpha": np.float64(-1.0)}, "alpha"),
        ({"wrench_des": np.zeros(5)}, "wrench_des"),
        ({"wrench_des": np.full(6, np.nan)}, "wrench_des"),
        ({"mu": 0.0}, "mu"),
        ({"mu": -0.5}, "mu"),
        ({"mu": np.ones(3)}, "mu"),
        ({"f_min": 600.0, "f_max": 500.0}, "f_min must not exceed f_max"),
        ({"f_min": -1.0}, "f_min"),
        ({"f_max": np.array([1.0, 2.0])}, "f_max"),
        ({"S": np.ones(5)}, "S must"),
        ({"S": -np.ones(6)}, "S must"),
        ({"W": np.eye(11)}, "W must have shape"),
        ({"W": -np.eye(12)}, "W must be positive definite"),
        ({"alpha": 0.0}, "alpha"),
        ({"J_legs": np.zeros((4, 3, 3))}, "tau_max"),
        ({"J_legs": np.zeros((3, 3, 3)), "tau_max": 150.0}, "J_legs"),
        ({"J_legs": np.zeros((4, 3, 3)), "tau_max": -1.0}, "tau_max"),
        ({"solver": "osqp"}, "solver"),
    ],
)
def test_bad_arguments_raise_naming_them(kwargs, match):
    """Each invalid argument raises ValueError naming it and what is valid."""
    args = {"p_feet_rel_com": P_GROOVE, "normals": N_GROOVE, "wrench_des": B_GRAVITY,
            "mu": 0.5, "f_min": 10.0, "f_max": 8500.0, **kwargs}  # fmt: skip
    with pytest.raises(ValueError, match=match):
        solve_grf(**args)


def test_torque_limit_rows_respected_when_active():
    """With tight torque limits |J_i^T f_i| <= tau_max holds and some rows are active."""
    rng = np.random.default_rng(8)
    J = np.stack([np.diag([0.35, 0.35, 0.35]) + rng.normal(0, 0.05, (3, 3)) for _ in range(4)])
    free = solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10, 8500)
    tau_free = np.einsum("ikj,ik->ij", J, free.forces)  # J^T f per leg
    tau_max = 0.8 * np.abs(tau_free).max()
    for solver in ("daqp", "quadprog"):
        res = solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10, 8500, J_legs=J, tau_max=tau_max,
                        solver=solver)  # fmt: skip
        tau = np.einsum("ikj,ik->ij", J, res.forces)
        assert np.abs(tau).max() <= tau_max + 1e-6
        assert np.isclose(np.abs(tau).max(), tau_max, atol=1e-6)  # active
        assert np.all(pyramid_violation(res.forces, N_GROOVE, 0.5, 10, 8500) < 1e-6)


def test_fmax_zero_unloads_foot():
    """f_max = 0 for one foot (f_min clipped to it) gives ~zero force there, in the controller."""
    qp = GrfQp()
    fmax = np.array([8500.0, 8500.0, 8500.0, 0.0])
    res = qp.solve(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10.0, fmax)
    assert res.status in ("optimal", "best_effort")
    assert np.linalg.norm(res.forces[3]) < 1e-6
    assert np.all(pyramid_violation(res.forces, N_GROOVE, 0.5, np.minimum(10, fmax), fmax) < 1e-6)
    assert qp.n_fallback == 0


def test_any_number_of_contacts():
    """One, two and three contacts are solved (Remark 2); one contact balances a pure force."""
    n = np.array([[0, 0, 1.0]])
    res = solve_grf(np.array([[0, 0, -0.6]]), n, B_GRAVITY, 0.5, 0, 1e4)
    assert res.status == "optimal"
    np.testing.assert_allclose(res.forces[0], [0, 0, MASS_KG * G], rtol=1e-3)
    for c in (2, 3):
        res = solve_grf(P_GROOVE[:c], N_GROOVE[:c], B_GRAVITY, 0.5, 10, 8500)
        assert res.forces.shape == (c, 3)
        assert np.all(pyramid_violation(res.forces, N_GROOVE[:c], 0.5, 10, 8500) < 1e-6)


def test_default_weights_equal_explicit():
    """S = None, W = None are diag(5, 5, 10, 10, 10, 10) and the identity."""
    a = solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10, 8500)
    b = solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10, 8500,
                  S=np.diag([5.0, 5, 10, 10, 10, 10]), W=np.eye(12))  # fmt: skip
    np.testing.assert_allclose(a.forces, b.forces, atol=1e-9)


def test_full_S_matrix():
    """A non-diagonal SPD S gives the minimiser of the cost of eq. (8) (checked by quadprog)."""
    rng = np.random.default_rng(0)
    M = rng.normal(size=(6, 6))
    S = M @ M.T + 6 * np.eye(6)
    a = solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10, 8500, S=S)
    b = solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10, 8500, S=S, solver="quadprog")
    np.testing.assert_allclose(a.forces, b.forces, atol=1e-6 * np.abs(b.forces).max())


def test_warm_started_controller_equals_stateless():
    """The warm-started GrfQp matches solve_grf over a slowly varying control-loop sequence."""
    qp = GrfQp()
    rng = np.random.default_rng(4)
    J = rng.normal(0, 0.3, (4, 3, 3))
    for k in range(200):
        b = B_GRAVITY + np.array([30 * np.sin(0.05 * k), 20 * np.cos(0.03 * k), 0, 5, -3, 0])
        p = P_GROOVE + 0.001 * k * np.array([1.0, 0, 0])
        fmax = np.array([8500, 8500, 8500, max(0.0, 8500 - 100 * k)])
        fmin = np.minimum(10.0, fmax)
        kw = {"J_legs": J, "tau_max": 150.0} if k % 2 else {}
        a = qp.solve(p, N_GROOVE, b, 0.5, 10.0, fmax, **kw)
        s = solve_grf(p, N_GROOVE, b, 0.5, fmin, fmax, **kw)
        np.testing.assert_allclose(a.forces, s.forces, atol=1e-6 * np.abs(s.forces).max())
        assert a.status == s.status
    assert qp.n_solves == 200 and qp.n_fallback == 0


class FailingSolver(QpSolver):
    """A solver that fails (or raises) on demand."""

    name = "failing"

    def __init__(self, inner: QpSolver, fail: bool = False, raise_: bool = False) -> None:
        self.inner, self.fail, self.raise_ = inner, fail, raise_

    def solve(self, problem, warm_start=None):
        """Fail, raise or delegate, as configured."""
        if self.raise_:
            raise RuntimeError("boom")
        if self.fail:
            return QpSolution(False, None, None, "injected failure", self.name)
        return self.inner.solve(problem, warm_start)


def test_fallback_counted_and_uses_last_good():
    """A failing solver gives status fallback, counted, with the last good forces of the stance."""
    from steepwalk.control.qp_solvers import DaqpSolver

    solver = FailingSolver(DaqpSolver())
    qp = GrfQp(solver=solver)
    good = qp.solve(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10, 8500)
    solver.fail = True
    res = qp.solve(P_GROOVE, N_GROOVE, B_GRAVITY + 1.0, 0.5, 10, 8500)
    assert res.status == GrfStatus.FALLBACK and qp.n_fallback == 1
    assert res.message == "injected failure"
    np.testing.assert_allclose(res.forces, good.forces, atol=1e-9)
    solver.raise_ = True
    res = qp.solve(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10, 8500)
    assert res.status == "fallback" and qp.n_fallback == 2 and "boom" in res.message
    assert qp.n_solves == 3


def test_fallback_safe_default_inside_pyramid():
    """Without a last good solution the fallback is a near-balancing force inside each pyramid."""
    qp = GrfQp(solver=FailingSolver(None, fail=True))
    res = qp.solve(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10, 8500, stance=("LF", "LH", "RF", "RH"))
    assert res.status == "fallback"
    assert np.all(pyramid_violation(res.forces, N_GROOVE, 0.5, 10, 8500) < 1e-9)
    assert res.forces.sum(axis=0)[2] == pytest.approx(MASS_KG * G, rel=0.02)


def test_controller_never_raises_on_nan_wrench():
    """A NaN wrench in the loop gives a counted fallback, not an exception."""
    qp = GrfQp()
    qp.solve(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10, 8500)
    res = qp.solve(P_GROOVE, N_GROOVE, np.full(6, np.nan), 0.5, 10, 8500)
    assert res.status == "fallback" and qp.n_fallback == 1
    assert np.all(np.isfinite(res.forces))


def test_stateless_weights_change_between_calls():
    """solve_grf with alternating S and alpha rebuilds its cached maps (matches fresh solves)."""
    S2 = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    ref = GrfQp(S=S2, alpha=0.1, build=reference_build)
    expect = ref.solve(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10.0, 8500.0).forces
    for _ in range(2):
        a = solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10.0, 8500.0)
        b = solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10.0, 8500.0, S=S2, alpha=0.1)
        np.testing.assert_allclose(b.forces, expect, rtol=0, atol=1e-9 * np.abs(expect).max())
        assert np.abs(a.forces - b.forces).max() > 1e-3


def tangential_ratio(forces, normals):
    fn = np.einsum("ij,ij->i", forces, normals)
    ft = forces - fn[:, None] * normals
    return np.linalg.norm(ft, axis=1), fn


def _random_problem(rng):
    c = int(rng.integers(1, 5))
    p, n = random_stance(rng, c)
    mu = rng.uniform(0.2, 1.0, c)
    fmin = rng.uniform(0, 20, c)
    fmax = fmin + rng.uniform(50, 800, c)
    # Large sideways wrenches push the forces onto the pyramids' boundaries.
    b = np.concatenate([rng.normal(0, 300, 3) + [0, 0, 800], rng.normal(0, 60, 3)])
    return p, n, b, mu, fmin, fmax


@pytest.mark.parametrize("facets", [8, 16])
@pytest.mark.parametrize("solver", ["daqp", "quadprog"])
def test_inscribed_facets_keep_forces_in_the_cone(facets, solver):
    """Inscribed N-gon pyramids: every returned force has |f_t| <= mu f_n (1e-9) on random QPs."""
    rng = np.random.default_rng(facets)
    worst = 0.0
    for _ in range(60):
        p, n, b, mu, fmin, fmax = _random_problem(rng)
        res = solve_grf(p, n, b, mu, fmin, fmax, facets=facets, inscribed=True, solver=solver)
        assert res.status in ("optimal", "best_effort")
        ft, fn = tangential_ratio(res.forces, n)
        assert np.all(ft <= mu * fn + 1e-9)
        kw = {"facets": facets, "inscribed": True}
        assert np.all(pyramid_violation(res.forces, n, mu, fmin, fmax, **kw) < 1e-6)
        worst = max(worst, float(np.max(ft / (mu * fn))))
    assert worst > np.cos(np.pi / facets)  # the constraints were active, not vacuous


@pytest.mark.parametrize("facets", [4, 8, 16])
def test_circumscribed_facets_reach_mu_over_cos(facets):
    """Circumscribed: a big sideways force drives feet to the edges, |f_t|/f_n -> mu / cos(pi/N)."""
    n = np.tile([0, 0, 1.0], (4, 1))
    mu = 0.5
    edge = mu / np.cos(np.pi / facets)
    # The first edge is at phi = pi / N: push along it, far beyond what friction allows.
    d = np.array([np.cos(np.pi / facets), np.sin(np.pi / facets), 0.0])
    b = np.concatenate([2000.0 * d + [0, 0, MASS_KG * G], np.zeros(3)])
    res = solve_grf(P_GROOVE, n, b, mu, 10, 8500, facets=facets)
    assert res.status == "best_effort"
    ft, fn = tangential_ratio(res.forces, n)
    assert np.all(ft <= edge * fn + 1e-9)
    np.testing.assert_allclose(ft / fn, edge, rtol=1e-6)
    ins = solve_grf(P_GROOVE, n, b, mu, 10, 8500, facets=facets, inscribed=True)
    ft, fn = tangential_ratio(ins.forces, n)
    np.testing.assert_allclose(ft / fn, mu, rtol=1e-6)


def test_facets_4_default_equals_explicit_and_inscribed_equals_old_trick():
    """facets=4 is the paper's problem; inscribed=True with 4 facets is mu / sqrt(2) as before."""
    a = solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10, 8500)
    b = solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10, 8500, facets=4, inscribed=False)
    np.testing.assert_array_equal(a.forces, b.forces)
    c = solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5 / np.sqrt(2), 10, 8500)
    d = solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10, 8500, facets=4, inscribed=True)
    np.testing.assert_array_equal(c.forces, d.forces)
    e = GrfQp(facets=4, inscribed=True).solve(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10.0, 8500.0)
    np.testing.assert_allclose(e.forces, d.forces, rtol=0, atol=1e-9 * np.abs(d.forces).max())


@pytest.mark.parametrize("seed", range(10))
@pytest.mark.parametrize("inscribed", [False, True])
def test_daqp_and_quadprog_agree_with_8_facets(seed, inscribed):
    """DAQP and quadprog agree with 8-facet pyramids, with and without torque rows."""
    rng = np.random.default_rng(200 + seed)
    p, n = random_stance(rng, 4)
    b = np.concatenate([rng.normal(0, 200, 3) + [0, 0, 850], rng.normal(0, 40, 3)])
    J = rng.normal(0, 0.3, (4, 3, 3))
    for kw in ({}, {"J_legs": J, "tau_max": 80.0}):
        kw = {**kw, "facets": 8, "inscribed": inscribed}
        a = solve_grf(p, n, b, 0.6, 10, 800, solver="daqp", **kw)
        q = solve_grf(p, n, b, 0.6, 10, 800, solver="quadprog", **kw)
        scale = np.abs(q.forces).max()
        np.testing.assert_allclose(a.forces, q.forces, rtol=0, atol=1e-6 * scale)
        assert a.status == q.status


@pytest.mark.parametrize("bad", [2, 0, -1, 8.0, 3.5, "8", None, True])
def test_bad_facets_raise(bad):
    """solve_grf and GrfQp reject facets < 3 or non-integers with a ValueError naming facets."""
    with pytest.raises(ValueError, match="facets"):
        solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10, 8500, facets=bad)
    with pytest.raises(ValueError, match="facets"):
        GrfQp(facets=bad)


@pytest.mark.parametrize("facets", [4, 8])
def test_fallback_clamp_inside_facet_pyramid(facets):
    """The fallback's clamp of a last good force outside the pyramid lands inside it."""
    from steepwalk.control.qp_solvers import DaqpSolver

    solver = FailingSolver(DaqpSolver())
    qp = GrfQp(solver=solver, facets=facets, inscribed=True)
    qp.solve(P_GROOVE, N_GROOVE, B_GRAVITY, 0.9, 10, 8500, stance="s")
    solver.fail = True  # now with a much smaller mu: the last good forces stick out
    res = qp.solve(P_GROOVE, N_GROOVE, B_GRAVITY, 0.05, 10, 8500, stance="s")
    assert res.status == "fallback"
    kw = {"facets": facets, "inscribed": True}
    assert np.all(pyramid_violation(res.forces, N_GROOVE, 0.05, 10, 8500, **kw) < 1e-9)
    ft, fn = tangential_ratio(res.forces, N_GROOVE)
    assert np.all(ft <= 0.05 * fn + 1e-9)


# -- fuzzing solve_grf's public arguments: a result or a ValueError with a message -------------

_ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True, width=64)
_NICE = st.floats(-2.0, 2.0)


def _arrays(shape_choices, elements):
    return st.sampled_from(shape_choices).flatmap(
        lambda sh: hnp.arrays(float, sh, elements=elements)
    )


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    p=_arrays([(1, 3), (2, 3), (3, 3), (4, 3), (3,), (0, 3), (2, 2)], st.one_of(_NICE, _ANY_FLOAT)),
    n=_arrays([(1, 3), (2, 3), (3, 3), (4, 3), (3, 2)], st.one_of(_NICE, _ANY_FLOAT)),
    b=_arrays([(6,), (5,), (6, 1)], st.one_of(st.floats(-2000, 2000), _ANY_FLOAT)),
    mu=st.one_of(_ANY_FLOAT, st.lists(_ANY_FLOAT, max_size=5)),
    f_min=st.one_of(_ANY_FLOAT, st.lists(_ANY_FLOAT, max_size=5)),
    f_max=st.one_of(_ANY_FLOAT, st.just(math.inf), st.lists(_ANY_FLOAT, max_size=5)),
    alpha=_ANY_FLOAT,
    facets=st.one_of(st.integers(-2, 70), st.just(4)),
    solver=st.sampled_from(["daqp", "quadprog", "nope"]),
)
def test_fuzzed_arguments_give_a_result_or_a_value_error(
    p, n, b, mu, f_min, f_max, alpha, facets, solver
):
    """Any arguments give a GrfResult with finite forces or a ValueError that says why."""
    try:
        res = solve_grf(p, n, b, mu, f_min, f_max, alpha=alpha, facets=facets, solver=solver)
    except ValueError as exc:
        assert str(exc)
        return
    assert res.forces.shape == (np.asarray(p).shape[0], 3)
    assert np.all(np.isfinite(res.forces))


def test_gravity_torque_rows_hold_on_random_stances_by_rnea():
    """With g_legs the torques holding each random stance (Pinocchio RNEA) are within tau_max."""
    from steepwalk.robot.leg_kinematics import LegKinematics, nominal_stance
    from steepwalk.robot.model import HyqModel
    from steepwalk.terrain import TerrainGeometry

    hyq = HyqModel()
    groove = TerrainGeometry.from_degrees("groove", 50.0)
    st = nominal_stance(LegKinematics(hyq.model), groove, foot_x_offset_m=0.0,
                        stance_width_m=0.45, height_m=0.6, foot_penetration_m=0.0)  # fmt: skip
    rng = np.random.default_rng(17)
    active = 0
    for _ in range(8):
        q_j = st.q_joints_rad + rng.normal(0.0, 0.08, 12)
        q = hyq.configuration(np.zeros(3), np.eye(3), q_j)
        hyq.update(q)
        p = hyq.foot_positions_in_world() - hyq.com_in_world()
        J_full = hyq.foot_jacobians_in_world()
        J = np.stack([J_full[i][:, 6 + 3 * i : 9 + 3 * i] for i in range(4)])
        g = hyq.gravity_torques(q)[6:].reshape(4, 3)
        free = solve_grf(p, N_GROOVE, B_GRAVITY, 0.5, 10, 8500, facets=8)
        tau_free = g - np.einsum("ikj,ik->ij", J, free.forces)
        tau_max = 0.85 * np.abs(tau_free).max()
        res = solve_grf(p, N_GROOVE, B_GRAVITY, 0.5, 10, 8500, J_legs=J, tau_max=tau_max,
                        g_legs=g, facets=8)  # fmt: skip
        assert res.status != GrfStatus.FALLBACK
        tau = rnea_torques(hyq, q, res.forces)[6:]
        assert np.abs(tau).max() <= tau_max + 1e-4
        active += np.isclose(np.abs(tau).max(), tau_max, atol=1e-4)
        assert np.all(pyramid_violation(res.forces, N_GROOVE, 0.5, 10, 8500) < 1e-6)
    assert active == 8  # the rows bind in every trial (tau_max below the free optimum's peak)


def test_controller_result_vectors_are_the_workspace_buffers():
    """GrfQp's wrench and residual are rewritten in place by the next solve of that size."""
    qp = GrfQp()
    first = qp.solve(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10.0, 8500.0)
    wrench_first = first.wrench.copy()
    b2 = B_GRAVITY + np.array([40.0, 0, 0, 0, 0, 0])
    second = qp.solve(P_GROOVE, N_GROOVE, b2, 0.5, 10.0, 8500.0)
    assert second.wrench is first.wrench and second.residual is first.residual
    np.testing.assert_allclose(second.wrench, b2, atol=1.0)  # the second solve's A f
    np.testing.assert_allclose(second.residual, second.wrench - b2, rtol=0, atol=0)
    assert not np.array_equal(second.wrench, wrench_first)
    assert second.forces is not first.forces  # forces stay the solver's own copy


def test_stateless_results_share_no_buffers():
    """solve_grf's results stay as returned when it is called again (no cached buffer)."""
    a = solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10.0, 8500.0)
    kept = (a.forces.copy(), a.wrench.copy(), a.residual.copy())
    solve_grf(P_GROOVE, N_GROOVE, B_GRAVITY + 50.0, 0.5, 10.0, 8500.0)
    for now, before in zip((a.forces, a.wrench, a.residual), kept, strict=True):
        np.testing.assert_array_equal(now, before)

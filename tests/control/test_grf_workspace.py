"""Tests of the GRF QP's workspace: the incremental build against the definitions, uploads."""

from __future__ import annotations

import numpy as np
import pytest

from steepwalk.control.grf_qp import GrfQp, solve_grf
from steepwalk.control.grf_workspace import GrfWorkspace, WrenchWeights, normal_force_lower_bound
from tests.control.reference_grf import objective, reference_build, wrench_map
from tests.control.test_grf_qp import B_GRAVITY, N_GROOVE, P_GROOVE, random_stance


def test_reference_wrench_map_gives_net_force_and_moment():
    """A f of eq. (7) is the sum of the forces and of p_i x f_i (the reference's own check)."""
    rng = np.random.default_rng(1)
    p, f = rng.normal(size=(3, 3)), rng.normal(size=(3, 3))
    w = wrench_map(p) @ f.reshape(-1)
    np.testing.assert_allclose(w[:3], f.sum(axis=0), atol=1e-12)
    np.testing.assert_allclose(w[3:], np.cross(p, f).sum(axis=0), atol=1e-12)


@pytest.mark.parametrize("full_S", [False, True])
def test_build_writes_eq_8_into_the_workspace(full_S):
    """After build: A of eq. (7), H = A^T S A + alpha W, g = -A^T S b (1e-12 relative)."""
    rng = np.random.default_rng(2)
    M = rng.normal(size=(6, 6))
    S = M @ M.T + 6 * np.eye(6)
    weights = (
        WrenchWeights(None, S, 0.02) if full_S else WrenchWeights(np.arange(1.0, 7.0), None, 0.02)
    )
    ws = GrfWorkspace(3, torque_rows=False)
    for W in (None, np.eye(9) + 0.1 * np.ones((9, 9))):
        p, n = random_stance(rng, 3)
        b = rng.normal(size=6) * 100
        ws.build(weights, p, n, b, 0.5, 10.0, 500.0, W, None, None)
        A, H, g = objective(weights, p, b, W)
        np.testing.assert_array_equal(ws.A, A)
        np.testing.assert_allclose(ws.H, H, rtol=0, atol=1e-12 * np.abs(H).max())
        np.testing.assert_allclose(ws.g, g, rtol=0, atol=1e-12 * np.abs(g).max())


def test_wrench_weights_factor_and_norm():
    """R^T R = S for the diagonal and the full S; norm2(v) = v^T S v."""
    rng = np.random.default_rng(3)
    M = rng.normal(size=(6, 6))
    S = M @ M.T + 6 * np.eye(6)
    v = rng.normal(size=6)
    for w, S_mat in ((WrenchWeights(np.arange(1.0, 7.0), None, 0.1), np.diag(np.arange(1.0, 7.0))),
                     (WrenchWeights(None, S, 0.1), S)):  # fmt: skip
        R = w.cholesky_factor()
        np.testing.assert_allclose(R.T @ R, S_mat, rtol=1e-12)
        assert w.norm2(v) == pytest.approx(v @ S_mat @ v, rel=1e-12)


def _sequence(rng, c, k_steps, torque):
    """A control-loop-like sequence of inputs that sometimes keeps, sometimes changes each one."""
    p, n = random_stance(rng, c)
    J = rng.normal(0, 0.3, (c, 3, 3))
    mu, fmax, tau = 0.6, 800.0, 120.0
    for k in range(k_steps):
        if k % 3 == 0:
            p = p + rng.normal(0, 0.002, (c, 3))  # CoM moves
        if k % 7 == 0:
            n = random_stance(rng, c)[1]  # believed normals change
        if k % 5 == 0:
            mu = rng.uniform(0.3, 1.0, c) if k % 2 else 0.6
            fmax = rng.uniform(300, 900, c) if k % 2 else 800.0
        if k % 4 == 0:
            J = J + rng.normal(0, 0.01, (c, 3, 3))
            tau = rng.uniform(60, 150, (c, 3)) if k % 8 else 120.0
        b = np.concatenate([rng.normal(0, 60, 3) + [0, 0, 700], rng.normal(0, 20, 3)])
        kw = {"J_legs": J, "tau_max": tau} if torque else {}
        yield p, n, b, mu, 10.0, fmax, kw


@pytest.mark.parametrize("c", [1, 2, 4])
@pytest.mark.parametrize("torque", [False, True])
@pytest.mark.parametrize("weights", ["default", "full_S", "W"])
def test_fast_build_matches_reference(c, torque, weights):
    """The incremental compiled build gives the reference's QP data and forces (1e-9)."""
    rng = np.random.default_rng(10 * c + torque)
    S = None
    if weights == "full_S":
        M = rng.normal(size=(6, 6))
        S = M @ M.T + 6 * np.eye(6)
    fast, ref = GrfQp(S=S), GrfQp(S=S, build=reference_build)
    for p, n, b, mu, fmin, fmax, kw in _sequence(rng, c, 60, torque):
        W = None
        if weights == "W":
            Q = rng.normal(size=(3 * c, 3 * c))
            W = np.eye(3 * c) + 0.1 * (Q @ Q.T) if rng.random() < 0.5 else np.eye(3 * c)
        a = fast.solve(p, n, b, mu, fmin, fmax, W=W, **kw)
        r = ref.solve(p, n, b, mu, fmin, fmax, W=W, **kw)
        wa, wr = fast.workspace(c, torque), ref.workspace(c, torque)
        scale = np.abs(wr.H).max()
        np.testing.assert_allclose(wa.H, wr.H, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(wa.g, wr.g, rtol=0, atol=1e-12 * np.abs(wr.g).max())
        np.testing.assert_array_equal(wa.C, wr.C)
        np.testing.assert_array_equal(wa.lower, wr.lower)
        np.testing.assert_array_equal(wa.upper, wr.upper)
        f_scale = max(np.abs(r.forces).max(), 1.0)
        np.testing.assert_allclose(a.forces, r.forces, rtol=0, atol=1e-9 * f_scale)
        np.testing.assert_allclose(a.wrench, r.wrench, rtol=0, atol=1e-9 * f_scale)
        assert a.status == r.status
        assert a.residual_norm_s == pytest.approx(r.residual_norm_s, rel=1e-6, abs=1e-9)
    assert fast.n_fallback == ref.n_fallback == 0


def test_fast_build_uploads_only_what_changed():
    """Still feet keep H (no refactorisation); moving feet, new bounds or normals bump revisions."""
    qp = GrfQp()
    qp.solve(P_GROOVE, N_GROOVE, B_GRAVITY, 0.5, 10.0, 8500.0)
    prob = qp.workspace(4, False).problem
    revs = (prob.H_revision, prob.bounds_revision, prob.C_revision)
    for k in range(5):
        qp.solve(P_GROOVE.copy(), N_GROOVE.copy(), B_GRAVITY + k, 0.5, 10.0, 8500.0)
    assert (prob.H_revision, prob.bounds_revision, prob.C_revision) == revs
    qp.solve(P_GROOVE + 1e-3, N_GROOVE, B_GRAVITY, 0.5, 10.0, 8500.0)
    assert prob.H_revision == revs[0] + 1
    qp.solve(P_GROOVE + 1e-3, N_GROOVE, B_GRAVITY, 0.5, 10.0, np.full(4, 900.0))
    assert prob.bounds_revision == revs[1] + 1
    qp.solve(P_GROOVE + 1e-3, N_GROOVE[[2, 3, 0, 1]], B_GRAVITY, 0.5, 10.0, np.full(4, 900.0))
    assert prob.C_revision == revs[2] + 1
    s = solve_grf(P_GROOVE + 1e-3, N_GROOVE[[2, 3, 0, 1]], B_GRAVITY, 0.5, 10.0, 900.0)
    res = qp.solve(P_GROOVE + 1e-3, N_GROOVE[[2, 3, 0, 1]], B_GRAVITY, 0.5, 10.0, 900.0)
    np.testing.assert_allclose(res.forces, s.forces, rtol=0, atol=1e-9 * np.abs(s.forces).max())


@pytest.mark.parametrize("facets", [3, 8, 16])
@pytest.mark.parametrize("torque", [False, True])
def test_fast_build_matches_reference_with_facets(facets, torque):
    """The incremental build with N facets equals the reference build (C exactly, forces 1e-9)."""
    rng = np.random.default_rng(facets + 7 * torque)
    fast = GrfQp(facets=facets, inscribed=True)
    ref = GrfQp(facets=facets, inscribed=True, build=reference_build)
    for p, n, b, mu, fmin, fmax, kw in _sequence(rng, 4, 40, torque):
        a = fast.solve(p, n, b, mu, fmin, fmax, **kw)
        r = ref.solve(p, n, b, mu, fmin, fmax, **kw)
        wa, wr = fast.workspace(4, torque), ref.workspace(4, torque)
        assert wa.C.shape[0] == 4 * (facets + 1) + (12 if torque else 0)
        np.testing.assert_array_equal(wa.C, wr.C)
        np.testing.assert_array_equal(wa.lower, wr.lower)
        np.testing.assert_array_equal(wa.upper, wr.upper)
        f_scale = max(np.abs(r.forces).max(), 1.0)
        np.testing.assert_allclose(a.forces, r.forces, rtol=0, atol=1e-9 * f_scale)
        s = solve_grf(p, n, b, mu, np.minimum(fmin, fmax), fmax, facets=facets, inscribed=True,
                      **kw)  # fmt: skip
        np.testing.assert_allclose(a.forces, s.forces, rtol=0, atol=1e-6 * f_scale)
    assert fast.n_fallback == ref.n_fallback == 0


def test_normal_force_lower_bound_is_f_min_clipped_to_f_max():
    """The scalar rule the compiled kernels use equals np.minimum, the array form."""
    assert normal_force_lower_bound(20.0, 850.0) == 20.0
    assert normal_force_lower_bound(20.0, 5.0) == 5.0  # a foot being unloaded
    assert normal_force_lower_bound(20.0, 20.0) == 20.0
    assert np.isnan(normal_force_lower_bound(20.0, float("nan")))
    rng = np.random.default_rng(0)
    for f_max in rng.uniform(-10.0, 100.0, 50):
        assert normal_force_lower_bound(20.0, f_max) == np.minimum(20.0, f_max)

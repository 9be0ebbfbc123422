"""Tests of the friction pyramid, eq. (10)."""

from __future__ import annotations

import numpy as np
import pytest

from steepwalk.control.friction import (
    block_diagonal_view,
    contact_tangents,
    friction_pyramid,
    pyramid_bounds,
    pyramid_rows,
    pyramid_violation,
)

RNG = np.random.default_rng(1)


def random_normals(c: int) -> np.ndarray:
    n = RNG.standard_normal((c, 3))
    n[:, 2] = np.abs(n[:, 2]) + 0.1
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def groove_normals() -> np.ndarray:
    s, c = np.sin(np.radians(50)), np.cos(np.radians(50))
    return np.array([[0, -s, c], [0, -s, c], [0, s, c], [0, s, c]])


def test_tangents_orthonormal_right_handed():
    """[t1 t2 n] is a rotation matrix for random normals."""
    n = random_normals(50)
    t1, t2 = contact_tangents(n)
    T = np.stack([t1, t2, n], axis=2)
    for Ti in T:
        np.testing.assert_allclose(Ti.T @ Ti, np.eye(3), atol=1e-12)
        assert np.linalg.det(Ti) == pytest.approx(1.0)


def test_t1_is_projected_world_x():
    """t1 is world x projected on the contact plane and normalised."""
    n = random_normals(20)
    t1, _ = contact_tangents(n)
    proj = np.array([1.0, 0, 0]) - n[:, 0:1] * n
    np.testing.assert_allclose(t1, proj / np.linalg.norm(proj, axis=1, keepdims=True), atol=1e-12)


def test_tangents_when_normal_parallel_to_x():
    """A normal along +-x gets t1 = world y (projected) and stays orthonormal."""
    n = np.array([[1.0, 0, 0], [-1.0, 0, 0], [0, 0, 1.0]])
    t1, t2 = contact_tangents(n)
    np.testing.assert_allclose(t1[:2], [[0, 1, 0], [0, 1, 0]], atol=1e-12)
    np.testing.assert_allclose(t2[0], [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(t2[1], [0, 0, -1], atol=1e-12)
    np.testing.assert_allclose(np.einsum("ij,ij->i", t1, n), 0, atol=1e-12)
    np.testing.assert_allclose(np.einsum("ij,ij->i", t2, n), 0, atol=1e-12)


def test_rows_match_eq10():
    """Each contact's five rows are -mu n + t1, -mu n + t2, mu n + t2, mu n + t1, n."""
    n = groove_normals()
    mu = np.array([0.5, 0.6, 0.7, 0.8])
    t1, t2 = contact_tangents(n)
    rows = pyramid_rows(n, mu)
    for i in range(4):
        m = mu[i]
        expected = [-m * n[i] + t1[i], -m * n[i] + t2[i], m * n[i] + t2[i], m * n[i] + t1[i], n[i]]
        np.testing.assert_allclose(rows[i], expected, atol=1e-15)


def test_bounds_match_eq10():
    """Bounds are (-inf, 0], (-inf, 0], [0, inf), [0, inf), [f_min, f_max] per contact."""
    lo, up = pyramid_bounds(np.array([1.0, 2.0]), np.array([10.0, 20.0]), 2)
    np.testing.assert_array_equal(lo, [-np.inf, -np.inf, 0, 0, 1, -np.inf, -np.inf, 0, 0, 2])
    np.testing.assert_array_equal(up, [0, 0, np.inf, np.inf, 10, 0, 0, np.inf, np.inf, 20])


def test_faces_touch_cone_and_edges_stick_out():
    """Forces on a face have |f_t|/f_n = mu; on an edge sqrt(2) mu; the cone is inside."""
    n = random_normals(10)
    mu = 0.5
    t1, t2 = contact_tangents(n)
    fn = 100.0
    face = fn * n + mu * fn * t1
    face2 = fn * n - mu * fn * t2
    edge = fn * n + mu * fn * (t1 + t2)
    for f in (face, face2):
        assert np.all(np.abs(pyramid_violation(f, n, mu, 0, 1e4)) < 1e-9)  # on the boundary
        ratio = np.linalg.norm(f - fn * n, axis=1) / fn
        np.testing.assert_allclose(ratio, mu)
    assert np.all(np.abs(pyramid_violation(edge, n, mu, 0, 1e4)) < 1e-9)
    np.testing.assert_allclose(np.linalg.norm(edge - fn * n, axis=1) / fn, np.sqrt(2) * mu)
    # Every force on the cone (any tangential direction) is inside the pyramid.
    for ang in np.linspace(0, 2 * np.pi, 37):
        f = fn * n + mu * fn * (np.cos(ang) * t1 + np.sin(ang) * t2)
        assert np.all(pyramid_violation(f, n, mu, 0, 1e4) < 1e-9)
    # Just beyond a face is outside.
    assert np.all(pyramid_violation(fn * n + 1.01 * mu * fn * t1, n, mu, 0, 1e4) > 0)


def test_block_diagonal_constraint():
    """friction_pyramid puts each contact's rows on its own diagonal block, zeros elsewhere."""
    n = random_normals(3)
    con = friction_pyramid(n, 0.5, 10.0, 500.0)
    assert con.C.shape == (15, 9)
    rows = pyramid_rows(n, 0.5)
    view = block_diagonal_view(con.C, 3, 5, 3)
    np.testing.assert_array_equal(view, rows)
    mask = np.kron(np.eye(3), np.ones((5, 3))) == 0
    assert np.all(con.C[mask] == 0)


def test_normal_bounds_violation():
    """A normal force above f_max or below f_min is reported as a violation in N."""
    n = np.array([[0, 0, 1.0]])
    assert pyramid_violation(np.array([[0, 0, 120.0]]), n, 0.5, 10, 100)[0] == pytest.approx(20)
    assert pyramid_violation(np.array([[0, 0, 4.0]]), n, 0.5, 10, 100)[0] == pytest.approx(6)

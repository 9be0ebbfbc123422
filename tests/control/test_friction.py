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


def test_facets_4_is_eq10_bit_for_bit():
    """facets=4 gives eq. (10)'s rows and bounds exactly; inscribed=True is mu / sqrt(2)."""
    n = random_normals(6)
    mu = RNG.uniform(0.3, 1.0, 6)
    np.testing.assert_array_equal(pyramid_rows(n, mu, facets=4), pyramid_rows(n, mu))
    t1, t2 = contact_tangents(n)
    m = mu[:, None]
    expected = np.stack([-m * n + t1, -m * n + t2, m * n + t2, m * n + t1, n], axis=1)
    np.testing.assert_array_equal(pyramid_rows(n, mu, facets=4), expected)
    np.testing.assert_array_equal(
        pyramid_rows(n, mu, facets=4, inscribed=True), pyramid_rows(n, mu / np.sqrt(2.0))
    )
    lo, up = pyramid_bounds(1.0, 9.0, 6, facets=4)
    lo0, up0 = pyramid_bounds(1.0, 9.0, 6)
    np.testing.assert_array_equal(lo, lo0)
    np.testing.assert_array_equal(up, up0)
    con = friction_pyramid(n, mu, 1.0, 9.0, facets=4)
    np.testing.assert_array_equal(con.C, friction_pyramid(n, mu, 1.0, 9.0).C)


@pytest.mark.parametrize("facets", [3, 5, 8, 16])
def test_facet_rows_and_bounds(facets):
    """Rows d_k - mu_face n (d_k = cos phi_k t1 + sin phi_k t2) then n; bounds (-inf, 0], f_n."""
    n = random_normals(3)
    mu = 0.6
    t1, t2 = contact_tangents(n)
    for inscribed, mu_face in ((False, mu), (True, mu * np.cos(np.pi / facets))):
        rows = pyramid_rows(n, mu, facets=facets, inscribed=inscribed)
        assert rows.shape == (3, facets + 1, 3)
        for k in range(facets):
            phi = 2 * np.pi * k / facets
            d = np.cos(phi) * t1 + np.sin(phi) * t2
            np.testing.assert_allclose(rows[:, k], d - mu_face * n, atol=1e-15)
        np.testing.assert_array_equal(rows[:, facets], n)
    lo, up = pyramid_bounds(np.array([1.0, 2, 3]), 50.0, 3, facets=facets)
    r = facets + 1
    assert lo.shape == up.shape == (3 * r,)
    np.testing.assert_array_equal(lo.reshape(3, r)[:, :facets], -np.inf)
    np.testing.assert_array_equal(up.reshape(3, r)[:, :facets], 0.0)
    np.testing.assert_array_equal(lo.reshape(3, r)[:, facets], [1, 2, 3])
    np.testing.assert_array_equal(up.reshape(3, r)[:, facets], 50.0)
    con = friction_pyramid(n, mu, 1.0, 50.0, facets=facets)
    assert con.C.shape == (3 * r, 9)
    view = block_diagonal_view(con.C, 3, r, 3)
    np.testing.assert_array_equal(view, pyramid_rows(n, mu, facets=facets))


@pytest.mark.parametrize("facets", [3, 4, 6, 8, 16])
def test_facet_edges_and_faces_on_the_cone(facets):
    """Circumscribed: faces at mu, edges at mu / cos(pi/N). Inscribed: edges at mu, faces lower."""
    n = random_normals(5)
    mu, fn = 0.5, 100.0
    t1, t2 = contact_tangents(n)
    half = np.pi / facets
    for inscribed, face in ((False, mu), (True, mu * np.cos(half))):
        edge = face / np.cos(half)
        kw = {"facets": facets, "inscribed": inscribed}
        for k in range(facets):
            phi_face, phi_edge = 2 * k * half, (2 * k + 1) * half
            on_face = fn * n + face * fn * (np.cos(phi_face) * t1 + np.sin(phi_face) * t2)
            on_edge = fn * n + edge * fn * (np.cos(phi_edge) * t1 + np.sin(phi_edge) * t2)
            for f in (on_face, on_edge):
                assert np.all(np.abs(pyramid_violation(f, n, mu, 0, 1e4, **kw)) < 1e-9)
            beyond = fn * n + 1.001 * edge * fn * (np.cos(phi_edge) * t1 + np.sin(phi_edge) * t2)
            assert np.all(pyramid_violation(beyond, n, mu, 0, 1e4, **kw) > 0)
        if inscribed:
            np.testing.assert_allclose(edge, mu)  # every allowed force has |f_t| <= mu f_n
        else:
            np.testing.assert_allclose(edge, mu / np.cos(half))
            for ang in np.linspace(0, 2 * np.pi, 73):  # the cone is inside
                f = fn * n + mu * fn * (np.cos(ang) * t1 + np.sin(ang) * t2)
                assert np.all(pyramid_violation(f, n, mu, 0, 1e4, **kw) < 1e-9)


@pytest.mark.parametrize("bad", [2, 0, -4, 8.0, 4.5, "8", None, True])
def test_bad_facets_raise_naming_facets(bad):
    """facets must be an integer >= 3."""
    n = random_normals(2)
    with pytest.raises(ValueError, match="facets"):
        pyramid_rows(n, 0.5, facets=bad)
    with pytest.raises(ValueError, match="facets"):
        friction_pyramid(n, 0.5, 0.0, 10.0, facets=bad)

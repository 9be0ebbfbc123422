"""Tests of the support triangle and CoM target (steepwalk.planning.support)."""

from __future__ import annotations

import numpy as np
import pytest

from steepwalk.planning.support import (
    com_target,
    largest_edge,
    margin,
    project_xy,
    support_legs,
    support_triangle,
)


def test_support_legs_exclude_swing_leg():
    """The support triangle is made of the three other feet, in LEGS order."""
    assert support_legs("RH") == ("LF", "LH", "RF")
    feet = np.arange(12.0).reshape(4, 3)
    np.testing.assert_array_equal(support_triangle(feet, "LH"), feet[[0, 2, 3]])
    with pytest.raises(ValueError, match="valid legs"):
        support_legs("XX")


def test_margin_of_right_triangle():
    """Margin = distance to the nearest edge inside, negative outside, order-independent."""
    tri = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    assert margin([0.1, 0.2], tri) == pytest.approx(0.1)
    assert margin([0.1, 0.2], tri[::-1]) == pytest.approx(0.1)
    assert margin([0.5, 0.5], tri) == pytest.approx(0.0, abs=1e-12)
    assert margin([-0.2, 0.3], tri) == pytest.approx(-0.2)


def test_target_on_median_at_distance_d():
    """The target is d from the largest edge's midpoint, towards the opposite vertex, inside."""
    # HyQ-like support triangle for a hind-leg swing: LF, LH, RF feet.
    tri = project_xy(np.array([[0.37, 0.33, 0.4], [-0.37, 0.33, 0.4], [0.37, -0.33, 0.4]]))
    tgt = com_target(tri, 0.09)
    (i, j), k = largest_edge(tri)
    assert {i, j} == {1, 2} and k == 0
    mid = 0.5 * (tri[1] + tri[2])
    assert np.linalg.norm(tgt.point_xy - mid) == pytest.approx(0.09)
    u = (tri[0] - mid) / np.linalg.norm(tri[0] - mid)
    np.testing.assert_allclose(tgt.point_xy, mid + 0.09 * u)
    assert tgt.margin_m > 0 and not tgt.clipped
    assert tgt.margin_m == pytest.approx(margin(tgt.point_xy, tri))


def test_target_clipped_when_d_too_large():
    """A d beyond the best point of the median is clipped to the largest margin and reported."""
    tri = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, 0.2]])
    tgt = com_target(tri, 5.0)
    assert tgt.clipped and tgt.distance_m < 0.2
    s = np.linspace(0, 0.2, 2001)
    best = max(margin([0.5, si], tri) for si in s)
    assert tgt.margin_m == pytest.approx(best, abs=1e-4)


def test_degenerate_triangle_reported():
    """Collinear feet give the edge midpoint, zero margin and the degenerate flag."""
    tri = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
    tgt = com_target(tri, 0.09)
    assert tgt.degenerate and tgt.clipped
    np.testing.assert_allclose(tgt.point_xy, [1.0, 0.0])


def test_negative_d_rejected():
    """A negative d is rejected with a message naming the valid range."""
    with pytest.raises(ValueError, match=">= 0"):
        com_target(np.eye(3)[:, :2], -0.1)


def test_random_triangles_properties():
    """On random triangles: target inside, margin non-decreasing in d up to clipping."""
    rng = np.random.default_rng(0)
    for _ in range(200):
        tri = rng.uniform(-1, 1, (3, 2))
        tgt_small = com_target(tri, 0.01)
        tgt = com_target(tri, 0.09)
        if tgt.degenerate:
            continue
        assert tgt.margin_m >= -1e-12
        assert tgt.margin_m >= tgt_small.margin_m - 1e-12
        if not tgt.clipped:
            (i, j), _ = largest_edge(tri)
            mid = 0.5 * (tri[i] + tri[j])
            assert np.linalg.norm(tgt.point_xy - mid) == pytest.approx(0.09)

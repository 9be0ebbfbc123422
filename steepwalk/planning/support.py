"""Support triangle of the three stance feet and the move-CoM target (section 3.1, Fig. 5).

All positions are in the world frame, m. ``P_xy`` projects onto the horizontal plane (the plane
perpendicular to gravity): static equilibrium on three feet needs the CoM's projection inside
the projected triangle ``P_xy T``, whatever the heights of the feet.

Reading of Fig. 5 / section 3.1 ("the distance from the midpoint of the largest edge"): the
target ``P_xy x_com^d`` lies on the median from the midpoint ``m`` of the projected triangle's
largest edge towards the opposite vertex ``v``, at distance ``d`` from ``m``::

    target = m + d (v - m) / |v - m|

For HyQ's gait the largest edge is the diagonal between the two feet that stay (the swing leg's
neighbours), so the target sits ``d`` from the middle of that diagonal, towards the third foot:
larger ``d``, larger margin, longer CoM shifts. The margin of a point is its signed distance to
the nearest edge of the triangle (positive inside). Along the median the margin grows and then
falls; a ``d`` beyond the point of largest margin (or beyond the vertex) is clipped to that
point and reported in :attr:`CoMTarget.clipped`. A degenerate triangle (area below
``min_area_m2``) gives the midpoint of its largest edge, with ``degenerate`` set.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from steepwalk.robot.legs import LEG_INDEX, LEGS, check_leg

DEFAULT_MIN_AREA_M2 = 1e-6


@dataclass(frozen=True)
class CoMTarget:
    """Horizontal CoM target inside a projected support triangle.

    Attributes:
        point_xy: the target (2,), m, world x and y.
        margin_m: its signed distance to the nearest edge of the projected triangle, m.
        distance_m: distance actually used from the largest edge's midpoint, m.
        requested_distance_m: the ``d`` asked for, m.
        clipped: ``distance_m < requested_distance_m`` (d too large, or degenerate triangle).
        degenerate: the projected triangle has (almost) no area.
        edge: indices (i, j) of the largest edge's vertices; ``opposite``: the third vertex.
    """

    point_xy: np.ndarray
    margin_m: float
    distance_m: float
    requested_distance_m: float
    clipped: bool
    degenerate: bool
    edge: tuple[int, int]
    opposite: int


def support_legs(swing_leg: str) -> tuple[str, ...]:
    """The three stance legs, in :data:`LEGS` order, when ``swing_leg`` is lifted."""
    check_leg(swing_leg)
    return tuple(leg for leg in LEGS if leg != swing_leg)


def support_triangle(p_feet_in_world: np.ndarray, swing_leg: str) -> np.ndarray:
    """Vertices (3, 3) of the support triangle, world, m: the feet other than ``swing_leg``."""
    p = np.asarray(p_feet_in_world, dtype=float)
    return np.stack([p[LEG_INDEX[leg]] for leg in support_legs(swing_leg)])


def project_xy(points: np.ndarray) -> np.ndarray:
    """``P_xy``: the horizontal (x, y) components of points (..., 3) -> (..., 2)."""
    return np.asarray(points, dtype=float)[..., :2]


def signed_area(tri_xy: np.ndarray) -> float:
    """Signed area of a 2-D triangle (3, 2), m^2 (positive counter-clockwise)."""
    a, b, c = np.asarray(tri_xy, dtype=float)
    return 0.5 * float((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))


def _edge_lines(tri_xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Inward unit normals (3, 2) and offsets (3,) with ``n.p - off`` = distance inside."""
    t = np.asarray(tri_xy, dtype=float)
    if signed_area(t) < 0.0:
        t = t[[0, 2, 1]]
    normals = np.zeros((3, 2))
    offsets = np.zeros(3)
    for k in range(3):
        p, q = t[k], t[(k + 1) % 3]
        e = q - p
        n = np.array([-e[1], e[0]])  # left of a counter-clockwise edge = inside
        length = np.linalg.norm(n)
        n = n / length if length > 0 else n
        normals[k] = n
        offsets[k] = n @ p
    return normals, offsets


def margin(point_xy: np.ndarray, tri_xy: np.ndarray) -> float:
    """Signed distance of a point (2,) to the nearest edge of a triangle (3, 2), m.

    Positive inside, negative outside (then it is minus the distance to the farthest-violated
    edge line, a lower bound on how far the point is out). Vertex order does not matter.
    """
    normals, offsets = _edge_lines(tri_xy)
    return float(np.min(normals @ np.asarray(point_xy, dtype=float) - offsets))


def largest_edge(tri_xy: np.ndarray) -> tuple[tuple[int, int], int]:
    """Indices of the largest edge's two vertices and of the opposite vertex."""
    t = np.asarray(tri_xy, dtype=float)
    pairs = ((0, 1), (1, 2), (2, 0))
    lengths = [np.linalg.norm(t[j] - t[i]) for i, j in pairs]
    k = int(np.argmax(lengths))
    i, j = pairs[k]
    return (i, j), 3 - i - j


def com_target(
    tri_xy: np.ndarray, distance_m: float, min_area_m2: float = DEFAULT_MIN_AREA_M2
) -> CoMTarget:
    """The move-CoM target of Fig. 5 in a projected support triangle (see module docstring).

    Args:
        tri_xy: the projected support triangle (3, 2), m, world x, y.
        distance_m: ``d`` (``GaitConfig.stability_margin_m``), m, >= 0.
        min_area_m2: area under which the triangle counts as degenerate, m^2.

    Raises:
        ValueError: if ``distance_m`` is negative or not finite.
    """
    if not (np.isfinite(distance_m) and distance_m >= 0.0):
        raise ValueError(f"distance_m = {distance_m!r}: must be a finite number >= 0")
    t = np.asarray(tri_xy, dtype=float)
    (i, j), k = largest_edge(t)
    mid = 0.5 * (t[i] + t[j])
    if abs(signed_area(t)) < min_area_m2:
        return CoMTarget(mid, 0.0, 0.0, float(distance_m), distance_m > 0.0, True, (i, j), k)
    to_vertex = t[k] - mid
    length = float(np.linalg.norm(to_vertex))
    u = to_vertex / length
    # Margin along the median is min_e (dist_e(mid) + s n_e.u): concave and piecewise linear in
    # s, so its maximum on [0, length] is at an end or where two edge distances cross.
    normals, offsets = _edge_lines(t)
    d0 = normals @ mid - offsets
    slope = normals @ u
    candidates = [0.0, length]
    for e1 in range(3):
        for e2 in range(e1 + 1, 3):
            if abs(slope[e1] - slope[e2]) > 1e-15:
                s = (d0[e2] - d0[e1]) / (slope[e1] - slope[e2])
                if 0.0 <= s <= length:
                    candidates.append(float(s))
    s_best = max(candidates, key=lambda s: float(np.min(d0 + s * slope)))
    s_used = min(float(distance_m), s_best)
    point = mid + s_used * u
    return CoMTarget(
        point_xy=point,
        margin_m=margin(point, t),
        distance_m=s_used,
        requested_distance_m=float(distance_m),
        clipped=s_used < float(distance_m),
        degenerate=False,
        edge=(i, j),
        opposite=k,
    )

"""Terrain geometry shared by the world and the controller (no simulator in here).

The simulator builds its terrain from the true :class:`TerrainGeometry`; the controller gets its
own copy from the scenario, possibly with an error in the inclination (``slope_error_deg``), and
takes contact normals from it. Nothing is ever read back from the simulator.

Geometry (world frame, z up, walking along +x):

* ``flat``: the plane z = 0, normal (0, 0, 1).
* ``slope``: the plane z = x tan(theta) rising along +x, normal (-sin theta, 0, cos theta).
* ``groove``: the horizontal V of the paper, z = |y| tan(theta); the left wall (y > 0) has normal
  (0, -sin theta, cos theta), the right wall (y < 0) has normal (0, sin theta, cos theta). The
  free space is the intersection of the half-spaces above the walls, so each wall is a plane.

The seam for other terrains is :class:`Terrain`: the queries the world builder, the planner and
the estimator make of a terrain (signed distance, height, the normal under a point, the faces
and which face is under a point). :class:`TerrainGeometry` is its one implementation today; a
height map or a mesh would be another class with the same methods (its faces the local planes
or triangles), built from its own config section, with no change to the code that queries it.
The MuJoCo world (:mod:`steepwalk.sim.world`) turns faces into planes; a height map would add
a height-field branch there. :class:`TerrainConfig` is the scenario files' ``[terrain]``
section.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numba import njit

from steepwalk.validation import check_choice, check_range, fail


@dataclass(frozen=True)
class Face:
    """One planar face ``{p : normal . p = offset}`` of a terrain; free space is above it."""

    name: str
    normal: np.ndarray
    offset_m: float = 0.0


@dataclass(frozen=True)
class TerrainConfig:
    """The true terrain, as the simulator builds it.

    Attributes:
        kind: ``flat``, ``slope`` (a single incline rising along world +x) or ``groove`` (the
            paper's horizontal V-shaped groove along world x, two walls inclined ``theta_deg``).
        theta_deg: inclination of the slope or of each groove wall, deg, in [0, 90).
        mu: the true friction coefficient the simulator uses (the paper estimated 1.0).
        length_m: length of the terrain along x, m (a 2.5 m walk plus margins).
        theta_end_deg: the inclination at the far end (``s = length_m`` along the axis), deg,
            in [0, 90): linear along the terrain from ``theta_deg``; None: constant.
        divergence_deg: (groove) each wall's line turns outward in plan view by this angle,
            deg, in (-30, 30) (negative: the walls converge); between the lines the floor is flat.
        turn_deg: (groove) after the first 0.5 m the axis bends by this angle, deg, in
            [-180, 180] (positive: to the left), along an arc of ``turn_radius_m``.
        turn_radius_m: the turn's radius, m, > 0 (the robot's own bound is checked where the
            scenario is assembled).
        roughness_m: RMS height of a smooth random perturbation of every surface, m, >= 0.
        roughness_wavelength_m: its wavelength (RMS wavenumber 2 pi / wavelength), m, > 0.
        seed: the perturbation's random seed.

    The shape keys are no-ops at their defaults (the planar terrain of today);
    :func:`steepwalk.shaped_terrain.terrain_from_config` builds the terrain they describe.
        patch_mu: true friction coefficient of a patch of every face (ice), or None (no
            patch, the default); with it, ``patch_from_m`` and ``patch_to_m`` are required.
        patch_from_m, patch_to_m: where the patch begins and ends along world x, m,
            ``0 <= from < to <= length_m`` (:mod:`steepwalk.sim.patches`).
    """

    kind: str = "groove"
    theta_deg: float = 50.0
    mu: float = 1.0
    length_m: float = 4.0
    theta_end_deg: float | None = None
    divergence_deg: float = 0.0
    turn_deg: float = 0.0
    turn_radius_m: float = 2.0
    roughness_m: float = 0.0
    roughness_wavelength_m: float = 0.5
    seed: int = 0
    # Friction patches (docs/ice.md): all three set, or none.
    patch_mu: float | None = None
    patch_from_m: float | None = None
    patch_to_m: float | None = None

    def __post_init__(self) -> None:
        check_choice("terrain.kind", self.kind, ("flat", "slope", "groove"))
        check_range("terrain.theta_deg", self.theta_deg, 0.0, 90.0, hi_open=True)
        check_range("terrain.mu", self.mu, 0.0, None, lo_open=True)
        check_range("terrain.length_m", self.length_m, 0.5, 100.0)
        if self.theta_end_deg is not None:
            check_range("terrain.theta_end_deg", self.theta_end_deg, 0.0, 90.0, hi_open=True)
            if self.kind == "flat" and self.theta_end_deg != self.theta_deg:
                fail("terrain.theta_end_deg", self.theta_end_deg, "has no meaning on flat ground")
        check_range("terrain.divergence_deg", self.divergence_deg, -30.0, 30.0, lo_open=True,
                    hi_open=True)  # fmt: skip
        check_range("terrain.turn_deg", self.turn_deg, -180.0, 180.0)
        check_range("terrain.turn_radius_m", self.turn_radius_m, 0.0, None, lo_open=True)
        for key in ("divergence_deg", "turn_deg"):
            if self.kind != "groove" and getattr(self, key) != 0.0:
                fail(
                    f"terrain.{key}", getattr(self, key), "must be 0 unless terrain.kind is groove"
                )
        check_range("terrain.roughness_m", self.roughness_m, 0.0, 0.2)
        check_range("terrain.roughness_wavelength_m", self.roughness_wavelength_m, 0.0, None,
                    lo_open=True)  # fmt: skip
        if self.roughness_m > 0.0 and self.roughness_wavelength_m < 0.05:
            fail("terrain.roughness_wavelength_m", self.roughness_wavelength_m,
                 "must be >= 0.05 m with roughness (the world's grid is 2 cm)")  # fmt: skip
        if self.seed < 0:
            fail("terrain.seed", self.seed, "must be an integer >= 0")
        self._check_patch()
        if self.patch_mu is not None and self.shaped:
            fail(
                "terrain.patch_mu",
                self.patch_mu,
                "is not supported yet on a shaped terrain (theta_end_deg, divergence_deg, "
                "turn_deg, roughness_m): friction patches are built on the planar faces",
            )

    @property
    def shaped(self) -> bool:
        """A shape key is set: the terrain is a height field, not the planar faces."""
        return (
            (self.theta_end_deg is not None and self.theta_end_deg != self.theta_deg)
            or self.divergence_deg != 0.0
            or self.turn_deg != 0.0
            or self.roughness_m > 0.0
        )

    def _check_patch(self) -> None:
        """The patch keys are set together, with a positive mu and an interval on the terrain."""
        keys = {"patch_mu": self.patch_mu, "patch_from_m": self.patch_from_m}
        keys["patch_to_m"] = self.patch_to_m
        unset = [k for k, v in keys.items() if v is None]
        if len(unset) == len(keys):
            return
        if unset:
            set_key = next(k for k in keys if k not in unset)
            fail(f"terrain.{unset[0]}", None, f"must be set when terrain.{set_key} is")
        check_range("terrain.patch_mu", self.patch_mu, 0.0, None, lo_open=True)
        check_range("terrain.patch_from_m", self.patch_from_m, 0.0, self.length_m, hi_open=True)
        check_range(
            "terrain.patch_to_m", self.patch_to_m, self.patch_from_m, self.length_m, lo_open=True
        )


@njit(cache=True)
def _normals_kernel(
    points_in_world: np.ndarray, face_normals: np.ndarray, split_at_y0: bool, out: np.ndarray
) -> None:
    """``out[i]`` = the normal of face 1 where ``split_at_y0`` and ``y_i < 0``, else of face 0.

    :meth:`TerrainGeometry.normals_at` every control cycle (the metrics, the backend's slip),
    compiled: the NumPy version (a comparison, a cast, ``np.take``) cost about 2 us a call.
    """
    for i in range(points_in_world.shape[0]):
        k = 1 if split_at_y0 and points_in_world[i, 1] < 0.0 else 0
        for j in range(3):
            out[i, j] = face_normals[k, j]


@runtime_checkable
class Terrain(Protocol):
    """What the world, the planner and the estimator ask of a terrain (world frame, z up).

    Free space is where :meth:`signed_distance` is positive. A face is a plane
    (:class:`Face`); on a terrain that is not piecewise planar, the faces are the local planes
    the contact model and the planner work with (a height map's cells, a mesh's triangles).
    """

    length_m: float

    @property
    def faces(self) -> tuple[Face, ...]:
        """The planar faces (for the world builder and the swing's foothold planes)."""

    def face_index(self, p_in_world: np.ndarray) -> int:
        """Index in :attr:`faces` of the face closest to (or under) a point (3,), m."""

    def face_at(self, p_in_world: np.ndarray) -> Face:
        """The plane the terrain is locally under a point (3,), m: its face, or its tangent plane.

        The planner places footholds and swings on it; on a piecewise-planar terrain it is
        ``faces[face_index(p)]``, on a curved or rough one the tangent plane at the surface
        point under ``p``.
        """

    def normal_at(self, p_in_world: np.ndarray) -> np.ndarray:
        """Unit normal (3,) of the face under a point (3,), m, pointing into free space."""

    def normals_at(self, points_in_world: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Unit normals (n, 3) of the faces under each of the points (n, 3), m."""

    def signed_distance(self, p_in_world: np.ndarray) -> float:
        """Distance of a point (3,) from the terrain, m: positive in free space."""

    def signed_distances(self, points_in_world: np.ndarray) -> np.ndarray:
        """:meth:`signed_distance` of every point of (..., 3): shape (...)."""

    def height_at(self, x_m: float, y_m: float) -> float:
        """Terrain height z under the world point (x, y), m."""


@dataclass(frozen=True)
class TerrainGeometry:
    """Piecewise-planar terrain.

    Args:
        kind: ``flat``, ``slope`` or ``groove``.
        theta_rad: inclination of the slope or of each groove wall, rad.
        length_m: extent along x (for rendering and for the walk's goal), m.
    """

    kind: str
    theta_rad: float
    length_m: float = 4.0

    def __post_init__(self) -> None:
        if self.kind not in ("flat", "slope", "groove"):
            raise ValueError(f"terrain kind {self.kind!r}: valid kinds are flat, slope, groove")
        if not (-math.pi / 2 < self.theta_rad < math.pi / 2):
            raise ValueError(f"theta_rad={self.theta_rad}: must lie in (-pi/2, pi/2)")

    @classmethod
    def from_degrees(cls, kind: str, theta_deg: float, length_m: float = 4.0) -> TerrainGeometry:
        """Build from an inclination in degrees."""
        return cls(kind, math.radians(theta_deg), length_m)

    @functools.cached_property
    def faces(self) -> tuple[Face, ...]:
        """The planar faces; a point is in free space when it is above all of them."""
        s, c = math.sin(self.theta_rad), math.cos(self.theta_rad)
        if self.kind == "flat":
            return (Face("ground", np.array([0.0, 0.0, 1.0])),)
        if self.kind == "slope":
            return (Face("slope", np.array([-s, 0.0, c])),)
        return (
            Face("left_wall", np.array([0.0, -s, c])),
            Face("right_wall", np.array([0.0, s, c])),
        )

    def face_index(self, p_in_world: np.ndarray) -> int:
        """Index of the face closest to (or under) a point."""
        if self.kind != "groove":
            return 0
        return 0 if p_in_world[1] >= 0.0 else 1

    def face_at(self, p_in_world: np.ndarray) -> Face:
        """The face under a point: ``faces[face_index(p)]``."""
        return self.faces[self.face_index(p_in_world)]

    @functools.cached_property
    def face_normals(self) -> np.ndarray:
        """Normals of :attr:`faces` stacked (n_faces, 3)."""
        return np.array([f.normal for f in self.faces])

    def normals_at(self, points_in_world: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Unit normals (n, 3) of the faces under each of ``points_in_world`` (n, 3).

        On the groove, the left wall's (face 0) where y >= 0, the right wall's where y < 0.
        """
        points = np.asarray(points_in_world, dtype=float)
        if out is None:
            out = np.empty((len(points), 3))
        _normals_kernel(points, self.face_normals, self.kind == "groove", out)
        return out

    def normal_at(self, p_in_world: np.ndarray) -> np.ndarray:
        """Unit normal (3,) of the face under ``p_in_world``, pointing into free space."""
        return self.faces[self.face_index(p_in_world)].normal.copy()

    def signed_distance(self, p_in_world: np.ndarray) -> float:
        """Distance of a point from the terrain, m: positive in free space."""
        return float(self.signed_distances(p_in_world))

    def signed_distances(self, points_in_world: np.ndarray) -> np.ndarray:
        """:meth:`signed_distance` of every point of ``points_in_world`` (..., 3): shape (...)."""
        p = np.asarray(points_in_world, dtype=float)
        return np.min([p @ f.normal - f.offset_m for f in self.faces], axis=0)

    def height_at(self, x_m: float, y_m: float) -> float:
        """Terrain height z under (x, y), m."""
        t = math.tan(self.theta_rad)
        if self.kind == "flat":
            return 0.0
        if self.kind == "slope":
            return x_m * t
        return abs(y_m) * t

    def footing_height_at(self, p_feet_in_world: np.ndarray, x_m: float, y_m: float) -> float:
        """Height z, m, at (x, y) of the mean plane of a set of footholds.

        The plane passes through the footholds' centroid ``p_bar`` and is normal to the mean
        ``n_bar`` of the face normals under them: ``z = p_bar_z - (n_bar_x (x - p_bar_x) +
        n_bar_y (y - p_bar_y)) / n_bar_z``. On one plane (flat, slope) it is that plane shifted
        to the feet (their height above the surface included); on the groove, with as many feet
        on either wall, ``n_bar`` is vertical and the height is the feet's mean height wherever
        (x, y) is. The "height of the CoM above the feet" of a static walk is measured from it,
        so that on a slope it does not change as the CoM moves along the slope relative to the
        feet's centroid (Fig. 5's target is not the centroid).

        Args:
            p_feet_in_world: footholds (n, 3), m, world.
            x_m: the horizontal point's x, m, world.
            y_m: the horizontal point's y, m, world.
        """
        p = np.asarray(p_feet_in_world, dtype=float)
        n = self.normals_at(p).mean(axis=0)
        centroid_z = p[:, 2].mean()  # n[2] > 0: every face normal points up (|theta| < pi/2)
        dx, dy = x_m - p[:, 0].mean(), y_m - p[:, 1].mean()
        return float(centroid_z - (n[0] * dx + n[1] * dy) / n[2])

    def project_to_surface(self, p_in_world: np.ndarray) -> np.ndarray:
        """Closest point of the face under ``p`` (orthogonal projection onto that face)."""
        p = np.asarray(p_in_world, dtype=float)
        f = self.faces[self.face_index(p)]
        return p - (f.normal @ p - f.offset_m) * f.normal


class PlaneQueries:
    """The :class:`Terrain` queries that follow from ``face_at``: a terrain of local planes.

    For a terrain (an estimated one, a height field) that answers ``face_at`` (the plane under
    a point) and ``normals_at``: the distance from, and projection onto, the plane under a
    point, and the footholds' mean plane of :meth:`TerrainGeometry.footing_height_at`.
    """

    def signed_distance(self, p_in_world: np.ndarray) -> float:
        """Distance of a point (3,) from the plane under it, m: positive above."""
        f = self.face_at(p_in_world)
        return float(f.normal @ np.asarray(p_in_world, dtype=float) - f.offset_m)

    def signed_distances(self, points_in_world: np.ndarray) -> np.ndarray:
        """:meth:`signed_distance` of every point of (..., 3): shape (...)."""
        p = np.asarray(points_in_world, dtype=float)
        flat = p.reshape(-1, 3)
        return np.array([self.signed_distance(q) for q in flat]).reshape(p.shape[:-1])

    footing_height_at = TerrainGeometry.footing_height_at  # the one mean-plane formula

    def project_to_surface(self, p_in_world: np.ndarray) -> np.ndarray:
        """Orthogonal projection of a point onto the plane under it."""
        p = np.asarray(p_in_world, dtype=float)
        f = self.face_at(p)
        return p - (f.normal @ p - f.offset_m) * f.normal


__all__ = ["Face", "PlaneQueries", "Terrain", "TerrainConfig", "TerrainGeometry"]

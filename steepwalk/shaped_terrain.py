"""Shaped terrains: the true surface as data when it is not a few planes (no simulator in here).

A :class:`ShapedTerrain` is a height field ``z = f(x, y)`` over the world plane, built from
four pieces of data, each a no-op at its default (then :func:`terrain_from_config` returns the
planar :class:`~steepwalk.terrain.TerrainGeometry` instead, so the paper's terrains are built
exactly as before):

* The axis (:class:`Axis`): the walk's centre line in plan view, a straight line along world +x
  up to ``TURN_START_M`` (0.5 m), an arc of radius ``turn_radius_m`` turning by ``turn_deg``
  (positive: to the left), then straight again. A point's axis coordinates are ``s`` (arc
  length along the axis of its closest axis point, m) and ``d`` (signed distance from the
  axis, left positive, m); :meth:`Axis.coordinates` computes them and the axis heading there.
* The inclination ``theta(s)``: ``theta_deg`` at ``s <= 0``, ``theta_end_deg`` at
  ``s >= length_m``, linear in between.
* Divergence (groove): each wall's bottom line lies ``w(s) = max(s, 0) tan(divergence)``
  outside the axis; between the two lines the floor is flat (``w < 0``: the walls converge, the
  V's bottom rises).
* Roughness: a smooth seeded random field ``h(x, y)`` added to every surface, the sum of
  ``N_MODES`` cosines ``a cos(k_i . p + phi_i)`` with ``a = roughness_m sqrt(2 / N_MODES)`` (RMS
  height ``roughness_m``), phases uniform and wave vectors ``k_i ~ N(0, k0^2 / 2 I)`` with
  ``k0 = 2 pi / roughness_wavelength_m`` (the RMS wavenumber is ``k0``; the field's covariance
  is ``roughness_m^2 exp(-k0^2 r^2 / 4)``): a Gaussian process, smooth, analytic gradient.

The surface (``m = max(|d| - w(s), 0)``)::

    groove: z = tan(theta(s)) m + h(x, y)
    slope:  z = integral_0^x tan(theta(u)) du + h(x, y)     (axis straight along x)
    flat:   z = h(x, y)

Its normal is ``(-f_x, -f_y, 1) / norm`` with the exact gradient (chain rule through
``(s, d)``: ``grad s = t / (1 - kappa d)``, ``grad d = n``, ``t`` the axis heading, ``n`` its
left normal, ``kappa`` the signed curvature). The queries that run every control cycle (the
normals under the feet, heights) are compiled (:func:`_surface_kernel`). The faces of the
:class:`~steepwalk.terrain.Terrain` protocol are the local tangent planes
(:meth:`ShapedTerrain.face_at`); :attr:`ShapedTerrain.faces` are the nominal faces at the start
(``s = 0``, no roughness), and :meth:`ShapedTerrain.face_index` says which wall (or the floor)
a point is over.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numba import njit

from steepwalk.terrain import Face, PlaneQueries, TerrainConfig, TerrainGeometry

TURN_START_M = 0.5
"""Arc length along the axis at which a turning groove's arc begins, m (the issue's 0.5 m)."""

N_MODES = 32
"""Number of cosine modes of the roughness field."""

_KIND_CODE = {"flat": 0, "slope": 1, "groove": 2}

# Indices of the parameter vector the compiled kernel reads.
_P_KIND, _P_S0, _P_KAPPA, _P_PHI, _P_TH0, _P_TH1, _P_LEN, _P_TANDIV = range(8)


@njit(cache=True)
def _axis_kernel(x: float, y: float, par: np.ndarray) -> tuple:
    """Axis coordinates of (x, y): ``(s, d, heading, metric)``, ``metric = 1 - kappa d``."""
    s0, kappa, phi = par[_P_S0], par[_P_KAPPA], par[_P_PHI]
    if kappa == 0.0 or x < s0:
        return x, y, 0.0, 1.0
    r = 1.0 / kappa  # signed radius; the arc's centre is (s0, r)
    # The arc's end point and heading; beyond the end line the axis is straight again.
    ex = s0 + math.sin(phi) * r
    ey = (1.0 - math.cos(phi)) * r
    tx, ty = math.cos(phi), math.sin(phi)
    along = (x - ex) * tx + (y - ey) * ty
    if along >= 0.0:
        return s0 + phi * r + along, -(x - ex) * ty + (y - ey) * tx, phi, 1.0
    vx, vy = x - s0, y - r
    psi = math.atan2(vx * kappa, -vy * kappa)
    dist = math.sqrt(vx * vx + vy * vy)
    d = (abs(r) - dist) if kappa > 0.0 else (dist - abs(r))
    # At the arc's centre (|d| = radius, far outside any groove) the metric vanishes: bound it.
    return s0 + psi * r, d, psi, max(1.0 - kappa * d, 1e-6)


@njit(cache=True)
def _theta(s: float, par: np.ndarray) -> tuple:
    """Inclination at arc length ``s`` and its derivative: ``(theta, dtheta/ds)``, rad, rad/m."""
    th0, th1, length = par[_P_TH0], par[_P_TH1], par[_P_LEN]
    if th1 == th0 or s <= 0.0:
        return th0, 0.0
    if s >= length:
        return th1, 0.0
    rate = (th1 - th0) / length
    return th0 + rate * s, rate


@njit(cache=True)
def _slope_height(s: float, par: np.ndarray) -> float:
    """``integral_0^s tan(theta(u)) du``, m (the changing slope's height along x)."""
    th0, th1, length = par[_P_TH0], par[_P_TH1], par[_P_LEN]
    if s <= 0.0 or th1 == th0:
        return s * math.tan(th0)
    rate = (th1 - th0) / length
    u = s if s < length else length
    z = (math.log(math.cos(th0)) - math.log(math.cos(th0 + rate * u))) / rate
    if s > length:
        z += (s - length) * math.tan(th1)
    return z


@njit(cache=True)
def _surface_kernel(x: float, y: float, par: np.ndarray, modes: np.ndarray) -> tuple:
    """Height and gradient of the surface at (x, y): ``(z, dz/dx, dz/dy, face)``, m.

    ``face``: 0 over the left wall (``d >= 0``; the only face of flat and slope), 1 over the
    right wall, 2 over a diverging groove's flat floor.
    """
    kind = int(par[_P_KIND])
    s, d, psi, metric = _axis_kernel(x, y, par)
    z = 0.0
    z_s = 0.0
    z_d = 0.0
    face = 0
    if kind == 1:
        th, _ = _theta(s, par)
        z = _slope_height(s, par)
        z_s = math.tan(th)
    elif kind == 2:
        th, dth = _theta(s, par)
        tan_div = par[_P_TANDIV]
        w = s * tan_div if s > 0.0 else 0.0
        dw = tan_div if s > 0.0 else 0.0
        m = abs(d) - w
        face = 0 if d >= 0.0 else 1
        if m > 0.0:
            t = math.tan(th)
            z = t * m
            z_s = dth * m / (math.cos(th) ** 2) - t * dw
            z_d = t if d >= 0.0 else -t
        else:
            face = 2
    c, sn = math.cos(psi), math.sin(psi)
    g_s = z_s / metric
    gx = g_s * c - z_d * sn
    gy = g_s * sn + z_d * c
    for i in range(modes.shape[0]):
        a, kx, ky, ph = modes[i, 0], modes[i, 1], modes[i, 2], modes[i, 3]
        arg = kx * x + ky * y + ph
        z += a * math.cos(arg)
        sa = a * math.sin(arg)
        gx -= sa * kx
        gy -= sa * ky
    return z, gx, gy, face


@njit(cache=True)
def _midline_height_kernel(x: float, y: float, par: np.ndarray, modes: np.ndarray) -> float:
    """The surface height at the axis point closest to (x, y) (its offset ``d`` taken off), m."""
    _, d, psi, _ = _axis_kernel(x, y, par)
    return _surface_kernel(x + d * math.sin(psi), y - d * math.cos(psi), par, modes)[0]


@njit(cache=True)
def _normals_kernel(points: np.ndarray, par: np.ndarray, modes: np.ndarray, out: np.ndarray):
    """``out[i]``: the unit surface normal under ``points[i]`` (x, y), pointing up."""
    for i in range(points.shape[0]):
        _, gx, gy, _ = _surface_kernel(points[i, 0], points[i, 1], par, modes)
        inv = 1.0 / math.sqrt(gx * gx + gy * gy + 1.0)
        out[i, 0] = -gx * inv
        out[i, 1] = -gy * inv
        out[i, 2] = inv


_CACHE_ROWS = 16
"""Up to how many points the last normals query is kept for a repeat (four feet are asked)."""


@njit(cache=True)
def _cached_normals_kernel(points, par, modes, out, last_points, last_normals, last_n) -> None:
    """:func:`_normals_kernel`, or the last call's normals when the points are the same.

    ``last_n[0]`` rows of ``last_points`` / ``last_normals`` hold the last call (0: none);
    points compare as ``np.array_equal`` does (by value, NaN never equal).
    """
    n = points.shape[0]
    if last_n[0] == n and n > 0:
        same = True
        for i in range(n):
            if (points[i, 0] != last_points[i, 0] or points[i, 1] != last_points[i, 1]
                    or points[i, 2] != last_points[i, 2]):  # fmt: skip
                same = False
                break
        if same:
            for i in range(n):
                out[i, 0], out[i, 1], out[i, 2] = (
                    last_normals[i, 0], last_normals[i, 1], last_normals[i, 2])  # fmt: skip
            return
    _normals_kernel(points, par, modes, out)
    if n <= last_points.shape[0]:
        for i in range(n):
            for k in range(3):
                last_points[i, k] = points[i, k]
                last_normals[i, k] = out[i, k]
        last_n[0] = n
    else:
        last_n[0] = 0


@njit(cache=True)
def _heights_kernel(xs: np.ndarray, ys: np.ndarray, par: np.ndarray, modes: np.ndarray, out):
    """``out[i, j]``: the surface height at ``(xs[j], ys[i])`` (a grid, rows along y), m."""
    for i in range(ys.shape[0]):
        for j in range(xs.shape[0]):
            out[i, j] = _surface_kernel(xs[j], ys[i], par, modes)[0]


@njit(cache=True)
def _signed_distances_kernel(points: np.ndarray, par: np.ndarray, modes: np.ndarray, out):
    """``out[i]``: the vertical gap above the surface times the normal's z (first order), m."""
    for i in range(points.shape[0]):
        z, gx, gy, _ = _surface_kernel(points[i, 0], points[i, 1], par, modes)
        out[i] = (points[i, 2] - z) / math.sqrt(gx * gx + gy * gy + 1.0)


def roughness_modes(
    roughness_m: float, wavelength_m: float, seed: int, n_modes: int = N_MODES
) -> np.ndarray:
    """The roughness field's modes ``(n, 4)``: amplitude m, wave vector (2,) rad/m, phase rad.

    Empty (0, 4) when ``roughness_m`` is 0 (no field).
    """
    if roughness_m == 0.0:
        return np.zeros((0, 4))
    rng = np.random.default_rng(seed)
    k0 = 2.0 * math.pi / wavelength_m
    k = rng.normal(0.0, k0 / math.sqrt(2.0), size=(n_modes, 2))
    phase = rng.uniform(0.0, 2.0 * math.pi, size=n_modes)
    amp = np.full(n_modes, roughness_m * math.sqrt(2.0 / n_modes))
    return np.column_stack([amp, k, phase])


@dataclass(frozen=True)
class Axis:
    """The groove's axis in plan view: straight along +x, an arc, straight again.

    Args:
        turn_rad: the arc's turn, rad (positive: to the left; 0: a straight axis, ``s = x``).
        radius_m: the arc's radius, m.
        start_m: arc length at which the arc begins, m.
    """

    turn_rad: float = 0.0
    radius_m: float = 2.0
    start_m: float = TURN_START_M

    @property
    def curvature_per_m(self) -> float:
        """Signed curvature of the arc, 1/m (0 on a straight axis)."""
        if self.turn_rad == 0.0:
            return 0.0
        return math.copysign(1.0 / self.radius_m, self.turn_rad)

    @property
    def arc_end_m(self) -> float:
        """Arc length at which the arc ends, m."""
        return self.start_m + abs(self.turn_rad) * self.radius_m

    def params(self) -> tuple[float, float, float]:
        """``(start, curvature, turn)`` for the compiled kernels."""
        return self.start_m, self.curvature_per_m, self.turn_rad

    def point_at(self, s_m: float) -> np.ndarray:
        """The axis point (x, y) (2,) at arc length ``s_m``, m (world plane)."""
        kappa, s0 = self.curvature_per_m, self.start_m
        if kappa == 0.0 or s_m <= s0:
            return np.array([s_m, 0.0])
        psi = kappa * (min(s_m, self.arc_end_m) - s0)
        p = np.array([s0 + math.sin(psi) / kappa, (1.0 - math.cos(psi)) / kappa])
        if s_m > self.arc_end_m:
            p += (s_m - self.arc_end_m) * np.array([math.cos(psi), math.sin(psi)])
        return p

    def heading_at_s(self, s_m: float) -> float:
        """The axis heading (yaw from world +x, rad) at arc length ``s_m``."""
        if self.curvature_per_m == 0.0 or s_m <= self.start_m:
            return 0.0
        return self.curvature_per_m * (min(s_m, self.arc_end_m) - self.start_m)


@runtime_checkable
class AxisTerrain(Protocol):
    """A terrain that also knows its groove's axis (beyond :class:`~steepwalk.terrain.Terrain`).

    The planner keeps a foothold's place across the groove in these coordinates when the
    terrain has them (:func:`steepwalk.planning.swing.foothold`); the metrics measure the walk
    along the axis.
    """

    def axis_coordinates(self, x_m: float, y_m: float) -> tuple[float, float, float]:
        """``(s, d, heading)``: arc length along the axis (m), offset left of it (m), yaw (rad)."""

    def point_from_axis(self, s_m: float, d_m: float) -> np.ndarray:
        """The world point (x, y) (2,) at arc length ``s_m`` and offset ``d_m`` left of the axis."""

    def wall_offset_at_s(self, s_m: float) -> float:
        """How far each groove wall's bottom line is outside the axis at ``s_m``, m."""

    def midline_height_at(self, x_m: float, y_m: float) -> float:
        """The height of the axis point closest to (x, y), m (the groove's mid-line)."""


@dataclass(frozen=True, eq=False)
class ShapedTerrain:
    """A terrain that is a height field (see the module docstring); implements ``Terrain``.

    Args:
        kind: ``flat``, ``slope`` or ``groove``.
        theta_rad: inclination at the start (``s <= 0``), rad.
        theta_end_rad: inclination at ``s >= length_m``, rad.
        length_m: extent along the axis, m (for rendering and for the walk's goal).
        divergence_rad: outward turn of each groove wall's line in plan view, rad.
        axis: the groove's axis.
        modes: the roughness modes (:func:`roughness_modes`), (n, 4).
    """

    kind: str
    theta_rad: float
    theta_end_rad: float
    length_m: float = 4.0
    divergence_rad: float = 0.0
    axis: Axis = Axis()
    modes: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))

    def __post_init__(self) -> None:
        if self.kind not in _KIND_CODE:
            raise ValueError(f"terrain kind {self.kind!r}: valid kinds are flat, slope, groove")
        for name in ("theta_rad", "theta_end_rad"):
            if not -math.pi / 2 < getattr(self, name) < math.pi / 2:
                raise ValueError(f"{name}={getattr(self, name)}: must lie in (-pi/2, pi/2)")
        object.__setattr__(self, "modes", np.ascontiguousarray(self.modes, dtype=float))
        par = np.zeros(8)
        par[_P_KIND] = _KIND_CODE[self.kind]
        par[_P_S0], par[_P_KAPPA], par[_P_PHI] = self.axis.params()
        par[_P_TH0], par[_P_TH1] = self.theta_rad, self.theta_end_rad
        par[_P_LEN] = self.length_m
        par[_P_TANDIV] = math.tan(self.divergence_rad)
        object.__setattr__(self, "_par", par)
        last = (np.zeros((_CACHE_ROWS, 3)), np.zeros((_CACHE_ROWS, 3)), np.zeros(1, np.int64))
        object.__setattr__(self, "_last", last)  # the last normals query: points, normals, rows

    # -- axis ---------------------------------------------------------------------------------
    def axis_coordinates(self, x_m: float, y_m: float) -> tuple[float, float, float]:
        """``(s, d, heading)``: arc length along the axis (m), offset left of it (m), yaw (rad)."""
        s, d, psi, _ = _axis_kernel(float(x_m), float(y_m), self._par)
        return s, d, psi

    def arc_length_at(self, p_in_world: np.ndarray) -> float:
        """Arc length along the axis of a point's closest axis point, m."""
        return self.axis_coordinates(p_in_world[0], p_in_world[1])[0]

    def heading_at(self, p_in_world: np.ndarray) -> float:
        """The axis heading (yaw from world +x, rad) at a point's closest axis point."""
        return self.axis_coordinates(p_in_world[0], p_in_world[1])[2]

    def theta_at_s(self, s_m: float) -> float:
        """The wall (or slope) inclination at arc length ``s_m``, rad."""
        return _theta(float(s_m), self._par)[0]

    def point_from_axis(self, s_m: float, d_m: float) -> np.ndarray:
        """The world point (x, y) (2,) at arc length ``s_m`` and offset ``d_m`` left of the axis."""
        psi = self.axis.heading_at_s(s_m)
        return self.axis.point_at(s_m) + d_m * np.array([-math.sin(psi), math.cos(psi)])

    def wall_offset_at_s(self, s_m: float) -> float:
        """How far each groove wall's bottom line is outside the axis at ``s_m``, m."""
        return max(float(s_m), 0.0) * math.tan(self.divergence_rad)

    # -- surface ------------------------------------------------------------------------------
    def surface(self, x_m: float, y_m: float) -> tuple[float, float, float, int]:
        """``(z, dz/dx, dz/dy, face)`` of the surface at (x, y) (see :func:`_surface_kernel`)."""
        return _surface_kernel(float(x_m), float(y_m), self._par, self.modes)

    def midline_height_at(self, x_m: float, y_m: float) -> float:
        """The height of the axis point closest to (x, y), m (the groove's mid-line)."""
        return _midline_height_kernel(float(x_m), float(y_m), self._par, self.modes)

    def heights(self, xs_m: np.ndarray, ys_m: np.ndarray) -> np.ndarray:
        """Heights (len(ys), len(xs)) on the grid of ``xs_m`` x ``ys_m``, rows along y, m."""
        xs = np.ascontiguousarray(xs_m, dtype=float)
        ys = np.ascontiguousarray(ys_m, dtype=float)
        out = np.empty((len(ys), len(xs)))
        _heights_kernel(xs, ys, self._par, self.modes, out)
        return out

    def height_at(self, x_m: float, y_m: float) -> float:
        """Terrain height z under (x, y), m."""
        return self.surface(x_m, y_m)[0]

    @functools.cached_property
    def faces(self) -> tuple[Face, ...]:
        """The nominal faces at the start (``s = 0``, no roughness): the groove's walls, floor."""
        nominal = TerrainGeometry(self.kind, self.theta_rad, self.length_m).faces
        if self.kind == "groove":
            return (*nominal, Face("floor", np.array([0.0, 0.0, 1.0])))
        return nominal

    def face_index(self, p_in_world: np.ndarray) -> int:
        """0 over the left wall (or the one face), 1 over the right wall, 2 over the floor."""
        return self.surface(p_in_world[0], p_in_world[1])[3]

    def face_at(self, p_in_world: np.ndarray) -> Face:
        """The tangent plane of the surface at the point straight below (or above) ``p``."""
        x, y = float(p_in_world[0]), float(p_in_world[1])
        z, gx, gy, face = self.surface(x, y)
        n = np.array([-gx, -gy, 1.0]) / math.sqrt(gx * gx + gy * gy + 1.0)
        name = ("left_wall", "right_wall", "floor")[face] if self.kind == "groove" else self.kind
        return Face(name, n, float(n @ np.array([x, y, z])))

    def normals_at(self, points_in_world: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Unit surface normals (n, 3) under each of ``points_in_world`` (n, 3), m.

        The last call's points and normals are kept: the backend and the metrics ask for the
        same four feet every cycle, and the second asks for free.
        """
        points = np.ascontiguousarray(points_in_world, dtype=float)
        if out is None:
            out = np.empty((len(points), 3))
        _cached_normals_kernel(points, self._par, self.modes, out, *self._last)
        return out

    def normal_at(self, p_in_world: np.ndarray) -> np.ndarray:
        """Unit normal (3,) of the surface under ``p_in_world``, pointing into free space."""
        _, gx, gy, _ = _surface_kernel(float(p_in_world[0]), float(p_in_world[1]), self._par,
                                       self.modes)  # fmt: skip
        inv = 1.0 / math.sqrt(gx * gx + gy * gy + 1.0)
        return np.array([-gx * inv, -gy * inv, inv])

    def signed_distances(self, points_in_world: np.ndarray) -> np.ndarray:
        """Distance of each point of (..., 3) from the surface, m, positive above (first order).

        The vertical gap to the surface times the normal's z component: exact on a plane,
        within the curvature's second order near a rough surface.
        """
        p = np.asarray(points_in_world, dtype=float)
        flat = np.ascontiguousarray(p.reshape(-1, 3))
        out = np.empty(len(flat))
        _signed_distances_kernel(flat, self._par, self.modes, out)
        return out.reshape(p.shape[:-1])

    def signed_distance(self, p_in_world: np.ndarray) -> float:
        """Distance of a point from the terrain, m: positive in free space."""
        return float(self.signed_distances(np.asarray(p_in_world, dtype=float).reshape(1, 3))[0])

    footing_height_at = PlaneQueries.footing_height_at  # the one mean-plane formula
    project_to_surface = PlaneQueries.project_to_surface  # onto the tangent plane under p


def is_shaped(terrain: TerrainConfig) -> bool:
    """Whether any of the shape keys of ``terrain`` is away from its no-op default."""
    return terrain.shaped


def terrain_from_config(
    terrain: TerrainConfig, theta_offset_deg: float = 0.0
) -> TerrainGeometry | ShapedTerrain:
    """The terrain a ``[terrain]`` section describes: planar at the defaults, else shaped.

    Args:
        terrain: the section.
        theta_offset_deg: added to every inclination (a belief's ``slope_error_deg``), deg.
    """
    if not is_shaped(terrain):
        return TerrainGeometry.from_degrees(
            terrain.kind, terrain.theta_deg + theta_offset_deg, terrain.length_m
        )
    theta_end = terrain.theta_deg if terrain.theta_end_deg is None else terrain.theta_end_deg
    return ShapedTerrain(
        kind=terrain.kind,
        theta_rad=math.radians(terrain.theta_deg + theta_offset_deg),
        theta_end_rad=math.radians(theta_end + theta_offset_deg),
        length_m=terrain.length_m,
        divergence_rad=math.radians(terrain.divergence_deg),
        axis=Axis(math.radians(terrain.turn_deg), terrain.turn_radius_m),
        modes=roughness_modes(terrain.roughness_m, terrain.roughness_wavelength_m, terrain.seed),
    )


__all__ = [
    "Axis",
    "AxisTerrain",
    "N_MODES",
    "ShapedTerrain",
    "TURN_START_M",
    "is_shaped",
    "roughness_modes",
    "terrain_from_config",
]

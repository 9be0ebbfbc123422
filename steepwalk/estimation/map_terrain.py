"""The terrain as a depth camera gives it: a noisy height map, normals from local plane fits.

``controller.terrain_model = "map"``. :class:`MapTerrain` samples the heights of the true
surface on a regular grid (``controller.map_resolution_m``), adds Gaussian noise
(``controller.map_noise_m``, seeded), and fits each cell a plane ``z = a + b dx + c dy`` by
least squares through the samples within ``controller.map_fit_radius_m`` of it (horizontally).
A point's plane is its cell's (the nearest grid node): normal ``(-b, -c, 1) / |.|`` through
``(x_c, y_c, a)``. The normal is the fit's, never the true surface's: with noise ``sigma``
on ``N`` samples spread ``s`` (RMS) across a cell's window, the slope of the fit is off by
about ``sigma / (s sqrt(N))`` rad. Where the window straddles a crease (the groove's bottom),
the fit blends the two walls; the feet stand far from it.

The map is built once, when the run starts (a map of the whole terrain, as from a survey);
:meth:`normals_at` is a compiled lookup (the QP's normals every cycle).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from steepwalk.terrain import Face, PlaneQueries, Terrain


@njit(cache=True)
def _cell_lookup_kernel(
    points: np.ndarray,
    x0: float,
    y0: float,
    inv_res: float,
    cell_normals: np.ndarray,
    out: np.ndarray,
) -> None:
    """``out[i]`` = the normal (3,) of the grid node nearest point i (clamped to the map)."""
    nx, ny = cell_normals.shape[0], cell_normals.shape[1]
    for i in range(points.shape[0]):
        ix = int(round((points[i, 0] - x0) * inv_res))
        iy = int(round((points[i, 1] - y0) * inv_res))
        ix = min(max(ix, 0), nx - 1)
        iy = min(max(iy, 0), ny - 1)
        for j in range(3):
            out[i, j] = cell_normals[ix, iy, j]


def local_plane_fits(
    heights_m: np.ndarray, resolution_m: float, radius_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares planes ``z = a + b dx + c dy`` of every grid node of a height map.

    Args:
        heights_m: (nx, ny) heights, m, on nodes ``resolution_m`` apart (x along axis 0).
        resolution_m: node spacing, m.
        radius_m: the samples within this horizontal distance of a node enter its fit, m
            (windows are cut at the map's edges).

    Returns:
        ``(normals (nx, ny, 3), a (nx, ny))``: the unit upward normals and the fitted heights
        at the nodes, m.
    """
    z = np.asarray(heights_m, dtype=float)
    nx, ny = z.shape
    r = int(math.floor(radius_m / resolution_m + 1e-9))
    # The normal equations' sums over each node's window, accumulated one offset at a time.
    sums = np.zeros((9, nx, ny))  # 1, dx, dy, dx^2, dy^2, dxdy, z, z dx, z dy
    for di in range(-r, r + 1):
        for dj in range(-r, r + 1):
            if di * di + dj * dj > r * r:
                continue
            xs = slice(max(0, -di), min(nx, nx - di))  # nodes whose neighbour (i+di, j+dj) exists
            ys = slice(max(0, -dj), min(ny, ny - dj))
            zs = z[max(0, di) : nx + min(0, di), max(0, dj) : ny + min(0, dj)]
            dx, dy = di * resolution_m, dj * resolution_m
            for k, v in enumerate((1.0, dx, dy, dx * dx, dy * dy, dx * dy)):
                sums[k, xs, ys] += v
            sums[6, xs, ys] += zs
            sums[7, xs, ys] += zs * dx
            sums[8, xs, ys] += zs * dy
    s1, sx, sy, sxx, syy, sxy, sz, szx, szy = sums
    A = np.stack(
        [np.stack([s1, sx, sy], -1), np.stack([sx, sxx, sxy], -1), np.stack([sy, sxy, syy], -1)],
        -2,
    )
    rhs = np.stack([sz, szx, szy], -1)[..., None]
    a, b, c = np.moveaxis(np.linalg.solve(A, rhs)[..., 0], -1, 0)
    normals = np.stack([-b, -c, np.ones_like(b)], -1)
    normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
    return normals, a


class MapTerrain(PlaneQueries):
    """A terrain belief from a noisy height map of the true surface (see the module docstring).

    Args:
        world: the true terrain (what the camera sees; only its heights are read).
        resolution_m: grid spacing, m.
        noise_m: standard deviation of the height noise, m.
        fit_radius_m: radius of each node's plane fit, m (>= resolution_m).
        seed: seed of the noise.
        x_range_m: (x_min, x_max) of the map, m (default: -1 m to the terrain's length).
        y_range_m: (y_min, y_max) of the map, m.
    """

    def __init__(
        self,
        world: Terrain,
        resolution_m: float = 0.05,
        noise_m: float = 0.005,
        fit_radius_m: float = 0.1,
        seed: int = 0,
        x_range_m: tuple[float, float] | None = None,
        y_range_m: tuple[float, float] = (-1.5, 1.5),
    ) -> None:
        if not resolution_m > 0:
            raise ValueError(f"resolution_m = {resolution_m}: must be > 0")
        if not fit_radius_m >= resolution_m:
            raise ValueError(f"fit_radius_m = {fit_radius_m}: must be >= resolution_m")
        self.world_faces = world.faces
        self.length_m = world.length_m
        x_lo, x_hi = x_range_m if x_range_m is not None else (-1.0, world.length_m)
        self.resolution_m = float(resolution_m)
        self.x0, self.y0 = float(x_lo), float(y_range_m[0])
        xs = np.arange(x_lo, x_hi + 0.5 * resolution_m, resolution_m)
        ys = np.arange(y_range_m[0], y_range_m[1] + 0.5 * resolution_m, resolution_m)
        true_z = np.array([[world.height_at(float(x), float(y)) for y in ys] for x in xs])
        rng = np.random.default_rng(seed)
        self.heights_m = true_z + rng.normal(0.0, noise_m, true_z.shape) if noise_m else true_z
        self.cell_normals, fitted_z = local_plane_fits(self.heights_m, resolution_m, fit_radius_m)
        X, Y = np.meshgrid(xs, ys, indexing="ij")
        self.cell_offsets_m = (
            self.cell_normals[..., 0] * X + self.cell_normals[..., 1] * Y
        ) + self.cell_normals[..., 2] * fitted_z
        self._inv_res = 1.0 / self.resolution_m

    def _cell(self, x_m: float, y_m: float) -> tuple[int, int]:
        nx, ny = self.cell_offsets_m.shape
        ix = min(max(int(round((x_m - self.x0) * self._inv_res)), 0), nx - 1)
        iy = min(max(int(round((y_m - self.y0) * self._inv_res)), 0), ny - 1)
        return ix, iy

    @property
    def faces(self) -> tuple[Face, ...]:
        """The true terrain's faces (the map has a plane per node: :meth:`face_at`)."""
        return self.world_faces

    def face_index(self, p_in_world: np.ndarray) -> int:
        """The flat index of the grid node nearest a point (a cell, not one of :attr:`faces`)."""
        ix, iy = self._cell(float(p_in_world[0]), float(p_in_world[1]))
        return ix * self.cell_offsets_m.shape[1] + iy

    def face_at(self, p_in_world: np.ndarray) -> Face:
        """The fitted plane of the node nearest a point (3,), m."""
        ix, iy = self._cell(float(p_in_world[0]), float(p_in_world[1]))
        return Face(
            f"map_{ix}_{iy}", self.cell_normals[ix, iy].copy(), float(self.cell_offsets_m[ix, iy])
        )

    def normals_at(self, points_in_world: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Unit normals (n, 3) of the fitted planes under each of the points (n, 3), m."""
        points = np.asarray(points_in_world, dtype=float).reshape(-1, 3)
        if out is None:
            out = np.empty((len(points), 3))
        _cell_lookup_kernel(points, self.x0, self.y0, self._inv_res, self.cell_normals, out)
        return out

    def normal_at(self, p_in_world: np.ndarray) -> np.ndarray:
        """Unit normal (3,) of the fitted plane under a point (3,), m."""
        ix, iy = self._cell(float(p_in_world[0]), float(p_in_world[1]))
        return self.cell_normals[ix, iy].copy()

    def height_at(self, x_m: float, y_m: float) -> float:
        """Height z, m, of the fitted plane of the node nearest (x, y)."""
        f = self.face_at(np.array([x_m, y_m, 0.0]))
        n = f.normal
        return float((f.offset_m - n[0] * x_m - n[1] * y_m) / n[2])

    def update(
        self, p_feet_in_world: np.ndarray, contact: np.ndarray, planned_stance: np.ndarray
    ) -> int:
        """The map does not learn from the feet: no-op (the beliefs' common interface)."""
        return 0

    def summary(self) -> dict:
        """The map's size (``summary.json``'s ``terrain_belief``)."""
        nx, ny = self.cell_offsets_m.shape
        return {"model": "map", "nodes": int(nx * ny), "resolution_m": self.resolution_m}


__all__ = ["MapTerrain", "local_plane_fits"]

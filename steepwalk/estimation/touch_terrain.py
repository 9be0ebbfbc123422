"""The terrain as the feet find it: a prior corrected by local plane fits through touchdowns.

``controller.terrain_model = "touch"`` (proprioception only). :class:`TouchTerrain` starts from
a prior (the terrain the controller is told, with its ``slope_error_deg``) and records every
touchdown: the estimated foot centre (leg kinematics on the base estimate) at the cycle its
contact is detected from the joint torques (the estimator's flags, as the swing's search uses
them). Each touch point carries a local plane (a *patch*): the fit of
:func:`~steepwalk.estimation.plane_fit.fit_plane` through the touch points within
``fit_radius_m`` of it (horizontally) on the same wall (their prior normals within
``same_wall_deg``), with the prior's normal at the point as the fit's prior. A new touch refits
the patches around it. The foot centres lie ``contact_offset_m`` (foot radius less the planned
penetration) above the surface along its normal, so each patch is the plane through the
centres' centroid moved that far down.

Queries (the :class:`~steepwalk.terrain.Terrain` protocol): a point's plane is the patch whose
touch point is horizontally nearest among the patches on its wall (the prior's normal there
within ``same_wall_deg`` of the patch's), the prior's face where the wall has no touch yet.
:meth:`normals_at` is one compiled pass over the patches (the QP's normals every cycle).

The footholds of a wall walked at constant stance width are collinear: their fit leaves the
wall's inclination (the rotation about the walking direction) to the prior. The planner's
active exploration (``controller.touch_explore_m``, every other foothold moved down the wall)
gives each fit a spread across that direction; :attr:`TouchTerrain.fits` records each
touchdown's fit with its conditioning (:class:`~steepwalk.estimation.plane_fit.PlaneFit`).

The bottom anchor (``bottom_anchor``, ``controller.touch_bottom_anchor``): on a groove, the
prior's line where its walls meet (the groove's bottom; where a diverging groove's floor meets
the wall) can be trusted more than its inclination: the slope error of the paper's experiment
(section 4.2) rotates each wall about it. With the anchor, each touch point brings a second,
virtual point into the fits: the point of that line in its cross-section (raised by
``contact_offset_m`` along the normal, as a foot centre would be: the prior's, then the fit's,
and fitted again). Two footholds of a
wall and the line fix the wall's plane, so the start stance's four touches already give both
walls' inclinations, before any foot lifts. It assumes planar walls down to the bottom: on a
rough or curved wall it averages the wall's slope between the foot and the bottom.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from steepwalk.estimation.plane_fit import fit_plane
from steepwalk.terrain import Face, PlaneQueries, Terrain


@njit(cache=True)
def _nearest_patch_kernel(
    points: np.ndarray,
    prior_normals: np.ndarray,
    centres: np.ndarray,
    patch_prior_normals: np.ndarray,
    patch_normals: np.ndarray,
    count: int,
    cos_same_wall: float,
    index_out: np.ndarray,
    normals_out: np.ndarray,
) -> None:
    """``index_out[i]``: the patch horizontally nearest point i on its wall, or -1.

    ``normals_out[i]``: that patch's normal, or the prior's where there is none.

    Args:
        points: (n, 3) query points, m, world.
        prior_normals: (n, 3) the prior's unit normal at each query point.
        centres: (>= count, 3) the patches' touch points, m, world.
        patch_prior_normals: (>= count, 3) the prior's unit normal at each touch point.
        patch_normals: (>= count, 3) the patches' fitted unit normals.
        count: number of patches.
        cos_same_wall: a patch is on the point's wall when the two prior normals' dot
            product is at least this.
        index_out: (n,) int64, written.
        normals_out: (n, 3), written (may be ``prior_normals`` itself).
    """
    for i in range(points.shape[0]):
        best = -1
        best_d2 = math.inf
        for k in range(count):
            dot = (
                prior_normals[i, 0] * patch_prior_normals[k, 0]
                + prior_normals[i, 1] * patch_prior_normals[k, 1]
                + prior_normals[i, 2] * patch_prior_normals[k, 2]
            )
            if dot < cos_same_wall:
                continue
            dx = points[i, 0] - centres[k, 0]
            dy = points[i, 1] - centres[k, 1]
            d2 = dx * dx + dy * dy
            if d2 < best_d2:
                best_d2 = d2
                best = k
        index_out[i] = best
        if best >= 0:
            for j in range(3):
                normals_out[i, j] = patch_normals[best, j]
        else:
            for j in range(3):
                normals_out[i, j] = prior_normals[i, j]


@dataclass(frozen=True)
class TouchFit:
    """The fit made at one touchdown (:attr:`TouchTerrain.fits`).

    Attributes:
        touch_index: index of the touch (and of its patch).
        leg: index of the leg in :data:`~steepwalk.robot.legs.LEGS` order.
        p_touch_in_world: the touchdown's foot centre (3,), m, world (as estimated).
        normal: the fitted unit normal (3,), world.
        conditioning: the fit's ``sqrt(lambda_2 / lambda_3)`` (0: collinear points).
        spread_m: the points' spread across their main direction, m.
        n_points: touch points in the fit.
    """

    touch_index: int
    leg: int
    p_touch_in_world: np.ndarray
    normal: np.ndarray
    conditioning: float
    spread_m: float
    n_points: int


class TouchTerrain(PlaneQueries):
    """A terrain belief learnt from touchdowns (see the module docstring).

    Args:
        prior: the terrain the controller is told (normals, faces and heights before any touch).
        contact_offset_m: height of a foot centre above the surface at a touchdown, along the
            normal, m (foot radius less the planned penetration).
        prior_weight_m2: the fit's prior weight per touch point, m^2
            (``controller.touch_prior_weight_m2``): a direction in which the points' RMS
            spread is below ``sqrt(prior_weight_m2)`` keeps the prior's tilt.
        fit_radius_m: touch points within this horizontal distance enter a fit, m.
        same_wall_deg: two points are on the same wall when the prior's normals at them are
            within this angle, deg.
        min_touch_spacing_m: a leg's contact detected again within this distance of its last
            touch point is the same touch (contact chatter), m.
        capacity: initial number of touch slots (grown as needed).
        bottom_anchor: each touch point's fits also take the prior's groove bottom in its
            cross-section as a point (see the module docstring); the prior must be a groove.
        same_leg: a fit takes only the touch points of its own leg: points that another leg
            touched much earlier (a hind foot stepping where a front foot stood, about 250 s
            later on groove50) carry the leg odometry's drift in between (centimetres), which
            tilts a fit through points a few centimetres apart by many degrees.

    Raises:
        ValueError: with ``bottom_anchor`` on a prior that is not a groove.
    """

    def __init__(
        self,
        prior: Terrain,
        contact_offset_m: float,
        prior_weight_m2: float = 2.5e-5,
        fit_radius_m: float = 0.8,
        same_wall_deg: float = 30.0,
        min_touch_spacing_m: float = 0.01,
        capacity: int = 256,
        bottom_anchor: bool = False,
        same_leg: bool = False,
    ) -> None:
        if bottom_anchor and prior.kind != "groove":
            raise ValueError(f"bottom_anchor needs a groove prior, got a {prior.kind!r} terrain")
        if not prior_weight_m2 >= 0.0:
            raise ValueError(f"prior_weight_m2 = {prior_weight_m2}: must be >= 0")
        if not fit_radius_m > 0.0:
            raise ValueError(f"fit_radius_m = {fit_radius_m}: must be > 0")
        self.prior = prior
        self.length_m = prior.length_m
        self.contact_offset_m = float(contact_offset_m)
        self.prior_weight_m2 = float(prior_weight_m2)
        self.fit_radius_m = float(fit_radius_m)
        self.cos_same_wall = math.cos(math.radians(same_wall_deg))
        self.min_touch_spacing_m = float(min_touch_spacing_m)
        self.bottom_anchor = bool(bottom_anchor)
        self.same_leg = bool(same_leg)
        self.count = 0
        self._alloc(capacity)
        self.fits: list[TouchFit] = []
        self._in_contact: list[bool] | None = None
        self._last_touch: dict[int, np.ndarray] = {}
        self._index_buf = np.empty(4, dtype=np.int64)

    def _alloc(self, capacity: int) -> None:
        old = self.count
        grown = (np.zeros((capacity, 3)) for _ in range(4))
        centres, prior_normals, normals, anchors = grown
        offsets = np.zeros(capacity)
        if old:
            centres[:old] = self.centres[:old]
            prior_normals[:old] = self.patch_prior_normals[:old]
            normals[:old] = self.patch_normals[:old]
            offsets[:old] = self.patch_offsets_m[:old]
            anchors[:old] = self.anchors[:old]
        self.centres, self.patch_prior_normals = centres, prior_normals
        self.patch_normals, self.patch_offsets_m = normals, offsets
        self.anchors = anchors  # each touch point's groove bottom, on the surface (bottom_anchor)
        legs = np.zeros(capacity, dtype=np.int64)
        if old:
            legs[:old] = self._legs[:old]
        self._legs = legs  # each touch point's leg

    # -- learning -------------------------------------------------------------------------------
    def update(
        self, p_feet_in_world: np.ndarray, contact: np.ndarray, planned_stance: np.ndarray
    ) -> int:
        """Record the touchdowns of one control cycle; return how many were new.

        A touchdown is a leg in the air as planned (the planner's intent of the last cycle:
        swing or search) whose detected contact rises, and a leg's first detected contact
        (the start stance). A stance foot's contact that drops and rises again (a foot being
        unloaded, loaded, or slipping) is not a touch: it would add points along the foot's
        own path.

        Args:
            p_feet_in_world: (4, 3) estimated foot centres, m, world.
            contact: (4,) detected contact flags.
            planned_stance: (4,) the planner's stance intent of the last cycle.
        """
        flags = contact.tolist()
        prev = self._in_contact
        if flags == prev:
            return 0
        self._in_contact = flags
        new = 0
        planned = planned_stance.tolist()
        for leg, now in enumerate(flags):
            rose = now and (prev is None or not prev[leg])
            if rose and (not planned[leg] or leg not in self._last_touch):
                new += self.add_touch(leg, p_feet_in_world[leg])
        return new

    def add_touch(self, leg: int, p_foot_in_world: np.ndarray) -> int:
        """Record one touch point (a foot centre at contact) and refit around it; 1 if kept.

        Args:
            leg: the leg's index in :data:`~steepwalk.robot.legs.LEGS` order.
            p_foot_in_world: the foot centre (3,), m, world.
        """
        p = np.array(p_foot_in_world, dtype=float)
        last = self._last_touch.get(leg)
        if last is not None and np.linalg.norm(p - last) < self.min_touch_spacing_m:
            return 0
        self._last_touch[leg] = p
        if self.count == len(self.centres):
            self._alloc(2 * len(self.centres))
        k = self.count
        self.centres[k] = p
        self.patch_prior_normals[k] = self.prior.normal_at(p)
        if self.bottom_anchor:
            self.anchors[k] = self._bottom_point(p)
        self._legs[k] = leg
        self.count += 1
        fit = self._refit(k)
        self.fits.append(
            TouchFit(k, int(leg), p, fit.normal, fit.conditioning, fit.spread_m, fit.n_points)
        )
        for j in self._neighbours(k):
            if j != k:
                self._refit(j)
        return 1

    @property
    def touch_leg(self) -> list[int]:
        """Each touch point's leg, in the order they were touched."""
        return self._legs[: self.count].tolist()

    def _neighbours(self, k: int) -> np.ndarray:
        """Indices of the touch points within the fit radius of touch k, on its wall."""
        n = self.count
        d = self.centres[:n, :2] - self.centres[k, :2]
        near = np.einsum("ij,ij->i", d, d) <= self.fit_radius_m**2
        same = self.patch_prior_normals[:n] @ self.patch_prior_normals[k] >= self.cos_same_wall
        if self.same_leg:
            same &= self._legs[:n] == self._legs[k]
        return np.flatnonzero(near & same)

    def _bottom_point(self, p: np.ndarray) -> np.ndarray:
        """The prior's groove bottom in the cross-section of ``p`` (3,), on its surface, m.

        On a groove with an axis (a shaped one) the wall's lower edge at ``p``'s arc length
        (the axis, or where a diverging groove's floor meets the wall); on the planar groove
        the line ``y = 0``.
        """
        x, y = float(p[0]), float(p[1])
        if hasattr(self.prior, "axis_coordinates"):
            s_m, d_m, _ = self.prior.axis_coordinates(x, y)
            x, y = self.prior.point_from_axis(
                s_m, math.copysign(self.prior.wall_offset_at_s(s_m), d_m)
            )
        else:
            y = 0.0
        return np.array([x, y, self.prior.height_at(x, y)])

    def _refit(self, k: int):
        """Fit patch k through its neighbours (the prior's normal at touch k as the prior)."""
        idx = self._neighbours(k)
        # The prior weighs as much as each point (it is compared with the points' RMS spread).
        w0 = self.prior_weight_m2 * len(idx)
        points, n0 = self.centres[idx], self.patch_prior_normals[k]
        fit = None
        if self.bottom_anchor:
            # The anchors are raised to the foot centres' plane along the normal: the prior's,
            # then the fit's (once more: the offset's error is then second order).
            for _ in range(2):
                raised = self.anchors[idx] + self.contact_offset_m * (
                    n0 if fit is None else fit.normal
                )
                fit = fit_plane(np.vstack((points, raised)), n0, w0)
        else:
            fit = fit_plane(points, n0, w0)
        self.patch_normals[k] = fit.normal
        self.patch_offsets_m[k] = float(fit.normal @ fit.point) - self.contact_offset_m
        return fit

    # -- the Terrain protocol -------------------------------------------------------------------
    @property
    def faces(self) -> tuple[Face, ...]:
        """The prior's faces (the walls the patches are grouped by)."""
        return self.prior.faces

    def face_index(self, p_in_world: np.ndarray) -> int:
        """The prior's face under a point."""
        return self.prior.face_index(p_in_world)

    def _patch_of(self, points: np.ndarray, out: np.ndarray | None = None):
        """The normal (n, 3) of the plane under each of ``points`` (n, 3), and its patch index.

        Returns:
            ``(normals, index)``: ``index[i]`` is -1 where the prior's face is the plane.
        """
        n = len(points)
        if n > len(self._index_buf):
            self._index_buf = np.empty(n, dtype=np.int64)
        normals = self.prior.normals_at(points, out=np.empty((n, 3)) if out is None else out)
        index = self._index_buf[:n]
        _nearest_patch_kernel(
            points, normals, self.centres, self.patch_prior_normals, self.patch_normals,
            self.count, self.cos_same_wall, index, normals,
        )  # fmt: skip
        return normals, index

    def face_at(self, p_in_world: np.ndarray) -> Face:
        """The patch plane under a point (the prior's face where its wall has no touch)."""
        p = np.asarray(p_in_world, dtype=float).reshape(1, 3)
        _, index = self._patch_of(p)
        k = int(index[0])
        if k < 0:
            return self.prior.face_at(p[0])
        return Face(f"touch_{k}", self.patch_normals[k].copy(), float(self.patch_offsets_m[k]))

    def normals_at(self, points_in_world: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Unit normals (n, 3) of the planes under each of the points (n, 3), m."""
        points = np.asarray(points_in_world, dtype=float)
        if points.ndim != 2:
            points = points.reshape(-1, 3)
        return self._patch_of(points, out)[0]

    def normal_at(self, p_in_world: np.ndarray) -> np.ndarray:
        """Unit normal (3,) of the plane under a point (3,), m."""
        return self.face_at(p_in_world).normal.copy()

    def height_at(self, x_m: float, y_m: float) -> float:
        """Height z, m, of the plane under (x, y) (the plane found at the prior's surface)."""
        f = self.face_at(np.array([x_m, y_m, self.prior.height_at(x_m, y_m)]))
        n = f.normal
        return float((f.offset_m - n[0] * x_m - n[1] * y_m) / n[2])

    def fits_table(self) -> dict[str, np.ndarray]:
        """Every touchdown's fit as arrays (``terrain_belief.npz`` of a run).

        Returns:
            ``leg`` (n,), ``p_touch_in_world`` (n, 3) m, ``normal`` (n, 3) at the touchdown,
            ``normal_final`` (n, 3) after the later refits, ``conditioning`` (n,),
            ``spread_m`` (n,), ``n_points`` (n,).
        """
        f = self.fits
        n = self.count
        return {
            "leg": np.array([x.leg for x in f], dtype=int),
            "p_touch_in_world": np.array([x.p_touch_in_world for x in f]).reshape(-1, 3),
            "normal": np.array([x.normal for x in f]).reshape(-1, 3),
            "normal_final": self.patch_normals[:n].copy(),
            "conditioning": np.array([x.conditioning for x in f]),
            "spread_m": np.array([x.spread_m for x in f]),
            "n_points": np.array([x.n_points for x in f], dtype=int),
        }

    def summary(self) -> dict:
        """Touches and the conditioning of their fits (``summary.json``'s ``terrain_belief``)."""
        cond = np.array([f.conditioning for f in self.fits])
        return {
            "model": "touch",
            "touches": self.count,
            "fit_conditioning": _stats(cond),
            "fit_spread_m": _stats(np.array([f.spread_m for f in self.fits])),
        }


def _stats(a: np.ndarray) -> dict:
    if a.size == 0:
        return {"median": None, "min": None, "max": None}
    return {"median": float(np.median(a)), "min": float(a.min()), "max": float(a.max())}


__all__ = ["TouchFit", "TouchTerrain"]

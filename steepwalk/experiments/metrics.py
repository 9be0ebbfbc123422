"""Ground-truth metrics of a run: what ``summary.json`` reports.

Everything here reads the simulator's ground truth (for logs and metrics only; the controller
never sees it). Definitions, as in the ``summary.json`` contract:

* ``distance_m``: forward (world +x) travel of the trunk since the start; on a shaped
  groove (:class:`~steepwalk.shaped_terrain.AxisTerrain`) the travel along its axis.
* ``max_stance_slip_m``: largest slip of any foot while in stance: the displacement, since that
  stance began (planned stance and true contact), of the foot's material point at the contact,
  i.e. the integral of the sliding velocity the simulator reports. The displacement of the foot
  sphere's centre, which also moves when the sphere rolls as the leg turns over it (a few mm per
  CoM shift, without any sliding), is reported beside it as ``max_stance_foot_displacement_m``.
* ``max_base_tilt_deg``: largest angle between the trunk's z axis and the world's (or, for a
  trunk planned at a pitch, ``gait.trunk_pitch_deg``, the desired trunk z axis).
* ``max_tangential_ratio``: largest ``|f_t| / f_n`` of a stance foot carrying at least 5 % of
  the robot's weight, from the measured contact force and the true terrain normal.
* Outcome ``fell``: the trunk 0.15 m below its starting height above the terrain's mid-line
  (the groove's bottom line, the slope under the trunk), or tilted more than 30 deg.
  ``slipped``: a stance foot moved more than 5 cm.

Cost: the update runs every 1 ms, so it is one compiled kernel on preallocated state (a
structured array per foot, one for the run); the terrain's normals and height under the trunk
are the only Python calls. Its dot products are rounded as the NumPy code it replaced rounded
them (:mod:`steepwalk.smallmath`), so that summaries and logs stayed bit-identical.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from steepwalk.robot.legs import N_LEGS
from steepwalk.shaped_terrain import AxisTerrain
from steepwalk.smallmath import dot3, dot3_einsum
from steepwalk.terrain import TerrainGeometry

SUMMARY_FIELDS = (
    "scenario",
    "controller",
    "outcome",
    "distance_m",
    "sim_time_s",
    "wall_time_s",
    "realtime_factor",
    "max_stance_slip_m",
    "max_base_tilt_deg",
    "feedback_ratio",
    "max_tangential_ratio",
    "torque_saturation_fraction",
    "qp_solve_us",
    "wbc_cycle_us",
    "steps_completed",
    "normal_error_deg",
    "heading_error_deg",
)
"""The ``summary.json`` fields other tools rely on (a contract: add fields, rename none)."""

FALL_DROP_M = 0.15
FALL_TILT_DEG = 30.0
SLIP_LIMIT_M = 0.05
CLEAN_SLIP_M = 0.005
"""A completed walk whose stance feet slid at most this walked cleanly (the docs' tables); the
run itself ends only at :data:`SLIP_LIMIT_M`."""
LOADED_FRACTION = 0.05


FOOT_STATE = np.dtype(
    [
        ("stance_start_in_world", "f8", (3,)),
        ("slip_in_world", "f8", (3,)),
        ("in_stance", "?"),
        ("displacement_m", "f8"),
        ("max_displacement_m", "f8"),
        ("slip_m", "f8"),
        ("max_slip_m", "f8"),
        ("tangential_ratio", "f8"),
    ]
)
"""What :class:`RunMetrics` keeps of each foot: where its stance began (m, world), the
integral of its sliding velocity since then (m, world), whether it is in stance (planned and
touching), its current and largest displacement and slip in stance (m), its current
``|f_t| / f_n`` (0 when not loaded)."""

RUN_STATE = np.dtype(
    [
        ("distance_m", "f8"),
        ("tilt_deg", "f8"),
        ("max_base_tilt_deg", "f8"),
        ("drop_m", "f8"),
        ("max_height_drop_m", "f8"),
        ("max_stance_slip_m", "f8"),
        ("max_stance_foot_displacement_m", "f8"),
        ("max_tangential_ratio", "f8"),
        ("last_time_s", "f8"),
        ("updated", "?"),
    ]
)
"""What :class:`RunMetrics` keeps of the run: the summary's figures (their names), the current
tilt (deg) and height drop (m), the time of the last update (s) and whether there was one."""

_NONE, _FELL, _SLIPPED = 0, 1, 2


@njit(cache=True)
def _max_of(a: np.ndarray) -> float:
    """The largest entry, NaN if one is (as ``ndarray.max``)."""
    m = a[0]
    for k in range(1, a.shape[0]):
        if math.isnan(m):
            break
        if math.isnan(a[k]) or a[k] > m:
            m = a[k]
    return m


@njit(cache=True)
def _maximum(a: float, b: float) -> float:
    """``np.maximum(a, b)``: NaN if either is."""
    if math.isnan(a) or math.isnan(b):
        return math.nan
    return b if b > a else a


@njit(cache=True)
def _update_foot(
    foot,
    stance: bool,
    p: np.ndarray,
    f: np.ndarray,
    n: np.ndarray,
    v_slip: np.ndarray,
    use_slip_velocity: bool,
    dt: float,
    loaded_n: float,
) -> None:
    """One foot's stance, displacement, slip and ``|f_t| / f_n`` (a :data:`FOOT_STATE` record).

    Args:
        foot: the foot's :data:`FOOT_STATE` record, updated.
        stance: planned stance and true contact.
        p: (3,) the foot centre, m, world.
        f: (3,) the ground's force on the foot, N, world axes.
        n: (3,) the true terrain's normal under the foot.
        v_slip: (3,) the foot's sliding velocity at its contact, m/s.
        use_slip_velocity: False: the slip is the foot centre's displacement.
        dt: time since the last update, s.
        loaded_n: the normal force above which a stance foot counts as loaded, N.
    """
    on = 1.0 if stance else 0.0
    started = stance and not foot.in_stance
    start = foot.stance_start_in_world
    if started:
        start[0], start[1], start[2] = p[0], p[1], p[2]
    foot.in_stance = stance
    d0, d1, d2 = p[0] - start[0], p[1] - start[1], p[2] - start[2]
    foot.displacement_m = math.sqrt(dot3_einsum(d0, d1, d2, d0, d1, d2)) * on
    foot.max_displacement_m = _maximum(foot.max_displacement_m, foot.displacement_m)
    if use_slip_velocity:
        slip = foot.slip_in_world
        if started:
            slip[:] = 0.0
        w = dt * on
        for k in range(3):
            slip[k] += v_slip[k] * w
        s0, s1, s2 = slip[0], slip[1], slip[2]
        foot.slip_m = math.sqrt(dot3_einsum(s0, s1, s2, s0, s1, s2)) * on
    else:
        foot.slip_m = foot.displacement_m
    foot.max_slip_m = _maximum(foot.max_slip_m, foot.slip_m)
    fn = dot3_einsum(f[0], f[1], f[2], n[0], n[1], n[2])
    t0, t1, t2 = f[0] - fn * n[0], f[1] - fn * n[1], f[2] - fn * n[2]
    ft = math.sqrt(dot3_einsum(t0, t1, t2, t0, t1, t2))
    if stance and fn >= loaded_n:
        foot.tangential_ratio = ft / fn
    else:
        foot.tangential_ratio = foot.tangential_ratio * 0.0


@njit(cache=True)
def _update_kernel(
    run: np.ndarray,
    feet: np.ndarray,
    time_s: float,
    p_base_in_world: np.ndarray,
    R_base_to_world: np.ndarray,
    p_feet_in_world: np.ndarray,
    f_feet_in_world: np.ndarray,
    foot_in_contact: np.ndarray,
    planned_stance: np.ndarray,
    v_feet_slip_in_world: np.ndarray,
    use_slip_velocity: bool,
    normals_in_world: np.ndarray,
    terrain_height_m: float,
    reference: np.ndarray,
    judge: bool,
) -> int:
    """One cycle of :meth:`RunMetrics.update` (see it and the module doc for the definitions).

    Args:
        run: (1,) :data:`RUN_STATE`, updated.
        feet: (4,) :data:`FOOT_STATE`, updated.
        time_s: simulated time, s.
        p_base_in_world: the trunk's position (3,), m.
        R_base_to_world: the trunk's orientation (3, 3).
        p_feet_in_world: the foot centres (4, 3), m.
        f_feet_in_world: the ground's force on each foot (4, 3), N, world axes.
        foot_in_contact: (4,) bool, the feet that touch.
        planned_stance: (4,) bool, the feet the planner has in stance.
        v_feet_slip_in_world: (4, 3) each foot's sliding velocity at its contact, m/s.
        use_slip_velocity: False: the slip is the foot centre's displacement.
        normals_in_world: (4, 3) the true terrain's normal under each foot.
        terrain_height_m: the terrain's height on its mid-line under the trunk, m.
        reference: (6,) the start's x (m) and height above the mid-line (m), the trunk's
            desired z axis (3), the load (N) above which a stance foot counts as loaded.
        judge: evaluate the outcome (False once it is decided).

    Returns:
        0, or 1 (fell) or 2 (slipped) when ``judge`` and that happened.
    """
    r = run[0]
    r.distance_m = p_base_in_world[0] - reference[0]
    R = R_base_to_world
    c = dot3(R[0, 2], R[1, 2], R[2, 2], reference[2], reference[3], reference[4])
    c = c if c < 1.0 else 1.0
    c = c if c > -1.0 else -1.0
    r.tilt_deg = math.degrees(math.acos(c))
    if r.tilt_deg > r.max_base_tilt_deg:
        r.max_base_tilt_deg = r.tilt_deg
    r.drop_m = reference[1] - (p_base_in_world[2] - terrain_height_m)
    if r.drop_m > r.max_height_drop_m:
        r.max_height_drop_m = r.drop_m
    dt = time_s - r.last_time_s if r.updated else 0.0
    for i in range(feet.shape[0]):
        _update_foot(
            feet[i],
            planned_stance[i] and foot_in_contact[i],
            p_feet_in_world[i],
            f_feet_in_world[i],
            normals_in_world[i],
            v_feet_slip_in_world[i],
            use_slip_velocity,
            dt,
            reference[5],
        )
    r.last_time_s = time_s
    r.updated = True
    r.max_stance_foot_displacement_m = _max_of(feet["max_displacement_m"])
    r.max_stance_slip_m = _max_of(feet["max_slip_m"])
    ratio = _max_of(feet["tangential_ratio"])
    if ratio > r.max_tangential_ratio:
        r.max_tangential_ratio = ratio
    if judge:
        if r.drop_m > FALL_DROP_M or r.tilt_deg > FALL_TILT_DEG:
            return _FELL
        if r.max_stance_slip_m > SLIP_LIMIT_M:
            return _SLIPPED
    return _NONE


class RunMetrics:
    """Accumulates the ground-truth metrics of a run, one control cycle at a time.

    Args:
        terrain: the true terrain.
        weight_n: the robot's true weight, N.
        p_base0_in_world: the trunk's starting position, m.
        z_base_des_in_world: the trunk's desired z axis (unit, world), from which the tilt is
            measured (default: vertical).

    Attributes:
        normals_true: (4, 3) the true terrain normal under each foot at the last update.
        slip_per_foot_m, displacement_per_foot_m: (4,) each foot's largest slip and
            displacement in stance so far, m (views of the per-foot state).
        current_slip_m, current_displacement_m: (4,) the same at the last update (0 out of
            stance), m.
        tangential_ratio: (4,) ``|f_t| / f_n`` of each loaded stance foot at the last update.
        outcome: ``fell``, ``slipped`` or None; reason: why, with the time.
    """

    def __init__(
        self,
        terrain: TerrainGeometry,
        weight_n: float,
        p_base0_in_world: np.ndarray,
        z_base_des_in_world: np.ndarray = (0.0, 0.0, 1.0),
    ):
        self.terrain = terrain
        z = np.asarray(z_base_des_in_world, dtype=float)
        if z.shape != (3,) or not np.isclose(np.linalg.norm(z), 1.0, atol=1e-9):
            raise ValueError(f"z_base_des_in_world must be a unit (3,) vector, got {z}")
        self.z_base_des_in_world = z
        self.weight_n = float(weight_n)
        # A shaped terrain's axis: the walk is measured along it (straight: s = x).
        self._axis = terrain if isinstance(terrain, AxisTerrain) else None
        self.x0_m = float(p_base0_in_world[0])
        self.s0_m = self._arc_length(p_base0_in_world) if self._axis is not None else 0.0
        self.h0_m = self._height_above_terrain(p_base0_in_world)
        self._reference = np.array(
            [self.x0_m, self.h0_m, *z, LOADED_FRACTION * self.weight_n], dtype=float
        )
        self._run = np.zeros(1, RUN_STATE)
        self._feet = np.zeros(N_LEGS, FOOT_STATE)
        self._no_slip_velocity = np.zeros((N_LEGS, 3))
        self.normals_true = np.zeros((N_LEGS, 3))
        self.slip_per_foot_m = self._feet["max_slip_m"]
        self.displacement_per_foot_m = self._feet["max_displacement_m"]
        self.current_slip_m = self._feet["slip_m"]
        self.current_displacement_m = self._feet["displacement_m"]
        self.tangential_ratio = self._feet["tangential_ratio"]
        self.min_height_drop_m = 0.0
        self.outcome: str | None = None
        self.reason = ""

    def _height_above_terrain(self, p: np.ndarray) -> float:
        # Along the groove's (or slope's) mid-line: in the V the wall height under a trunk that
        # shifts sideways is not the trunk's height above the walk.
        return float(p[2] - self._midline_height(p))

    def _midline_height(self, p: np.ndarray) -> float:
        """The terrain's height on its mid-line (y = 0, or a shaped groove's axis) beside p, m."""
        if self._axis is None:
            return self.terrain.height_at(float(p[0]), 0.0)
        return self._axis.midline_height_at(float(p[0]), float(p[1]))

    def _arc_length(self, p: np.ndarray) -> float:
        """Arc length along a shaped groove's axis of the point p (3,), m."""
        return self._axis.axis_coordinates(float(p[0]), float(p[1]))[0]

    def _figure(self, name: str) -> float:
        return float(self._run[name][0])

    @property
    def distance_m(self) -> float:
        """Forward (world +x, or along a shaped groove's axis) travel of the trunk, m."""
        return self._figure("distance_m")

    @property
    def max_base_tilt_deg(self) -> float:
        """Largest tilt of the trunk's z axis from the desired one, deg."""
        return self._figure("max_base_tilt_deg")

    @property
    def max_height_drop_m(self) -> float:
        """Largest drop of the trunk below its start height above the mid-line, m."""
        return self._figure("max_height_drop_m")

    @property
    def max_stance_slip_m(self) -> float:
        """Largest slip of any foot in stance, m."""
        return self._figure("max_stance_slip_m")

    @property
    def max_stance_foot_displacement_m(self) -> float:
        """Largest displacement of any foot centre in stance, m."""
        return self._figure("max_stance_foot_displacement_m")

    @property
    def max_tangential_ratio(self) -> float:
        """Largest ``|f_t| / f_n`` of a loaded stance foot."""
        return self._figure("max_tangential_ratio")

    def update(
        self,
        time_s: float,
        p_base_in_world: np.ndarray,
        R_base_to_world: np.ndarray,
        p_feet_in_world: np.ndarray,
        f_feet_in_world: np.ndarray,
        foot_in_contact: np.ndarray,
        planned_stance: np.ndarray,
        v_feet_slip_in_world: np.ndarray | None = None,
    ) -> str | None:
        """Add one cycle; return ``fell`` or ``slipped`` when that happened, else None.

        Args:
            time_s: simulated time, s.
            p_base_in_world: the trunk's position (3,), m.
            R_base_to_world: the trunk's orientation (3, 3).
            p_feet_in_world: the foot centres (4, 3), m.
            f_feet_in_world: the ground's force on each foot (4, 3), N, world axes.
            foot_in_contact: (4,) bool, the feet that touch.
            planned_stance: (4,) bool, the feet the planner has in stance.
            v_feet_slip_in_world: (4, 3) the simulator's sliding velocity of each foot at its
                contact, m/s; without it the slip is the foot centre's displacement.
        """
        normals = self.terrain.normals_at(p_feet_in_world, out=self.normals_true)
        use_v = v_feet_slip_in_world is not None
        code = _update_kernel(
            self._run,
            self._feet,
            time_s,
            p_base_in_world,
            R_base_to_world,
            p_feet_in_world,
            f_feet_in_world,
            foot_in_contact,
            planned_stance,
            v_feet_slip_in_world if use_v else self._no_slip_velocity,
            use_v,
            normals,
            self._midline_height(p_base_in_world),
            self._reference,
            self.outcome is None,
        )
        if self._axis is not None:
            self._run["distance_m"][0] = self._arc_length(p_base_in_world) - self.s0_m
        if code != _NONE:
            drop, tilt = self._figure("drop_m"), self._figure("tilt_deg")
            if code == _FELL:
                self.outcome = "fell"
                self.reason = f"t={time_s:.2f}s: trunk dropped {drop:.3f} m, tilted {tilt:.1f} deg"
            else:
                self.outcome = "slipped"
                self.reason = f"t={time_s:.2f}s: a stance foot moved {self.max_stance_slip_m:.3f} m"
            self.outcome_time_s = time_s
        return self.outcome

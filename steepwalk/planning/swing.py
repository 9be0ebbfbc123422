"""Swing-leg foothold and trajectory (section 3.3, Fig. 5), world frame, m, s.

Foothold. At the start of the swing the foothold is computed from the hip (the HAA joint origin
in world), not from the foot, so that the feet do not drift apart along the walk: the anchor
``hip + step_length_offset_m * forward`` (``forward``: the trunk heading projected on the face;
world +x for a level, aligned trunk) is projected onto the terrain face along its normal ``n``,
and the foot-sphere centre target is that surface point plus ``(foot_radius - penetration) n``.
That is the literal reading (``p_lift_in_world=None``). On the 50 deg groove, though, the normal
through the hip meets the wall some 0.4 m outside the hip (far wider than the stance the robot
starts in) and the hip sways sideways with every CoM shift, so the footholds would wander up and
down the walls. With ``p_lift_in_world`` given (what the planner does) only the forward
coordinate comes from the hip: the anchor is the lift-off point moved along ``forward`` until it
is ``step_length_offset_m`` ahead of the hip (measured along ``forward``), then projected onto
the lift-off face; the foot keeps its place across the slope and the stance width never drifts.

Which point of the face "under the hip" is (``hip_projection``). The paper's reading projects
along the face normal (``normal``). A static walk, though, keeps the CoM's *vertical* projection
in the support triangle, so over a face of inclination theta walked up or down the trunk stands
above its feet along gravity, not along the normal: with the hips ``h_n`` above the face
(perpendicular), the normal foot of a hip is ``h_n tan(theta)`` up the slope from the point
straight below it. Footholds taken from the normal projection are then that much too far up the
slope for the balance (0.2 m on 20 deg at h_n = 0.56 m); the CoM follows the feet, the hips follow
the CoM, and the strides grow until the trailing feet hang 0.4-0.5 m behind their hips, beyond
the hind legs' reach (slope20, docs/slope.md). ``vertical`` takes the point of the face straight
below the hip (along gravity), which is where the balance keeps the feet: the stance relative to
the hips is the flat-ground one whatever theta is. Where the normals lie across the walk (the
groove, whose walls are inclined about x) the two have the same forward coordinate, so with the
lift-off's place kept across the slope they give the same foothold.

Which surface (``plane``). The literal reading places the foot on the believed face. The planner
works in the estimated frame, though (hips and feet from leg odometry), and the odometry drifts:
on slope20 the estimate ends some 0.16 m above the believed face (along its normal) after 35
cycles, so targets on the believed face are 0.16 m below the feet as estimated, the swing foot
strikes the true slope early in its transfer, and (with the vertical projection, which grows with
the hip's height above the face by ``tan(theta)``) the strides shrink to nothing. ``lift_off``
places the target on the plane parallel to the face through the lift-off foot as estimated:
the foothold then depends only on where the hip is relative to that foot, which the drift does not
change (the face's normal still comes from the believed terrain).

Trajectory, in the plane normal to the terrain that contains the lift-off point and the target
(spanned by ``n`` and the tangential direction ``e_t`` from lift-off to target). With ``s`` the
distance along ``e_t`` and ``z`` the height along ``n`` above the target::

    lift/transfer  [0, T1], T1 = (1 - swing_touchdown_fraction) t_sw:
        z: minimum jerk from z_lift to z_top = max(step_height, z_lift) over [0, T1/2], then held;
        s: minimum jerk from 0 to L over [0, T1]     -> ends at the via point target + z_top n
    pre-touchdown  [T1, t_sw]: z: minimum jerk from z_top to 0, s = L  (straight along -n)
    searching      t > t_sw: z = -search_speed (t - t_sw)   (constant speed along -n)

Position, velocity and acceleration are continuous up to ``t_sw`` (every piece starts and ends at
rest); the searching motion starts with a velocity step to ``search_speed`` as in the paper
("constant velocity"). An early contact stops the leg: :meth:`SwingTrajectory.evaluate` with
``hold_from_s`` returns the position at that time and zero velocity/acceleration afterwards. The
searching motion ends at contact or when :func:`workspace_limit_reached` says so (out of reach,
outside the joint limits, or the foot Jacobian's lowest singular value under a threshold).
"""

from __future__ import annotations

import math

import numpy as np

from steepwalk.errors import KinematicsError
from steepwalk.planning.spline import min_jerk
from steepwalk.robot.leg_kinematics import LegKinematics
from steepwalk.robot.legs import FOOT_RADIUS_M, LEG_INDEX
from steepwalk.shaped_terrain import AxisTerrain
from steepwalk.terrain import Terrain

HIP_PROJECTIONS = ("normal", "vertical")  # how :func:`foothold` brings the hip onto the face
FOOTHOLD_PLANES = ("terrain", "lift_off")  # the surface :func:`foothold` places the foot on


class FootholdOutOfReachError(KinematicsError):
    """A foothold on a shaped terrain that the swing leg cannot reach (a groove too wide).

    Attributes:
        leg: the swing leg.
        time_s: when its swing was to start, s.
        p_target_in_base: the foot-centre target (3,), m, in the desired base frame.
    """

    def __init__(self, message: str, leg: str, time_s: float, p_target_in_base: np.ndarray):
        super().__init__(message)
        self.leg, self.time_s, self.p_target_in_base = leg, time_s, p_target_in_base


def forward_on_face(heading_in_world: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Unit vector (3,) of ``heading_in_world`` projected on the plane normal to ``normal``."""
    h = np.asarray(heading_in_world, dtype=float)
    t = h - (h @ normal) * normal
    norm = np.linalg.norm(t)
    if norm < 1e-9:
        raise ValueError(f"heading {h} is along the terrain normal {normal}: no forward direction")
    return t / norm


def foothold(
    hip_in_world: np.ndarray,
    terrain: Terrain,
    step_length_offset_m: float,
    *,
    heading_in_world: np.ndarray = (1.0, 0.0, 0.0),
    p_lift_in_world: np.ndarray | None = None,
    foot_radius_m: float = FOOT_RADIUS_M,
    penetration_m: float = 0.0,
    hip_projection: str = "normal",
    plane: str = "terrain",
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Foothold of a swing foot (see the module docstring).

    Args:
        hip_in_world: HAA joint origin (3,), m, world.
        terrain: the (believed) terrain.
        step_length_offset_m: ``stepLoff``, m, forward of the hip.
        heading_in_world: trunk forward axis (3,), world (projected on the face).
        p_lift_in_world: the foot centre at lift-off (3,), m; given, the foot keeps its place
            across the slope and only its forward coordinate comes from the hip; None: the
            literal projection of the hip's anchor along the normal.
        foot_radius_m: foot sphere radius, m.
        penetration_m: planned penetration of the foot into the terrain, m.
        hip_projection: how the hip is brought onto the face before the offset is added:
            ``normal`` (along the face normal, the paper's reading) or ``vertical`` (along
            gravity, the line the static balance is about; see the module docstring).
        plane: the surface the foothold is placed on: ``terrain`` (the believed face) or
            ``lift_off`` (the plane parallel to that face through the lift-off point as
            estimated, ``radius - penetration`` below the foot centre; needs
            ``p_lift_in_world``): a foothold that depends only on the hip relative to the foot,
            whatever the estimate's drift (see the module docstring).

    Returns:
        ``(p_foot_target, p_surface, normal)``: foot-centre target, surface point and the unit
        face normal, each (3,), world.
    """
    if hip_projection not in HIP_PROJECTIONS:
        raise ValueError(f"hip_projection = {hip_projection!r}: must be one of {HIP_PROJECTIONS}")
    hip = np.asarray(hip_in_world, dtype=float)
    if p_lift_in_world is None:
        face = terrain.face_at(hip)
    else:
        lift = np.asarray(p_lift_in_world, dtype=float)
        face = terrain.face_at(lift)
    if plane not in FOOTHOLD_PLANES:
        raise ValueError(f"plane = {plane!r}: must be one of {FOOTHOLD_PLANES}")
    normal = face.normal
    offset = face.offset_m
    if plane == "lift_off":
        if p_lift_in_world is None:
            raise ValueError("plane = 'lift_off' needs p_lift_in_world")
        offset = float(normal @ lift) - (foot_radius_m - penetration_m)
    fwd = forward_on_face(heading_in_world, normal)
    if hip_projection == "vertical":
        if abs(normal[2]) < 1e-9:
            raise ValueError(f"face normal {normal} is horizontal: no vertical projection")
        # The point of the plane straight below (or above) the hip.
        hip = hip - ((normal @ hip - offset) / normal[2]) * np.array([0.0, 0.0, 1.0])
    if p_lift_in_world is None:
        anchor = hip + step_length_offset_m * fwd
    else:
        anchor = lift + ((hip - lift) @ fwd + step_length_offset_m) * fwd
    if p_lift_in_world is not None and isinstance(terrain, AxisTerrain):
        # The forward coordinate in plan view, along the heading: on a rough face the tangent
        # plane's tilt along x would otherwise lengthen or shorten the step by the hip's height
        # over the foot times that tilt (+-7 cm on 1.5 cm roughness).
        h = np.array([heading_in_world[0], heading_in_world[1], 0.0], dtype=float)
        h /= np.linalg.norm(h)
        anchor = lift + ((hip - lift) @ h + step_length_offset_m) * h
        return _across_the_axis(
            terrain, lift, anchor, foot_radius_m - penetration_m, plane == "lift_off"
        )
    surface = anchor - (normal @ anchor - offset) * normal
    return surface + (foot_radius_m - penetration_m) * normal, surface, normal.copy()


def _across_the_axis(
    terrain: AxisTerrain, lift: np.ndarray, anchor: np.ndarray, lift_m: float, keep_drift: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A foothold on a shaped terrain: the lift-off's place across its wall, on the surface.

    The lift-off's contact point is the foot of the perpendicular from the foot centre to the
    surface (two tangent-plane steps); the target has the anchor's (the lift-off moved along
    the heading in plan view until ``stepLoff`` ahead of the hip) arc length along the axis
    and the contact's distance from its wall's bottom line (``|d| - w(s)``: the stance widens
    with diverging walls and follows a turn), on the surface there (its tangent plane). With
    ``keep_drift`` (``plane = 'lift_off'``) it is moved along the normal by the lift-off
    centre's distance from the surface less ``lift_m`` (the estimate's drift), and the foot
    centre is ``lift_m`` above that. The foot keeps its place across the walls whatever the
    roughness under it.
    """
    contact = lift
    for _ in range(2):
        face = terrain.face_at(contact)
        height = float(face.normal @ lift) - face.offset_m
        contact = lift - height * face.normal
    shift_m = height - lift_m if keep_drift else 0.0
    s_l, d_l, _ = terrain.axis_coordinates(float(contact[0]), float(contact[1]))
    s_a, _, _ = terrain.axis_coordinates(float(anchor[0]), float(anchor[1]))
    across = abs(d_l) - terrain.wall_offset_at_s(s_l)
    d = math.copysign(across + terrain.wall_offset_at_s(s_a), d_l)
    x, y = terrain.point_from_axis(s_a, d)
    face = terrain.face_at(np.array([x, y, anchor[2]]))
    n = face.normal
    surface = np.array([x, y, (face.offset_m - n[0] * x - n[1] * y) / n[2]]) + shift_m * n
    return surface + lift_m * n, surface, n.copy()


class SwingTrajectory:
    """Swing trajectory from lift-off to the target, then the searching motion.

    Args:
        p_lift_in_world: foot-centre position at lift-off (3,), m.
        p_target_in_world: foot-centre target (3,), m (from :func:`foothold`).
        normal_in_world: unit terrain normal at the target (3,).
        t_swing_s: t_sw, s.
        step_height_m: stepH, m, along the normal above the target.
        touchdown_fraction: share of t_sw spent in the pre-touchdown approach.
        search_speed_m_s: speed of the searching motion along -normal, m/s.

    Attributes:
        t_apex_s: end of the lift/transfer part (T1), s; the via point is reached there.
        p_via_in_world: the via point (3,), m.
        tangent_in_world: unit tangential direction of the swing plane (3,) (zero if the target
            is straight along the normal from the lift-off).
    """

    def __init__(
        self,
        p_lift_in_world: np.ndarray,
        p_target_in_world: np.ndarray,
        normal_in_world: np.ndarray,
        t_swing_s: float,
        step_height_m: float,
        touchdown_fraction: float,
        search_speed_m_s: float,
    ) -> None:
        if not 0.0 < touchdown_fraction < 1.0:
            raise ValueError(f"touchdown_fraction = {touchdown_fraction}: must lie in (0, 1)")
        if not t_swing_s > 0.0:
            raise ValueError(f"t_swing_s = {t_swing_s}: must be > 0")
        self.p_lift_in_world = np.array(p_lift_in_world, dtype=float)
        self.p_target_in_world = np.array(p_target_in_world, dtype=float)
        n = np.asarray(normal_in_world, dtype=float)
        self.normal_in_world = n / np.linalg.norm(n)
        self.t_swing_s = float(t_swing_s)
        self.search_speed_m_s = float(search_speed_m_s)
        delta = self.p_target_in_world - self.p_lift_in_world
        z_lift = -float(delta @ self.normal_in_world)
        tangential = delta + z_lift * self.normal_in_world
        length = float(np.linalg.norm(tangential))
        self.tangent_in_world = tangential / length if length > 1e-12 else np.zeros(3)
        self.length_m = length
        self.z_top_m = max(float(step_height_m), z_lift)
        self.t_apex_s = (1.0 - touchdown_fraction) * self.t_swing_s
        self._s = min_jerk(self.t_apex_s, 0.0, length)
        self._z_lift = min_jerk(0.5 * self.t_apex_s, z_lift, self.z_top_m)
        self._z_down = min_jerk(self.t_swing_s - self.t_apex_s, self.z_top_m, 0.0)
        self.p_via_in_world = self.p_target_in_world + self.z_top_m * self.normal_in_world
        self._floats = (
            tuple(self.p_target_in_world.tolist()),
            tuple(self.tangent_in_world.tolist()),
            tuple(self.normal_in_world.tolist()),
        )

    def plane_coordinates(self, t_s: float) -> tuple[tuple[float, float, float], ...]:
        """``(s, sd, sdd)`` and ``(z, zd, zdd)`` in the swing plane at ``t_s`` (no hold)."""
        t = max(float(t_s), 0.0)
        s = self._s.evaluate(t)
        if t <= self.t_apex_s:
            z = self._z_lift.evaluate(t)
        elif t <= self.t_swing_s:
            z = self._z_down.evaluate(t - self.t_apex_s)
        else:
            z = (-self.search_speed_m_s * (t - self.t_swing_s), -self.search_speed_m_s, 0.0)
        return s, z

    def evaluate(
        self, t_s: float, hold_from_s: float | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Foot-centre position, velocity, acceleration (3,) each, world, at ``t_s`` into the swing.

        Args:
            t_s: time since lift-off, s (beyond t_sw: the searching motion).
            hold_from_s: if given and ``t_s >= hold_from_s``, the leg has stopped (contact or
                workspace limit) at ``hold_from_s``: its position then, zero velocity and
                acceleration.
        """
        p, v, a = self.evaluate_floats(t_s, hold_from_s)
        return np.array(p), np.array(v), np.array(a)

    def evaluate_floats(self, t_s: float, hold_from_s: float | None = None) -> tuple:
        """:meth:`evaluate` as three 3-tuples of Python floats (no NumPy, for per-cycle use)."""
        held = hold_from_s is not None and t_s >= hold_from_s
        (s, sd, sdd), (z, zd, zdd) = self.plane_coordinates(hold_from_s if held else t_s)
        (px, py, pz), (ex, ey, ez), (nx, ny, nz) = self._floats
        ds = s - self.length_m
        p = (px + ds * ex + z * nx, py + ds * ey + z * ny, pz + ds * ez + z * nz)
        if held:
            return p, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        v = (sd * ex + zd * nx, sd * ey + zd * ny, sd * ez + zd * nz)
        return p, v, (sdd * ex + zdd * nx, sdd * ey + zdd * ny, sdd * ez + zdd * nz)


def workspace_limit_reached(
    kinematics: LegKinematics,
    leg: str,
    p_foot_in_base: np.ndarray,
    min_singular_value: float,
) -> bool:
    """True if a foot target is out of reach, outside the joint limits, or near a singularity.

    Args:
        kinematics: the leg kinematics.
        leg: the leg's name.
        p_foot_in_base: the foot-centre target (3,), m, base frame.
        min_singular_value: threshold on the lowest singular value of the foot Jacobian, m/rad.
    """
    x, y, z = (float(c) for c in p_foot_in_base)
    return workspace_limit_reached_xyz(kinematics, LEG_INDEX[leg], x, y, z, min_singular_value)


def workspace_limit_reached_xyz(
    kinematics: LegKinematics,
    leg_index: int,
    x: float,
    y: float,
    z: float,
    min_singular_value: float,
) -> bool:
    """:func:`workspace_limit_reached` for leg ``leg_index`` and a target ``(x, y, z)`` (floats).

    Scalar per-leg IK and the closed-form lowest singular value (no arrays, no SVD).
    """
    q0, q1, q2, reachable, within = kinematics.leg_inverse(leg_index, x, y, z)
    if not (reachable and within):
        return True
    return kinematics.leg_min_singular_value(leg_index, q0, q1, q2) < min_singular_value

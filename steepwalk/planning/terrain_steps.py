"""The static walk's steps on terrains beyond the paper's planes: exploration, turns, reach.

Helpers of :class:`~steepwalk.planning.static_walk.StaticWalkPlanner`, each a pure function of
the planner's state it is given:

* :func:`exploration_offset`: active haptic exploration, footholds alternately moved down a
  wall and back, so that the touchdowns of a wall determine its inclination (``touch``);
* :func:`yaw_spline`: on a groove with an axis, each move-CoM turns the trunk to the axis;
* :func:`check_reach`: a foothold out of the leg's reach ends the walk with a reason;
* :func:`retreat_into_reach`: a foothold out of reach moved along its face toward the hip,
  on the surface, until the leg reaches it (``gait.foothold_retreat_m``);
* :func:`probe_points`: where a swing touches before its foothold (``gait.probe_touches``).
"""

from __future__ import annotations

import math

import numpy as np

from steepwalk.planning.config import GaitConfig
from steepwalk.planning.motion_reference import MotionReference
from steepwalk.planning.spline import QuinticSpline, min_jerk
from steepwalk.planning.swing import (
    FootholdOutOfReachError,
    forward_on_face,
    workspace_limit_reached_xyz,
)
from steepwalk.robot.leg_kinematics import LegKinematics
from steepwalk.robot.legs import LEG_INDEX
from steepwalk.shaped_terrain import AxisTerrain
from steepwalk.terrain import Terrain


def exploration_offset(
    explore_across_m: float,
    explored: list[bool],
    i: int,
    normal: np.ndarray,
    heading: np.ndarray,
    to_hip: np.ndarray,
) -> np.ndarray:
    """Active haptic exploration: leg ``i``'s foothold moved down the face, or back (3,), m.

    Every other step of each leg goes ``explore_across_m`` across the walking direction
    down the face (on a level face: toward the hip, ``to_hip`` from the foothold), the
    next one back, so that the touchdowns of a wall are not collinear and a plane fit
    through them determines the wall's inclination
    (:mod:`steepwalk.estimation.touch_terrain`). Down, not up: 5 cm up the
    50 deg walls from 0.45 m the legs leave their workspace (IK fails in a move-CoM or
    load phase of the first cycle, open loop; 8 cm down fails too, 5 cm down does not).
    ``explored[i]`` (each leg's last foothold went down) is toggled.
    """
    across = down_the_face(normal, heading, to_hip)
    inward = not explored[i]
    explored[i] = inward
    return (explore_across_m if inward else -explore_across_m) * across


def down_the_face(normal: np.ndarray, heading: np.ndarray, to_hip: np.ndarray) -> np.ndarray:
    """The unit direction on a face across the walking direction, downhill (3,), world.

    On a level face (no downhill) the direction toward the hip (``to_hip``, from the
    foothold).
    """
    across = np.cross(normal, forward_on_face(heading, normal))
    if across[2] > 1e-9 or (across[2] > -1e-9 and across @ to_hip < 0.0):
        across = -across  # down the face; on a level one, toward the hip
    return across


def yaw_spline(
    terrain: Terrain,
    gait: GaitConfig,
    R_des: np.ndarray,
    com_goal: np.ndarray,
    p_feet_in_world: np.ndarray | None = None,
) -> QuinticSpline | None:
    """The trunk's yaw from now (``R_des``) to the axis heading at the CoM's goal, or None.

    On a terrain with an axis (:class:`~steepwalk.shaped_terrain.AxisTerrain`) the heading
    follows the axis: each move-CoM turns the trunk, by a minimum-jerk spline over
    ``t_mcom``, to the axis heading at its CoM goal. With ``gait.heading_from_footholds`` the
    heading is the groove's as the feet found it instead: the direction from the midpoint of
    the hind feet to that of the front feet (``p_feet_in_world``, (4, 3), the stance points;
    each pair has a foot on either wall, so its midpoint is on the axis, and on an arc the chord
    between two of its points has the tangent's direction at its middle, near the CoM). None on
    a straight axis, on the paper's terrains, or when the heading is already there.
    """
    if gait.heading_from_footholds and p_feet_in_world is not None:
        p = np.asarray(p_feet_in_world)
        front = 0.5 * (p[LEG_INDEX["LF"]] + p[LEG_INDEX["RF"]])
        hind = 0.5 * (p[LEG_INDEX["LH"]] + p[LEG_INDEX["RH"]])
        goal = float(np.arctan2(front[1] - hind[1], front[0] - hind[0]))
    elif isinstance(terrain, AxisTerrain):
        goal = terrain.axis_coordinates(float(com_goal[0]), float(com_goal[1]))[2]
    else:
        return None
    x = R_des[:, 0]
    now = float(np.arctan2(x[1], x[0]))
    if goal == now:
        return None
    return min_jerk(gait.t_move_com_s, now, goal)


def check_reach(
    terrain: AxisTerrain,
    kin: LegKinematics,
    ref: MotionReference,
    gait: GaitConfig,
    t_s: float,
    leg: str,
    i: int,
    target: np.ndarray,
) -> None:
    """Raise :class:`FootholdOutOfReachError` if the swing leg cannot reach ``target``.

    On a shaped terrain the footholds follow the walls (diverging walls widen the stance),
    so the walk ends cleanly (outcome ``error``, this message as the reason) when the
    groove is wider than the legs span: the target (3,) m, world, is checked from the
    desired base of the swing (``ref``: the CoM holds still while a foot is in the air) with
    the search's own workspace test.
    """
    p = _in_base(ref, target)
    if _out_of_reach(kin, i, p, gait):
        s = terrain.axis_coordinates(float(target[0]), float(target[1]))[0]
        raise FootholdOutOfReachError(
            f"t={t_s:.2f}s: the {leg} foothold at {s:.2f} m along the axis is beyond the "
            f"leg's reach (base frame {np.round(p, 3).tolist()} m): the groove is wider "
            "than the legs span there, or its surface lower than they reach",
            leg,
            t_s,
            p,
        )


def retreat_into_reach(
    terrain: Terrain,
    kin: LegKinematics,
    ref: MotionReference,
    gait: GaitConfig,
    i: int,
    target: np.ndarray,
    normal: np.ndarray,
    heading: np.ndarray,
    to_hip: np.ndarray,
    lift_m: float,
) -> tuple[np.ndarray, np.ndarray, float] | None:
    """A foothold out of the swing leg's reach moved along its face toward the hip, into reach.

    On a rough wall a foothold in a dip, or on diverging walls one far out, is farther than
    the leg reaches from the desired base of the swing (:func:`check_reach`'s test). The
    foothold is moved across the walking direction along the face, to the side of the hip
    (``to_hip``, from the foothold: on the groove's walls, with the feet 0.45 m out and below
    the hips, up the wall), in steps of :data:`RETREAT_STEP_M`, each candidate put back on the
    surface (its foot centre ``lift_m`` above the plane under it along that plane's normal, two
    tangent-plane steps),
    up to ``gait.foothold_retreat_m``; the first candidate in reach is taken
    :data:`RETREAT_MARGIN_STEPS` steps further (within the budget), because the base moves on
    after the swing. Returns ``(target (3,), normal (3,), moved m)``, or None if no candidate
    is in reach, the foothold already is, or ``gait.foothold_retreat_m`` is 0.
    """
    if gait.foothold_retreat_m <= 0.0 or not _out_of_reach(kin, i, _in_base(ref, target), gait):
        return None
    across = np.cross(normal, forward_on_face(heading, normal))
    if across @ to_hip < 0.0:
        across = -across
    n_steps = int(gait.foothold_retreat_m / RETREAT_STEP_M + 1e-9)
    found = None
    for k in range(1, n_steps + 1):
        c, normal_c = _onto_surface(terrain, target + (k * RETREAT_STEP_M) * across, lift_m)
        if found is None and not _out_of_reach(kin, i, _in_base(ref, c), gait):
            found = k
        if found is not None and (k == found + RETREAT_MARGIN_STEPS or k == n_steps):
            return c, normal_c, k * RETREAT_STEP_M
    return None


def probe_points(
    terrain: Terrain,
    target: np.ndarray,
    normal: np.ndarray,
    heading: np.ndarray,
    gait: GaitConfig,
    lift_m: float,
) -> list[tuple[np.ndarray, np.ndarray]]:
    """The probe points of a swing (active haptic exploration), each ``(foot centre, normal)``.

    ``gait.probe_touches`` points at ``gait.probe_radius_m`` from the foothold ``target``
    (a foot centre (3,), world, on the face of unit ``normal``): the first up the face and
    behind (120 deg from the walking direction), the second straight behind, so that with the
    foothold they form an equilateral triangle on the surface of side ``probe_radius_m``:
    three touches that determine the local plane (the conditioning of a fit through them is 1
    on a plane). None is down the face: from feet 0.45 m out on the 50 deg walls a point 3.5
    cm down is beyond HyQ's hind legs (open loop, the IK fails). Each is put on the believed
    surface as :func:`retreat_into_reach` puts its candidates (``lift_m`` above the plane
    under it). The swing goes lift-off, up-behind, behind, foothold.
    """
    fwd = forward_on_face(heading, normal)
    up = -down_the_face(normal, heading, np.zeros(3))
    r = gait.probe_radius_m
    offsets = (r * (-0.5 * fwd + 0.5 * math.sqrt(3.0) * up), -r * fwd)
    points = []
    for d in offsets[: gait.probe_touches]:
        points.append(_onto_surface(terrain, target + d, lift_m))
    return points


RETREAT_STEP_M = 0.01
"""The step of :func:`retreat_into_reach`'s search along the face, m."""

RETREAT_MARGIN_STEPS = 2
"""Steps :func:`retreat_into_reach` goes past the first candidate in reach."""


def _onto_surface(
    terrain: Terrain, p_in_world: np.ndarray, lift_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """A foot centre ``lift_m`` above the surface under ``p`` (3,), and the normal there.

    Two tangent-plane steps (the plane under the point, then under the projected point: on a
    curved surface the second moves it by the first's error squared).
    """
    c = np.asarray(p_in_world, dtype=float)
    for _ in range(2):
        face = terrain.face_at(c)
        c = c - (float(face.normal @ c) - face.offset_m - lift_m) * face.normal
    return c, face.normal.copy()


def _in_base(ref: MotionReference, target: np.ndarray) -> np.ndarray:
    """A world point (3,) in the desired base frame of ``ref``, m."""
    return ref.R_base_to_world_des.T @ (np.asarray(target) - ref.p_base_in_world)


def _out_of_reach(kin: LegKinematics, i: int, p_in_base: np.ndarray, gait: GaitConfig) -> bool:
    x, y, z = (float(c) for c in p_in_base)
    return workspace_limit_reached_xyz(kin, i, x, y, z, gait.min_singular_value)


__all__ = [
    "RETREAT_MARGIN_STEPS",
    "RETREAT_STEP_M",
    "check_reach",
    "down_the_face",
    "exploration_offset",
    "probe_points",
    "retreat_into_reach",
    "yaw_spline",
]

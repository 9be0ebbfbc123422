"""The static-walk planner (paper section 3): references for the whole-body controller.

Every control cycle :meth:`StaticWalkPlanner.update` turns the time, the estimated state and the
detected contacts into a :class:`MotionReference`: desired CoM (position, velocity,
acceleration), trunk attitude, the planner's stance intent, the upper bounds ``f_max`` of the
normal forces, desired foot positions/velocities and the joint references of eq. (12), and the
contact normals of the believed terrain. Phases follow :mod:`steepwalk.planning.gait` (Fig. 4).

Decisions where the paper leaves room (each is a docstring claim the tests check):

* Move-CoM (sec. 3.1): a minimum-jerk quintic over ``t_mcom`` from the *previous desired* CoM
  (so the reference is continuous; the paper writes it ``x^d_com(0)``) to the target of Fig. 5
  (:func:`steepwalk.planning.support.com_target`) in the support triangle of the three feet that
  stay, with height ``height_m`` above the mean plane of the four planned footholds at the
  target (:meth:`~steepwalk.terrain.TerrainGeometry.footing_height_at`: through their centroid,
  normal to their mean contact normal; all four are down in move-CoM, using the three support
  feet would make the trunk bob on uneven footholds). On flat ground and on the groove it is the
  feet's mean height; on a slope it keeps the CoM's height above the surface constant while the
  target moves up and down the slope relative to the feet's centroid (+-3 cm on 20 deg with the
  mean height instead).
  The trunk is kept level (or at ``GaitConfig.trunk_pitch_deg``) at the heading it had at
  :meth:`reset` (``omega_des = 0``); on a terrain with an axis
  (:class:`~steepwalk.shaped_terrain.AxisTerrain`: a turning groove) each move-CoM also turns
  it, by a minimum-jerk spline of the yaw over ``t_mcom`` (``omega_des`` its rate about z), to
  the axis heading at the CoM goal (at 1 kHz references: below, the yaw holds between
  evaluations).
* Stance-leg references (sec. 3.1, eq. 13): each stance foot is fixed in world at its touchdown
  point; the exact integral of eq. (13) is ``p_foot_in_base = R_des^T (p_foot - p_base_des)``
  and its velocity ``R_des^T (-v_base_des - omega_des x (p_foot - p_base_des))``; joint angles and
  rates follow by the analytic IK and the foot Jacobian. ``p_base_des = com_des - R_des c_b`` with
  ``c_b`` the CoM in the base frame (``com_in_base``, evaluated at the previous joint references,
  a one-cycle lag), ``v_base_des = com_vel - R_des (dc_b/dq) qd_des`` (one fixed-point
  correction: the legs' motion moves the CoM in the base).
* Unload / load (sec. 3.2): the swing leg's ``f_max`` is a minimum-jerk spline from
  ``f_max_nominal_n`` to 0 over ``t_load`` and back. The leg counts as stance (intent) until the
  swing starts and again from the touchdown.
* Swing (sec. 3.3): foothold and trajectory from :mod:`steepwalk.planning.swing`, computed at the
  start of the swing from the estimated base pose (hip in world, heading; the hip brought onto
  the face along ``GaitConfig.foothold_hip_projection``); lift-off from the
  foot's stance reference. The touchdown point kept for stance is the *estimated* foot position at
  the touchdown (where the foot really is). A searching foot that reaches the workspace limit
  (IK, joint limits or ``min_singular_value``) is held at its last valid reference.
* Height correction (sec. 3.4, eq. 14): the paper shifts the new stance foot's reference along z
  relative to the base so that the CoM is ``h_d`` above it. Here stance feet are fixed in world and
  the base follows the planned CoM, so the same correction is the CoM height target: during load
  the desired CoM height is splined (minimum jerk over ``t_load``) to ``h_d`` above the mean plane
  of the four feet at the CoM, touchdown point included; the legs' references then have the
  corrected lengths. Its size, the Delta of eq. (14), is reported in ``height_correction_m``.
* Reference rate (``GaitConfig.reference_rate_hz``, default 1000 Hz: every cycle). The splines
  of seconds that the controller's wrench and force bounds follow (CoM, ``f_max``) are
  evaluated every cycle; below 1 kHz the dear part (the CoM in the base, IK, foot Jacobians,
  joint rates, contact normals) only every ``1 / reference_rate_hz``, and the cycles between
  hold it to first order (``q = q_k + qd_k (t - t_k)``, the feet likewise, the base with the
  CoM). A phase change, a CoM shift or a reset always evaluates everything; the searching
  foot's workspace check runs at the evaluations only (a touchdown, detected every cycle by
  the state machine, is a phase change).

The per-leg numerics (feet in the desired base frame, IK, Jacobians, damped joint rates) are
the compiled kernels of :mod:`steepwalk.planning.leg_references`, which compile the scalar
functions of :mod:`steepwalk.robot.leg_kinematics` themselves (bit-identical to them), behind
its :class:`~steepwalk.planning.leg_references.LegReferences`. With the model's compiled CoM
(:class:`~steepwalk.robot.leg_chain.ChainCom`, what the closed loop passes) the CoM's drift in
the base, eq. (13)'s base-velocity correction, is in the same compiled call.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from steepwalk.planning.config import GaitConfig
from steepwalk.planning.gait import Event, GaitStateMachine, State
from steepwalk.planning.leg_references import LegReferences
from steepwalk.planning.motion_reference import FLOAT_FIELDS, MotionReference, bind_buffers
from steepwalk.planning.phase_plan import PhasePlan, _HeldReferences
from steepwalk.planning.spline import min_jerk
from steepwalk.planning.support import com_target, project_xy, support_triangle
from steepwalk.planning.swing import (
    SwingTrajectory,
    foothold,
    workspace_limit_reached_xyz,
)
from steepwalk.planning.terrain_steps import (
    check_reach,
    exploration_offset,
    probe_points,
    retreat_into_reach,
    yaw_spline,
)
from steepwalk.robot.leg_kinematics import LegKinematics, pitch_rotation
from steepwalk.robot.legs import FOOT_RADIUS_M, LEG_INDEX, LEGS
from steepwalk.shaped_terrain import AxisTerrain
from steepwalk.terrain import TerrainGeometry

N_LEGS = len(LEGS)


def _level(R: np.ndarray) -> np.ndarray:
    """The rotation about world z with the heading (projected x axis) of ``R``."""
    x = np.asarray(R, dtype=float)[:, 0]
    yaw = np.arctan2(x[1], x[0])
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class StaticWalkPlanner:
    """Quasi-static walk of section 3 (see the module docstring for the decisions).

    Args:
        gait: the walk's parameters (Table 1).
        terrain: the terrain the controller believes in (normals, footholds).
        kinematics: the analytic leg kinematics.
        com_in_base: CoM in the base frame, m: a (3,) constant or a callable ``q_joints -> (3,)``.
        f_max_nominal_n: nominal upper bound of each normal force, N (the paper: 10 m g).
        foot_radius_m: foot sphere radius, m.
        penetration_m: planned penetration of a foot into the terrain at its foothold, m.
        keep_stance_width: keep each foot's place across the slope, taking only the forward
            coordinate of the foothold from the hip (see :mod:`steepwalk.planning.swing`);
            False: the literal projection of the hip along the normal.
        com_with_jacobian: optional companion of a callable ``com_in_base``: ``q_joints ->
            (CoM (3,), dCoM/dq_joints (3, 12))`` in the base frame, e.g. Pinocchio's
            ``jacobianCenterOfMass`` (columns 6:). Given (or found as the attribute
            ``com_in_base.with_jacobian``), the planner calls it once per cycle instead of
            ``com_in_base`` twice, and the CoM drift uses the exact Jacobian rather than a
            finite difference.
        normals_terrain: where the contact normals of the reference come from, face by face of
            ``terrain`` (same kind, so the same faces), e.g. ``terrain`` tilted by an error;
            None: ``terrain``'s own normals.
        fill: how each cycle's references are evaluated from :attr:`plan` into :attr:`ref`,
            ``fill(planner, t_s)``; default the scalar per-leg evaluation the controller runs.
            The tests inject a plain NumPy reference here.
        explore_across_m: active haptic exploration for a terrain learnt by touch: every other
            foothold of each leg is moved this far across the walking direction down the face
            (on level ground toward the trunk), the next one back
            (:func:`~steepwalk.planning.terrain_steps.exploration_offset`), m; 0 (default)
            places every foothold where
            :func:`~steepwalk.planning.swing.foothold` puts it.

    Attributes:
        plan: the current phase's :class:`PhasePlan`.
        ref: the :class:`MotionReference`, updated in place every cycle.
        machine: the gait's state machine.
        com_in_base: the CoM in the base frame, ``q_joints -> (3,)``, m.
        com_varies: ``com_in_base`` depends on the joint angles.
        reanchors: the stance feet re-planned where they stood (``gait.stance_reanchor_m``),
            as ``(time s, leg index, distance from the plan m)``.
        retreats: the footholds moved along their face toward the hip into the leg's reach
            (``gait.foothold_retreat_m``), as ``(time s, leg index, distance moved m)``.
    """

    def __init__(
        self,
        gait: GaitConfig,
        terrain: TerrainGeometry,
        kinematics: LegKinematics,
        com_in_base: np.ndarray | Callable[[np.ndarray], np.ndarray] = (0.0, 0.0, 0.0),
        f_max_nominal_n: float = 8500.0,
        foot_radius_m: float = FOOT_RADIUS_M,
        penetration_m: float = 0.0,
        keep_stance_width: bool = True,
        com_with_jacobian: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]] | None = None,
        normals_terrain: TerrainGeometry | None = None,
        fill: Callable[[StaticWalkPlanner, float], None] | None = None,
        explore_across_m: float = 0.0,
    ) -> None:
        if not f_max_nominal_n > 0.0:
            raise ValueError(f"f_max_nominal_n = {f_max_nominal_n}: must be > 0")
        if normals_terrain is not None and normals_terrain.kind != terrain.kind:
            raise ValueError(
                f"normals_terrain is a {normals_terrain.kind!r} terrain, the planner's a "
                f"{terrain.kind!r}: the normals are taken face by face, so the kinds must match"
            )
        self.gait = gait
        self.terrain = terrain
        self.kin = kinematics
        default = type(terrain)
        self._normals_from = normals_terrain
        self._normals_f = (
            tuple(tuple(f.normal.tolist()) for f in (normals_terrain or terrain).faces)
            if normals_terrain is not None
            or (
                default.normal_at is TerrainGeometry.normal_at
                and default.face_index is TerrainGeometry.face_index
            )
            else None
        )  # the faces' normals (the terrain is piecewise planar), None: ask normal_at
        self.f_max_nominal_n = float(f_max_nominal_n)
        self.foot_radius_m = float(foot_radius_m)
        self.penetration_m = float(penetration_m)
        self.keep_stance_width = keep_stance_width
        self.machine = GaitStateMachine(gait)
        self.ref = MotionReference()
        self._fbuf, self._bbuf = bind_buffers(self.ref)
        self.plan = PhasePlan()
        self._R_f = tuple(self.plan.R_des.reshape(-1).tolist())  # R_des as 9 floats
        self._omega_f = [0.0, 0.0, 0.0]  # omega_des, rad/s, world (a turn's yaw rate)
        r = self.ref
        self.legs = LegReferences(kinematics, com_in_base, com_with_jacobian)
        self.legs.bind(r.p_feet_des_in_base.reshape(-1), r.q_joints_des, r.qd_joints_des, r.ik_ok)
        self.com_in_base, self.com_varies = self.legs.com_in_base, self.legs.com_varies
        # The buffer's slices the fill writes (the legs write the ones between).
        offsets = np.cumsum([0] + [getattr(r, n).size for n in FLOAT_FIELDS])
        self._n_head = int(offsets[FLOAT_FIELDS.index("p_feet_des_in_base")])
        self._normals_from_k = int(offsets[FLOAT_FIELDS.index("normals_in_world")])
        # Below the 1 kHz control rate the expensive references are held between evaluations.
        self._held = None if gait.reference_rate_hz >= 1000.0 else _HeldReferences(
            1.0 / gait.reference_rate_hz)  # fmt: skip
        self._fill = fill if fill is not None else StaticWalkPlanner._scalar_fill
        self._initialised = False
        self._blend = None
        self._blend_leg = 0
        self._blend_offset = np.zeros(3)
        self._blend_start = 0.0
        self.explore_across_m = float(explore_across_m)
        self._explored = [False] * N_LEGS  # each leg's last foothold was moved down the face
        self.reanchors: list[tuple[float, int, float]] = []  # (time s, leg, distance m)
        self.retreats: list[tuple[float, int, float]] = []  # (time s, leg, distance m)

    # -- set-up ---------------------------------------------------------------------------------
    def normal_at(self, p_in_world: np.ndarray) -> np.ndarray:
        """The contact normal at a point of the terrain (from ``normals_terrain`` if given)."""
        if self._normals_from is None:
            return self.terrain.normal_at(p_in_world)
        return self._normals_from.faces[self.terrain.face_index(p_in_world)].normal

    def reset(
        self,
        t_s: float,
        p_base_in_world: np.ndarray,
        R_base_to_world: np.ndarray,
        com_in_world: np.ndarray,
        p_feet_in_world: np.ndarray,
    ) -> MotionReference:
        """Start planning from a four-foot stance (state STAND); returns the first reference."""
        self.machine = GaitStateMachine(self.gait)
        self.machine.phase_start_s = t_s
        self.plan.phase_start_s = t_s
        self.plan.R_des = _level(R_base_to_world) @ pitch_rotation(
            np.deg2rad(self.gait.trunk_pitch_deg)
        )
        self._R_f = tuple(self.plan.R_des.reshape(-1).tolist())
        self.legs.scratch.R[:] = self._R_f
        self.plan.feet_stance_in_world[:] = p_feet_in_world
        r = self.ref
        r.com_in_world[:] = com_in_world
        r.com_vel_in_world[:] = 0.0
        r.com_acc_in_world[:] = 0.0
        r.f_max_n[:] = self.f_max_nominal_n
        r.stance[:] = True
        r.p_feet_des_in_world[:] = p_feet_in_world
        # Joint references consistent with the estimated pose to start with.
        r.q_joints_des[:] = self.kin.inverse(
            (np.asarray(p_feet_in_world) - p_base_in_world) @ np.asarray(R_base_to_world)
        ).q_joints_rad
        self.plan.com_spline = self.plan.f_spline = self.plan.swing = None
        self.plan.yaw_spline = None
        self._omega_f = [0.0, 0.0, 0.0]
        self._blend = None
        self._initialised = True
        self._fill(self, t_s)
        self._keep_evaluation(t_s)
        return r

    def start(self, t_s: float) -> None:
        """Begin the walk (START event)."""
        self._require_init()
        self.machine.start(t_s)
        self._enter(t_s, None, None)

    def shift_com(self, t_s: float, goal_in_world: np.ndarray, duration_s: float) -> None:
        """Move the desired CoM to ``goal_in_world`` over ``duration_s`` while all feet stay.

        A posture shift in the STAND state (no step): a minimum-jerk spline from the current
        desired CoM, as in move-CoM. Used by the ``shift`` task to visit each support triangle.

        Raises:
            RuntimeError: outside the STAND state (during a walk the gait owns the CoM).
        """
        self._require_init()
        if self.machine.state is not State.STAND:
            raise RuntimeError(f"shift_com needs the STAND state, not {self.machine.state}")
        if duration_s <= 0:
            raise ValueError(f"duration_s={duration_s}: must be > 0 s")
        self.plan.com_spline = min_jerk(duration_s, self.ref.com_in_world.copy(), goal_in_world)
        self.plan.phase_start_s = t_s

    def stop(self, t_s: float) -> None:
        """Stop the walk at the next four-foot stance."""
        self.machine.request_stop(t_s)

    def _require_init(self) -> None:
        if not self._initialised:
            raise RuntimeError("call StaticWalkPlanner.reset(...) before start/update")

    # -- the cycle ------------------------------------------------------------------------------
    def update(
        self,
        t_s: float,
        p_base_in_world: np.ndarray,
        R_base_to_world: np.ndarray,
        com_in_world: np.ndarray,
        p_feet_in_world: np.ndarray,
        contact: np.ndarray,
    ) -> MotionReference:
        """One planning cycle; returns the (in-place updated) reference.

        Args:
            t_s: time, s.
            p_base_in_world: estimated base position (3,), m.
            R_base_to_world: estimated base orientation (3, 3).
            com_in_world: estimated CoM (3,), m.
            p_feet_in_world: estimated foot centres (4, 3), m.
            contact: (4,) bool contact flags detected by estimation.
        """
        self._require_init()
        m = self.machine
        before = m.state
        swing_i = LEG_INDEX[m.swing_leg]
        changed = m.update(
            t_s,
            swing_foot_contact=bool(contact[swing_i]),
            workspace_limit=self.plan.workspace_hit,
        )
        if changed:
            est = (np.asarray(p_base_in_world), np.asarray(R_base_to_world))
            self._leave(t_s, before, swing_i, p_feet_in_world, est)
            self._enter(t_s, est, p_feet_in_world)
        if self._hold_due(t_s):
            self._hold_fill(t_s)
        else:
            self._fill(self, t_s)
            self._keep_evaluation(t_s)
        self._apply_blend(t_s)
        return self.ref

    # -- phase changes --------------------------------------------------------------------------
    def _leave(self, t_s: float, state: State, swing_i: int, p_feet_in_world, est) -> None:
        if state in (State.SWING, State.SEARCH) and self.machine.state is State.LOAD:
            # Touchdown (or stop at the workspace limit): keep the foot where it is.
            self.plan.feet_stance_in_world[swing_i] = p_feet_in_world[swing_i]
            self.plan.hold_from_s = t_s - self.plan.swing_start_s
            # Bumpless transfer: the stance reference of the landed foot is placed from the
            # *desired* trunk pose, so its joint reference differs from the measured angles by
            # the trunk's tracking error (1-2 cm, several degrees at the knee), which a stiff
            # stance PD turns into a kick. Start from the measured angles and blend the
            # difference out over the load phase.
            p_base, R = est
            r = self.ref
            q_meas = self.kin.leg_inverse(swing_i, *(R.T @ (p_feet_in_world[swing_i] - p_base)))
            q_ref = self.kin.leg_inverse(
                swing_i,
                *(r.R_base_to_world_des.T @ (p_feet_in_world[swing_i] - r.p_base_in_world)),
            )
            self._blend_leg = swing_i
            self._blend_offset = np.asarray(q_meas[:3], dtype=float) - np.asarray(
                q_ref[:3], dtype=float
            )
            self._blend = min_jerk(self.gait.t_load_s, 1.0, 0.0)
            self._blend_start = t_s

    def _apply_blend(self, t_s: float) -> None:
        """Add the decaying touchdown offset to the landed leg's joint references."""
        if self._blend is None:
            return
        w, wd, _ = self._blend.evaluate(t_s - self._blend_start)
        sl = slice(3 * self._blend_leg, 3 * self._blend_leg + 3)
        self.ref.q_joints_des[sl] += w * self._blend_offset
        self.ref.qd_joints_des[sl] += wd * self._blend_offset
        if t_s - self._blend_start >= self.gait.t_load_s:
            self._blend = None

    def _enter(self, t_s: float, est, p_feet_in_world) -> None:
        g, r, m, plan = self.gait, self.ref, self.machine, self.plan
        s = m.state
        leg = m.swing_leg
        i = LEG_INDEX[leg]
        if s is State.MOVE_COM:
            if g.stance_reanchor_m > 0.0 and p_feet_in_world is not None:
                self._reanchor(t_s, p_feet_in_world)
            tri = support_triangle(plan.feet_stance_in_world, leg)
            target = com_target(project_xy(tri), g.stability_margin_m)
            x, y = target.point_xy
            z = self.terrain.footing_height_at(plan.feet_stance_in_world, x, y) + g.height_m
            goal = np.array([x, y, z])
            plan.com_spline = min_jerk(g.t_move_com_s, r.com_in_world.copy(), goal)
            plan.yaw_spline = yaw_spline(
                self.terrain, self.gait, self.plan.R_des, goal, plan.feet_stance_in_world
            )
            r.com_target = target
            plan.f_spline = None
            plan.workspace_hit = False
            plan.hold_from_s = None
        elif s is State.UNLOAD:
            if plan.yaw_spline is not None:  # the turn of this move-CoM, to its end
                self._set_yaw(plan.yaw_spline.evaluate_floats(g.t_move_com_s)[0][0], 0.0)
                plan.yaw_spline = None
            plan.com_spline = None
            plan.f_spline = min_jerk(g.t_load_s, r.f_max_n[i], 0.0)
        elif s is State.SWING:
            plan.f_spline = None
            if m.history[-1].event is Event.PROBE_TOUCH:  # a probe touched: on to the next
                target, normal = plan.probe_targets.pop(0)
                plan.swing = SwingTrajectory(
                    np.array(p_feet_in_world[i], dtype=float),
                    target,
                    normal,
                    g.t_probe_s,
                    g.probe_height_m,
                    g.swing_touchdown_fraction,
                    g.search_speed_m_s,
                )
            else:
                plan.swing = self._new_swing(t_s, est, leg, i)
            plan.swing_start_s = t_s
            plan.hold_from_s = None
            plan.workspace_hit = False
        elif s is State.LOAD:
            plan.swing = None
            plan.f_spline = min_jerk(g.t_load_s, 0.0, self.f_max_nominal_n)
            x, y, z_now = r.com_in_world
            z_goal = self.terrain.footing_height_at(plan.feet_stance_in_world, x, y) + g.height_m
            r.height_correction_m = float(z_goal - z_now)
            goal = r.com_in_world.copy()
            goal[2] = z_goal
            plan.com_spline = min_jerk(g.t_load_s, r.com_in_world.copy(), goal)
        elif s is State.DONE:
            plan.com_spline = plan.f_spline = plan.swing = None
        plan.phase_start_s = t_s

    def _new_swing(self, t_s: float, est, leg: str, i: int) -> SwingTrajectory:
        """The swing of leg ``i`` from its stance point to its foothold (or first probe point).

        The foothold of :func:`~steepwalk.planning.swing.foothold` from the estimated (or
        desired) trunk, moved by the exploration, into reach on a shaped terrain; with
        ``gait.probe_touches`` the swing goes to the first probe point and
        ``plan.probe_targets`` holds the rest, the foothold last.
        """
        g, plan = self.gait, self.plan
        lift_m = self.foot_radius_m - self.penetration_m
        p_base, R = est if est is not None else (self.ref.p_base_in_world, plan.R_des)
        hip = p_base + R @ self.kin.hip_in_base[i]
        target, _, normal = foothold(
            hip,
            self.terrain,
            g.step_length_offset_m,
            heading_in_world=R[:, 0],
            p_lift_in_world=plan.feet_stance_in_world[i] if self.keep_stance_width else None,
            foot_radius_m=self.foot_radius_m,
            penetration_m=self.penetration_m,
            hip_projection=g.foothold_hip_projection,
            plane=g.foothold_plane if self.keep_stance_width else "terrain",
        )
        if self.explore_across_m > 0.0:
            target = target + exploration_offset(
                self.explore_across_m, self._explored, i, normal, R[:, 0], hip - target
            )
        if isinstance(self.terrain, AxisTerrain):
            moved = retreat_into_reach(
                self.terrain, self.kin, self.ref, g, i, target, normal, R[:, 0],
                hip - target, lift_m,
            )  # fmt: skip
            if moved is not None:
                target, normal = moved[0], moved[1]
                self.retreats.append((float(t_s), int(i), moved[2]))
            check_reach(self.terrain, self.kin, self.ref, g, t_s, leg, i, target)
        first = target
        if g.probe_touches > 0:
            probes = probe_points(self.terrain, target, normal, R[:, 0], g, lift_m)
            plan.probe_targets = probes[1:] + [(target, normal)]
            first, normal = probes[0]
        return SwingTrajectory(
            plan.feet_stance_in_world[i],
            first,
            normal,
            g.t_swing_s,
            g.step_height_m,
            g.swing_touchdown_fraction,
            g.search_speed_m_s,
        )

    def _reanchor(self, t_s: float, p_feet_in_world: np.ndarray) -> None:
        """Re-plan each foot farther than ``gait.stance_reanchor_m`` from its plan where it is."""
        held = self.plan.feet_stance_in_world
        moved = np.linalg.norm(np.asarray(p_feet_in_world) - held, axis=1)
        for i in np.flatnonzero(moved > self.gait.stance_reanchor_m):
            held[i] = p_feet_in_world[i]
            self.reanchors.append((float(t_s), int(i), float(moved[i])))

    def _set_yaw(self, yaw_rad: float, yaw_rate_rad_s: float) -> None:
        """Desired trunk attitude: ``yaw_rad`` about z, the gait's pitch; its yaw rate."""
        c, s = np.cos(yaw_rad), np.sin(yaw_rad)
        Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        self.plan.R_des = Rz @ pitch_rotation(np.deg2rad(self.gait.trunk_pitch_deg))
        self._R_f = tuple(self.plan.R_des.reshape(-1).tolist())
        self.legs.scratch.R[:] = self._R_f
        self._omega_f = [0.0, 0.0, float(yaw_rate_rad_s)]

    # -- references -----------------------------------------------------------------------------
    def _scalar_fill(self, t_s: float) -> None:
        """The per-cycle references: Python floats, compiled legs, one NumPy write of the outputs.

        The same numbers, to rounding, as the plain NumPy evaluation of the tests
        (``tests/planning/reference_fill.py``). The reference's float arrays are views into one
        buffer (:func:`~steepwalk.planning.motion_reference.bind_buffers`): the compiled legs
        write the feet in the base, joint angles and rates and IK flags into it, the rest is
        written in two slices. ``com_in_base`` is called once per cycle with a
        ``com_with_jacobian`` companion, twice without (its value at the previous joint
        references is cached from the last cycle), not at all when it is a
        :class:`~steepwalk.robot.leg_chain.ChainCom` (compiled into the legs' call).
        """
        r, m, plan = self.ref, self.machine, self.plan
        s = m.state
        r.t_s = t_s
        r.state = s
        leg = m.swing_leg
        r.swing_leg = None if s is State.STAND or s is State.DONE else leg
        i = LEG_INDEX[leg]
        tau = t_s - plan.phase_start_s
        r.search_stopped = plan.workspace_hit
        airborne = s is State.SWING or s is State.SEARCH
        com, com_v, com_a, f_max, stance = self._spline_references(tau, airborne, i)
        if plan.yaw_spline is not None:
            (yaw,), (yaw_rate,), _ = plan.yaw_spline.evaluate_floats(tau)
            self._set_yaw(yaw, yaw_rate)
        R_f = self._R_f
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = R_f
        cb0, cb1, cb2 = self.legs.com_b(r.q_joints_des)
        base = [
            com[0] - (r00 * cb0 + r01 * cb1 + r02 * cb2),
            com[1] - (r10 * cb0 + r11 * cb1 + r12 * cb2),
            com[2] - (r20 * cb0 + r21 * cb1 + r22 * cb2),
        ]
        feet = plan.feet_stance_in_world.tolist()
        v_sw = None
        if airborne and plan.swing is not None:
            feet[i], v_sw = self._swing_reference(t_s, s is State.SEARCH, i, base)
        # Writes the feet in the base, q, qd and the IK flags into the reference's buffer.
        self.legs.solve(plan.feet_stance_in_world, feet[i], base, v_sw, i, com_v)
        v_feet = [0.0] * 12
        if v_sw is not None:
            v_feet[3 * i : 3 * i + 3] = v_sw
        flat_feet = [c for p in feet for c in p]
        fbuf = self._fbuf
        fbuf[: self._n_head] = (
            com + com_v + com_a + base + list(R_f) + self._omega_f + f_max + flat_feet + v_feet
        )
        fbuf[self._normals_from_k :] = self._feet_normals(feet)
        self._bbuf[:N_LEGS] = stance

    def _spline_references(self, tau: float, airborne: bool, i: int) -> tuple[list, ...]:
        """The references that are splines of the phase time ``tau`` (s), as Python floats.

        Returns:
            ``(com, com_vel, com_acc, f_max, stance)``: the desired CoM (3 floats each, m,
            m/s, m/s^2, world frame), the normal-force bounds (4 floats, N) and the stance
            intent (4 bools) for swing leg ``i``.
        """
        r, plan = self.ref, self.plan
        if plan.com_spline is not None:
            com, com_v, com_a = plan.com_spline.evaluate_floats(tau)
        else:
            com, com_v, com_a = r.com_in_world.tolist(), [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        f_nom = self.f_max_nominal_n
        f_max = [f_nom, f_nom, f_nom, f_nom]
        stance = [True, True, True, True]
        if plan.f_spline is not None:
            f_max[i] = plan.f_spline.evaluate_floats(tau)[0][0]
        if airborne:
            stance[i] = False
            f_max[i] = 0.0
        return com, com_v, com_a, f_max, stance

    def _hold_due(self, t_s: float) -> bool:
        """This cycle holds the expensive references (``GaitConfig.reference_rate_hz``)."""
        held = self._held
        return (
            held is not None
            and t_s - held.t_s < held.period_s - 1e-9
            and self.machine.state is held.state
            and self.plan.phase_start_s == held.phase_start_s
        )

    def _keep_evaluation(self, t_s: float) -> None:
        """Remember this cycle's references as the hold's origin (below the control rate)."""
        held, r = self._held, self.ref
        if held is None:
            return
        held.t_s, held.state, held.phase_start_s = t_s, self.machine.state, self.plan.phase_start_s
        held.q[:] = r.q_joints_des  # before the landed leg's blend (added every cycle)
        held.qd[:] = r.qd_joints_des
        held.feet[:] = r.p_feet_des_in_world
        held.v_feet[:] = r.v_feet_des_in_world
        held.com[:] = r.com_in_world
        held.base[:] = r.p_base_in_world

    def _hold_fill(self, t_s: float) -> None:
        """A cycle between two evaluations: splines exact, the rest by a first-order hold.

        The CoM and ``f_max`` splines are evaluated at ``t_s``; the base follows the CoM
        (``R_des`` and the CoM in the base held); joint angles and foot positions advance along
        the rates of the last evaluation, ``q = q_k + qd_k (t - t_k)``, which hold. Stance
        flags, IK flags, feet in the base and contact normals keep their evaluated values (a
        phase change always evaluates).
        """
        r, m, plan, held = self.ref, self.machine, self.plan, self._held
        s = m.state
        r.t_s = t_s
        tau = t_s - plan.phase_start_s
        airborne = s is State.SWING or s is State.SEARCH
        com, com_v, com_a, f_max, _ = self._spline_references(tau, airborne, LEG_INDEX[m.swing_leg])
        r.com_in_world[:] = com
        r.com_vel_in_world[:] = com_v
        r.com_acc_in_world[:] = com_a
        r.f_max_n[:] = f_max
        np.subtract(r.com_in_world, held.com, out=r.p_base_in_world)
        r.p_base_in_world += held.base
        dt = t_s - held.t_s
        np.multiply(held.qd, dt, out=r.q_joints_des)
        r.q_joints_des += held.q
        r.qd_joints_des[:] = held.qd
        np.multiply(held.v_feet, dt, out=r.p_feet_des_in_world)
        r.p_feet_des_in_world += held.feet

    def _swing_reference(self, t_s: float, searching: bool, i: int, base: list[float]):
        """The swing foot's ``(p, v)`` (3 floats each, world frame, m and m/s) at ``t_s``.

        A searching foot whose reference leaves the workspace (IK, joint limits or
        ``min_singular_value``) is held from the last valid swing time on.
        """
        plan = self.plan
        t_sw = t_s - plan.swing_start_s
        p, v, _ = plan.swing.evaluate_floats(t_sw, plan.hold_from_s)
        if searching and plan.hold_from_s is None:
            r00, r01, r02, r10, r11, r12, r20, r21, r22 = self._R_f
            d0, d1, d2 = p[0] - base[0], p[1] - base[1], p[2] - base[2]
            x = d0 * r00 + d1 * r10 + d2 * r20
            y = d0 * r01 + d1 * r11 + d2 * r21
            z = d0 * r02 + d1 * r12 + d2 * r22
            if workspace_limit_reached_xyz(self.kin, i, x, y, z, self.gait.min_singular_value):
                # Stop at the last reference that was still valid.
                plan.workspace_hit = True
                plan.hold_from_s = min(plan.last_valid_t_sw_s, t_sw)
                p, v, _ = plan.swing.evaluate_floats(t_sw, plan.hold_from_s)
            else:
                plan.last_valid_t_sw_s = t_sw
        else:
            plan.last_valid_t_sw_s = t_sw
        return p, v

    def _feet_normals(self, feet: list) -> list[float]:
        """The believed terrain's unit normal under each foot (12 floats, world frame)."""
        normals = self._normals_f
        if normals is None:  # a terrain that is not faces: one call for the four feet
            return self.terrain.normals_at(np.asarray(feet, dtype=float)).ravel().tolist()
        face_index = self.terrain.face_index
        nrm = []
        for p in feet:
            nrm += normals[face_index(p)]
        return nrm


__all__ = ["Event", "MotionReference", "PhasePlan", "StaticWalkPlanner"]

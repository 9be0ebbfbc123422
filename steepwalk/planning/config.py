"""Settings of the static walk (the scenario files' ``[gait]`` section; paper Table 1)."""

from __future__ import annotations

from dataclasses import dataclass

from steepwalk.robot.legs import LEGS
from steepwalk.validation import check_choice, check_range, fail

POSTURES: tuple[str, ...] = ("given", "min_torque")
"""The valid ``gait.posture`` values (see :class:`GaitConfig`)."""


@dataclass(frozen=True)
class GaitConfig:
    """The static walk (paper section 3, Table 1).

    Attributes:
        sequence: order of the swing legs (Table 1: RH, RF, LH, LF).
        t_move_com_s: duration of the move-CoM phase, s (t_mcom).
        t_load_s: duration of each of the unload and load phases, s (t_load = t_unload).
        t_swing_s: duration of the swing, s (t_sw).
        step_length_offset_m: foothold offset forward of the hip, m (stepLoff).
        step_height_m: swing clearance normal to the terrain, m (stepH).
        stability_margin_m: distance d of the CoM target from the midpoint of the support
            triangle's largest edge, m (Fig. 5).
        height_m: desired height of the CoM above the feet, m (h_d).
        foot_x_offset_m: initial x offset of the feet (Appendix A): front feet forward and hind
            feet backward of the hips by this much at the start, m.
        stance_width_m: lateral distance of each foot from the trunk's mid-plane at start, m
            (kept through the walk). Not in Table 1; 0.45 puts the feet higher on the groove's
            walls, where the hips' and knees' torques are lower (docs/results.md).
        trunk_pitch_deg: desired trunk pitch, deg, nose up positive (0: level, the paper's
            groove). On an incline walked uphill a trunk parallel to the slope keeps the hind
            legs off full extension (slope20).
        foothold_hip_projection: how a foothold's anchor, the hip, is brought onto the terrain
            face: ``normal`` (along the face normal, the paper's reading; the default, the
            groove's behaviour) or ``vertical`` (along gravity, where static balance keeps the
            feet: use it on inclines walked up or down, slope20; see
            :mod:`steepwalk.planning.swing`). The same footholds on the groove.
        foothold_plane: the surface a foothold is placed on: ``terrain`` (the believed face,
            the default) or ``lift_off`` (parallel to it through the lift-off foot as
            estimated: footholds immune to the leg odometry's drift normal to the terrain,
            which on a slope grows with the distance walked; slope20).
        search_speed_m_s: speed of the searching motion along the terrain normal, m/s.
        min_singular_value: lowest singular value of the foot Jacobian below which the leg
            stops (the searching motion's singularity guard).
        swing_touchdown_fraction: fraction of the swing spent in the pre-touchdown approach.
        n_cycles: gait cycles to walk (0: until the distance goal or the time limit).
        reference_rate_hz: how often the planner evaluates the expensive references (IK,
            foot Jacobians, joint rates, CoM in the base, contact normals), Hz. At or above
            the 1 kHz control rate (the default, 1000): every cycle, the paper's planner. Below
            it, the cycles in between hold them by a first-order hold (joint angles and foot
            positions advanced along their rates from the last evaluation, the landed leg's
            blend exact), while the splines the controller's wrench and bounds follow (CoM,
            ``f_max``) are still evaluated every cycle and every phase change evaluates all at
            once (:mod:`steepwalk.planning.static_walk`).
        posture: where ``height_m``, ``stance_width_m``, ``trunk_pitch_deg`` and
            ``foot_x_offset_m`` come from: ``given`` (the values above, the default) or
            ``min_torque`` (replaced, before the run, by the posture that minimises the peak
            ``|tau| / tau_max`` of static equilibrium in every support of the walk, from the
            values above: :mod:`steepwalk.experiments.posture`, docs/torque-frontier.md).
        stance_reanchor_m: at the start of every move-CoM phase, a stance foot whose estimated
            centre is farther than this from where the plan holds it (its touchdown point) is
            re-planned where it is: a foot that slid (a push, a slippery patch) then bounds
            the support triangle the CoM moves into, and its stance reference and its next
            swing start from where it stands, m. 0 (the default, the paper's planner): the
            plan keeps every touchdown point until the foot lifts (docs/robustness.md).
        foothold_retreat_m: on a shaped terrain (rough, diverging, steepening, turning), a
            foothold beyond the swing leg's reach (in a dip, or on walls that moved apart) is
            moved across the walking direction along its face toward the hip, on the surface,
            in 1 cm steps up to this far until the leg reaches it (2 cm more, as a margin);
            beyond that the walk ends with outcome ``error`` and the reason, m.
            0 (the default): no search, the walk ends at the first foothold out of reach
            (:func:`~steepwalk.planning.terrain_steps.retreat_into_reach`, docs/terrain.md).
        probe_touches: active haptic exploration (the paper's conclusion: touch three points
            and fit a plane): each swing first touches this many probe points near its
            foothold, ``probe_radius_m`` from it behind and to either side, before it lands
            on the foothold; each probe is a short swing of ``t_probe_s`` with its own
            searching motion, the leg unloaded. 0 (the default, the paper's swing): none
            (:mod:`steepwalk.planning.gait`, docs/terrain.md).
        probe_radius_m: distance of each probe point from the foothold, m.
        t_probe_s: duration of the swing from one probe touch to the next point, s.
        probe_height_m: clearance of that swing along the normal, m.
        heading_from_footholds: the trunk's yaw reference of each move-CoM is the groove's
            heading as the feet found it (from the midpoint of the hind feet to that of the
            front feet, each pair across the two walls) rather than the told terrain's axis;
            False (the default): the told axis, world +x on the paper's terrains
            (:func:`~steepwalk.planning.terrain_steps.yaw_spline`).
    """

    sequence: tuple[str, ...] = ("RH", "RF", "LH", "LF")
    t_move_com_s: float = 4.0
    t_load_s: float = 2.5
    t_swing_s: float = 2.0
    step_length_offset_m: float = 0.11
    step_height_m: float = 0.1
    stability_margin_m: float = 0.09
    height_m: float = 0.6
    foot_x_offset_m: float = 0.0
    stance_width_m: float = 0.33
    trunk_pitch_deg: float = 0.0
    foothold_hip_projection: str = "normal"
    foothold_plane: str = "terrain"
    search_speed_m_s: float = 0.05
    min_singular_value: float = 0.05
    swing_touchdown_fraction: float = 0.3
    n_cycles: int = 0
    reference_rate_hz: float = 1000.0
    posture: str = "given"
    stance_reanchor_m: float = 0.0
    foothold_retreat_m: float = 0.0
    probe_touches: int = 0
    probe_radius_m: float = 0.04
    t_probe_s: float = 0.8
    probe_height_m: float = 0.02
    heading_from_footholds: bool = False

    def __post_init__(self) -> None:
        p = "gait."
        if len(self.sequence) == 0:
            fail(p + "sequence", self.sequence, f"must list legs among {', '.join(LEGS)}")
        for leg in self.sequence:
            if leg not in LEGS:
                fail(p + "sequence", self.sequence, f"unknown leg {leg!r}; legs are {LEGS}")
        check_range(p + "t_move_com_s", self.t_move_com_s, 0.0, 100.0, lo_open=True)
        check_range(p + "t_load_s", self.t_load_s, 0.0, 100.0, lo_open=True)
        check_range(p + "t_swing_s", self.t_swing_s, 0.0, 100.0, lo_open=True)
        # Sanity bounds for any robot of robot.description.ROBOTS (2.5 to 90 kg), not HyQ's.
        check_range(p + "step_length_offset_m", self.step_length_offset_m, -0.5, 0.5)
        check_range(p + "step_height_m", self.step_height_m, 0.0, 0.5)
        check_range(p + "stability_margin_m", self.stability_margin_m, 0.0, 0.5)
        check_range(p + "height_m", self.height_m, 0.1, 1.2)
        check_range(p + "foot_x_offset_m", self.foot_x_offset_m, -0.3, 0.3)
        check_range(p + "stance_width_m", self.stance_width_m, 0.05, 0.8)
        check_range(p + "trunk_pitch_deg", self.trunk_pitch_deg, -30.0, 30.0)
        check_choice(
            p + "foothold_hip_projection", self.foothold_hip_projection, ("normal", "vertical")
        )
        check_choice(p + "foothold_plane", self.foothold_plane, ("terrain", "lift_off"))
        check_range(p + "search_speed_m_s", self.search_speed_m_s, 0.0, 1.0, lo_open=True)
        check_range(p + "min_singular_value", self.min_singular_value, 0.0, 1.0)
        check_range(p + "swing_touchdown_fraction", self.swing_touchdown_fraction, 0.05, 0.95)
        check_range(p + "n_cycles", self.n_cycles, 0, 10_000)
        check_range(p + "reference_rate_hz", self.reference_rate_hz, 1.0, 1e6)
        check_choice(p + "posture", self.posture, POSTURES)
        check_range(p + "stance_reanchor_m", self.stance_reanchor_m, 0.0, 1.0)
        check_range(p + "foothold_retreat_m", self.foothold_retreat_m, 0.0, 0.3)
        check_range(p + "probe_touches", self.probe_touches, 0, 2)
        check_range(p + "probe_radius_m", self.probe_radius_m, 0.005, 0.2)
        check_range(p + "t_probe_s", self.t_probe_s, 0.05, 10.0)
        check_range(p + "probe_height_m", self.probe_height_m, 0.0, 0.2)


__all__ = ["POSTURES", "GaitConfig"]

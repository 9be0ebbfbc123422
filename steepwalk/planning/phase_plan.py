"""The plan of a static-walk phase and the held references of a slower reference rate.

:class:`PhasePlan` is what :class:`~steepwalk.planning.static_walk.StaticWalkPlanner` writes
when a phase starts and evaluates every cycle; :class:`_HeldReferences` is the last full
evaluation that a first-order hold extrapolates below 1 kHz (``gait.reference_rate_hz``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from steepwalk.planning.gait import State
from steepwalk.planning.spline import QuinticSpline
from steepwalk.planning.swing import SwingTrajectory
from steepwalk.robot.legs import N_JOINTS, N_LEGS


class _HeldReferences:
    """The last full evaluation of the references, the origin of the first-order hold."""

    def __init__(self, period_s: float) -> None:
        self.period_s = period_s  # time between two evaluations, s
        self.t_s = -float("inf")
        self.state: State | None = None
        self.phase_start_s = 0.0
        self.q = np.zeros(N_JOINTS)
        self.qd = np.zeros(N_JOINTS)
        self.feet = np.zeros((N_LEGS, 3))
        self.v_feet = np.zeros((N_LEGS, 3))
        self.com = np.zeros(3)
        self.base = np.zeros(3)


@dataclass
class PhasePlan:
    """The plan of the current phase, from which every cycle's references are evaluated.

    Written when a phase starts (and by the search, which may stop at the workspace limit);
    read by the planner's ``fill`` every cycle.

    Attributes:
        phase_start_s: start of the current phase (or of a CoM shift), s.
        com_spline: the desired CoM's minimum-jerk spline, world frame, m (None: hold the CoM).
        f_spline: the swing leg's ``f_max`` spline, N (None: the nominal bound).
        swing: the swing foot's trajectory (None outside a swing).
        swing_start_s: start of the swing, s.
        hold_from_s: swing time from which the foot reference is held (the touchdown or the
            workspace limit), s, or None.
        last_valid_t_sw_s: the last swing time whose reference was inside the workspace, s.
        workspace_hit: the searching foot has reached the workspace limit in this step.
        R_des: desired trunk orientation, base to world (3, 3).
        feet_stance_in_world: (4, 3) where each stance foot is held, m, world frame.
        yaw_spline: on a shaped groove's axis (a turn), the trunk's yaw in move-CoM, rad
            (None: the yaw holds).
        probe_targets: the swing's targets after the current one, each ``(foot centre (3,),
            normal (3,))`` in world: the remaining probe points, then the foothold
            (``gait.probe_touches``; empty without probes or at the last).
    """

    phase_start_s: float = 0.0
    com_spline: QuinticSpline | None = None
    f_spline: QuinticSpline | None = None
    swing: SwingTrajectory | None = None
    swing_start_s: float = 0.0
    hold_from_s: float | None = None
    last_valid_t_sw_s: float = 0.0
    workspace_hit: bool = False
    R_des: np.ndarray = field(default_factory=lambda: np.eye(3))
    feet_stance_in_world: np.ndarray = field(default_factory=lambda: np.zeros((N_LEGS, 3)))
    yaw_spline: QuinticSpline | None = None
    probe_targets: list = field(default_factory=list)


__all__ = ["PhasePlan"]

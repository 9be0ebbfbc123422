"""What a run asks of the robot (``task.kind``): stand, shift the CoM, or walk.

A task owns the planner and decides, from what the robot itself estimates, when to start and
stop: the walk ends when leg odometry says the trunk has travelled ``task.distance_goal_m`` (or
after ``gait.n_cycles`` cycles), at the next four-foot stance. The ground-truth distance is
reported by the metrics, not used here.

Every task exposes the same small interface to the runner, :class:`Task`: ``planner``, ``reference``
(the current :class:`~steepwalk.planning.static_walk.MotionReference`), ``update(t_s, est)``,
``done``, ``steps_completed`` and ``outcome_at_time_limit()``.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from steepwalk.estimation.state_estimator import EstimatedState
from steepwalk.experiments.beliefs import believed_normals_terrain
from steepwalk.experiments.config import Scenario
from steepwalk.planning.gait import State
from steepwalk.planning.static_walk import MotionReference, StaticWalkPlanner
from steepwalk.planning.support import com_target, project_xy, support_triangle
from steepwalk.robot.leg_chain import ChainCom
from steepwalk.robot.leg_kinematics import LegKinematics, NominalStance
from steepwalk.robot.model import HyqModel
from steepwalk.shaped_terrain import AxisTerrain
from steepwalk.terrain import TerrainGeometry


class Task(Protocol):
    """What the runner asks of a task (:class:`WalkTask`, :class:`ShiftTask`).

    Attributes:
        planner: the static-walk planner the task drives.
        reference: the latest motion reference.
        steps_completed: steps (walk) or CoM shifts (shift) completed so far.
    """

    planner: StaticWalkPlanner
    reference: MotionReference
    steps_completed: int

    def update(self, t_s: float, est: EstimatedState) -> MotionReference:
        """Advance the plan with the latest estimate; return the new reference."""

    @property
    def done(self) -> bool:
        """The task has ended (the run is ``completed``)."""

    def outcome_at_time_limit(self) -> str:
        """The outcome of a run that reaches its time limit with the task not done."""


def _planner_at_start(
    scenario: Scenario,
    believed: TerrainGeometry,
    kinematics: LegKinematics,
    model: HyqModel,
    start: NominalStance,
) -> tuple[StaticWalkPlanner, MotionReference, np.ndarray]:
    """A planner reset at the start stance, its first reference and the believed start CoM.

    With ``controller.normal_error_deg`` the contact normals come from the believed terrain
    tilted by that error, while footholds and swings stay on the believed terrain. With
    ``controller.terrain_model = "touch"`` the footholds explore the walls
    (``controller.touch_explore_m``).
    """
    com_in_base = ChainCom(model.leg_chain, model.body_inertias)  # Pinocchio's CoM, compiled
    normals = believed_normals_terrain(believed, scenario.controller.beliefs)
    planner = StaticWalkPlanner(
        scenario.gait,
        believed,
        kinematics,
        com_in_base=com_in_base,
        f_max_nominal_n=scenario.controller.wbc.nominal_f_max_n(model.mass_kg),
        foot_radius_m=model.description.foot_radius_m,
        penetration_m=scenario.sim.foot_penetration_m,
        normals_terrain=normals,
        explore_across_m=_exploration_m(scenario),
    )
    R0 = start.R_base_to_world
    com0 = start.p_base_in_world + R0 @ com_in_base(start.q_joints_rad)
    ref = planner.reset(0.0, start.p_base_in_world, R0, com0, start.p_feet_in_world)
    return planner, ref, com0


def _exploration_m(scenario: Scenario) -> float:
    """The footholds' active exploration, m: ``touch_explore_m`` with ``terrain_model = touch``."""
    tb = scenario.controller.terrain_belief
    return tb.touch_explore_m if tb.terrain_model == "touch" else 0.0


class WalkTask:
    """Stand for ``task.stand_s``, then walk until the distance goal, then stop."""

    def __init__(
        self,
        scenario: Scenario,
        believed: TerrainGeometry,
        kinematics: LegKinematics,
        model: HyqModel,
        start: NominalStance,
    ) -> None:
        self.scenario = scenario
        self.planner, self.reference, _ = _planner_at_start(
            scenario, believed, kinematics, model, start
        )
        self.x0_m = float(start.p_base_in_world[0])
        self.s0_m = (
            believed.axis_coordinates(self.x0_m, float(start.p_base_in_world[1]))[0]
            if isinstance(believed, AxisTerrain)
            else 0.0
        )
        self.started = False
        self.stopping = False
        self.steps_completed = 0
        self._last_state = self.reference.state
        # Once: a runtime-checkable protocol's isinstance costs about 30 us a call.
        terrain = self.planner.terrain
        self._axis = terrain if isinstance(terrain, AxisTerrain) else None

    def _travelled(self, p_base_in_world: np.ndarray) -> float:
        """The estimated travel, m: along x, or along the believed groove's axis if it has one."""
        axis = self._axis
        if axis is not None:
            s = axis.axis_coordinates(float(p_base_in_world[0]), float(p_base_in_world[1]))[0]
            return s - self.s0_m
        return float(p_base_in_world[0]) - self.x0_m

    def update(self, t_s: float, est: EstimatedState) -> MotionReference:
        """Advance the plan with the latest estimate."""
        task, gait = self.scenario.task, self.scenario.gait
        if not self.started and t_s >= task.stand_s:
            self.planner.start(t_s)
            self.started = True
        if self.started and not self.stopping:
            travelled = self._travelled(est.p_base_in_world)
            cycles_done = gait.n_cycles and self.steps_completed >= gait.n_cycles * len(
                gait.sequence
            )
            if (task.distance_goal_m > 0 and travelled >= task.distance_goal_m) or cycles_done:
                self.planner.stop(t_s)
                self.stopping = True
        ref = self.planner.update(
            t_s,
            est.p_base_in_world,
            est.R_base_to_world,
            est.com_in_world,
            est.p_feet_in_world,
            est.contact,
        )
        if self._last_state is State.LOAD and ref.state is not State.LOAD:
            self.steps_completed += 1
        self._last_state = ref.state
        self.reference = ref
        return ref

    @property
    def done(self) -> bool:
        """The walk has stopped at a four-foot stance."""
        return self.reference.state is State.DONE

    def outcome_at_time_limit(self) -> str:
        """A walk that has not finished by the time limit timed out."""
        return "timeout"


class ShiftTask:
    """Stand, then shift the CoM into each support triangle of the gait and back.

    After ``task.stand_s`` of standing, for each leg of the gait sequence the CoM moves into the
    support triangle of the other three (the Fig. 5 target with margin d), holds, and moves
    back. ``kind = "stand"`` only stands. All four feet stay down throughout.
    """

    def __init__(
        self,
        scenario: Scenario,
        believed: TerrainGeometry,
        kinematics: LegKinematics,
        model: HyqModel,
        start: NominalStance,
    ) -> None:
        self.scenario = scenario
        self.planner, self.reference, com0 = _planner_at_start(
            scenario, believed, kinematics, model, start
        )
        g = scenario.gait
        self._schedule: list[tuple[float, np.ndarray, float]] = []
        t = scenario.task.stand_s
        if scenario.task.kind == "shift":
            feet = start.p_feet_in_world
            for leg in g.sequence:
                target = com_target(project_xy(support_triangle(feet, leg)), g.stability_margin_m)
                goal = com0.copy()
                goal[:2] = target.point_xy
                self._schedule.append((t, goal, g.t_move_com_s))
                t += g.t_move_com_s + g.t_load_s
                self._schedule.append((t, com0.copy(), g.t_move_com_s))
                t += g.t_move_com_s + g.t_load_s
        self.end_s = t
        self.steps_completed = 0
        self._next = 0

    def update(self, t_s: float, est: EstimatedState) -> MotionReference:
        """Start the next CoM shift when its time comes; hold the feet."""
        if self._next < len(self._schedule) and t_s >= self._schedule[self._next][0]:
            _, goal, duration = self._schedule[self._next]
            self.planner.shift_com(t_s, goal, duration)
            self._next += 1
            self.steps_completed = self._next // 2
        self.reference = self.planner.update(
            t_s,
            est.p_base_in_world,
            est.R_base_to_world,
            est.com_in_world,
            est.p_feet_in_world,
            est.contact,
        )
        return self.reference

    @property
    def done(self) -> bool:
        """Every shift is done (a pure ``stand`` lasts until the time limit)."""
        return (
            bool(self._schedule)
            and self._next == len(self._schedule)
            and (self.reference.t_s >= self.end_s)
        )

    def outcome_at_time_limit(self) -> str:
        """Standing until the time limit is the task; unfinished shifts are a timeout."""
        return "completed" if self._next == len(self._schedule) else "timeout"


def make_task(
    scenario: Scenario,
    believed: TerrainGeometry,
    kinematics: LegKinematics,
    model: HyqModel,
    start: NominalStance,
) -> Task:
    """The task of ``scenario.task.kind``, its planner reset at the start stance."""
    if scenario.task.kind == "walk":
        return WalkTask(scenario, believed, kinematics, model, start)
    return ShiftTask(scenario, believed, kinematics, model, start)

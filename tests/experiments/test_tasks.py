"""Tasks decide from the robot's own estimate when to start, shift and stop."""

from types import SimpleNamespace

import numpy as np

from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.runner import controller_model, controller_terrain
from steepwalk.experiments.tasks import ShiftTask, WalkTask
from steepwalk.planning.gait import State
from steepwalk.planning.support import margin, project_xy, support_triangle
from steepwalk.robot.leg_kinematics import LegKinematics, nominal_stance


def _setup(name, overrides=()):
    s = load_scenario(name, list(overrides))
    model = controller_model(s)
    kin = LegKinematics(model.model)
    terrain = controller_terrain(s)

    def com_b(q):
        qq = model.neutral()
        qq[7:] = q
        model.update(qq, with_jacobians=False)
        return model.com_in_world()

    start = nominal_stance(
        kin,
        terrain,
        foot_x_offset_m=0.0,
        stance_width_m=0.33,
        height_m=0.6,
        foot_penetration_m=0.002,
        com_in_base=com_b,
    )
    return s, terrain, kin, model, start


def _est_from(ref, contact=None, dx=0.0):
    shift = np.array([dx, 0.0, 0.0])
    return SimpleNamespace(
        p_base_in_world=ref.p_base_in_world + shift,
        R_base_to_world=ref.R_base_to_world_des,
        com_in_world=ref.com_in_world + shift,
        p_feet_in_world=ref.p_feet_des_in_world.copy(),
        contact=np.ones(4, dtype=bool) if contact is None else contact,
    )


def test_walk_starts_after_standing_and_stops_at_the_estimated_goal():
    """The walk starts at task.stand_s; odometry past the goal stops it at the next stance."""
    s, terrain, kin, model, start = _setup("groove50", ["task.stand_s=0.5"])
    task = WalkTask(s, terrain, kin, model, start)
    task.update(0.4, _est_from(task.reference))
    assert task.reference.state is State.STAND
    task.update(0.5, _est_from(task.reference))
    assert task.reference.state is State.MOVE_COM
    task.update(0.51, _est_from(task.reference, dx=3.0))  # odometry says 3 m travelled
    assert task.stopping
    t = 0.51
    while not task.done and t < 5.0:
        t += 0.01
        task.update(t, _est_from(task.reference))
    assert task.done and task.outcome_at_time_limit() == "timeout"


def test_shift_visits_every_support_triangle_with_margin():
    """Each shift target lies inside the support triangle of the other three feet by ~d."""
    s, terrain, kin, model, start = _setup("stand50", ["task.stand_s=0.0"])
    task = ShiftTask(s, terrain, kin, model, start)
    goals = [g for _, g, _ in task._schedule[::2]]
    assert len(goals) == len(s.gait.sequence)
    for leg, goal in zip(s.gait.sequence, goals, strict=True):
        tri = project_xy(support_triangle(start.p_feet_in_world, leg))
        assert margin(goal[:2], tri) > 0.02
    t = 0.0
    while not task.done and t < task.end_s + 1:
        task.update(t, _est_from(task.reference))
        t += 0.05
    assert task.done and task.steps_completed == len(s.gait.sequence)
    assert task.outcome_at_time_limit() == "completed"


def test_literal_f_max_reading_bounds_every_stance_foot_by_ten_times_the_mass():
    """controller.f_max_reading=10m: the planner's nominal f_max is 10 x the model's kg, in N."""
    s, terrain, kin, model, start = _setup("groove50", ["controller.f_max_reading=10m"])
    task = WalkTask(s, terrain, kin, model, start)
    assert task.planner.f_max_nominal_n == 10.0 * model.mass_kg
    np.testing.assert_allclose(task.reference.f_max_n, 10.0 * model.mass_kg)

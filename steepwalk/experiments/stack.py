"""The closed loop of one run, assembled: world, estimator, planner, controller, metrics.

:func:`build_stack` builds it from a scenario (the true terrain and robot for the simulator,
the told terrain, the belief and the model with its errors for the controller); a
:class:`Stack` runs one control period (:meth:`Stack.control`: observe, estimate, plan,
control) and judges it (:meth:`Stack.judge`). The run loop, its log and outputs are
:mod:`steepwalk.experiments.runner`'s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from steepwalk.control.controller import Controller
from steepwalk.control.factory import make_controller
from steepwalk.estimation.factory import Estimator, estimate, make_estimator
from steepwalk.estimation.slip import SlipMonitor
from steepwalk.estimation.state_estimator import EstimatedState
from steepwalk.estimation.terrain_belief import TerrainBelief, make_terrain_belief
from steepwalk.experiments.beliefs import believed_model, believed_terrain
from steepwalk.experiments.config import Scenario
from steepwalk.experiments.loop_guard import LoopGuard
from steepwalk.experiments.metrics import RunMetrics
from steepwalk.experiments.posture import apply_posture
from steepwalk.experiments.tasks import Task, make_task
from steepwalk.physics import GRAVITY_M_S2
from steepwalk.planning.static_walk import MotionReference
from steepwalk.robot.leg_kinematics import LegKinematics, NominalStance, nominal_stance
from steepwalk.robot.legs import N_LEGS
from steepwalk.robot.model import HyqModel
from steepwalk.shaped_terrain import terrain_from_config
from steepwalk.sim.backend import CONTROL_PERIOD_S, Backend, GroundTruth, Observation
from steepwalk.sim.patches import friction_patch
from steepwalk.terrain import Terrain


def controller_terrain(scenario: Scenario) -> Terrain:
    """The terrain the controller is told: the true one with ``slope_error_deg`` added."""
    return believed_terrain(scenario.terrain, scenario.controller.beliefs)


def true_terrain(scenario: Scenario) -> Terrain:
    """The terrain the simulator builds (planar at the shape keys' defaults, else shaped)."""
    return terrain_from_config(scenario.terrain)


def controller_model(scenario: Scenario) -> HyqModel:
    """The controller's model of the robot: its URDF with the scenario's CoM and mass errors."""
    nz = scenario.nuisance
    return believed_model(
        scenario.controller.beliefs, nz.trunk_mass_error_kg, scenario.robot.description(), nz
    )


@dataclass
class Stack:
    """Everything one run is made of, and the one-way data flow of a control period.

    Attributes:
        scenario: the validated scenario.
        backend: the simulated robot (the only access to the world).
        estimator: sensors to the estimated state.
        task: what the run asks (:mod:`steepwalk.experiments.tasks`); ``task.planner`` is the
            static-walk planner it drives.
        controller: estimate and reference to joint torques.
        metrics: the run's verdict from ground truth.
        true_model: the URDF model of the simulated robot (its mass is the summary's).
        start: the nominal stance the robot started from.
        guard: the software-fault checks between sensors and actuators
            (:mod:`steepwalk.experiments.loop_guard`; built from the robot's limits if None).
        terrain_belief: the controller's estimated terrain (``controller.terrain_model`` map
            or touch; the planner holds it as its terrain), fed every estimate; None with
            ``given``.
        slip: slip detection and the friction estimate (:mod:`steepwalk.estimation.slip`;
            built from ``controller.slip_*`` if None); with ``controller.slip_recovery = on``
            the controller's QP assumes its per-foot mu.
    """

    scenario: Scenario
    backend: Backend
    estimator: Estimator
    task: Task
    controller: Controller
    metrics: RunMetrics
    true_model: HyqModel
    start: NominalStance
    guard: LoopGuard | None = None
    terrain_belief: TerrainBelief | None = None
    slip: SlipMonitor | None = None

    def __post_init__(self) -> None:
        if self.guard is None:
            n = self.true_model.description.n_joints
            self.guard = LoopGuard(n, self.scenario.robot.joint_torque_limits_nm(n))
        if self.slip is None:
            c = self.scenario.controller
            self.slip = SlipMonitor(c.slip, c.mu, N_LEGS, CONTROL_PERIOD_S)
        # Slip recovery: the QP reads the monitor's per-foot mu (a controller with a QP only).
        if self.scenario.controller.slip.recovery and hasattr(self.controller, "assume_friction"):
            self.controller.assume_friction(self.slip.mu_assumed)

    def estimate(self, obs: Observation) -> EstimatedState:
        """The estimated state from one observation and the planner's current intent."""
        ref = self.task.reference
        est = estimate(self.estimator, obs, ref.stance, ref.normals_in_world)
        if self.terrain_belief is not None:  # the touchdowns of this cycle (touch)
            self.terrain_belief.update(est.p_feet_in_world, est.contact, ref.stance)
        return est

    def control(self) -> tuple[EstimatedState, MotionReference, np.ndarray]:
        """Sensors to torques for one period: observe, estimate, plan, control.

        Returns:
            ``(est, ref, tau)``: the estimate, the reference and the torques (12,) to apply.
        """
        obs = self.backend.observe()
        if not self.guard.accept(obs):  # a NaN or stale observation: hold the last command
            return self.estimator.state, self.task.reference, self.guard.held_torques()
        est = self.estimate(obs)
        ref = self.task.update(obs.time_s, est)
        self.slip.update(est, ref.stance, ref.normals_in_world)
        return est, ref, self.guard.torques(self.controller.update(est, ref))

    def judge(self, ref: MotionReference) -> tuple[GroundTruth, str | None]:
        """Ground truth after a step and the metrics' verdict (``fell``, ``slipped`` or None)."""
        gt = self.backend.ground_truth()
        outcome = self.metrics.update(
            gt.time_s,
            gt.p_base_in_world,
            gt.R_base_to_world,
            gt.p_feet_in_world,
            gt.f_feet_in_world,
            gt.foot_in_contact,
            ref.stance,
            gt.v_feet_slip_in_world,
        )
        return gt, outcome


def build_stack(scenario: Scenario) -> Stack:
    """Build the world, the estimator, the planner and the controller for ``scenario``.

    With ``gait.posture = "min_torque"`` the stack's scenario is the one whose gait posture
    :func:`~steepwalk.experiments.posture.apply_posture` optimised.
    """
    from steepwalk.sim.mujoco_backend import MujocoBackend

    scenario = apply_posture(scenario)

    world = true_terrain(scenario)
    told = controller_terrain(scenario)
    true_model = HyqModel(description=scenario.robot.description())
    kin = LegKinematics(true_model.model, true_model.description)

    start = nominal_stance(
        kin,
        world,
        foot_x_offset_m=scenario.gait.foot_x_offset_m,
        stance_width_m=scenario.gait.stance_width_m,
        trunk_pitch_rad=np.deg2rad(scenario.gait.trunk_pitch_deg),
        height_m=scenario.gait.height_m,
        foot_penetration_m=scenario.sim.foot_penetration_m,
        com_in_base=true_model.com_in_base,
        foot_radius_m=true_model.description.foot_radius_m,
    )
    backend = MujocoBackend(
        world,
        scenario.terrain.mu,
        scenario.sim,
        scenario.robot,
        scenario.nuisance,
        patch=friction_patch(scenario.terrain),
    )
    backend.reset(start.p_base_in_world, start.R_base_to_world, start.q_joints_rad)

    model = controller_model(scenario)
    belief = make_terrain_belief(
        scenario.controller.terrain_belief,
        told,
        world,
        contact_offset_m=model.description.foot_radius_m - scenario.sim.foot_penetration_m,
        seed=scenario.nuisance.seed,
    )
    believed = told if belief is None else belief
    estimator = make_estimator(
        scenario.controller.estimation,
        controller_model(scenario),
        start.p_base_in_world,
        start.q_joints_rad,
        start.R_base_to_world,
    )
    task = make_task(
        scenario, believed, LegKinematics(model.model, model.description), model, start
    )
    limits = scenario.robot.joint_torque_limits_nm(model.description.n_joints)
    controller = make_controller(scenario.controller.control, model, limits)
    metrics = RunMetrics(
        world,
        true_model.mass_kg * GRAVITY_M_S2,
        start.p_base_in_world,
        z_base_des_in_world=start.R_base_to_world[:, 2],
    )
    return Stack(
        scenario, backend, estimator, task, controller, metrics, true_model, start,
        terrain_belief=belief,
    )  # fmt: skip


__all__ = ["Stack", "build_stack", "controller_model", "controller_terrain", "true_terrain"]

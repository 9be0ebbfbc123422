"""steepwalk's public Python API: one import for what a user's own code calls.

Everything here is a re-export of the layer that owns it, plus three thin helpers that the
layers do not offer in one call (:func:`start_stance`, :func:`make_backend`,
:func:`hold_reference`). ``docs/api.md`` shows each entry point with a runnable example and
says which parts are a contract.

* Running a scenario: :func:`load_scenario`, :func:`apply_overrides`, :func:`run_scenario`
  (the summary dict; the run directory's ``summary.json``, ``log.npz`` read by
  :func:`load_log`, the plots).
* The GRF QP of eqs. (7)-(10) on a user's own contact set: :func:`solve_grf`, its
  :class:`GrfResult` and :class:`GrfStatus`.
* The whole-body controller on a user's own stance and model: :class:`WholeBodyController`
  with :class:`WbcConfig`, fed an :class:`EstimatedState` (from :class:`StateEstimator`)
  and a :class:`MotionReference` (e.g. :func:`hold_reference`).
* The simulator boundary for a user's own controller: :class:`Backend`
  (``reset/observe/step/ground_truth/close``), :class:`Observation` (what the robot
  measures) apart from :class:`GroundTruth` (what only the experimenter knows),
  :class:`MujocoBackend` (:func:`make_backend` builds it for a scenario) and
  :class:`MockBackend`.
* Sweeps from Python: :func:`make_spec`, :func:`run_sweep` (``workers=0`` in-process),
  :class:`SweepResult`, :func:`load_results`.
"""

from __future__ import annotations

import numpy as np

from steepwalk.control.config import WbcConfig
from steepwalk.control.controller import Controller
from steepwalk.control.grf_qp import GrfResult, GrfStatus, solve_grf
from steepwalk.control.wbc import WholeBodyController
from steepwalk.errors import ConfigError, SteepwalkError
from steepwalk.estimation.state_estimator import EstimatedState, StateEstimator
from steepwalk.experiments.config import (
    Scenario,
    apply_overrides,
    available_scenarios,
    load_scenario,
    scenario_from_dict,
)
from steepwalk.experiments.run_log import load_log
from steepwalk.experiments.runner import run_scenario, true_terrain
from steepwalk.experiments.sweep import SweepResult, load_results, make_spec, run_sweep
from steepwalk.planning.motion_reference import MotionReference
from steepwalk.robot.leg_kinematics import LegKinematics, NominalStance, nominal_stance
from steepwalk.robot.legs import JOINT_NAMES, LEGS
from steepwalk.robot.model import HyqModel
from steepwalk.sim.backend import CONTROL_PERIOD_S, Backend, GroundTruth, MockBackend, Observation
from steepwalk.sim.mujoco_backend import MujocoBackend
from steepwalk.sim.patches import friction_patch
from steepwalk.terrain import TerrainGeometry


def start_stance(scenario: Scenario, model: HyqModel | None = None) -> NominalStance:
    """The standing configuration a scenario's run starts from, on its true terrain.

    The same call as the runner's (``gait.foot_x_offset_m``, ``gait.stance_width_m``,
    ``gait.trunk_pitch_deg``, ``gait.height_m``, ``sim.foot_penetration_m``), with the CoM of
    ``model``.

    Args:
        scenario: a validated scenario (:func:`load_scenario`).
        model: the robot whose CoM sets the base height; the URDF's HyQ if None.

    Returns:
        The :class:`NominalStance`: base pose, joint angles (rad), foot centres and CoM (m,
        world frame).
    """
    model = model if model is not None else HyqModel()
    g = scenario.gait
    return nominal_stance(
        LegKinematics(model.model),
        true_terrain(scenario),
        foot_x_offset_m=g.foot_x_offset_m,
        stance_width_m=g.stance_width_m,
        trunk_pitch_rad=float(np.deg2rad(g.trunk_pitch_deg)),
        height_m=g.height_m,
        foot_penetration_m=scenario.sim.foot_penetration_m,
        com_in_base=model.com_in_base,
    )


def make_backend(
    scenario: Scenario, *, visual_meshes: bool = False
) -> tuple[MujocoBackend, NominalStance]:
    """The scenario's MuJoCo world with HyQ reset, at rest, in its start stance.

    The world is the scenario's true terrain and friction (``terrain.*``), contact settings
    (``sim.*``), torque limits (``robot.torque_limits``) and nuisances (``nuisance.*``), as in
    :func:`run_scenario`.

    Args:
        scenario: a validated scenario (:func:`load_scenario`).
        visual_meshes: load HyQ's meshes (only renderers need them; physics does not).

    Returns:
        ``(backend, stance)``: the backend, reset at time 0 (use it as a context manager or
        call ``close()``), and the :class:`NominalStance` it was reset to.
    """
    stance = start_stance(scenario)
    backend = MujocoBackend(
        true_terrain(scenario),
        scenario.terrain.mu,
        scenario.sim,
        scenario.robot,
        scenario.nuisance,
        visual_meshes=visual_meshes,
        patch=friction_patch(scenario.terrain),
    )
    backend.reset(stance.p_base_in_world, stance.R_base_to_world, stance.q_joints_rad)
    return backend, stance


def hold_reference(
    est: EstimatedState,
    normals_in_world: np.ndarray,
    q_joints_des: np.ndarray,
    *,
    stance: np.ndarray | None = None,
    f_max_n: float = WbcConfig.f_max_n,
) -> MotionReference:
    """A motion reference that holds the estimated CoM and trunk orientation, at rest.

    What :class:`WholeBodyController` reads of a reference: the desired CoM, its velocity and
    acceleration (here the estimate's CoM, zero, zero), the desired trunk orientation and
    angular velocity (the estimate's, zero), the stance flags, each foot's normal-force bound,
    the contact normals and the joint references of eq. (12).

    Args:
        est: the estimated state to hold (:meth:`StateEstimator.update`).
        normals_in_world: (4, 3) unit contact normals in :data:`LEGS` order, world frame.
        q_joints_des: (12,) joint references, rad, in :data:`JOINT_NAMES` order.
        stance: (4,) bool stance flags in :data:`LEGS` order; all four feet if None.
        f_max_n: upper bound of every stance foot's normal force, N (the WBC treats a bound
            below ``WbcConfig.f_max_n`` as a foot being loaded or unloaded).

    Returns:
        A new :class:`MotionReference` (its arrays are copies).

    Raises:
        ValueError: an array of the wrong shape, or normals that are not unit vectors.
    """
    normals = np.array(normals_in_world, dtype=float)
    if normals.shape != (len(LEGS), 3):
        raise ValueError(f"normals_in_world must have shape ({len(LEGS)}, 3), got {normals.shape}")
    if not np.allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-6):
        raise ValueError("normals_in_world must be unit vectors (|n| = 1 within 1e-6)")
    q = np.array(q_joints_des, dtype=float)
    if q.shape != (len(JOINT_NAMES),):
        raise ValueError(f"q_joints_des must have shape ({len(JOINT_NAMES)},), got {q.shape}")
    flags = np.ones(len(LEGS), dtype=bool) if stance is None else np.array(stance, dtype=bool)
    if flags.shape != (len(LEGS),):
        raise ValueError(f"stance must have shape ({len(LEGS)},), got {flags.shape}")
    if not f_max_n > 0:
        raise ValueError(f"f_max_n must be > 0 N, got {f_max_n}")
    return MotionReference(
        t_s=float(est.time_s),
        com_in_world=est.com_in_world.copy(),
        p_base_in_world=est.p_base_in_world.copy(),
        R_base_to_world_des=est.R_base_to_world.copy(),
        stance=flags,
        f_max_n=np.where(flags, float(f_max_n), 0.0),
        q_joints_des=q,
        normals_in_world=normals,
    )


__all__ = [
    "CONTROL_PERIOD_S",
    "JOINT_NAMES",
    "LEGS",
    "Backend",
    "ConfigError",
    "Controller",
    "EstimatedState",
    "GrfResult",
    "GrfStatus",
    "GroundTruth",
    "HyqModel",
    "MockBackend",
    "MotionReference",
    "MujocoBackend",
    "NominalStance",
    "Observation",
    "Scenario",
    "StateEstimator",
    "SteepwalkError",
    "SweepResult",
    "TerrainGeometry",
    "WbcConfig",
    "WholeBodyController",
    "apply_overrides",
    "available_scenarios",
    "hold_reference",
    "load_log",
    "load_results",
    "load_scenario",
    "make_backend",
    "make_spec",
    "run_scenario",
    "run_sweep",
    "scenario_from_dict",
    "solve_grf",
    "start_stance",
]

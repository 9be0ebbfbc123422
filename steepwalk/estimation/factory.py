"""Build the estimator a scenario asks for (``controller.estimator``) and feed it an observation.

``kinematic`` is :class:`~steepwalk.estimation.state_estimator.StateEstimator` (the paper's,
the default), ``fused`` :class:`~steepwalk.estimation.fused.FusedStateEstimator`;
:func:`estimate` calls either with what it reads of an
:class:`~steepwalk.sim.backend.Observation` (the fused one also reads the accelerometer).
"""

from __future__ import annotations

import numpy as np

from steepwalk.estimation.config import EstimatorConfig
from steepwalk.estimation.fused import FusedStateEstimator
from steepwalk.estimation.state_estimator import EstimatedState, StateEstimator
from steepwalk.robot.model import HyqModel
from steepwalk.sim.backend import Observation

Estimator = StateEstimator | FusedStateEstimator


def make_estimator(
    config: EstimatorConfig,
    model: HyqModel,
    p_base0_in_world: np.ndarray,
    q_joints0_rad: np.ndarray,
    R0_base_to_world: np.ndarray,
) -> Estimator:
    """The estimator of ``config.estimator`` on the controller's ``model``, at the start pose."""
    if config.estimator == "fused":
        return FusedStateEstimator(model, p_base0_in_world, q_joints0_rad, R0_base_to_world, config)
    return StateEstimator(
        model,
        p_base0_in_world,
        q_joints0_rad,
        R0_base_to_world,
        config.contact_threshold_n,
        foot_compliance_m_per_n=config.foot_compliance_m_per_n,
        foot_rolling=config.foot_rolling,
    )


def estimate(
    estimator: Estimator,
    obs: Observation,
    planned_stance: np.ndarray,
    normals_in_world: np.ndarray,
) -> EstimatedState:
    """One estimate from ``obs`` and the planner's stance intent and believed normals."""
    if isinstance(estimator, FusedStateEstimator):
        return estimator.update(
            obs.time_s,
            obs.q_joints_rad,
            obs.qd_joints_rad_s,
            obs.tau_joints_measured_nm,
            obs.R_base_to_world,
            obs.omega_base_in_base_rad_s,
            obs.acc_base_in_base_m_s2,
            planned_stance,
            normals_in_world,
        )
    return estimator.update(
        obs.time_s,
        obs.q_joints_rad,
        obs.qd_joints_rad_s,
        obs.tau_joints_measured_nm,
        obs.R_base_to_world,
        obs.omega_base_in_base_rad_s,
        planned_stance,
        normals_in_world,
    )


__all__ = ["Estimator", "estimate", "make_estimator"]

"""Build the controller a scenario asks for (``controller.kind``)."""

from __future__ import annotations

import numpy as np

from steepwalk.control.baselines import JointPDController, PDGravityController
from steepwalk.control.controller import Controller
from steepwalk.control.wbc import WholeBodyController
from steepwalk.experiments.config import Scenario
from steepwalk.robot.model import HyqModel


def make_controller(scenario: Scenario, model: HyqModel) -> Controller:
    """The controller of ``scenario.controller.kind`` on the controller's ``model``."""
    c = scenario.controller
    limits = np.full(12, scenario.robot.torque_limit_nm) if scenario.robot.limits_on else None
    if c.kind in ("wbc", "wbc_flat"):
        return WholeBodyController(
            c,
            model.mass_kg,
            limits,
            vertical_normals=c.kind == "wbc_flat",
        )
    if c.kind == "joint_pd":
        return JointPDController(c.kp_joint_pd_nm_rad, c.kd_joint_pd_nms_rad, limits)
    if c.kind == "pd_gravity":
        return PDGravityController(c.kp_pd_gravity_nm_rad, c.kd_pd_gravity_nms_rad, model, limits)
    raise ValueError(
        f"controller.kind {c.kind!r}: valid kinds are wbc, wbc_flat, joint_pd, pd_gravity"
    )  # pragma: no cover - the config validates it first

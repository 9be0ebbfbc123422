"""Build the controller a scenario asks for (``controller.kind``)."""

from __future__ import annotations

import numpy as np

from steepwalk.control.baselines import JointPDController, PDGravityController
from steepwalk.control.config import ControlConfig
from steepwalk.control.controller import Controller
from steepwalk.control.wbc import WholeBodyController
from steepwalk.robot.model import HyqModel


def make_controller(
    config: ControlConfig, model: HyqModel, torque_limit_nm: np.ndarray | None
) -> Controller:
    """The controller of ``config.kind`` on the controller's ``model``.

    Args:
        config: the kind of controller and the settings of each kind.
        model: the controller's model of the robot (its mass, Jacobians, gravity torques).
        torque_limit_nm: (n_joints,) limits the actuators saturate at, Nm, or None.
    """
    c = config
    if c.kind in ("wbc", "wbc_flat"):
        return WholeBodyController(
            c.wbc,
            model.mass_kg,
            torque_limit_nm,
            vertical_normals=c.kind == "wbc_flat",
        )
    g = c.baselines
    if c.kind == "joint_pd":
        return JointPDController(
            g.kp_joint_pd_nm_rad, g.kd_joint_pd_nms_rad, torque_limit_nm, model.description
        )
    if c.kind == "pd_gravity":
        return PDGravityController(
            g.kp_pd_gravity_nm_rad, g.kd_pd_gravity_nms_rad, model, torque_limit_nm
        )
    raise ValueError(
        f"controller.kind {c.kind!r}: valid kinds are wbc, wbc_flat, joint_pd, pd_gravity"
    )  # pragma: no cover - the config validates it first

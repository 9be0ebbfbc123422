"""What every controller offers the runner: torques from the estimate and the reference.

A controller maps an :class:`~steepwalk.estimation.state_estimator.EstimatedState` and a motion
reference from the planner to the joint torques (12 on HyQ) of one 1 ms control period, and
keeps what the logs and the summary report: the desired contact forces (zero where it has none),
the PD part of the torques (for the feedback ratio ``int|tau_PD| / int|tau|``), saturation
counts, QP timings. Its buffers are sized by the robot's description
(:class:`~steepwalk.robot.description.RobotDescription`), not by HyQ's constants.
"""

from __future__ import annotations

import abc

import numpy as np
from numba import njit

from steepwalk.control.torque_map import TorqueSaturation, _saturate_kernel
from steepwalk.robot.description import RobotDescription, hyq_description


@njit(cache=True)
def _add_kernel(tau_ff: np.ndarray, tau_pd: np.ndarray, tau_cmd: np.ndarray) -> float:
    """``tau_cmd = tau_ff + tau_pd``; returns ``sum |tau_pd|``."""
    total = 0.0
    for k in range(tau_cmd.shape[0]):
        tau_cmd[k] = tau_ff[k] + tau_pd[k]
        total += abs(tau_pd[k])
    return total


@njit(cache=True)
def _abs_sum_kernel(x: np.ndarray) -> float:
    """``sum |x|``."""
    total = 0.0
    for k in range(x.shape[0]):
        total += abs(x[k])
    return total


@njit(cache=True)
def _command_kernel(tau_ff, tau_pd, tau_cmd, limit, saturated, per_joint, sums) -> bool:
    """``tau_cmd = tau_ff + tau_pd``, clipped to ``limit`` (None: no limits), in one call.

    ``sums`` (2,) is written with ``sum |tau_pd|`` and the clipped ``sum |tau_cmd|``; the
    clipping and its counts are :func:`~steepwalk.control.torque_map._saturate_kernel`'s.

    Returns:
        True if a joint saturated.
    """
    sums[0] = _add_kernel(tau_ff, tau_pd, tau_cmd)
    hit = False
    if limit is not None:
        hit = _saturate_kernel(tau_cmd, limit, saturated, per_joint)
    sums[1] = _abs_sum_kernel(tau_cmd)
    return hit


class Controller(abc.ABC):
    """Base class: bookkeeping shared by the whole-body controller and the baselines.

    Args:
        torque_limit_nm: (n_joints,) joint torque limits the actuators saturate at, or None.
        robot: the robot, whose legs and joints size the buffers; HyQ if None.
    """

    name = "controller"

    def __init__(
        self, torque_limit_nm: np.ndarray | None, robot: RobotDescription | None = None
    ) -> None:
        robot = robot if robot is not None else hyq_description()
        self.robot = robot
        self.saturation = TorqueSaturation(torque_limit_nm, robot.n_joints)
        self.f_des_in_world = np.zeros((robot.n_legs, 3))
        self.tau_cmd_nm = np.zeros(robot.n_joints)
        self.tau_ff_nm = np.zeros(robot.n_joints)
        self.tau_pd_nm = np.zeros(robot.n_joints)
        self.qp_solve_us: list[float] = []
        self.last_qp_status_code = -1
        self._sum_abs_pd = 0.0
        self._sum_abs_tau = 0.0
        self._sums = np.zeros(2)  # this cycle's sum |tau_PD| and sum |tau|

    @abc.abstractmethod
    def compute(self, est, ref) -> None:
        """Fill ``tau_ff_nm`` and ``tau_pd_nm`` (and ``f_des_in_world``) for this cycle."""

    def update(self, est, ref) -> np.ndarray:
        """Torques (n_joints,), Nm, to apply for the next control period (after saturation)."""
        self.compute(est, ref)
        sat, sums = self.saturation, self._sums
        sat.count(
            _command_kernel(
                self.tau_ff_nm, self.tau_pd_nm, self.tau_cmd_nm, sat.limit_nm,
                sat.last_saturated, sat.saturated_per_joint, sums,
            )
        )  # fmt: skip
        self._sum_abs_pd += float(sums[0])
        self._sum_abs_tau += float(sums[1])
        return self.tau_cmd_nm

    @property
    def feedback_ratio(self) -> float:
        """``int|tau_PD| / int|tau|`` over the run so far, all joints (paper: about 18 %)."""
        return self._sum_abs_pd / self._sum_abs_tau if self._sum_abs_tau > 0 else 0.0

    def qp_counts(self) -> dict:
        """Counts of QP outcomes (empty for controllers without a QP)."""
        return {}

"""What every controller offers the runner: torques from the estimate and the reference.

A controller maps an :class:`~steepwalk.estimation.state_estimator.EstimatedState` and a motion
reference from the planner to the 12 joint torques of one 1 ms control period, and keeps what the
logs and the summary report: the desired contact forces (zero where it has none), the PD part of
the torques (for the feedback ratio ``int|tau_PD| / int|tau|``), saturation counts, QP timings.
"""

from __future__ import annotations

import abc

import numpy as np
from numba import njit

from steepwalk.control.torque_map import TorqueSaturation
from steepwalk.robot.legs import N_JOINTS, N_LEGS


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


class Controller(abc.ABC):
    """Base class: bookkeeping shared by the whole-body controller and the baselines.

    Args:
        torque_limit_nm: (12,) joint torque limits the actuators saturate at, or None.
    """

    name = "controller"

    def __init__(self, torque_limit_nm: np.ndarray | None) -> None:
        self.saturation = TorqueSaturation(torque_limit_nm)
        self.f_des_in_world = np.zeros((N_LEGS, 3))
        self.tau_cmd_nm = np.zeros(N_JOINTS)
        self.tau_ff_nm = np.zeros(N_JOINTS)
        self.tau_pd_nm = np.zeros(N_JOINTS)
        self.qp_solve_us: list[float] = []
        self.last_qp_status_code = -1
        self._sum_abs_pd = 0.0
        self._sum_abs_tau = 0.0

    @abc.abstractmethod
    def compute(self, est, ref) -> None:
        """Fill ``tau_ff_nm`` and ``tau_pd_nm`` (and ``f_des_in_world``) for this cycle."""

    def update(self, est, ref) -> np.ndarray:
        """Torques (12,), Nm, to apply for the next control period (after saturation)."""
        self.compute(est, ref)
        self._sum_abs_pd += _add_kernel(self.tau_ff_nm, self.tau_pd_nm, self.tau_cmd_nm)
        self.saturation.apply(self.tau_cmd_nm)
        self._sum_abs_tau += _abs_sum_kernel(self.tau_cmd_nm)
        return self.tau_cmd_nm

    @property
    def feedback_ratio(self) -> float:
        """``int|tau_PD| / int|tau|`` over the run so far, all joints (paper: about 18 %)."""
        return self._sum_abs_pd / self._sum_abs_tau if self._sum_abs_tau > 0 else 0.0

    def qp_counts(self) -> dict:
        """Counts of QP outcomes (empty for controllers without a QP)."""
        return {}

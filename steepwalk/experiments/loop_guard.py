"""Faults of the software between the sensors and the actuators: counted, replaced, never raised.

A real control loop meets observations that are not numbers (a sensor driver's NaN) or that did
not advance (a stale packet: the same time stamp again), and commands it must not send (a NaN
out of a bad solve, a torque beyond the joint's limit). :class:`LoopGuard` is the runner's one
place for them; each is counted in :attr:`LoopGuard.counts` (``summary.json``'s
``loop_faults``) and answered so that the loop goes on:

* ``nonfinite_observation``, ``stale_observation``: the observation is not used (the estimator
  would keep a NaN in its filters, and a repeated time stamp is no news); the last command is
  applied again (:meth:`LoopGuard.held_torques`);
* ``nonfinite_torque``: each non-finite entry of a command is replaced by that joint's last
  applied torque (0 before any);
* ``torque_out_of_limits``: a command beyond the limits is clipped to them (the controllers
  saturate their own commands, so this counts only commands from elsewhere).

A failure of the QP solver is handled inside the GRF QP (:class:`~steepwalk.control.grf_qp.GrfQp`
falls back to its last good forces and counts it in ``qp_counts``); the guard sees only its
result. With healthy sensors and controllers the guard returns the command itself, unchanged,
so a run's numbers do not depend on it.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from steepwalk.sim.backend import Observation

FAULTS: tuple[str, ...] = (
    "nonfinite_observation",
    "stale_observation",
    "nonfinite_torque",
    "torque_out_of_limits",
)
"""The faults counted, the keys of :attr:`LoopGuard.counts`."""


@njit(cache=True, inline="always")
def _finite(a: np.ndarray) -> bool:
    """True when every entry of the flat array ``a`` is finite."""
    for k in range(a.shape[0]):
        if not np.isfinite(a[k]):
            return False
    return True


@njit(cache=True)
def _observation_finite(time_s, q, qd, tau, omega, acc, R) -> bool:
    """True when the time stamp and every entry of the observation's arrays are finite."""
    return (
        np.isfinite(time_s)
        and _finite(q)
        and _finite(qd)
        and _finite(tau)
        and _finite(omega)
        and _finite(acc)
        and _finite_2d(R)
    )


@njit(cache=True, inline="always")
def _finite_2d(a: np.ndarray) -> bool:
    """True when every entry of the 2-D array ``a`` (any layout) is finite."""
    for i in range(a.shape[0]):
        for j in range(a.shape[1]):
            if not np.isfinite(a[i, j]):
                return False
    return True


@njit(cache=True)
def _repair(tau: np.ndarray, last: np.ndarray, limit: np.ndarray, out: np.ndarray) -> int:
    """``out``: ``tau`` with non-finite entries from ``last``, clipped to ``+-limit``.

    Returns:
        1 for a non-finite entry, 2 for a clipped one, 3 for both, 0 when ``out == tau``.
    """
    flags = 0
    for k in range(tau.shape[0]):
        v = tau[k]
        if not np.isfinite(v):
            v = last[k]
            flags |= 1
        if v > limit[k]:
            v = limit[k]
            flags |= 2
        elif v < -limit[k]:
            v = -limit[k]
            flags |= 2
        out[k] = v
    return flags


class LoopGuard:
    """Checks each observation and each command of the control loop (see the module doc).

    Args:
        n_joints: length of a command.
        torque_limit_nm: (n_joints,) limits a command is clipped to, Nm, or None (no limit).

    Attributes:
        counts: how often each fault of :data:`FAULTS` happened.
        last_time_s: time stamp of the last accepted observation, s.
    """

    def __init__(self, n_joints: int, torque_limit_nm: np.ndarray | None = None) -> None:
        self.counts = dict.fromkeys(FAULTS, 0)
        self.last_time_s = -math.inf
        self._limit = (
            np.full(n_joints, np.inf)
            if torque_limit_nm is None
            else np.array(torque_limit_nm, dtype=float)
        )
        if self._limit.shape != (n_joints,) or np.any(self._limit <= 0):
            raise ValueError(f"torque_limit_nm must be ({n_joints},) positive values")
        self._last_tau = np.zeros(n_joints)
        self._out = np.zeros(n_joints)

    def accept(self, obs: Observation) -> bool:
        """True when ``obs`` is finite and newer than the last accepted one (counted if not)."""
        ok = _observation_finite(
            obs.time_s, obs.q_joints_rad, obs.qd_joints_rad_s, obs.tau_joints_measured_nm,
            obs.omega_base_in_base_rad_s, obs.acc_base_in_base_m_s2, obs.R_base_to_world,
        )  # fmt: skip
        if not ok:
            self.counts["nonfinite_observation"] += 1
            return False
        if obs.time_s <= self.last_time_s:
            self.counts["stale_observation"] += 1
            return False
        self.last_time_s = obs.time_s
        return True

    def held_torques(self) -> np.ndarray:
        """The last applied command again (zeros before any)."""
        return self._last_tau

    def torques(self, tau_joints_nm: np.ndarray) -> np.ndarray:
        """The command to apply: ``tau_joints_nm`` itself when healthy, else repaired."""
        flags = _repair(tau_joints_nm, self._last_tau, self._limit, self._out)
        if flags & 1:
            self.counts["nonfinite_torque"] += 1
        if flags & 2:
            self.counts["torque_out_of_limits"] += 1
        out = tau_joints_nm if flags == 0 else self._out
        self._last_tau[:] = out
        return out

    @property
    def total(self) -> int:
        """Faults counted so far."""
        return sum(self.counts.values())


__all__ = ["FAULTS", "LoopGuard"]

"""The closed loop of a run, one control period at a time, for identification experiments.

The same data flow as :func:`steepwalk.experiments.runner.run_scenario` (sensors -> estimator ->
planner -> controller -> torques) on the stack of
:func:`~steepwalk.experiments.runner.build_stack`, but stepped by the caller, who may command
posture shifts between steps and add joint torques of its own to the controller's (the friction
experiment's squeeze). Ground truth is returned for labels and reports only.
"""

from __future__ import annotations

import numpy as np

from steepwalk.estimation.state_estimator import EstimatedState
from steepwalk.experiments.config import Scenario
from steepwalk.experiments.runner import build_stack
from steepwalk.planning.static_walk import StaticWalkPlanner


class ClosedLoop:
    """The whole stack of ``scenario``, stepped by the caller.

    Attributes:
        stack: the :class:`~steepwalk.experiments.runner.Stack` (backend, estimator, task,
            controller, metrics, true model, start pose).
        est: the latest estimated state (valid until the next :meth:`step`).
        gt: the latest ground truth (for labels and reports only).
        outcome: None while the robot stands; ``fell`` or ``slipped`` once the run metrics say so.
    """

    def __init__(self, scenario: Scenario) -> None:
        self.stack = build_stack(scenario)
        self.est = None
        self.gt = None
        self.outcome: str | None = None

    @property
    def planner(self) -> StaticWalkPlanner:
        """The static-walk planner of the task."""
        return self.stack.task.planner

    @property
    def time_s(self) -> float:
        """Simulated time, s."""
        return self.stack.backend.time_s

    def step(self, extra_tau_nm: np.ndarray | None = None) -> EstimatedState:
        """One 1 ms control period; ``extra_tau_nm`` (12,) is added to the controller's torques.

        Returns:
            The estimated state after the observation of this period.
        """
        s = self.stack
        est, ref, tau = s.control()
        if extra_tau_nm is not None:
            tau = tau + extra_tau_nm
        s.backend.step(tau)
        gt, out = s.judge(ref)
        self.outcome = self.outcome or out
        self.est, self.gt = est, gt
        return est

    def close(self) -> None:
        """Release the simulator."""
        self.stack.backend.close()

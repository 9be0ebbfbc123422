"""The controller base class: torque sum, saturation and the feedback ratio's bookkeeping."""

import numpy as np

from steepwalk.control.controller import Controller


class _Replay(Controller):
    """Plays back given feedforward and PD torques."""

    def __init__(self, limit, tau_ff, tau_pd):
        super().__init__(limit)
        self._ff, self._pd, self._k = tau_ff, tau_pd, 0

    def compute(self, est, ref) -> None:
        self.tau_ff_nm[:] = self._ff[self._k]
        self.tau_pd_nm[:] = self._pd[self._k]
        self._k += 1


def test_update_sums_saturates_and_accumulates_the_feedback_ratio():
    """tau = clip(ff + pd); ratio = sum|pd| / sum|tau| over the run (NumPy reference, random)."""
    rng = np.random.default_rng(9)
    ff, pd = rng.normal(0, 100, (40, 12)), rng.normal(0, 30, (40, 12))
    limit = np.full(12, 150.0)
    ctrl = _Replay(limit, ff, pd)
    sum_pd = sum_tau = 0.0
    for k in range(40):
        tau = ctrl.update(None, None)
        expect = np.clip(ff[k] + pd[k], -limit, limit)
        np.testing.assert_array_equal(tau, expect)
        sum_pd += np.abs(pd[k]).sum()
        sum_tau += np.abs(expect).sum()
    assert np.isclose(ctrl.feedback_ratio, sum_pd / sum_tau, rtol=1e-12, atol=0.0)
    assert ctrl.saturation.n_saturated_cycles > 0


def test_update_without_limits_counts_cycles_and_never_clips():
    """No torque limits: tau = ff + pd unclipped, every cycle counted, none saturated."""
    rng = np.random.default_rng(10)
    ff, pd = rng.normal(0, 500, (5, 12)), rng.normal(0, 30, (5, 12))
    ctrl = _Replay(None, ff, pd)
    for k in range(5):
        np.testing.assert_array_equal(ctrl.update(None, None), ff[k] + pd[k])
    sat = ctrl.saturation
    assert (sat.n_cycles, sat.n_saturated_cycles, sat.fraction) == (5, 0, 0.0)

"""Quintic (5th-order) polynomial between two boundary states.

``x(s) = c0 + c1 s + ... + c5 s^5`` on ``s in [0, T]`` matches position, velocity and
acceleration at both ends (six conditions, six coefficients per dimension). With both ends at
rest (zero velocity and acceleration) it is the minimum-jerk trajectory of the paper's move-CoM
phase (section 3.1): ``x = x0 + (x1 - x0)(10 r^3 - 15 r^4 + 6 r^5)``, ``r = s / T``, whose
midpoint is the average of the ends and whose peak speed is 1.875 times the mean speed.
"""

from __future__ import annotations

import numpy as np


class QuinticSpline:
    """Quintic polynomial, scalar or vector valued, clamped outside ``[0, T]``.

    Args:
        duration_s: T, s (> 0).
        x0, x1: positions at ``t = 0`` and ``t = T`` (scalar or (n,)), in any unit [x].
        v0, v1: velocities at the ends, [x]/s (default 0).
        a0, a1: accelerations at the ends, [x]/s^2 (default 0).

    Outside ``[0, T]`` the spline holds its end state: position clamped, velocity and
    acceleration those of the end (zero for a minimum-jerk spline), so a late caller sees the
    target, not an extrapolated polynomial.

    Raises:
        ValueError: if ``duration_s`` is not a positive finite number or the shapes disagree.
    """

    def __init__(
        self,
        duration_s: float,
        x0,
        x1,
        v0=0.0,
        v1=0.0,
        a0=0.0,
        a1=0.0,
    ) -> None:
        if not (np.isfinite(duration_s) and duration_s > 0.0):
            raise ValueError(f"duration_s = {duration_s!r}: must be a finite number > 0")
        x0 = np.asarray(x0, dtype=float)
        self._scalar = x0.ndim == 0
        try:
            ends = np.broadcast_arrays(x0, *(np.asarray(v, float) for v in (x1, v0, v1, a0, a1)))
        except ValueError as exc:
            raise ValueError(f"boundary states have incompatible shapes: {exc}") from exc
        x0, x1, v0, v1, a0, a1 = (np.atleast_1d(e).astype(float) for e in ends)
        self._scalar = self._scalar and np.ndim(ends[0]) == 0
        T = float(duration_s)
        self.duration_s = T
        # Solve the 3x3 system for (c3, c4, c5) in closed form.
        h = x1 - x0 - v0 * T - 0.5 * a0 * T**2
        dv = v1 - v0 - a0 * T
        da = a1 - a0
        c3 = (10.0 * h - 4.0 * dv * T + 0.5 * da * T**2) / T**3
        c4 = (-15.0 * h + 7.0 * dv * T - da * T**2) / T**4
        c5 = (6.0 * h - 3.0 * dv * T + 0.5 * da * T**2) / T**5
        self._c = np.stack([x0, v0, 0.5 * a0, c3, c4, c5])  # (6, n)
        self._cl = [tuple(row) for row in self._c.T.tolist()]  # per dimension, Python floats

    def evaluate(self, t_s: float) -> tuple:
        """Position, velocity and acceleration at ``t_s`` (clamped to ``[0, T]``), s."""
        p, v, a = self.evaluate_floats(t_s)
        if self._scalar:
            return p[0], v[0], a[0]
        return np.array(p), np.array(v), np.array(a)

    def evaluate_floats(self, t_s: float) -> tuple[list[float], list[float], list[float]]:
        """Position, velocity, acceleration at ``t_s`` (clamped) as lists of Python floats.

        The allocation-light path for per-cycle callers (no NumPy); :meth:`evaluate` wraps it.
        """
        t = min(max(float(t_s), 0.0), self.duration_s)
        p, v, a = [], [], []
        for c0, c1, c2, c3, c4, c5 in self._cl:
            p.append(c0 + t * (c1 + t * (c2 + t * (c3 + t * (c4 + t * c5)))))
            v.append(c1 + t * (2 * c2 + t * (3 * c3 + t * (4 * c4 + t * 5 * c5))))
            a.append(2 * c2 + t * (6 * c3 + t * (12 * c4 + t * 20 * c5)))
        return p, v, a

    def position(self, t_s: float):
        """Position at ``t_s`` (clamped), [x]."""
        return self.evaluate(t_s)[0]

    def velocity(self, t_s: float):
        """Velocity at ``t_s`` (clamped), [x]/s."""
        return self.evaluate(t_s)[1]

    def acceleration(self, t_s: float):
        """Acceleration at ``t_s`` (clamped), [x]/s^2."""
        return self.evaluate(t_s)[2]


def min_jerk(duration_s: float, x0, x1) -> QuinticSpline:
    """Minimum-jerk quintic from ``x0`` to ``x1`` at rest at both ends (section 3.1)."""
    return QuinticSpline(duration_s, x0, x1)

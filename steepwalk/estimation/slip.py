"""Slip detection from proprioception, and an online estimate of the friction under the feet.

A stance foot's contact point moves in the world at

    v_c = v_base + omega x (p_c - p_base) + J_c qdot_leg                               (S1)

with the base velocity and angular velocity of the state estimate, ``p_c`` the contact point
and ``J_c`` the leg Jacobian of the foot's material point at the contact (world axes, from
:class:`~steepwalk.estimation.state_estimator.EstimatedState`). A foot that rolls has
``v_c = 0``; a foot that slides has a tangential ``v_t = v_c - (v_c . n) n`` (``n`` the
believed terrain normal). Leg odometry takes the stance feet as fixed, so one sliding foot
among three biases the base velocity by a third of its sliding and shows the other two thirds
in (S1); the ``fused`` estimator's IMU-driven Kalman filter shows more of it.

:class:`SlipDetector` low-passes ``v_t`` (first order, ``slip_filter_hz``) and flags a foot as
slipping once the filtered speed has stayed above ``slip_speed_threshold_m_s`` for
``slip_hold_s``; the first ``slip_settle_s`` of each stance are ignored (the foot is still
being loaded and sinks into the ground, which moves its contact point). It also reports each
stance foot's force ratio ``|f_t| / f_n`` of the force estimated from the joint torques,
against the believed normal: while a foot slides, that ratio is the true friction coefficient
(the force sits on the true cone's boundary), which is how section 5.1 of the paper estimates
mu offline (:mod:`steepwalk.identification.friction`).

:class:`FrictionBelief` keeps that estimate where it was measured: cells along world x
(``slip_cell_m``), one row per side of the walk (y >= 0 and y < 0: the groove's two walls),
each holding the mean force ratio of the latest slip measured there (NaN: none, the
controller's ``mu`` holds). :class:`SlipMonitor` joins the two: it averages each foot's force
ratio over the cycles of a slip and writes that mean into the cell under the foot.
:meth:`FrictionBelief.mu_for_feet` gives the mu the force QP should assume for each foot,
``slip_mu_safety`` times the estimate of the cell under it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from steepwalk.validation import check_choice, check_range

SECTION = "controller."
"""Prefix of these keys in the scenario files and in their error messages."""

SLIP_RECOVERY: tuple[str, ...] = ("off", "on")
"""The valid ``controller.slip_recovery`` values."""


@dataclass(frozen=True)
class SlipConfig:
    """Slip detection, the online friction estimate and whether the controller uses it.

    Attributes:
        slip_recovery: ``off`` (the default: detection and the estimate are logged, the QP
            keeps ``controller.mu``) or ``on`` (the QP assumes, per foot, ``slip_mu_safety``
            times the friction estimated under it: docs/ice.md).
        slip_speed_threshold_m_s: filtered tangential speed of a stance foot above which it
            may be slipping, m/s.
        slip_filter_hz: cut-off of the first-order low-pass on the foot's velocity, Hz.
        slip_hold_s: how long the filtered speed must stay above the threshold, s.
        slip_settle_s: time after a foot's touchdown during which it is not watched, s.
        slip_min_normal_n: estimated normal force below which the force ratio is not
            measured (a lightly loaded foot's ratio is noise), N.
        slip_mu_safety: the QP assumes this fraction of the estimated friction, in (0, 1].
        slip_cell_m: length along world x of a cell of the friction belief, m.
    """

    slip_recovery: str = "off"
    slip_speed_threshold_m_s: float = 0.02
    slip_filter_hz: float = 10.0
    slip_hold_s: float = 0.02
    slip_settle_s: float = 0.15
    slip_min_normal_n: float = 50.0
    slip_mu_safety: float = 0.8
    slip_cell_m: float = 0.1

    def __post_init__(self) -> None:
        p = SECTION
        check_choice(p + "slip_recovery", self.slip_recovery, SLIP_RECOVERY)
        check_range(
            p + "slip_speed_threshold_m_s", self.slip_speed_threshold_m_s, 0.0, 10.0, lo_open=True
        )
        check_range(p + "slip_filter_hz", self.slip_filter_hz, 0.0, 500.0, lo_open=True)
        check_range(p + "slip_hold_s", self.slip_hold_s, 0.0, 10.0)
        check_range(p + "slip_settle_s", self.slip_settle_s, 0.0, 10.0)
        check_range(p + "slip_min_normal_n", self.slip_min_normal_n, 0.0, 1e4)
        check_range(p + "slip_mu_safety", self.slip_mu_safety, 0.0, 1.0, lo_open=True)
        check_range(p + "slip_cell_m", self.slip_cell_m, 0.0, 10.0, lo_open=True)

    @property
    def recovery(self) -> bool:
        """Whether the controller assumes the estimated friction."""
        return self.slip_recovery == "on"


@njit(cache=True)
def _slip_kernel(
    v_base, omega, p_base, p_contacts, J_legs, qd, f_feet, normals, stance, dt, alpha,
    threshold, n_hold, n_settle, min_fn, v_filt, count, stance_age, speed, ratio, slipping,
):  # fmt: skip
    """One period of :class:`SlipDetector` (eq. S1, the filter, the hold, the force ratio)."""
    for i in range(p_contacts.shape[0]):
        n0, n1, n2 = normals[i, 0], normals[i, 1], normals[i, 2]
        f0, f1, f2 = f_feet[i, 0], f_feet[i, 1], f_feet[i, 2]
        fn = f0 * n0 + f1 * n1 + f2 * n2
        ft = math.sqrt(max(f0 * f0 + f1 * f1 + f2 * f2 - fn * fn, 0.0))
        ratio[i] = ft / fn if fn > min_fn else math.nan
        if not stance[i]:
            stance_age[i] = 0
            count[i] = 0
            slipping[i] = False
            speed[i] = 0.0
            for k in range(3):
                v_filt[i, k] = 0.0
            continue
        stance_age[i] += 1
        r0 = p_contacts[i, 0] - p_base[0]
        r1 = p_contacts[i, 1] - p_base[1]
        r2 = p_contacts[i, 2] - p_base[2]
        v0 = v_base[0] + omega[1] * r2 - omega[2] * r1
        v1 = v_base[1] + omega[2] * r0 - omega[0] * r2
        v2 = v_base[2] + omega[0] * r1 - omega[1] * r0
        for k in range(3):
            a = J_legs[i, 0, k] * qd[3 * i + k]
            b = J_legs[i, 1, k] * qd[3 * i + k]
            c = J_legs[i, 2, k] * qd[3 * i + k]
            v0 += a
            v1 += b
            v2 += c
        vn = v0 * n0 + v1 * n1 + v2 * n2
        t0, t1, t2 = v0 - vn * n0, v1 - vn * n1, v2 - vn * n2
        if stance_age[i] <= n_settle:
            v_filt[i, 0], v_filt[i, 1], v_filt[i, 2] = t0, t1, t2
            speed[i] = 0.0
            count[i] = 0
            slipping[i] = False
            continue
        v_filt[i, 0] += alpha * (t0 - v_filt[i, 0])
        v_filt[i, 1] += alpha * (t1 - v_filt[i, 1])
        v_filt[i, 2] += alpha * (t2 - v_filt[i, 2])
        s = math.sqrt(v_filt[i, 0] ** 2 + v_filt[i, 1] ** 2 + v_filt[i, 2] ** 2)
        speed[i] = s
        count[i] = count[i] + 1 if s > threshold else 0
        slipping[i] = count[i] >= n_hold


class SlipDetector:
    """Per stance foot: the tangential speed of eq. (S1), filtered, held, and the force ratio.

    Args:
        config: thresholds and filter.
        n_legs: number of legs.
        period_s: the control period, s.

    Attributes:
        speed_m_s: (n_legs,) filtered tangential speed of each watched stance foot, m/s (0 in
            swing and while settling).
        force_ratio: (n_legs,) ``|f_t| / f_n`` of the estimated force against the believed
            normal (NaN below ``slip_min_normal_n``).
        slipping: (n_legs,) bool, the detection.
    """

    def __init__(self, config: SlipConfig, n_legs: int, period_s: float) -> None:
        self.config = config
        self.period_s = float(period_s)
        self._alpha = 1.0 - math.exp(-2.0 * math.pi * config.slip_filter_hz * period_s)
        self._n_hold = max(1, int(round(config.slip_hold_s / period_s)))
        self._n_settle = int(round(config.slip_settle_s / period_s))
        self._v_filt = np.zeros((n_legs, 3))
        self._count = np.zeros(n_legs, dtype=np.int64)
        self._age = np.zeros(n_legs, dtype=np.int64)
        self.speed_m_s = np.zeros(n_legs)
        self.force_ratio = np.full(n_legs, np.nan)
        self.slipping = np.zeros(n_legs, dtype=bool)

    def update(
        self,
        v_base_in_world: np.ndarray,
        omega_base_in_world: np.ndarray,
        p_base_in_world: np.ndarray,
        p_contacts_in_world: np.ndarray,
        J_legs_in_world: np.ndarray,
        qd_joints_rad_s: np.ndarray,
        f_feet_in_world: np.ndarray,
        normals_in_world: np.ndarray,
        stance: np.ndarray,
    ) -> np.ndarray:
        """One control period; returns :attr:`slipping` (updated in place).

        Args:
            v_base_in_world: (3,) estimated base velocity, m/s.
            omega_base_in_world: (3,) base angular velocity, world axes, rad/s.
            p_base_in_world: (3,) estimated base position, m.
            p_contacts_in_world: (n_legs, 3) contact points, m.
            J_legs_in_world: (n_legs, 3, 3) contact-point Jacobians of each leg's joints.
            qd_joints_rad_s: (3 n_legs,) joint rates, rad/s.
            f_feet_in_world: (n_legs, 3) ground forces estimated from joint torques, N.
            normals_in_world: (n_legs, 3) believed terrain normals under the feet.
            stance: (n_legs,) bool, the feet standing (planned and detected contact).
        """
        c = self.config
        _slip_kernel(
            v_base_in_world, omega_base_in_world, p_base_in_world, p_contacts_in_world,
            J_legs_in_world, qd_joints_rad_s, f_feet_in_world, normals_in_world, stance,
            self.period_s, self._alpha, c.slip_speed_threshold_m_s, self._n_hold,
            self._n_settle, c.slip_min_normal_n, self._v_filt, self._count, self._age,
            self.speed_m_s, self.force_ratio, self.slipping,
        )  # fmt: skip
        return self.slipping


class FrictionBelief:
    """The friction measured where feet slipped: cells along x, one row per side (y sign).

    Args:
        config: ``slip_cell_m`` and ``slip_mu_safety``.
        mu_default: the controller's friction coefficient, where nothing was measured.
        x_min_m: the first cell's start along world x, m.
        x_max_m: the last cell's end, m (feet beyond fall in the end cells).

    Attributes:
        mu_cells: (2, n_cells) the friction measured per cell by the latest slip there (NaN:
            none), row 0 for y >= 0, row 1 for y < 0.
    """

    def __init__(
        self, config: SlipConfig, mu_default: float, x_min_m: float = -2.0, x_max_m: float = 8.0
    ) -> None:
        self.config = config
        self.mu_default = float(mu_default)
        self.x_min_m = float(x_min_m)
        n = max(1, int(math.ceil((x_max_m - x_min_m) / config.slip_cell_m)))
        self.mu_cells = np.full((2, n), np.nan)
        self._mu_feet = np.full(4, self.mu_default)

    def _cell(self, p_in_world: np.ndarray) -> tuple[int, int]:
        k = int((p_in_world[0] - self.x_min_m) // self.config.slip_cell_m)
        return (0 if p_in_world[1] >= 0.0 else 1), min(max(k, 0), self.mu_cells.shape[1] - 1)

    def observe(self, p_in_world: np.ndarray, mu_measured: float) -> None:
        """Record a friction coefficient measured at a sliding foot (3,), m (NaN ignored)."""
        if not math.isfinite(mu_measured) or mu_measured <= 0.0:
            return
        row, k = self._cell(p_in_world)
        self.mu_cells[row, k] = mu_measured

    def estimate_at(self, p_in_world: np.ndarray) -> float:
        """The measured friction of the cell under a point (3,), m; NaN if none."""
        row, k = self._cell(p_in_world)
        return float(self.mu_cells[row, k])

    def mu_for_feet(self, p_feet_in_world: np.ndarray) -> np.ndarray:
        """The friction the QP should assume for each foot (n, 3): the default, or less.

        ``min(mu_default, slip_mu_safety * estimate)`` of the cell under each foot.
        """
        out = self._mu_feet
        s = self.config.slip_mu_safety
        for i in range(len(p_feet_in_world)):
            m = self.estimate_at(p_feet_in_world[i])
            out[i] = self.mu_default if not math.isfinite(m) else min(self.mu_default, s * m)
        return out


class SlipMonitor:
    """The detector and the friction belief of one run, fed by the state estimate.

    Args:
        config: the slip settings.
        mu_default: the controller's friction coefficient (``controller.mu``).
        n_legs: number of legs.
        period_s: the control period, s.

    Attributes:
        detector: the :class:`SlipDetector`.
        belief: the :class:`FrictionBelief`.
        mu_estimate: (n_legs,) each slipping foot's mean force ratio over its slip so far (NaN
            when the foot is not slipping or its ratio was not measured).
        mu_assumed: (n_legs,) the friction the QP should assume per foot (the belief's).
    """

    def __init__(self, config: SlipConfig, mu_default: float, n_legs: int, period_s: float):
        self.config = config
        self.detector = SlipDetector(config, n_legs, period_s)
        self.belief = FrictionBelief(config, mu_default)
        self._sum = np.zeros(n_legs)
        self._n = np.zeros(n_legs, dtype=np.int64)
        self.mu_estimate = np.full(n_legs, np.nan)
        self.mu_assumed = np.full(n_legs, float(mu_default))
        self._measured = False

    def update(self, est, normals_in_world: np.ndarray) -> np.ndarray:
        """One period from an :class:`EstimatedState`; returns :attr:`mu_assumed`.

        Args:
            est: the state estimate (base and joint velocities, contacts, Jacobians, forces,
                the odometry's stance flags).
            normals_in_world: (n_legs, 3) believed terrain normals under the feet.
        """
        slipping = self.detector.update(
            est.v_base_in_world, est.omega_base_in_world, est.p_base_in_world,
            est.p_contacts_in_world, est.J_legs_in_world, est.qd_joints_rad_s,
            est.f_feet_in_world, normals_in_world, est.stance,
        )  # fmt: skip
        if not self._measured and not slipping.any():
            return self.mu_assumed  # nothing measured yet: every foot keeps the default
        self._measured = True
        ratio = self.detector.force_ratio
        for i in range(len(slipping)):
            if not slipping[i]:
                self._sum[i], self._n[i] = 0.0, 0
                self.mu_estimate[i] = np.nan
                continue
            if math.isfinite(ratio[i]):
                self._sum[i] += ratio[i]
                self._n[i] += 1
            if self._n[i]:
                self.mu_estimate[i] = self._sum[i] / self._n[i]
                self.belief.observe(est.p_contacts_in_world[i], self.mu_estimate[i])
        self.mu_assumed[...] = self.belief.mu_for_feet(est.p_contacts_in_world)
        return self.mu_assumed


__all__ = ["SLIP_RECOVERY", "FrictionBelief", "SlipConfig", "SlipDetector", "SlipMonitor"]

"""Slip detection from proprioception, and an online estimate of the friction under the feet.

A stance foot's contact point moves in the world at

    v_c = v_base + omega x (p_c - p_base) + J_c qdot_leg                               (S1)

with the base velocity and angular velocity of the state estimate, ``p_c`` the contact point
and ``J_c`` the leg Jacobian of the foot's material point at the contact (world axes, from
:class:`~steepwalk.estimation.state_estimator.EstimatedState`). A foot that rolls has
``v_c = 0``; a foot that slides has a tangential ``v_t = v_c - (v_c . n) n`` (``n`` the
believed terrain normal). Leg odometry takes the stance feet as fixed, so one sliding foot
biases the base estimate, and (S1) shows that bias as a common velocity of the feet that do not
slide (measured on the ice patch: a foot sliding at 0.17 m/s while it was loaded made the
three others seem to move at 0.047 m/s together). With three or more feet on the ground the
detector therefore takes each foot's velocity relative to the componentwise median of theirs
(one sliding foot leaves the median at the others' velocity), which also removes any error
of the base velocity estimate; the price is that the whole robot sliding together is not
detected (with two feet on the ground, (S1) is used as it is).

:class:`SlipDetector` low-passes ``v_t`` (first order, ``slip_filter_hz``) and flags a foot as
slipping once the filtered speed has stayed above ``slip_speed_threshold_m_s`` for
``slip_hold_s`` while the estimated tangential force opposed the sliding, as kinetic
friction does (``slip_alignment_min``); the first ``slip_settle_s`` of each planned stance are
ignored (the foot
touches down and sinks into the ground, which moves its contact point), and a planned stance
foot is watched only while its contact is detected. It also reports each
stance foot's force ratio ``|f_t| / f_n`` of the force estimated from the joint torques,
against the believed normal: while a foot slides, that ratio is the true friction coefficient
(the force sits on the true cone's boundary), which is how section 5.1 of the paper estimates
mu offline (:mod:`steepwalk.identification.friction`).

:class:`FrictionBelief` keeps that estimate where it was measured: cells along world x
(``slip_cell_m``), one row per side of the walk (y >= 0 and y < 0: the groove's two walls),
each holding the lowest of the estimates of the slips measured there (none: the controller's
``mu`` holds). :class:`SlipMonitor` joins the two. The true force ratio never exceeds the
true mu and equals it while the foot slides, so a slip's estimate is the largest ratio
measured while the foot slid (its unfiltered speed above the threshold) against a tangential
force that opposes the sliding (``slip_alignment_min``); it is written into the cell under
the foot. Once the QP assumes the lower mu, the foot's ratio drops and the foot stops: those
later samples are smaller and leave the estimate where it is.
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
            1 (the default): a slip's estimate is its largest measured ratio, which is biased
            up (0.35-0.43 on a 0.35 patch) and the QP's pyramid is inscribed in the cone;
            0.8 made the three-leg phases on the patch infeasible for the QP (docs/ice.md).
        slip_cell_m: length along world x of a cell of the friction belief, m.
        slip_alignment_min: a foot counts as sliding (for the detection and for a sample of
            its force ratio) only while its estimated tangential force opposes its sliding
            this well (the cosine of their angle): kinetic friction does, a foot whose motion
            is an error of the estimate need not. A foot loaded below ``slip_min_normal_n``
            is judged on its speed alone.
        slip_mu_min: the lowest friction coefficient the QP is ever told to assume.
    """

    slip_recovery: str = "off"
    slip_speed_threshold_m_s: float = 0.02
    slip_filter_hz: float = 10.0
    slip_hold_s: float = 0.02
    slip_settle_s: float = 0.05
    slip_min_normal_n: float = 50.0
    slip_mu_safety: float = 1.0
    slip_cell_m: float = 0.1
    slip_alignment_min: float = 0.8
    slip_mu_min: float = 0.1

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
        check_range(p + "slip_alignment_min", self.slip_alignment_min, -1.0, 1.0)
        check_range(p + "slip_mu_min", self.slip_mu_min, 0.0, 10.0, lo_open=True)

    @property
    def recovery(self) -> bool:
        """Whether the controller assumes the estimated friction."""
        return self.slip_recovery == "on"


@njit(cache=True)
def _median3(a: np.ndarray, m: np.ndarray, out: np.ndarray) -> None:
    """``out[k]`` = the median of ``a[i, k]`` over the rows where ``m[i]`` (componentwise)."""
    n = a.shape[0]
    buf = np.empty(n)
    for k in range(3):
        c = 0
        for i in range(n):
            if m[i]:
                buf[c] = a[i, k]
                c += 1
        b = np.sort(buf[:c])
        out[k] = b[c // 2] if c % 2 == 1 else 0.5 * (b[c // 2 - 1] + b[c // 2])


@njit(cache=True)
def _slip_kernel(
    v_base, omega, p_base, p_contacts, J_legs, qd, f_feet, normals, planned, contact, params,
    floats, ints, slipping,
):  # fmt: skip
    """One period of :class:`SlipDetector` (:func:`_slip_step`) on its packed state.

    ``params`` is ``(alpha, threshold, align_min, n_hold, n_settle, min_fn)``; ``floats`` and
    ``ints`` are the detector's state (:data:`_FLOAT_STATE`, :data:`_INT_STATE`), packed so
    that the call has few arguments. Returns the number of slipping feet.
    """
    n = p_contacts.shape[0]
    _slip_step(
        v_base, omega, p_base, p_contacts, J_legs, qd, f_feet, normals, planned, contact,
        params[0], params[1], params[2], int(params[3]), int(params[4]), params[5],
        floats[0 : 3 * n].reshape((n, 3)), floats[3 * n : 6 * n].reshape((n, 3)), ints[0:n],
        ints[n : 2 * n], floats[6 * n : 7 * n], floats[7 * n : 8 * n], slipping,
        floats[8 * n : 9 * n], floats[9 * n : 10 * n],
    )  # fmt: skip
    n_slipping = 0
    for i in range(n):
        n_slipping += slipping[i]
    return n_slipping


@njit(cache=True, inline="always")
def _slip_step(
    v_base, omega, p_base, p_contacts, J_legs, qd, f_feet, normals, planned, contact, alpha,
    threshold, align_min, n_hold, n_settle, min_fn, v_feet, v_filt, count, stance_age, speed, ratio,
    slipping, alignment, raw_speed,
):  # fmt: skip
    """Eq. (S1) per stance foot, the median of the watched feet, the filter and the hold."""
    n_legs = p_contacts.shape[0]
    watched = np.zeros(n_legs, dtype=np.bool_)
    n_watched = 0
    for i in range(n_legs):
        n0, n1, n2 = normals[i, 0], normals[i, 1], normals[i, 2]
        f0, f1, f2 = f_feet[i, 0], f_feet[i, 1], f_feet[i, 2]
        fn = f0 * n0 + f1 * n1 + f2 * n2
        ft = math.sqrt(max(f0 * f0 + f1 * f1 + f2 * f2 - fn * fn, 0.0))
        ratio[i] = ft / fn if fn > min_fn else math.nan
        alignment[i] = math.nan
        raw_speed[i] = 0.0
        if not planned[i]:
            stance_age[i] = 0
            count[i] = 0
            slipping[i] = False
            speed[i] = 0.0
            continue
        stance_age[i] += 1
        r0 = p_contacts[i, 0] - p_base[0]
        r1 = p_contacts[i, 1] - p_base[1]
        r2 = p_contacts[i, 2] - p_base[2]
        v0 = v_base[0] + omega[1] * r2 - omega[2] * r1
        v1 = v_base[1] + omega[2] * r0 - omega[0] * r2
        v2 = v_base[2] + omega[0] * r1 - omega[1] * r0
        for k in range(3):
            v0 += J_legs[i, 0, k] * qd[3 * i + k]
            v1 += J_legs[i, 1, k] * qd[3 * i + k]
            v2 += J_legs[i, 2, k] * qd[3 * i + k]
        v_feet[i, 0], v_feet[i, 1], v_feet[i, 2] = v0, v1, v2
        if contact[i]:
            watched[i] = True
            n_watched += 1
    # The feet's common motion is the base estimate's error (leg odometry spreads one foot's
    # sliding over all of them): with three or more feet on the ground, slip is a foot's
    # motion relative to the median of theirs.
    med = np.zeros(3)
    if n_watched >= 3:
        _median3(v_feet, watched, med)
    for i in range(n_legs):
        if not planned[i]:
            continue
        if not watched[i]:  # planned but not (yet, or for a moment no longer) in contact
            count[i] = 0
            slipping[i] = False
            continue
        n0, n1, n2 = normals[i, 0], normals[i, 1], normals[i, 2]
        v0, v1, v2 = v_feet[i, 0] - med[0], v_feet[i, 1] - med[1], v_feet[i, 2] - med[2]
        vn = v0 * n0 + v1 * n1 + v2 * n2
        t0, t1, t2 = v0 - vn * n0, v1 - vn * n1, v2 - vn * n2
        raw_speed[i] = math.sqrt(t0 * t0 + t1 * t1 + t2 * t2)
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
        # Kinetic friction opposes the sliding: cos of the angle between v_t and -f_t.
        fn = f_feet[i, 0] * n0 + f_feet[i, 1] * n1 + f_feet[i, 2] * n2
        g0, g1, g2 = f_feet[i, 0] - fn * n0, f_feet[i, 1] - fn * n1, f_feet[i, 2] - fn * n2
        g = math.sqrt(g0 * g0 + g1 * g1 + g2 * g2)
        if s > 0.0 and g > 0.0:
            alignment[i] = -(v_filt[i, 0] * g0 + v_filt[i, 1] * g1 + v_filt[i, 2] * g2) / (s * g)
        sliding = s > threshold and (alignment[i] >= align_min or fn <= min_fn)
        count[i] = count[i] + 1 if sliding else 0
        slipping[i] = count[i] >= n_hold


_FLOAT_STATE = (
    ("_v_feet", 3), ("_v_filt", 3), ("speed_m_s", 1), ("force_ratio", 1), ("alignment", 1),
    ("raw_speed_m_s", 1),
)  # fmt: skip
"""The detector's float state in :func:`_slip_kernel`'s buffer: name and columns per leg."""
_INT_STATE = ("_count", "_age")
"""Its integer state (consecutive sliding periods, periods in stance), in that order."""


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
        alignment: (n_legs,) cosine of the angle between the filtered sliding velocity and
            minus the estimated tangential force (1: the force opposes the sliding, as kinetic
            friction does; NaN in swing, while settling or without a force).
        raw_speed_m_s: (n_legs,) the unfiltered tangential speed of eq. (S1) (relative to
            the median), m/s.
        n_slipping: how many feet :attr:`slipping` flags.
    """

    def __init__(self, config: SlipConfig, n_legs: int, period_s: float) -> None:
        self.config = config
        self.period_s = float(period_s)
        self._alpha = 1.0 - math.exp(-2.0 * math.pi * config.slip_filter_hz * period_s)
        self._n_hold = max(1, int(round(config.slip_hold_s / period_s)))
        self._n_settle = int(round(config.slip_settle_s / period_s))
        self._floats = np.zeros(n_legs * sum(cols for _, cols in _FLOAT_STATE))
        k = 0
        for name, cols in _FLOAT_STATE:
            view = self._floats[k : k + cols * n_legs]
            setattr(self, name, view.reshape(n_legs, cols) if cols > 1 else view)
            k += cols * n_legs
        self.force_ratio[:] = np.nan
        self.alignment[:] = np.nan
        self._ints = np.zeros(len(_INT_STATE) * n_legs, dtype=np.int64)
        for j, name in enumerate(_INT_STATE):
            setattr(self, name, self._ints[j * n_legs : (j + 1) * n_legs])
        self.slipping = np.zeros(n_legs, dtype=bool)
        self.n_slipping = 0
        self._params = np.array([
            self._alpha, config.slip_speed_threshold_m_s, config.slip_alignment_min,
            self._n_hold, self._n_settle, config.slip_min_normal_n,
        ])  # fmt: skip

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
        planned_stance: np.ndarray,
        contact: np.ndarray,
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
            planned_stance: (n_legs,) bool, the planner's stance feet (a foot's stance time
                counts from the planner's flag, which does not flicker).
            contact: (n_legs,) bool, detected contact: a planned stance foot is watched only
                while in contact.
        """
        self.n_slipping = _slip_kernel(
            v_base_in_world, omega_base_in_world, p_base_in_world, p_contacts_in_world,
            J_legs_in_world, qd_joints_rad_s, f_feet_in_world, normals_in_world, planned_stance,
            contact, self._params, self._floats, self._ints, self.slipping,
        )  # fmt: skip
        return self.slipping


class FrictionBelief:
    """The friction measured where feet slipped: cells along x, one row per side (y sign).

    Args:
        config: ``slip_cell_m``, ``slip_mu_safety`` and ``slip_mu_min``.
        mu_default: the controller's friction coefficient, where nothing was measured.

    Attributes:
        mu_cells: ``{(row, k): mu}``, the friction measured (:class:`SlipMonitor`) in cell ``k``
            (``floor(x / slip_cell_m)``) of row 0 (y >= 0) or 1 (y < 0); a cell without a
            measurement is absent.
    """

    def __init__(self, config: SlipConfig, mu_default: float) -> None:
        self.config = config
        self.mu_default = float(mu_default)
        self.mu_cells: dict[tuple[int, int], float] = {}
        self._mu_feet = np.full(4, self.mu_default)

    def _cell(self, p_in_world: np.ndarray) -> tuple[int, int]:
        return (0 if p_in_world[1] >= 0.0 else 1), int(p_in_world[0] // self.config.slip_cell_m)

    def observe(self, p_in_world: np.ndarray, mu_measured: float) -> None:
        """Set the friction of the cell under a point (3,), m (NaN or <= 0 ignored)."""
        if not math.isfinite(mu_measured) or mu_measured <= 0.0:
            return
        self.mu_cells[self._cell(p_in_world)] = float(mu_measured)

    def estimate_at(self, p_in_world: np.ndarray) -> float:
        """The measured friction of the cell under a point (3,), m; NaN if none."""
        return self.mu_cells.get(self._cell(p_in_world), math.nan)

    def mu_for_feet(self, p_feet_in_world: np.ndarray) -> np.ndarray:
        """The friction the QP should assume for each foot (n, 3): the default, or less.

        ``min(mu_default, max(slip_mu_min, slip_mu_safety * estimate))`` of the cell under
        each foot.
        """
        out = self._mu_feet
        s, lo = self.config.slip_mu_safety, self.config.slip_mu_min
        for i in range(len(p_feet_in_world)):
            m = self.estimate_at(p_feet_in_world[i])
            out[i] = (
                self.mu_default if not math.isfinite(m) else min(self.mu_default, max(lo, s * m))
            )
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
        mu_estimate: (n_legs,) each slipping foot's friction estimate, the largest force ratio
            measured while it slid (NaN when the foot is not slipping or no sample counted).
        mu_assumed: (n_legs,) the friction the QP should assume per foot (the belief's).
    """

    def __init__(self, config: SlipConfig, mu_default: float, n_legs: int, period_s: float):
        self.config = config
        self.detector = SlipDetector(config, n_legs, period_s)
        self.belief = FrictionBelief(config, mu_default)
        self._max = np.zeros(n_legs)
        self._before = np.full(n_legs, np.nan)
        self.mu_estimate = np.full(n_legs, np.nan)
        self.mu_assumed = np.full(n_legs, float(mu_default))
        self._measured = False

    def update(self, est, planned_stance: np.ndarray, normals_in_world: np.ndarray) -> np.ndarray:
        """One period from an :class:`EstimatedState`; returns :attr:`mu_assumed`.

        Args:
            est: the state estimate (base and joint velocities, contacts, Jacobians, forces).
            planned_stance: (n_legs,) bool, the planner's stance feet.
            normals_in_world: (n_legs, 3) believed terrain normals under the feet.
        """
        slipping = self.detector.update(
            est.v_base_in_world, est.omega_base_in_world, est.p_base_in_world,
            est.p_contacts_in_world, est.J_legs_in_world, est.qd_joints_rad_s,
            est.f_feet_in_world, normals_in_world, planned_stance, est.contact,
        )  # fmt: skip
        if not self._measured and self.detector.n_slipping == 0:
            return self.mu_assumed  # nothing measured yet: every foot keeps the default
        self._measured = True
        det = self.detector
        ratio, align, raw = det.force_ratio, det.alignment, det.raw_speed_m_s
        a_min, v_min = self.config.slip_alignment_min, self.config.slip_speed_threshold_m_s
        for i in range(len(slipping)):
            if not slipping[i]:
                self._max[i] = 0.0
                self.mu_estimate[i] = np.nan
                continue
            # A sample of mu: the foot slides now (not the filter's memory of it) against a
            # force that opposes the sliding. The true ratio never exceeds the true mu and
            # equals it while the foot slides, so the slip's estimate is the largest sample:
            # once the QP lowers the foot's ratio, the later, smaller samples do not count.
            if math.isfinite(ratio[i]) and align[i] >= a_min and raw[i] > v_min:
                if self._max[i] == 0.0:  # the slip's first sample: what the cell held before
                    self._before[i] = self.belief.estimate_at(est.p_contacts_in_world[i])
                self._max[i] = max(self._max[i], ratio[i])
            if self._max[i] > 0.0:
                self.mu_estimate[i] = self._max[i]
                # A cell keeps the lowest of its slips' estimates: a violent slide can
                # overestimate (0.50 on the 0.35 patch), a lower one was measured there too.
                before = self._before[i]
                mu = self._max[i] if not before <= self._max[i] else before
                self.belief.observe(est.p_contacts_in_world[i], mu)
        self.mu_assumed[...] = self.belief.mu_for_feet(est.p_contacts_in_world)
        return self.mu_assumed


__all__ = ["SLIP_RECOVERY", "FrictionBelief", "SlipConfig", "SlipDetector", "SlipMonitor"]

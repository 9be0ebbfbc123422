"""Settings of the controllers: the whole-body controller's gains and QP, the baselines' gains.

These are keys of the scenario files' ``[controller]`` section (``--set controller.<key>``),
which keeps them flat beside the estimator's settings
(:class:`steepwalk.estimation.config.EstimatorConfig`) and the controller's belief errors
(:class:`steepwalk.experiments.beliefs.BeliefErrors`); the scenario loader
(:class:`steepwalk.experiments.config.ControllerConfig`) composes the three. Each class here
validates its own keys, naming them ``controller.<key>`` as the files do.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from steepwalk.validation import check_choice, check_positive_vector, check_range, fail

SECTION = "controller."
"""Prefix of these keys in the scenario files and in their error messages."""

CONTROLLER_KINDS: tuple[str, ...] = ("wbc", "joint_pd", "wbc_flat", "pd_gravity")
"""The valid ``controller.kind`` values (see :class:`ControlConfig`)."""

F_MAX_READINGS: tuple[str, ...] = ("10mg", "10m")
"""The valid ``controller.f_max_reading`` values (see :class:`WbcConfig`)."""


@dataclass(frozen=True)
class WbcConfig:
    """The whole-body controller's gains and QP settings (paper section 2, Table 1).

    Attributes:
        mu: friction coefficient the controller assumes (Table 1: 0.5).
        rate_hz: rate of the whole-body controller, Hz (1 kHz default; 133 Hz as on HyQ).
        kp_com_n_m: Kp_com diagonal, N/m, eq. (5).
        kd_com_ns_m: Kd_com diagonal, Ns/m, eq. (5).
        kp_base_nm_rad: Kp_base diagonal, Nm/rad, eq. (6).
        kd_base_nms_rad: Kd_base diagonal, Nms/rad, eq. (6).
        wrench_weights: diagonal of S, eq. (8).
        alpha: weight of the regulariser, eq. (8).
        regulariser: ``force`` (W = I), ``torque`` (section 5.3), ``tangential`` (eq. 18).
        w_tau: W_tau diagonal per leg (HAA, HFE, KFE), section 5.3.
        tangential_weights: (Kt1, Kt2) of eq. (18).
        transition_tangential_weight: eq. (18)'s tangential penalty added to the regulariser of
            a foot being loaded or unloaded (f_max below f_max_n) only, 1/N^2 (times alpha: 100
            makes it comparable with the wrench error); 0 turns it off.
        torque_limit_rows: add hard joint-torque limits to the QP (beyond the paper, which could
            not afford them in real time: 9.82 ms). Off by default, as in the paper: with them
            the groove50 walk no longer saturates (it does in 4.5 % of its cycles without), but
            the forces jump by up to 80 Nm of joint torque at the ends of unload and load, where
            the rows and the vanishing f_max meet in a weakly regularised QP
            (docs/results.md).
        torque_limit_rows_gravity: with ``torque_limit_rows``, the rows bound the whole
            feedforward torque of eq. (11), the legs' own gravity torques included
            (``|g_i - J_i^T f_i| <= tau_max``, with ``leg_gravity``); off: ``|J_i^T f_i|``
            alone, as the rows were first written (docs/torque-frontier.md).
        torque_limit_margin_nm: headroom left for the joint PD under the QP's torque rows:
            the rows bound the feedforward torques by the limit minus this, Nm.
        f_min_n: lower bound on each stance foot's normal force, N.
        f_max_n: nominal upper bound on each normal force, N (the paper: 10 m g), with
            ``f_max_reading = "10mg"``.
        f_max_reading: how section 3.2's nominal bound "10m" is read. ``10mg`` (default):
            ``f_max_n`` (8500 N, ten times HyQ's weight), which the unload/load spline crosses
            only in its last tenth. ``10m``: ten times the controller model's mass in kg, as
            newtons (868 N for HyQ, about its weight), the paper's words taken literally, so
            that the spline bounds the foot's force over the whole phase; ``f_max_n`` is then
            not used (see :meth:`nominal_f_max_n`, docs/reproduction.md).
        solver: QP solver, ``daqp`` or ``quadprog``.
        kp_stance_nm_rad, kd_stance_nms_rad: joint PD gains of stance legs, eq. (12). Table 1
            does not give them (the paper says "low"); with 30 / 2 the trunk rolled over in the
            first three-leg phase in the groove (docs/results.md), 300 / 6 holds it.
        kp_swing_nm_rad, kd_swing_nms_rad: joint PD gains of the swing leg (Table 1 K_sw, D_sw).
        pd_load_ramp_n: a stance leg's PD gains scale with its f_max up to this bound, N: a leg
            being loaded or unloaded is soft (0 turns the scaling off).
        friction_pyramid: ``inscribed`` (default) puts the pyramid's edges on the cone of
            ``mu`` (faces at ``mu / sqrt 2``), so every allowed force has ``|f_t| <= mu f_n``;
            ``circumscribed`` uses eq. (10) with ``mu`` itself, whose faces touch the cone and
            whose edges allow ``sqrt(2) mu`` (see docs/results.md for what that does). With
            ``friction_facets = N``: edges on the cone (faces at ``mu cos(pi / N)``), or faces on
            it (edges at ``mu / cos(pi / N)``).
        friction_facets: faces N of each friction pyramid, 3 to 64; 4 is eq. (10)'s square
            pyramid, 8 (default) or 16 approximate the cone within 8 % or 2 %: inscribed, the
            square loses 29 % of mu and made the three-leg stances infeasible, circumscribed it
            let the measured |f_t|/f_n reach 0.72 at mu = 0.5 (docs/results.md).
        leg_gravity: add the legs' own gravity torques to eq. (11) (exact quasi-statics);
            off is the paper's eq. (11) verbatim.
        stance_from_contact: the QP's stance set follows detected contact as well as the
            planner's intent: a foot the planner has in stance enters the QP once its contact
            is detected (from the joint torques) and stays until the planner lifts it, so a
            foot that stopped in the air (the search's workspace limit) is not loaded. Off
            (default): the planner's flags alone, as the paper (and every existing log).
    """

    mu: float = 0.5
    rate_hz: float = 1000.0
    kp_com_n_m: tuple[float, float, float] = (1000.0, 1000.0, 500.0)
    kd_com_ns_m: tuple[float, float, float] = (200.0, 200.0, 0.0)
    kp_base_nm_rad: tuple[float, float, float] = (1000.0, 1000.0, 1000.0)
    kd_base_nms_rad: tuple[float, float, float] = (200.0, 200.0, 200.0)
    wrench_weights: tuple[float, float, float, float, float, float] = (5, 5, 10, 10, 10, 10)
    alpha: float = 0.01
    regulariser: str = "torque"
    w_tau: tuple[float, float, float] = (5e-3, 50e-3, 2e-3)
    tangential_weights: tuple[float, float] = (10.0, 10.0)
    transition_tangential_weight: float = 0.0
    torque_limit_rows: bool = False
    torque_limit_rows_gravity: bool = False
    torque_limit_margin_nm: float = 15.0
    f_min_n: float = 10.0
    f_max_n: float = 8500.0
    f_max_reading: str = "10mg"
    solver: str = "daqp"
    kp_stance_nm_rad: float = 300.0
    kd_stance_nms_rad: float = 6.0
    kp_swing_nm_rad: float = 300.0
    kd_swing_nms_rad: float = 6.0
    pd_load_ramp_n: float = 500.0
    friction_pyramid: str = "inscribed"
    friction_facets: int = 8
    leg_gravity: bool = True
    stance_from_contact: bool = False

    def __post_init__(self) -> None:
        p = SECTION
        check_choice(p + "friction_pyramid", self.friction_pyramid, ("inscribed", "circumscribed"))
        nf = self.friction_facets
        if isinstance(nf, bool) or not isinstance(nf, int) or not 3 <= nf <= 64:
            fail(p + "friction_facets", nf, "must be an integer in [3, 64]")
        check_range(p + "mu", self.mu, 0.0, None, lo_open=True)
        check_range(p + "rate_hz", self.rate_hz, 10.0, 1000.0)
        check_positive_vector(p + "kp_com_n_m", self.kp_com_n_m, 3, allow_zero=True)
        check_positive_vector(p + "kd_com_ns_m", self.kd_com_ns_m, 3, allow_zero=True)
        check_positive_vector(p + "kp_base_nm_rad", self.kp_base_nm_rad, 3, allow_zero=True)
        check_positive_vector(p + "kd_base_nms_rad", self.kd_base_nms_rad, 3, allow_zero=True)
        check_positive_vector(p + "wrench_weights", self.wrench_weights, 6)
        check_range(p + "alpha", self.alpha, 0.0, None, lo_open=True)
        check_choice(p + "regulariser", self.regulariser, ("force", "torque", "tangential"))
        check_positive_vector(p + "w_tau", self.w_tau, 3)
        check_positive_vector(p + "tangential_weights", self.tangential_weights, 2)
        check_range(p + "transition_tangential_weight", self.transition_tangential_weight, 0, 1e6)
        check_range(p + "torque_limit_margin_nm", self.torque_limit_margin_nm, 0.0, 1e3)
        check_range(p + "f_min_n", self.f_min_n, 0.0, None)
        check_range(p + "f_max_n", self.f_max_n, 0.0, None, lo_open=True)
        if self.f_min_n > self.f_max_n:
            fail(
                p + "f_min_n", self.f_min_n, f"must not exceed controller.f_max_n = {self.f_max_n}"
            )
        check_choice(p + "f_max_reading", self.f_max_reading, F_MAX_READINGS)
        check_choice(p + "solver", self.solver, ("daqp", "quadprog"))
        for name in (
            "kp_stance_nm_rad",
            "kd_stance_nms_rad",
            "kp_swing_nm_rad",
            "kd_swing_nms_rad",
        ):
            check_range(p + name, getattr(self, name), 0.0, 1e5)
        check_range(p + "pd_load_ramp_n", self.pd_load_ramp_n, 0.0, 1e5)

    def nominal_f_max_n(self, mass_kg: float) -> float:
        """The nominal upper bound of each normal force, N: what f_max is splined from and to.

        Args:
            mass_kg: mass of the controller's model of the robot, kg.

        Returns:
            ``f_max_n`` for the ``10mg`` reading; ``10 * mass_kg`` (read as newtons) for
            ``10m``, section 3.2's "10m, where m is the mass of the robot" word for word.
        """
        if self.f_max_reading == "10m":
            return 10.0 * float(mass_kg)
        return self.f_max_n


@dataclass(frozen=True)
class BaselineGains:
    """Joint PD gains of the paper's baselines (section 4.2.4).

    Attributes:
        kp_joint_pd_nm_rad, kd_joint_pd_nms_rad: gains of baseline 1 (K = 500, D = 6).
        kp_pd_gravity_nm_rad, kd_pd_gravity_nms_rad: gains of baseline 3 (K = 150, D = 3).
    """

    kp_joint_pd_nm_rad: float = 500.0
    kd_joint_pd_nms_rad: float = 6.0
    kp_pd_gravity_nm_rad: float = 150.0
    kd_pd_gravity_nms_rad: float = 3.0

    def __post_init__(self) -> None:
        for f in (
            "kp_joint_pd_nm_rad",
            "kd_joint_pd_nms_rad",
            "kp_pd_gravity_nm_rad",
            "kd_pd_gravity_nms_rad",
        ):
            check_range(SECTION + f, getattr(self, f), 0.0, 1e5)


@dataclass(frozen=True)
class ControlConfig:
    """Which controller runs, with the settings of each (what :func:`make_controller` reads).

    Attributes:
        kind: ``wbc`` (the paper's controller), ``joint_pd`` (baseline 1: high-gain joint PD),
            ``wbc_flat`` (baseline 2: the WBC told theta = 0), ``pd_gravity`` (baseline 3:
            low-gain PD plus floating-base gravity compensation, eq. 15).
        wbc: the whole-body controller's settings (``wbc`` and ``wbc_flat``).
        baselines: the gains of ``joint_pd`` and ``pd_gravity``.
    """

    kind: str = "wbc"
    wbc: WbcConfig = field(default_factory=WbcConfig)
    baselines: BaselineGains = field(default_factory=BaselineGains)

    def __post_init__(self) -> None:
        check_choice(SECTION + "kind", self.kind, CONTROLLER_KINDS)


__all__ = ["CONTROLLER_KINDS", "F_MAX_READINGS", "BaselineGains", "ControlConfig", "WbcConfig"]

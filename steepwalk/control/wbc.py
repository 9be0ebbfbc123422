"""The paper's whole-body controller (section 2): CoM/attitude PD -> GRF QP -> joint torques.

Every ``1000 / rate_hz`` control periods (1 kHz by default, 133 Hz as on HyQ) it

1. computes the desired wrench about the CoM from the CoM and attitude errors (eqs. 5-6),
2. distributes it over the stance feet by the QP of eqs. (7)-(10) with the friction pyramids of
   the controller's believed terrain normals, its ``mu`` and the planner's normal-force bounds
   (``f_max`` splined to 0 to unload a leg, section 3.2), regularised by the configured ``W``,
3. maps the forces to feedforward torques (eq. 11, plus the legs' own gravity, see
   :mod:`steepwalk.control.torque_map`);

and at every period it adds the joint PD of eq. (12) (low stance gains, K_sw / D_sw on a leg the
planner does not have in stance). The feedforward part is held between QP updates, as a 1 kHz
torque loop under a slower whole-body controller would.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from steepwalk.control.centroidal_pd import CentroidalPD, wrench_kernel
from steepwalk.control.config import WbcConfig
from steepwalk.control.controller import Controller
from steepwalk.control.grf_qp import GrfQp, GrfStatus
from steepwalk.control.grf_workspace import TorqueBounds
from steepwalk.control.regularisers import (
    TORQUE_WEIGHT_EPS,
    _torque_weight_kernel,
    tangential_weight,
)
from steepwalk.control.torque_map import _feedforward_kernel, _joint_pd_kernel
from steepwalk.robot.legs import N_LEGS

_STATUS_CODE = {GrfStatus.OPTIMAL: 0, GrfStatus.BEST_EFFORT: 1, GrfStatus.FALLBACK: 2}
_VERTICAL = np.array([0.0, 0.0, 1.0])


@njit(cache=True)
def _joint_gains_kernel(stance, f_max, ramp, kp_stance, kd_stance, kp_swing, kd_swing, kp, kd):
    """Eq. (12)'s gains per joint: stance legs' scaled by ``min(1, f_max / ramp)`` (ramp > 0)."""
    for leg in range(stance.shape[0]):
        scale = 1.0
        if ramp > 0:
            scale = f_max[leg] / ramp
            if scale >= 1.0:  # min(1, .), NaN kept as np.minimum does
                scale = 1.0
        for j in range(3):
            k = 3 * leg + j
            if stance[leg]:
                kp[k], kd[k] = kp_stance * scale, kd_stance * scale
            else:
                kp[k], kd[k] = kp_swing, kd_swing


@njit(cache=True)
def stance_views(buffer, c):
    """The views of a :class:`StanceData` buffer for ``c`` stance legs (the one layout).

    Returns:
        ``(p_feet_rel_com (c, 3), normals (c, 3), J_legs (c, 3, 3), f_max_n (c,),
        W_torque (3c, 3c))``, views of ``buffer`` ((16 c + 9 c^2,)).
    """
    n = 3 * c
    return (
        buffer[0:n].reshape(c, 3),
        buffer[n : 2 * n].reshape(c, 3),
        buffer[2 * n : 5 * n].reshape(c, 3, 3),
        buffer[5 * n : 5 * n + c],
        buffer[5 * n + c : 5 * n + c + n * n].reshape(n, n),
    )


@njit(cache=True)
def _stance_kernel(
    com, com_vel, R, omega, com_des, com_vel_des, com_acc_des, R_des, omega_des, pd_gains,
    pd_out, legs, p_contacts, normals_all, J_all, f_max_all, w_tau, eps, stance_buffer,
):  # fmt: skip
    """Everything before the QP in one call: the desired wrench and the stance feet's QP data.

    Args:
        com: estimated CoM (3,), m, world frame.
        com_vel: estimated CoM velocity (3,), m/s, world frame.
        R: estimated trunk orientation, base to world (3, 3).
        omega: estimated trunk angular velocity (3,), rad/s, world axes.
        com_des: desired CoM (3,), m, world frame.
        com_vel_des: desired CoM velocity (3,), m/s, world frame.
        com_acc_des: desired CoM acceleration (3,), m/s^2, world frame.
        R_des: desired trunk orientation, base to world (3, 3).
        omega_des: desired trunk angular velocity (3,), rad/s, world axes.
        pd_gains: eqs. (5)-(6)'s packed mass and gains (13,)
            (:func:`~steepwalk.control.centroidal_pd.wrench_kernel`).
        pd_out: their packed outputs (12,), written; ``pd_out[:6]`` is the wrench ``b``.
        legs: (c,) indices of the stance legs, ascending.
        p_contacts: (4, 3) every leg's contact point, m, world frame.
        normals_all: (4, 3) every leg's unit contact normal, world frame.
        J_all: (4, 3, 3) every leg's Jacobian, joint rates to contact-point velocity, world axes.
        f_max_all: (4,) every leg's upper normal-force bound, N.
        w_tau: section 5.3's torque weights, (1, 3) or (c, 3), 1/Nm^2; (0, 3) skips ``W``
            (another regulariser is configured).
        eps: multiple of the identity added to ``W``.
        stance_buffer: a :class:`StanceData` buffer for c legs, written: the stance legs'
            ``p_contact - com`` (m, world frame), normals, Jacobians and bounds gathered, and
            ``W = blockdiag(J_i W_tau J_i^T) + eps I`` (see :func:`stance_views`).

    Returns:
        False if a ``W_tau`` entry is <= 0 (``W`` is then not written), else True.
    """
    wrench_kernel(
        com, com_vel, R, omega, com_des, com_vel_des, com_acc_des, R_des, omega_des, pd_gains,
        pd_out,
    )  # fmt: skip
    p, normals, J, f_max, W = stance_views(stance_buffer, legs.shape[0])
    for i in range(legs.shape[0]):
        leg = legs[i]
        f_max[i] = f_max_all[leg]
        for k in range(3):
            p[i, k] = p_contacts[leg, k] - com[k]
            normals[i, k] = normals_all[leg, k]
            for j in range(3):
                J[i, k, j] = J_all[leg, k, j]
    if w_tau.shape[0] == 0:
        return True
    W[...] = 0.0
    return _torque_weight_kernel(J, w_tau, eps, W)


@njit(cache=True)
def _post_qp_kernel(legs, forces, J_all, g_joints, f_des, tau_ff) -> None:
    """Scatter the stance feet's forces into ``f_des`` (zero elsewhere), then eq. (11)."""
    f_des[...] = 0.0
    for i in range(legs.shape[0]):
        for k in range(3):
            f_des[legs[i], k] = forces[i, k]
    _feedforward_kernel(J_all, f_des, g_joints, tau_ff)


@njit(cache=True)
def _joint_torque_kernel(
    stance, f_max, ramp, kp_stance, kd_stance, kp_swing, kd_swing, kp, kd, q, qd, q_des, qd_des,
    tau_pd,
):  # fmt: skip
    """Eq. (12) with the load-scaled stance gains of :func:`_joint_gains_kernel`."""
    _joint_gains_kernel(stance, f_max, ramp, kp_stance, kd_stance, kp_swing, kd_swing, kp, kd)
    _joint_pd_kernel(q, qd, q_des, qd_des, kp, kd, tau_pd)


class StanceFeet(NamedTuple):
    """The stance legs of one set of stance flags.

    Attributes:
        legs: (c,) indices of the stance legs in :data:`~steepwalk.robot.legs.LEGS` order.
        key: a small hashable key of the set, for the QP's last good solution of that stance.
    """

    legs: np.ndarray
    key: int


class StanceData:
    """The stance feet's QP inputs for ``c`` contacts, rewritten every QP cycle.

    The arrays are views of one buffer (:func:`stance_views`), the compiled kernel's argument.

    Attributes:
        buffer: (16 c + 9 c^2,) the storage of the arrays below.
        p_feet_rel_com: (c, 3) contact point minus CoM, m, world frame.
        normals: (c, 3) unit contact normals, world frame.
        J_legs: (c, 3, 3) leg Jacobians, joint rates to contact-point velocity, world axes.
        f_max_n: (c,) upper bounds of the normal forces, N.
        W_torque: (3c, 3c) the torque regulariser of section 5.3 (when it is the one used).
    """

    def __init__(self, c: int) -> None:
        self.buffer = np.zeros(16 * c + 9 * c * c)
        (self.p_feet_rel_com, self.normals, self.J_legs, self.f_max_n,
         self.W_torque) = stance_views(self.buffer, c)  # fmt: skip


class WholeBodyController(Controller):
    """GRF-optimising whole-body controller of section 2.

    Args:
        cfg: the controller configuration (Table 1 defaults).
        mass_kg: total mass of the controller's model, kg.
        torque_limit_nm: (12,) actuator limits (saturation and optional QP rows), or None.
        vertical_normals: tell the QP every normal is vertical (baseline 2, "theta = 0").
    """

    name = "wbc"

    def __init__(
        self,
        cfg: WbcConfig,
        mass_kg: float,
        torque_limit_nm: np.ndarray | None,
        vertical_normals: bool = False,
    ) -> None:
        super().__init__(torque_limit_nm)
        self.cfg = cfg
        self.pd = CentroidalPD(
            mass_kg, cfg.kp_com_n_m, cfg.kd_com_ns_m, cfg.kp_base_nm_rad, cfg.kd_base_nms_rad
        )
        self.qp = GrfQp(
            S=np.asarray(cfg.wrench_weights, dtype=float),
            alpha=cfg.alpha,
            solver=cfg.solver,
            facets=cfg.friction_facets,
            inscribed=(cfg.friction_pyramid == "inscribed"),
        )
        self.decimation = max(1, int(round(1000.0 / cfg.rate_hz)))
        self.vertical_normals = vertical_normals
        self.leg_gravity = cfg.leg_gravity
        self.tau_max = None
        if cfg.torque_limit_rows and torque_limit_nm is not None:
            limit = np.asarray(torque_limit_nm, dtype=float) - cfg.torque_limit_margin_nm
            self.tau_max = np.maximum(limit, 0.0).reshape(N_LEGS, 3)
        self._k = 0
        self._stance_cache: dict[bytes, StanceFeet] = {}
        self._vertical = np.tile(_VERTICAL, (N_LEGS, 1))
        self._w_tau = np.asarray(cfg.w_tau, dtype=float)
        # The torque regulariser's W is computed with the stance data; (0, 3): another one.
        self._w_tau_rows = self._w_tau.reshape(-1, 3) if cfg.regulariser == "torque" else (
            np.zeros((0, 3)))  # fmt: skip
        self._kp = np.empty(3 * N_LEGS)
        self._kd = np.empty(3 * N_LEGS)
        self._stance_data: dict[int, StanceData] = {}
        self._no_penalty = not cfg.transition_tangential_weight > 0
        self._f_max_nominal_n = cfg.nominal_f_max_n(mass_kg)
        self.last_result = None
        self.stance_from_contact = cfg.stance_from_contact
        self.qp_stance = np.zeros(N_LEGS, dtype=bool)  # the stance set of the last QP
        self.contact_mu: np.ndarray | None = None  # per-leg mu (slip recovery); None: cfg.mu

    def _qp_stance(self, planned: np.ndarray, contact: np.ndarray) -> np.ndarray:
        """The feet the QP loads (4,): the planner's intent, or with ``stance_from_contact``.

        With ``stance_from_contact``: the planned feet whose contact has been detected since
        the planner put them down. Latched rather than ``planned & contact``: a foot being
        loaded starts from ``f_min`` and an unloading one ends near zero, both below the
        contact threshold, so a plain conjunction would drop a foot the QP is loading (and
        never load it).
        """
        if not self.stance_from_contact:
            return planned
        latched = self.qp_stance
        latched |= planned & contact
        latched &= planned
        return latched

    def assume_friction(self, mu_per_leg: np.ndarray | None) -> None:
        """Make the QP assume ``mu_per_leg`` (N_LEGS,) per foot; None: ``cfg.mu`` for all.

        Slip recovery (docs/ice.md) lowers the friction of a foot on a patch it measured;
        the array is read, not copied, at every QP cycle.
        """
        self.contact_mu = mu_per_leg

    def _stance_feet(self, stance: np.ndarray) -> StanceFeet:
        """The stance legs of the planner's flags (cached per set of flags)."""
        raw = stance.tobytes()  # the cheapest hashable view of the flags
        hit = self._stance_cache.get(raw)
        if hit is None:
            key = int(np.packbits(stance, bitorder="little")[0])
            hit = self._stance_cache[raw] = StanceFeet(np.flatnonzero(stance), key)
        return hit

    def _regulariser(self, data: StanceData) -> np.ndarray | None:
        """The ``W`` of eq. (8): the configured regulariser, plus eq. (18)'s transition penalty.

        The penalty (``transition_tangential_weight``) acts on the feet being loaded or unloaded
        (``f_max`` below its nominal value) alone.
        """
        kind = self.cfg.regulariser
        if kind == "torque" and self._no_penalty:
            return data.W_torque
        W = None
        if kind == "torque":
            W = data.W_torque
        elif kind == "tangential":
            W = tangential_weight(data.normals, *self.cfg.tangential_weights)
        k = self.cfg.transition_tangential_weight
        if not k > 0:
            return W
        f_max, normals = data.f_max_n, data.normals
        loading = f_max < self._f_max_nominal_n
        if loading.any():
            # A foot being loaded or unloaded carries little normal force, so a few newtons of
            # difference between the QP's force and the contact's make a large |f_t|/f_n: keep
            # its force near the normal with eq. (18)'s tangential penalty on that foot alone.
            if W is None:
                W = np.eye(3 * len(f_max))
            else:
                W = W.copy()
            for i in np.flatnonzero(loading):
                n = normals[i]
                W[3 * i : 3 * i + 3, 3 * i : 3 * i + 3] += k * (np.eye(3) - np.outer(n, n))
        return W

    def _torque_bounds(self, legs: np.ndarray, est) -> np.ndarray | TorqueBounds:
        """The stance legs' torque-row bounds: on ``-J^T f``, or on ``g - J^T f`` (eq. 11).

        ``+-tau_max`` bounds the rows ``-J_i^T f_i`` by default; with
        ``torque_limit_rows_gravity`` the bounds move by the legs' gravity torques ``g_i`` so
        that the whole feedforward of eq. (11) stays within ``+-tau_max``.
        """
        tau_max = self.tau_max[legs]
        if self.cfg.torque_limit_rows_gravity and self.leg_gravity:
            return TorqueBounds.around(tau_max, est.g_joints_nm.reshape(N_LEGS, 3)[legs])
        return tau_max

    def _solve_forces(self, est, ref) -> None:
        """The desired wrench, the QP over the stance feet, eq. (11)'s feedforward torques."""
        legs, key = self._stance_feet(self._qp_stance(ref.stance, est.contact))
        c = legs.size
        data = self._stance_data.get(c) or self._stance_data.setdefault(c, StanceData(c))
        pd, cfg = self.pd, self.cfg
        ok = _stance_kernel(
            est.com_in_world, est.com_vel_in_world, est.R_base_to_world, est.omega_base_in_world,
            ref.com_in_world, ref.com_vel_in_world, ref.com_acc_in_world, ref.R_base_to_world_des,
            ref.omega_des_in_world, pd.gains, pd.out, legs, est.p_contacts_in_world,
            self._vertical if self.vertical_normals else ref.normals_in_world,
            est.J_legs_in_world, ref.f_max_n, self._w_tau_rows, TORQUE_WEIGHT_EPS, data.buffer,
        )  # fmt: skip
        if not ok:
            raise ValueError(f"w_tau must be > 0 for every joint, got {cfg.w_tau}")
        forces = self.f_des_in_world  # unused without a stance foot
        if c:
            torque_rows = self.tau_max is not None
            res = self.qp.solve(
                data.p_feet_rel_com,
                data.normals,
                pd.wrench,
                # The QP puts faces (circumscribed) or edges (inscribed) on mu.
                cfg.mu if self.contact_mu is None else self.contact_mu[legs],
                cfg.f_min_n,
                data.f_max_n,
                W=self._regulariser(data),
                J_legs=data.J_legs if torque_rows else None,
                tau_max=self._torque_bounds(legs, est) if torque_rows else None,
                stance=key,
            )
            self.last_result = res
            self.last_qp_status_code = _STATUS_CODE.get(res.status, 2)
            self.qp_solve_us.append(res.total_time_s * 1e6)
            forces = res.forces
        _post_qp_kernel(
            legs, forces, est.J_legs_in_world, est.g_joints_nm if self.leg_gravity else None,
            self.f_des_in_world, self.tau_ff_nm,
        )  # fmt: skip

    def compute(self, est, ref) -> None:
        """QP forces at the WBC rate, joint PD every period."""
        if self._k % self.decimation == 0:
            self._solve_forces(est, ref)
        self._k += 1
        # A stance leg's stiffness follows its load: a foot that is being loaded or unloaded
        # can take little tangential force before it slides, and the PD's response to the
        # trunk's tracking error is mostly tangential at the foot.
        cfg = self.cfg
        _joint_torque_kernel(
            ref.stance, ref.f_max_n, cfg.pd_load_ramp_n, cfg.kp_stance_nm_rad,
            cfg.kd_stance_nms_rad, cfg.kp_swing_nm_rad, cfg.kd_swing_nms_rad, self._kp, self._kd,
            est.q_joints_rad, est.qd_joints_rad_s, ref.q_joints_des, ref.qd_joints_des,
            self.tau_pd_nm,
        )  # fmt: skip

    def qp_counts(self) -> dict:
        """Solves, best efforts and fallbacks of the QP so far."""
        return {
            "solves": self.qp.n_solves,
            "best_effort": self.qp.n_best_effort,
            "fallback": self.qp.n_fallback,
        }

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

import math
import time

import numpy as np
from numba import njit

from steepwalk.control.centroidal_pd import CentroidalPD, _wrench_kernel
from steepwalk.control.config import WbcConfig
from steepwalk.control.controller import Controller
from steepwalk.control.grf_qp import GrfQp, GrfStatus, _build_kernel, normal_force_lower_bound
from steepwalk.control.regularisers import (
    TORQUE_WEIGHT_EPS,
    _torque_weight_kernel,
    joint_torque_weight,
    tangential_weight,
)
from steepwalk.control.torque_map import _feedforward_kernel, _joint_pd_kernel, feedforward_torques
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
def _differs(a: float, b: float) -> bool:
    """True unless ``a`` and ``b`` are the same float to the bit (NaN always differs)."""
    return not (a == b and math.copysign(1.0, a) == math.copysign(1.0, b))


_H_CHANGED, _BOUNDS_CHANGED, _NORMALS_CHANGED, _BAD_W_TAU = 1, 2, 4, 8


@njit(cache=True)
def _pre_qp_kernel(
    com, com_vel, R, omega, com_des, com_vel_des, com_acc_des, R_des, omega_des, mass, kp_com,
    kd_com, kp_base, kd_base, wrench, com_error, orientation_error, idx, p_contacts, normals_all,
    J_all, f_max_all, f_min, w_tau, eps, p, normals, J, W, W_new, NS, Rw, B, alpha, H, g, upper_fn,
    lower_fn, force,
):  # fmt: skip
    """Everything before the QP in one call: the wrench, the stance's data, W, H, g and bounds.

    The wrench ``b`` of eqs. (5)-(6) (:func:`~steepwalk.control.centroidal_pd._wrench_kernel`);
    the stance feet's ``p = p_contact - com``, normals, Jacobians and ``f_max`` gathered by
    ``idx``; the torque regulariser ``W`` of section 5.3 (``_torque_weight_kernel``); ``H`` and
    ``g`` (``_build_kernel``) when ``p`` or ``W`` changed to the bit (or ``force``), otherwise
    neither (the caller then sets ``g``); the normal bounds ``upper = f_max``,
    ``lower = min(f_min, f_max)`` rewritten only when they changed.

    Returns:
        Flags: ``_H_CHANGED``, ``_BOUNDS_CHANGED``, ``_NORMALS_CHANGED`` (the pyramid rows must be
        rebuilt), ``_BAD_W_TAU`` (a W_tau entry <= 0, nothing past W written).
    """
    _wrench_kernel(
        com, com_vel, R, omega, com_des, com_vel_des, com_acc_des, R_des, omega_des, mass,
        kp_com, kd_com, kp_base, kd_base, wrench, com_error, orientation_error,
    )  # fmt: skip
    flags = 0
    new_p = force
    new_n = force
    for i in range(idx.shape[0]):
        leg = idx[i]
        for k in range(3):
            v = p_contacts[leg, k] - com[k]
            new_p = new_p or _differs(v, p[i, k])
            p[i, k] = v
            v = normals_all[leg, k]
            new_n = new_n or _differs(v, normals[i, k])
            normals[i, k] = v
            for j in range(3):
                J[i, k, j] = J_all[leg, k, j]
    W_new[...] = 0.0
    if not _torque_weight_kernel(J, w_tau, eps, W_new):
        return _BAD_W_TAU
    new_W = False
    for r in range(W.shape[0]):
        for c in range(W.shape[1]):
            v = W_new[r, c]
            new_W = new_W or _differs(v, W[r, c])
            W[r, c] = v
    if new_p or new_W:
        _build_kernel(p, NS, Rw, B, W, alpha, H, True, wrench, g)
        flags |= _H_CHANGED
    if new_n:
        flags |= _NORMALS_CHANGED
    new_b = force
    for i in range(idx.shape[0]):
        up = f_max_all[idx[i]]
        lo = normal_force_lower_bound(f_min, up)
        new_b = new_b or _differs(up, upper_fn[i]) or _differs(lo, lower_fn[i])
    if new_b:
        for i in range(idx.shape[0]):
            up = f_max_all[idx[i]]
            upper_fn[i] = up
            lower_fn[i] = normal_force_lower_bound(f_min, up)
        flags |= _BOUNDS_CHANGED
    return flags


@njit(cache=True)
def _post_qp_kernel(idx, forces, J_all, g_joints, f_des, tau_ff) -> None:
    """Scatter the stance feet's forces into ``f_des`` (zero elsewhere), then eq. (11)."""
    f_des[...] = 0.0
    for i in range(idx.shape[0]):
        for k in range(3):
            f_des[idx[i], k] = forces[i, k]
    _feedforward_kernel(J_all, f_des, g_joints, tau_ff)


@njit(cache=True)
def _joint_torque_kernel(
    stance, f_max, ramp, kp_stance, kd_stance, kp_swing, kd_swing, kp, kd, q, qd, q_des, qd_des,
    tau_pd,
):  # fmt: skip
    """Eq. (12) with the load-scaled stance gains of :func:`_joint_gains_kernel`."""
    _joint_gains_kernel(stance, f_max, ramp, kp_stance, kd_stance, kp_swing, kd_swing, kp, kd)
    _joint_pd_kernel(q, qd, q_des, qd_des, kp, kd, tau_pd)


class _FastBuffers:
    """The fast path's per-contact-count buffers, around the QP's own workspace."""

    def __init__(self, qp: GrfQp, c: int) -> None:
        self.ws = ws = qp.workspace(c, False)
        ws.use_weights(qp._s_diag, qp._S, qp.alpha)
        n = 3 * c
        self.p = np.zeros((c, 3))
        self.normals = np.zeros((c, 3))
        self.J = np.zeros((c, 3, 3))
        self.W = np.zeros((n, n))
        self.W_new = np.zeros((n, n))
        self.fresh = True  # the first solve rewrites everything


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
        self._stance_cache: dict[bytes, tuple[np.ndarray, int, bool]] = {}
        self._vertical = np.tile(_VERTICAL, (N_LEGS, 1))
        self._w_tau = np.asarray(cfg.w_tau, dtype=float)
        self._kp = np.empty(3 * N_LEGS)
        self._kd = np.empty(3 * N_LEGS)
        self.last_result = None
        # The common case (torque regulariser, no transition penalty, no torque rows) has a
        # compiled fast path; anything else goes through the validated general one.
        self.fast_path = (
            cfg.regulariser == "torque"
            and not cfg.transition_tangential_weight > 0
            and self.tau_max is None
        )
        self._w_tau_rows = self._w_tau.reshape(-1, 3)
        self._fast: dict[int, _FastBuffers] = {}

    def _stance_index(self, stance: np.ndarray) -> tuple[np.ndarray, int, bool]:
        """Indices of the stance feet, a small key for the QP's fallback memory, all-four flag."""
        raw = stance.tobytes()  # the cheapest hashable view of the flags
        hit = self._stance_cache.get(raw)
        if hit is None:
            key = int(np.packbits(stance, bitorder="little")[0])
            idx = np.flatnonzero(stance)
            hit = self._stance_cache[raw] = (idx, key, idx.size == N_LEGS)
        return hit

    def _regulariser(
        self, J_legs: np.ndarray, normals: np.ndarray, f_max: np.ndarray
    ) -> np.ndarray | None:
        kind = self.cfg.regulariser
        W = None
        if kind == "torque":
            W = joint_torque_weight(J_legs, self._w_tau)
        elif kind == "tangential":
            W = tangential_weight(normals, *self.cfg.tangential_weights)
        k = self.cfg.transition_tangential_weight
        loading = f_max < self.cfg.f_max_n if k > 0 else None
        if k > 0 and loading.any():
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

    def _solve_forces_fast(self, est, ref) -> None:
        """:meth:`_solve_forces_general` for the common case, in two compiled calls."""
        t0 = time.perf_counter_ns()
        idx, key, _ = self._stance_index(ref.stance)
        c = idx.size
        if c:
            buf = self._fast.get(c) or self._fast.setdefault(c, _FastBuffers(self.qp, c))
            ws, pd, cfg = buf.ws, self.pd, self.cfg
            normals_all = self._vertical if self.vertical_normals else ref.normals_in_world
            flags = _pre_qp_kernel(
                est.com_in_world, est.com_vel_in_world, est.R_base_to_world,
                est.omega_base_in_world, ref.com_in_world, ref.com_vel_in_world,
                ref.com_acc_in_world, ref.R_base_to_world_des, ref.omega_des_in_world, pd.mass_kg,
                pd.kp_com, pd.kd_com, pd.kp_base, pd.kd_base, pd.wrench, pd.com_error_m,
                pd.orientation_error_rad, idx, est.p_contacts_in_world, normals_all,
                est.J_legs_in_world, ref.f_max_n, cfg.f_min_n, self._w_tau_rows,
                TORQUE_WEIGHT_EPS, buf.p, buf.normals, buf.J, buf.W, buf.W_new, ws.NS, ws.Rw,
                ws.B, self.qp.alpha, ws.H, ws.g, ws.upper_fn, ws.lower_fn, buf.fresh,
            )  # fmt: skip
            if flags & _BAD_W_TAU:
                raise ValueError(f"w_tau must be > 0 for every joint, got {cfg.w_tau}")
            buf.fresh = False
            problem = ws.problem
            if flags & _H_CHANGED:
                problem.H_revision += 1
            else:
                np.dot(pd.wrench, ws.NSA, out=ws.g)  # g = -A^T S b, as GrfQp's build does
            if flags & _BOUNDS_CHANGED:
                problem.bounds_revision += 1
            if flags & _NORMALS_CHANGED:
                ws._build_rows(buf.normals, cfg.mu)
                problem.C_revision += 1
            ws.forget_keys()  # GrfQp.solve must not trust its keys after this build
            res = self.qp.solve_built(ws, buf.normals, pd.wrench, key, t0)
            self.last_result = res
            self.last_qp_status_code = _STATUS_CODE.get(res.status, 2)
            self.qp_solve_us.append(res.total_time_s * 1e6)
            forces = res.forces
        else:
            pd = self.pd
            pd.update(
                est.com_in_world, est.com_vel_in_world, est.R_base_to_world,
                est.omega_base_in_world, ref.com_in_world, ref.com_vel_in_world,
                ref.com_acc_in_world, ref.R_base_to_world_des, ref.omega_des_in_world,
            )  # fmt: skip
            forces = self.f_des_in_world  # unused: no stance foot
        _post_qp_kernel(
            idx, forces, est.J_legs_in_world, est.g_joints_nm if self.leg_gravity else None,
            self.f_des_in_world, self.tau_ff_nm,
        )  # fmt: skip

    def _solve_forces(self, est, ref) -> None:
        if self.fast_path:
            self._solve_forces_fast(est, ref)
        else:
            self._solve_forces_general(est, ref)

    def _solve_forces_general(self, est, ref) -> None:
        R = est.R_base_to_world
        wrench = self.pd.update(
            est.com_in_world,
            est.com_vel_in_world,
            R,
            est.omega_base_in_world,
            ref.com_in_world,
            ref.com_vel_in_world,
            ref.com_acc_in_world,
            ref.R_base_to_world_des,
            ref.omega_des_in_world,
        )
        idx, key, all_feet = self._stance_index(ref.stance)
        self.f_des_in_world[:] = 0.0
        if idx.size:
            if all_feet:  # whole arrays: no fancy-indexing copies
                p_rel = est.p_contacts_in_world - est.com_in_world
                normals = ref.normals_in_world
                J = est.J_legs_in_world
                f_max = ref.f_max_n
            else:
                p_rel = est.p_contacts_in_world[idx] - est.com_in_world
                normals = np.ascontiguousarray(ref.normals_in_world[idx])
                J = est.J_legs_in_world[idx]
                f_max = ref.f_max_n[idx]
            if self.vertical_normals:
                normals = self._vertical[: idx.size]
            res = self.qp.solve(
                p_rel,
                normals,
                wrench,
                self.cfg.mu,  # the QP puts faces (circumscribed) or edges (inscribed) on mu
                self.cfg.f_min_n,
                f_max,
                W=self._regulariser(J, normals, f_max),
                J_legs=J if self.tau_max is not None else None,
                tau_max=self.tau_max[idx] if self.tau_max is not None else None,
                stance=key,
            )
            self.f_des_in_world[idx] = res.forces
            self.last_result = res
            self.last_qp_status_code = _STATUS_CODE.get(res.status, 2)
            self.qp_solve_us.append(res.total_time_s * 1e6)
        feedforward_torques(
            est.J_legs_in_world,
            self.f_des_in_world,
            est.g_joints_nm if self.leg_gravity else None,
            out=self.tau_ff_nm,
        )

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

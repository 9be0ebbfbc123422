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

import numpy as np
from numba import njit

from steepwalk.control.centroidal_pd import CentroidalPD
from steepwalk.control.controller import Controller
from steepwalk.control.grf_qp import GrfQp, GrfStatus
from steepwalk.control.regularisers import joint_torque_weight, tangential_weight
from steepwalk.control.torque_map import feedforward_torques, joint_pd
from steepwalk.experiments.config import ControllerConfig
from steepwalk.robot.legs import N_LEGS
from steepwalk.smallmath import congruence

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


class WholeBodyController(Controller):
    """GRF-optimising whole-body controller of section 2.

    Args:
        cfg: the controller configuration (Table 1 defaults).
        mass_kg: total mass of the controller's model, kg.
        I_com_in_base: (3, 3) centroidal rotational inertia in base axes, kg m^2 (the ``I_G``
            of eq. 7), rotated into the world every cycle.
        torque_limit_nm: (12,) actuator limits (saturation and optional QP rows), or None.
        vertical_normals: tell the QP every normal is vertical (baseline 2, "theta = 0").
    """

    name = "wbc"

    def __init__(
        self,
        cfg: ControllerConfig,
        mass_kg: float,
        I_com_in_base: np.ndarray,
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
        self.I_com_in_base = np.asarray(I_com_in_base, dtype=float)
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
        self._I_world = np.empty((3, 3))
        self.last_result = None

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
        loading = f_max < self.cfg.f_max_n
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

    def _solve_forces(self, est, ref) -> None:
        R = est.R_base_to_world
        I_world = congruence(R, self.I_com_in_base, self._I_world)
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
            I_world,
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
        _joint_gains_kernel(
            ref.stance, ref.f_max_n, cfg.pd_load_ramp_n, cfg.kp_stance_nm_rad,
            cfg.kd_stance_nms_rad, cfg.kp_swing_nm_rad, cfg.kd_swing_nms_rad, self._kp, self._kd,
        )  # fmt: skip
        joint_pd(
            est.q_joints_rad,
            est.qd_joints_rad_s,
            ref.q_joints_des,
            ref.qd_joints_des,
            self._kp,
            self._kd,
            out=self.tau_pd_nm,
        )

    def qp_counts(self) -> dict:
        """Solves, best efforts and fallbacks of the QP so far."""
        return {
            "solves": self.qp.n_solves,
            "best_effort": self.qp.n_best_effort,
            "fallback": self.qp.n_fallback,
        }

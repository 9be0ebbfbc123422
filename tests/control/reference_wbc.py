"""The whole-body controller's QP cycle written plainly in NumPy, to check the compiled one.

:class:`ReferenceWbc` does what :meth:`WholeBodyController._solve_forces` does, step by step
with the package's public functions: the wrench of eqs. (5)-(6) (:class:`CentroidalPD`), the
stance feet's data gathered by fancy indexing, the regulariser from
:mod:`steepwalk.control.regularisers` plus eq. (18)'s transition penalty, the QP
(:class:`GrfQp` built from the same configuration) and eq. (11) (:func:`feedforward_torques`).
"""

from __future__ import annotations

import numpy as np

from steepwalk.control.centroidal_pd import CentroidalPD
from steepwalk.control.grf_qp import GrfQp
from steepwalk.control.regularisers import joint_torque_weight, tangential_weight
from steepwalk.control.torque_map import feedforward_torques


class ReferenceWbc:
    """The QP cycle of the whole-body controller for ``cfg`` (a ``WbcConfig``).

    Args:
        cfg: the controller configuration.
        mass_kg: the controller model's mass, kg.
        tau_max: (4, 3) the QP's torque-row limits, Nm, or None.
        vertical_normals: every normal told vertical (baseline 2).
    """

    def __init__(self, cfg, mass_kg: float, tau_max, vertical_normals: bool = False) -> None:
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
        self.tau_max = tau_max
        self.vertical_normals = vertical_normals

    def regulariser(self, J: np.ndarray, normals: np.ndarray, f_max: np.ndarray):
        """``W``: the configured regulariser, plus the transition penalty on loading feet."""
        cfg = self.cfg
        W = None
        if cfg.regulariser == "torque":
            W = joint_torque_weight(J, np.asarray(cfg.w_tau, dtype=float))
        elif cfg.regulariser == "tangential":
            W = tangential_weight(normals, *cfg.tangential_weights)
        k = cfg.transition_tangential_weight
        loading = f_max < cfg.f_max_n
        if k > 0 and loading.any():
            W = np.eye(3 * len(f_max)) if W is None else W.copy()
            for i in np.flatnonzero(loading):
                n = normals[i]
                W[3 * i : 3 * i + 3, 3 * i : 3 * i + 3] += k * (np.eye(3) - np.outer(n, n))
        return W

    def forces_and_torques(self, est, ref, leg_gravity: bool = True):
        """``(f_des (4, 3) N, tau_ff (12,) Nm, the GrfResult or None)`` of one QP cycle."""
        wrench = self.pd.update(
            est.com_in_world, est.com_vel_in_world, est.R_base_to_world,
            est.omega_base_in_world, ref.com_in_world, ref.com_vel_in_world,
            ref.com_acc_in_world, ref.R_base_to_world_des, ref.omega_des_in_world,
        )  # fmt: skip
        idx = np.flatnonzero(ref.stance)
        f_des = np.zeros((4, 3))
        res = None
        if idx.size:
            p_rel = est.p_contacts_in_world[idx] - est.com_in_world
            normals = np.ascontiguousarray(ref.normals_in_world[idx])
            if self.vertical_normals:
                normals = np.tile([0.0, 0.0, 1.0], (idx.size, 1))
            J = est.J_legs_in_world[idx]
            f_max = ref.f_max_n[idx]
            res = self.qp.solve(
                p_rel, normals, wrench, self.cfg.mu, self.cfg.f_min_n, f_max,
                W=self.regulariser(J, normals, f_max),
                J_legs=J if self.tau_max is not None else None,
                tau_max=self.tau_max[idx] if self.tau_max is not None else None,
                stance=int(np.packbits(ref.stance, bitorder="little")[0]),
            )  # fmt: skip
            f_des[idx] = res.forces
        g = est.g_joints_nm if leg_gravity else None
        return f_des, feedforward_torques(est.J_legs_in_world, f_des, g), res

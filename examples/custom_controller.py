"""Your own controller driving the MuJoCo backend: joint PD plus a static feed-forward.

The controller reads only what the robot measures (:class:`~steepwalk.api.Observation`:
encoders, torque sensors, IMU) and returns 12 joint torques each 1 ms. It holds HyQ's start
stance in the 50 deg groove of ``stand50``: a joint PD (the paper's baseline gains, K = 500
Nm/rad, D = 6 Nms/rad) around the start joint angles, plus the torques that carry the robot's
weight, computed once from the model at the start stance: ``tau_ff = g_joints - sum_i
J_i^T f_i`` with the feet's forces ``f_i`` a GRF distribution (``solve_grf``) of the weight.
The ground truth (:class:`~steepwalk.api.GroundTruth`) is read only to measure what happened.

Run: ``.venv/bin/python examples/custom_controller.py [seconds]`` (3 simulated s by default,
a few seconds of wall time).
"""

from __future__ import annotations

import sys

import numpy as np

from steepwalk.api import (
    LEGS,
    HyqModel,
    Observation,
    TerrainGeometry,
    load_scenario,
    make_backend,
    solve_grf,
)

KP_NM_RAD = 500.0
KD_NMS_RAD = 6.0


class HoldStance:
    """Joint PD around ``q_des`` plus the static torques of a GRF distribution of the weight.

    Args:
        model: the controller's model of the robot (mass, Jacobians, gravity).
        p_base_in_world, R_base_to_world, q_joints_des: the stance to hold (m, -, rad).
        normals_in_world: (4, 3) contact normals the controller believes, world frame.
        mu: the friction coefficient the controller assumes.
    """

    def __init__(
        self,
        model: HyqModel,
        p_base_in_world,
        R_base_to_world,
        q_joints_des,
        normals_in_world,
        mu: float,
    ) -> None:
        self.q_des = np.array(q_joints_des, dtype=float)
        q = model.configuration(p_base_in_world, R_base_to_world, self.q_des)
        model.update(q)
        com = model.com_in_world()
        weight = np.array([0.0, 0.0, model.mass_kg * 9.81, 0.0, 0.0, 0.0])
        res = solve_grf(
            model.foot_positions_in_world() - com,
            normals_in_world,
            weight,
            mu=mu,
            f_min=10.0,
            f_max=8500.0,
            inscribed=True,
        )
        J = model.foot_jacobians_in_world()  # (4, 3, 18), foot centres, world axes
        g = model.gravity_torques(q)  # (18,): base rows first, then the 12 joints
        # Static equilibrium M vdot + h = S^T tau + sum J_i^T f_i with vdot = v = 0:
        tau_all = g - np.einsum("lij,li->j", J, res.forces)
        self.tau_ff = tau_all[6:]
        self.base_residual = tau_all[:6]  # ~0: the forces balance the whole robot's weight
        self.grf_status = res.status

    def torques(self, obs: Observation) -> np.ndarray:
        """Joint torques (12,), Nm, from one observation."""
        return (
            self.tau_ff
            + KP_NM_RAD * (self.q_des - obs.q_joints_rad)
            - KD_NMS_RAD * obs.qd_joints_rad_s
        )


def main(duration_s: float = 3.0) -> int:
    """Hold the stance for ``duration_s`` simulated seconds; print what was measured."""
    scenario = load_scenario("stand50")
    t = scenario.terrain
    believed = TerrainGeometry.from_degrees(t.kind, t.theta_deg, t.length_m)  # told the truth
    backend, start = make_backend(scenario)
    ctrl = HoldStance(
        HyqModel(),
        start.p_base_in_world,
        start.R_base_to_world,
        start.q_joints_rad,
        believed.normals_at(start.p_feet_in_world),
        scenario.controller.mu,
    )
    print(
        f"feed-forward from a GRF distribution ({ctrl.grf_status}); base-row residual "
        f"{np.abs(ctrl.base_residual).max():.2f} N or Nm"
    )
    gt0 = backend.ground_truth().copy()
    tau_max = slip_max = ratio_max = 0.0
    with backend:
        for _ in range(int(round(duration_s / backend.control_period_s))):
            tau = ctrl.torques(backend.observe())
            backend.step(tau)
            gt = backend.ground_truth()
            tau_max = max(tau_max, float(np.abs(tau).max()))
            slip_max = max(
                slip_max,
                float(np.linalg.norm(gt.p_feet_in_world - gt0.p_feet_in_world, axis=1).max()),
            )
            n = believed.normals_at(gt.p_feet_in_world)
            f_n = np.einsum("ij,ij->i", gt.f_feet_in_world, n)
            f_t = np.linalg.norm(gt.f_feet_in_world - f_n[:, None] * n, axis=1)
            loaded = f_n > 10.0
            if loaded.any():
                ratio_max = max(ratio_max, float((f_t[loaded] / f_n[loaded]).max()))
        drift_mm = 1e3 * np.linalg.norm(gt.p_base_in_world - gt0.p_base_in_world)
        tilt_deg = np.degrees(np.arccos(np.clip(gt.R_base_to_world[2, 2], -1.0, 1.0)))
        feet = ", ".join(f"{leg} {f:.0f}" for leg, f in zip(LEGS, f_n, strict=True))
    print(
        f"held the stance for {gt.time_s:.1f} s: base moved {drift_mm:.1f} mm, tilt "
        f"{tilt_deg:.2f} deg, largest foot displacement {1e3 * slip_max:.2f} mm"
    )
    print(
        f"max |tau| {tau_max:.1f} Nm; max |f_t|/f_n {ratio_max:.3f} (true mu "
        f"{scenario.terrain.mu}); normal forces at the end (N): {feet}"
    )
    return 0 if drift_mm < 50.0 and tilt_deg < 5.0 else 1


if __name__ == "__main__":
    sys.exit(main(float(sys.argv[1]) if len(sys.argv) > 1 else 3.0))

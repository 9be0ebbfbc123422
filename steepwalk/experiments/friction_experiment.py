"""``steepwalk estimate-friction``: push the feet apart on flat ground until one slips.

How the tangential forces are produced (the paper's "horizontal GRFs, increasing up to the point
at which one of the feet slipped", section 5.1). The robot stands on flat ground under the
whole-body controller. After ``settle_s`` each pair of feet across the trunk (LF-RF and LH-RH)
is given an internal force of growing magnitude ``s(t) = rate (t - t0)``: the ground force on
the left foot ``s u`` and on the right foot ``-s u``, ``u`` the horizontal unit vector from the
left foot to the right one (the legs push the feet apart). It is added to the controller's
torques as ``tau_leg = -J_leg^T f`` (eq. 11), with the leg Jacobians of the estimator. Equal
and opposite forces along the line joining two feet have zero net force and zero net moment, so
the trunk's wrench, the QP and the CoM are undisturbed while every foot's tangential force grows
at the same rate; the normal forces stay those of standing, and the foot with the smallest normal
force reaches its cone first. (Pushing the feet apart rather than together keeps the HAA torques
inside the 150 Nm limits: the squeeze's moment about the hip opposes that of the normal force.)

Detection, from what the robot measures: the leg-odometry foot positions (kinematics plus IMU),
median drift removed, moving more than ``slip_threshold_m`` from where they were when the push
began (:func:`~steepwalk.identification.friction.detect_slip`). The ground-truth feet, with a
finer threshold, give the label. The estimate is ``|f_t| / f_n`` of the slipping foot at the
slide's onset (the last sample, before the detection, at which that foot had moved at most a
tenth of the threshold), from the forces estimated from the joint torques; the same at the
detection itself, at the ground-truth onset, and with MuJoCo's contact forces is reported beside
it.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from steepwalk.experiments.closed_loop import ClosedLoop
from steepwalk.experiments.config import Scenario
from steepwalk.identification.com import skew
from steepwalk.identification.friction import detect_slip, friction_from_forces
from steepwalk.robot.legs import FOOT_RADIUS_M, LEG_INDEX, LEGS

PAIRS: tuple[tuple[str, str], ...] = (("LF", "RF"), ("LH", "RH"))
"""Feet pushed apart, (left, right)."""


@dataclass(frozen=True)
class PushSchedule:
    """The growing push.

    Attributes:
        settle_s: standing time before the push, s.
        rate_n_s: growth rate of the internal force of each pair, N/s.
        max_force_n: the push stops growing here, N (no slip: no estimate).
        after_slip_s: time simulated after the robot detects the slip, s.
        slip_threshold_m: robot-side displacement that counts as a slip, m.
        label_threshold_m: ground-truth displacement of the label, m.
    """

    settle_s: float = 1.5
    rate_n_s: float = 100.0
    max_force_n: float = 400.0
    after_slip_s: float = 0.1
    slip_threshold_m: float = 0.002
    label_threshold_m: float = 0.0005

    def __post_init__(self) -> None:
        for name in ("rate_n_s", "max_force_n", "slip_threshold_m", "label_threshold_m"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} = {getattr(self, name)}: must be > 0")


class ContactPointForces:
    """Ground forces from joint torques with the Jacobian of the contact point, not the foot centre.

    The estimator maps torques to forces with the Jacobian of the foot sphere's centre, but the
    ground pushes at the sphere's lowest point ``c = p - r n``. The lower leg is rigid, so
    ``v_c = v_p + omega x (c - p) = (J_p + [r n]_x J_w) qd``, and a tangential force acting at
    ``c`` loads the joints more than the same force at ``p``: by about ``r / h`` (4 % for
    HyQ's 2.2 cm feet at 0.6 m height), which the centre Jacobian reads as extra tangential force.

    Args:
        model: the robot's :class:`~steepwalk.robot.model.HyqModel` (kinematics only).
        radius_m: foot sphere radius, m.
    """

    def __init__(self, model, radius_m: float = FOOT_RADIUS_M) -> None:
        import pinocchio as pin

        self._pin = pin
        self.model = model
        self._data = model.model.createData()
        self._q = model.neutral()
        self.radius_m = radius_m

    def __call__(self, est, normals_in_world: np.ndarray) -> np.ndarray:
        """(4, 3) ground forces, N, world frame, from the estimated state ``est``."""
        pin, m, d = self._pin, self.model.model, self._data
        self._q[7:] = est.q_joints_rad
        pin.computeJointJacobians(m, d, self._q)
        pin.updateFramePlacements(m, d)
        R = est.R_base_to_world
        tau = (est.tau_joints_nm - est.g_joints_nm).reshape(len(LEGS), 3)
        f = np.zeros((len(LEGS), 3))
        for i, fid in enumerate(self.model.foot_frame_ids):
            J = pin.getFrameJacobian(m, d, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            cols = slice(6 + 3 * i, 9 + 3 * i)
            rn_b = self.radius_m * (R.T @ normals_in_world[i])
            Jc = R @ (J[:3, cols] + skew(rn_b) @ J[3:, cols])
            f[i] = np.linalg.solve(Jc.T, -tau[i])
        return f


def squeeze_torques(
    p_feet_in_world: np.ndarray, J_legs_in_world: np.ndarray, s_n: float
) -> tuple[np.ndarray, np.ndarray]:
    """Joint torques that add the internal force ``s_n`` to each pair of :data:`PAIRS`.

    Args:
        p_feet_in_world: (4, 3) estimated foot positions, m.
        J_legs_in_world: (4, 3, 3) leg Jacobians (joint rates to foot velocity, world axes).
        s_n: magnitude of each pair's internal force, N.

    Returns:
        ``tau`` (12,), Nm, and the added ground forces (4, 3), N (zero net force and moment).
    """
    f = np.zeros((len(LEGS), 3))
    for left, right in PAIRS:
        i, j = LEG_INDEX[left], LEG_INDEX[right]
        u = p_feet_in_world[j] - p_feet_in_world[i]
        u[2] = 0.0
        u /= np.linalg.norm(u)
        f[i], f[j] = s_n * u, -s_n * u
    tau = -np.einsum("lji,lj->li", J_legs_in_world, f).reshape(-1)
    return tau, f


def push_until_slip(scenario: Scenario, schedule: PushSchedule) -> dict:
    """Stand, push the feet apart with a growing force; record until after the slip.

    Returns:
        Arrays over the 1 ms samples of the push (``time_s``, ``push_n``, ``f_est_in_world``,
        ``f_meas_in_world``, ``p_feet_est_in_world``, ``p_feet_true_in_world``, ``tau_nm``),
        the robot-side and ground-truth :class:`SlipEvent` (or None), ``outcome``.
    """
    scenario = replace(scenario, task=replace(scenario.task, kind="stand"))
    loop = ClosedLoop(scenario)
    contact_forces = ContactPointForces(loop.stack.estimator.model)
    up = np.tile([0.0, 0.0, 1.0], (len(LEGS), 1))
    rows: dict[str, list] = {
        k: []
        for k in (
            "time_s",
            "push_n",
            "f_est_in_world",
            "f_contact_est_in_world",
            "f_meas_in_world",
            "p_feet_est_in_world",
            "p_feet_true_in_world",
            "tau_nm",
        )
    }
    dt = 0.001
    n_settle = int(round(schedule.settle_s / dt))
    n_push = int(round(schedule.max_force_n / schedule.rate_n_s / dt))
    n_after = int(round(schedule.after_slip_s / dt))
    robot_slip = None
    stop_at = None
    try:
        for _ in range(n_settle):
            loop.step()
        est = loop.est
        for k in range(n_push + n_after):
            s_n = min(schedule.max_force_n, schedule.rate_n_s * k * dt)
            tau_sq, _ = squeeze_torques(est.p_feet_in_world, est.J_legs_in_world, s_n)
            est = loop.step(tau_sq)
            gt = loop.gt
            rows["time_s"].append(est.time_s)
            rows["push_n"].append(s_n)
            rows["f_est_in_world"].append(est.f_feet_in_world.copy())
            rows["f_contact_est_in_world"].append(contact_forces(est, up))
            rows["f_meas_in_world"].append(gt.f_feet_in_world.copy())
            rows["p_feet_est_in_world"].append(est.p_feet_in_world.copy())
            rows["p_feet_true_in_world"].append(gt.p_feet_in_world.copy())
            rows["tau_nm"].append(loop.stack.controller.tau_cmd_nm + tau_sq)
            if robot_slip is None and k % 10 == 0:
                robot_slip = detect_slip(
                    np.array(rows["p_feet_est_in_world"]), schedule.slip_threshold_m
                )
                if robot_slip is not None:
                    stop_at = k + n_after
            if stop_at is not None and k >= stop_at:
                break
            if loop.outcome == "fell":
                break
    finally:
        loop.close()
    out = {k: np.array(v) for k, v in rows.items()}
    out["robot_slip"] = detect_slip(out["p_feet_est_in_world"], schedule.slip_threshold_m)
    out["true_slip"] = detect_slip(out["p_feet_true_in_world"], schedule.label_threshold_m)
    out["outcome"] = loop.outcome
    return out


def estimate_friction(scenario: Scenario, schedule: PushSchedule = PushSchedule()) -> dict:
    """One push experiment: the estimated mu against the simulator's."""
    rec = push_until_slip(scenario, schedule)
    n = np.array([0.0, 0.0, 1.0])
    res = {
        "mu_true": scenario.terrain.mu,
        "outcome": rec["outcome"],
        "push_rate_n_s": schedule.rate_n_s,
    }

    def _event(ev):
        if ev is None:
            return None
        return {
            "time_s": float(rec["time_s"][ev.index]),
            "foot": LEGS[ev.foot],
            "push_n": float(rec["push_n"][ev.index]),
        }

    rs, ts = rec["robot_slip"], rec["true_slip"]
    res["robot_slip"] = _event(rs)
    res["true_slip"] = _event(ts)
    res["mu_est"] = (
        friction_from_forces(rec["f_est_in_world"], n, rs.onset_index + 1, rs.foot) if rs else None
    )
    res["mu_est_contact_point"] = (
        friction_from_forces(rec["f_contact_est_in_world"], n, rs.onset_index + 1, rs.foot)
        if rs
        else None
    )
    res["mu_est_at_detection"] = (
        friction_from_forces(rec["f_est_in_world"], n, rs.index, rs.foot) if rs else None
    )
    res["mu_est_at_true_slip"] = (
        friction_from_forces(rec["f_est_in_world"], n, ts.onset_index + 1, ts.foot) if ts else None
    )
    res["mu_measured_forces_at_true_slip"] = (
        friction_from_forces(rec["f_meas_in_world"], n, ts.onset_index + 1, ts.foot) if ts else None
    )
    if rs is not None:
        res["fn_slipping_foot_n"] = float(rec["f_est_in_world"][rs.onset_index, rs.foot, 2])
    res["max_abs_tau_nm"] = float(np.abs(rec["tau_nm"]).max()) if len(rec["tau_nm"]) else None
    res["detection_delay_s"] = (
        res["robot_slip"]["time_s"] - res["true_slip"]["time_s"] if rs and ts else None
    )
    return res


def run_estimate_friction(
    base: Scenario, mus: list[float], out_dir: Path | None, schedule: PushSchedule = PushSchedule()
) -> list[dict]:
    """The push experiment for each true mu; writes ``friction.json`` and ``friction.md``."""
    rows = []
    for mu in mus:
        t0 = time.perf_counter()
        sc = replace(
            base,
            terrain=replace(base.terrain, kind="flat", theta_deg=0.0, mu=float(mu)),
        )
        r = estimate_friction(sc, schedule)
        r["wall_time_s"] = time.perf_counter() - t0
        rows.append(r)
    if out_dir is not None:
        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        (out_dir / "friction.json").write_text(json.dumps(rows, indent=2))
        (out_dir / "friction.md").write_text(friction_table(rows))
    return rows


def friction_table(rows: list[dict]) -> str:
    """Markdown table: estimate vs truth."""

    def f(v, fmt="{:.3f}"):
        return "-" if v is None else fmt.format(v)

    lines = [
        "| true mu | estimate (robot-side onset) | same, contact-point Jacobian | estimate at "
        "robot detection | estimate at true onset | MuJoCo forces at true onset | slipping foot "
        "| push at slip [N] | detection delay [ms] |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        rs = r["robot_slip"] or {}
        delay_ms = None if r["detection_delay_s"] is None else 1e3 * r["detection_delay_s"]
        lines.append(
            f"| {r['mu_true']:.2f} | {f(r['mu_est'])} | {f(r['mu_est_contact_point'])} | "
            f"{f(r['mu_est_at_detection'])} | "
            f"{f(r['mu_est_at_true_slip'])} | "
            f"{f(r['mu_measured_forces_at_true_slip'])} | {rs.get('foot', '-')} | "
            f"{f(rs.get('push_n'), '{:.0f}')} | "
            f"{f(delay_ms, '{:.0f}')} |"
        )
    return "\n".join(lines) + "\n"

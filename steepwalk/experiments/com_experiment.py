"""``steepwalk identify-com``: identify the CoM from static poses in the simulated world.

The procedure (paper section 5.2). The robot stands (all four feet down, in the groove by
default) and the planner shifts the desired CoM to a list of poses (``shift_com``: minimum-jerk
moves of the CoM in the world, trunk level, feet fixed), holding each. In the settled part of
each hold (``settle_s`` after the move and joint rates below ``max_joint_rate_rad_s``) every
``sample_period_s`` the robot records, from its own sensors only:

* the ground force on each foot estimated from the measured joint torques (leg weight removed),
  rotated into the base frame with the IMU orientation: ``f_b = R^T f_world``;
* the foot positions in the base frame from the joint encoders (forward kinematics);
* the URDF's whole-body CoM in the base frame at the measured joint angles (the reference for
  the controller's offset).

The regression of :mod:`steepwalk.identification.com` is solved in the base frame
(:func:`steepwalk.identification.com_fit.identify_from_samples`). The trunk is
kept level by the planner, so the net ground force is vertical in the base frame at every pose:
the CoM's height is unobservable (the module docstring of ``com`` derives why), and unless the
3D problem is well conditioned (condition number below ``max_condition``) only x and y are
identified, z being held at the controller's model value. Ground truth (MuJoCo's CoM) is read
for the report only.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from steepwalk.experiments.closed_loop import ClosedLoop
from steepwalk.experiments.config import Scenario
from steepwalk.identification.com_fit import identify_from_samples

DEFAULT_POSES_M: tuple[tuple[float, float, float], ...] = (
    (0.0, 0.0, 0.0),
    (0.05, 0.0, 0.0),
    (-0.05, 0.0, 0.0),
    (0.0, 0.04, 0.0),
    (0.0, -0.04, 0.0),
    (0.04, 0.03, 0.03),
    (-0.04, -0.03, 0.03),
    (0.04, -0.03, -0.03),
    (-0.04, 0.03, -0.03),
)
"""CoM displacements of the poses from the starting CoM, world frame, m (x, y, height)."""

QUICK_POSES_M: tuple[tuple[float, float, float], ...] = (
    (0.0, 0.0, 0.0),
    (0.04, 0.03, 0.0),
    (-0.04, -0.03, 0.02),
)
"""A CI-sized set of poses."""


@dataclass(frozen=True)
class PoseSchedule:
    """The static poses and their timing.

    Attributes:
        poses_m: CoM displacements from the start, world frame, m, one per pose.
        initial_stand_s: standing time before the first move, s.
        move_s: duration of each CoM move, s.
        hold_s: time held at each pose after its move, s (the paper's static poses).
        settle_s: part of the hold not used (transients), s.
        sample_period_s: time between two recorded samples, s.
        max_joint_rate_rad_s: a sample is used only if every joint is slower than this, rad/s.
    """

    poses_m: tuple[tuple[float, float, float], ...] = DEFAULT_POSES_M
    initial_stand_s: float = 1.5
    move_s: float = 1.0
    hold_s: float = 1.5
    settle_s: float = 0.5
    sample_period_s: float = 0.01
    max_joint_rate_rad_s: float = 0.05

    def __post_init__(self) -> None:
        if not self.poses_m:
            raise ValueError("poses_m: need at least one pose")
        for name in ("move_s", "hold_s", "sample_period_s", "max_joint_rate_rad_s"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} = {getattr(self, name)}: must be > 0")
        if not 0 <= self.settle_s < self.hold_s:
            raise ValueError(f"settle_s = {self.settle_s}: must be in [0, hold_s = {self.hold_s})")

    @property
    def duration_s(self) -> float:
        """Simulated time of the whole schedule, s."""
        return self.initial_stand_s + len(self.poses_m) * (self.move_s + self.hold_s)


QUICK_SCHEDULE = PoseSchedule(
    poses_m=QUICK_POSES_M, initial_stand_s=1.0, move_s=0.8, hold_s=1.0, settle_s=0.4
)


class _UrdfCom:
    """Whole-body CoM of the URDF (no offset), base frame, at given joint angles."""

    def __init__(self) -> None:
        import pinocchio as pin

        from steepwalk.robot.model import HyqModel

        self._pin = pin
        self.model = HyqModel()
        self._data = self.model.model.createData()
        self._q = self.model.neutral()

    def __call__(self, q_joints: np.ndarray) -> np.ndarray:
        self._q[7:] = q_joints
        return self._pin.centerOfMass(self.model.model, self._data, self._q, False).copy()


def collect_static_poses(scenario: Scenario, schedule: PoseSchedule) -> dict:
    """Run the poses in closed loop; return the settled samples (robot-side) and ground truth.

    Returns:
        A dict of arrays over the N samples: ``time_s`` (N,), ``pose`` (N,) index,
        ``f_feet_in_base`` (N, 4, 3) N, ``p_feet_in_base`` (N, 4, 3) m, ``q_joints_rad`` (N, 12),
        ``urdf_com_in_base`` (N, 3), ``model_com_in_base`` (N, 3) (the controller's),
        ``true_com_in_base`` (N, 3) (MuJoCo, report only); plus ``outcome`` (None or
        ``fell``/``slipped``), ``sim_time_s``, ``start_q_joints_rad``.
    """
    scenario = replace(scenario, task=replace(scenario.task, kind="stand"))
    loop = ClosedLoop(scenario)
    urdf_com = _UrdfCom()
    start = loop.stack.start
    R0 = start.R_base_to_world
    com0 = loop.stack.task.reference.com_in_world.copy()
    dt = 0.001
    rows: dict[str, list] = {
        k: []
        for k in (
            "time_s",
            "pose",
            "f_feet_in_base",
            "p_feet_in_base",
            "q_joints_rad",
            "urdf_com_in_base",
            "model_com_in_base",
            "true_com_in_base",
        )
    }
    sample_every = max(1, int(round(schedule.sample_period_s / dt)))
    n_stand = int(round(schedule.initial_stand_s / dt))
    n_move = int(round(schedule.move_s / dt))
    n_hold = int(round(schedule.hold_s / dt))
    n_settle = int(round(schedule.settle_s / dt))
    try:
        for _ in range(n_stand):
            loop.step()
            if loop.outcome:
                break
        for k, d in enumerate(schedule.poses_m):
            if loop.outcome:
                break
            goal = com0 + np.asarray(d, dtype=float)
            loop.planner.shift_com(loop.time_s, goal, schedule.move_s)
            for j in range(n_move + n_hold):
                est = loop.step()
                if loop.outcome:
                    break
                held = j - n_move
                if held < n_settle or held % sample_every:
                    continue
                if np.abs(est.qd_joints_rad_s).max() > schedule.max_joint_rate_rad_s:
                    continue
                R = est.R_base_to_world
                gt = loop.gt
                rows["time_s"].append(est.time_s)
                rows["pose"].append(k)
                rows["f_feet_in_base"].append(est.f_feet_in_world @ R)  # rows R^T f
                rows["p_feet_in_base"].append(est.p_feet_in_base.copy())
                rows["q_joints_rad"].append(est.q_joints_rad.copy())
                rows["urdf_com_in_base"].append(urdf_com(est.q_joints_rad))
                rows["model_com_in_base"].append(est.com_in_base.copy())
                rows["true_com_in_base"].append(
                    gt.R_base_to_world.T @ (gt.com_in_world - gt.p_base_in_world)
                )
    finally:
        sim_time = loop.time_s
        loop.close()
    out = {k: np.array(v) for k, v in rows.items()}
    out["outcome"] = loop.outcome
    out["sim_time_s"] = sim_time
    out["start_q_joints_rad"] = start.q_joints_rad.copy()
    out["start_R_base_to_world"] = R0
    out["urdf_com_nominal_in_base"] = urdf_com(start.q_joints_rad)
    return out


def plot_rls(result: dict, path: Path) -> Path:
    """The RLS estimate over the poses against the per-pose LS, the truth and the model."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h = result["rls_history"]
    t = np.array([r["time_s"] for r in h])
    x = np.array([r["com_in_base_m"] for r in h])
    n_axes = 3 if result["z_observable"] else 2
    fig, axes = plt.subplots(n_axes, 1, figsize=(8, 2.6 * n_axes), sharex=True)
    for k, ax in enumerate(axes):
        ax.plot(t, 1e3 * x[:, k], ".", ms=2, color="C0", label="RLS estimate")
        for q in result["per_pose"]:
            tk = t[np.array([r["pose"] for r in h]) == q["pose"]]
            ax.plot(tk, np.full(len(tk), 1e3 * q["com_in_base_m"][k]), "C1", lw=2)
            ax.plot(tk, np.full(len(tk), 1e3 * q["true_com_in_base_m"][k]), "k", lw=1)
        ax.axhline(1e3 * result["com_in_base_m"][k], color="C0", ls=":", label="LS, all poses")
        ax.axhline(1e3 * result["model_com_in_base_m"][k], color="C3", ls="--", label="model")
        ax.plot([], [], "C1", lw=2, label="LS per pose")
        ax.plot([], [], "k", lw=1, label="true (MuJoCo) per pose")
        ax.set_ylabel(f"CoM {'xyz'[k]} in base [mm]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, ncol=3, loc="best")
    axes[0].set_title(f"CoM identification, RLS forgetting {result['rls_forgetting']}")
    axes[-1].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def run_identify_com(
    scenario: Scenario,
    out_dir: Path | None,
    schedule: PoseSchedule = PoseSchedule(),
    forgetting: float = 0.99,
    max_condition: float = 30.0,
) -> dict:
    """Collect the static poses, identify the CoM, write ``com.json`` and ``com_rls.png``."""
    wall0 = time.perf_counter()
    samples = collect_static_poses(scenario, schedule)
    result = identify_from_samples(samples, forgetting, max_condition)
    result["scenario"] = scenario.name
    result["controller_com_offset_in_base_m"] = [
        scenario.controller.com_offset_x_m,
        scenario.controller.com_offset_y_m,
        0.0,
    ]
    result["poses_m"] = [list(d) for d in schedule.poses_m]
    result["wall_time_s"] = time.perf_counter() - wall0
    if out_dir is not None:
        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        (out_dir / "com.json").write_text(json.dumps(result, indent=2))
        plot_rls(result, out_dir / "com_rls.png")
    return result

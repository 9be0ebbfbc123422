"""PNG plots of a run, of the kinds of the paper's Figs. 6-9.

Each function takes the arrays of a ``log.npz`` (see :mod:`steepwalk.experiments.runner` for the
channels) and writes one PNG; :func:`plot_run` writes them all.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from steepwalk.robot.legs import LEGS  # noqa: E402

_AXES = ("x", "y", "z")


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_com_tracking(log: dict, path: Path) -> Path:
    """Fig. 6: desired vs actual (ground truth) and estimated CoM, x, y, z."""
    t = log["time_s"]
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for k, ax in enumerate(axes):
        ax.plot(t, log["com_des_in_world"][:, k], "k--", lw=1.2, label="desired")
        ax.plot(t, log["com_true_in_world"][:, k], "C0", lw=1.0, label="actual (ground truth)")
        ax.plot(t, log["com_est_in_world"][:, k], "C1", lw=0.8, alpha=0.7, label="estimated")
        ax.set_ylabel(f"CoM {_AXES[k]} [m]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title("CoM tracking (cf. paper Fig. 6)")
    return _save(fig, path)


def plot_orientation_tracking(log: dict, path: Path) -> Path:
    """Fig. 7: desired vs actual trunk roll, pitch, yaw."""
    t = log["time_s"]
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for k, (ax, name) in enumerate(zip(axes, ("roll", "pitch", "yaw"), strict=True)):
        ax.plot(t, np.degrees(log["rpy_des_rad"][:, k]), "k--", lw=1.2, label="desired")
        ax.plot(t, np.degrees(log["rpy_true_rad"][:, k]), "C0", lw=1.0, label="actual")
        ax.set_ylabel(f"{name} [deg]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title("Trunk orientation tracking (cf. paper Fig. 7)")
    return _save(fig, path)


def plot_foot_force(log: dict, path: Path, leg: str = "LF") -> Path:
    """Fig. 8: one foot's desired (QP) vs measured (simulator) contact force, x, y, z."""
    i = LEGS.index(leg)
    t = log["time_s"]
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for k, ax in enumerate(axes):
        ax.plot(t, log["f_des_in_world"][:, i, k], "k--", lw=1.2, label="desired (QP)")
        ax.plot(t, log["f_meas_in_world"][:, i, k], "C3", lw=1.0, label="measured (simulator)")
        ax.set_ylabel(f"f{_AXES[k]} [N]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title(f"{leg} foot contact force (cf. paper Fig. 8)")
    return _save(fig, path)


def plot_friction_cones(
    log: dict, path: Path, mu_true: float, mu_controller: float, weight_n: float
) -> Path:
    """Fig. 9: each foot's normal force against the norm of its tangential force.

    Only samples with the foot in stance and loaded by at least 5 % of the weight are drawn;
    the lines are the cone boundaries ``|f_t| = mu f_n`` for the true and the controller's mu.
    """
    fig, axes = plt.subplots(2, 2, figsize=(9, 8), sharex=True, sharey=True)
    fn_all = log["fn_meas_n"]
    ft_all = log["ft_meas_n"]
    top = max(float(np.nanmax(fn_all)) if fn_all.size else 1.0, 1.0)
    for i, ax in enumerate(axes.ravel()):
        mask = (log["stance_true"][:, i] > 0.5) & (fn_all[:, i] >= 0.05 * weight_n)
        ax.plot(ft_all[mask, i], fn_all[mask, i], ".", ms=2, color="C0", alpha=0.5)
        fn = np.linspace(0, top, 10)
        ax.plot(mu_true * fn, fn, "g-", lw=1.5, label=f"mu = {mu_true:g} (true)")
        ax.plot(mu_controller * fn, fn, "g--", lw=1.5, label=f"mu = {mu_controller:g} (controller)")
        ax.set_title(LEGS[i])
        ax.grid(alpha=0.3)
        ax.set_xlim(0, top * max(mu_true, mu_controller) * 1.05)
        ax.set_ylim(0, top * 1.05)
    axes[0, 0].legend(fontsize=8, loc="lower right")
    for ax in axes[1]:
        ax.set_xlabel("|f_t| [N]")
    for ax in axes[:, 0]:
        ax.set_ylabel("f_n [N]")
    fig.suptitle("Normal vs tangential contact force, measured (cf. paper Fig. 9)")
    return _save(fig, path)


def plot_slip_and_torques(log: dict, path: Path, torque_limit_nm: float | None) -> Path:
    """Slip of each stance foot and the commanded joint torques, with the limit."""
    t = log["time_s"]
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for i, leg in enumerate(LEGS):
        axes[0].plot(t, 1e3 * log["slip_m"][:, i], lw=1.0, label=leg)
    axes[0].set_ylabel("stance slip [mm]")
    axes[0].legend(fontsize=8, ncol=4)
    axes[0].grid(alpha=0.3)
    axes[1].plot(t, log["tau_cmd_nm"], lw=0.6)
    if torque_limit_nm is not None:
        for s in (-1, 1):
            axes[1].axhline(s * torque_limit_nm, color="r", ls="--", lw=1)
    axes[1].set_ylabel("joint torques [Nm]")
    axes[1].set_xlabel("time [s]")
    axes[1].grid(alpha=0.3)
    return _save(fig, path)


def plot_run(
    log: dict,
    out_dir: Path,
    mu_true: float,
    mu_controller: float,
    weight_n: float,
    torque_limit_nm: float | None,
) -> list[Path]:
    """Write every plot of a run into ``out_dir``; return their paths."""
    out_dir = Path(out_dir)
    if len(log["time_s"]) < 2:
        return []
    return [
        plot_com_tracking(log, out_dir / "com_tracking.png"),
        plot_orientation_tracking(log, out_dir / "orientation_tracking.png"),
        plot_foot_force(log, out_dir / "lf_contact_force.png", "LF"),
        plot_friction_cones(log, out_dir / "friction_cones.png", mu_true, mu_controller, weight_n),
        plot_slip_and_torques(log, out_dir / "slip_and_torques.png", torque_limit_nm),
    ]

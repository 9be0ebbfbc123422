"""The time series of a run's plots, named once for the recordings (rerun, MCAP).

The PNG plots of :mod:`steepwalk.experiments.plots` draw these channels of ``log.npz``; the
recordings carry the same series under slash-separated names whose first part states the unit:

* ``com_m/{x,y,z}/{desired,true,estimated}``: CoM tracking (paper Fig. 6), world frame, m;
* ``orientation_deg/{roll,pitch,yaw}/{desired,true}``: trunk orientation (Fig. 7), ZYX, deg;
* ``force_n/{leg}/{x,y,z}/{qp,measured}``: ground force on each foot (Fig. 8), world frame, N;
* ``contact_force_n/{leg}/{normal,tangential}``: measured normal force and tangential norm on
  the true terrain normal (Fig. 9), N;
* ``slip_mm/{leg}``: sliding at the contact since the stance began, mm;
* ``torque_nm/{joint}``: commanded joint torques after saturation, Nm;
* ``gait/state`` (index in :data:`steepwalk.viz.scene.GAIT_STATE_NAMES`), ``qp/status``.
"""

from __future__ import annotations

import numpy as np

from steepwalk.robot.legs import JOINT_NAMES, LEGS

AXES = ("x", "y", "z")
ANGLES = ("roll", "pitch", "yaw")


def plot_series(log: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The plots' series of a log, ``{name: (n,) float64}`` in the order above.

    Args:
        log: the arrays of ``log.npz`` (:func:`steepwalk.experiments.run_log.load_log`).
    """
    out: dict[str, np.ndarray] = {}
    for k, axis in enumerate(AXES):
        for label, key in (
            ("desired", "com_des_in_world"),
            ("true", "com_true_in_world"),
            ("estimated", "com_est_in_world"),
        ):
            out[f"com_m/{axis}/{label}"] = log[key][:, k]
    for k, angle in enumerate(ANGLES):
        out[f"orientation_deg/{angle}/desired"] = np.degrees(log["rpy_des_rad"][:, k])
        out[f"orientation_deg/{angle}/true"] = np.degrees(log["rpy_true_rad"][:, k])
    for i, leg in enumerate(LEGS):
        for k, axis in enumerate(AXES):
            out[f"force_n/{leg}/{axis}/qp"] = log["f_des_in_world"][:, i, k]
            out[f"force_n/{leg}/{axis}/measured"] = log["f_meas_in_world"][:, i, k]
    for i, leg in enumerate(LEGS):
        out[f"contact_force_n/{leg}/normal"] = log["fn_meas_n"][:, i]
        out[f"contact_force_n/{leg}/tangential"] = log["ft_meas_n"][:, i]
    for i, leg in enumerate(LEGS):
        out[f"slip_mm/{leg}"] = 1e3 * log["slip_m"][:, i]
    for j, joint in enumerate(JOINT_NAMES):
        out[f"torque_nm/{joint}"] = log["tau_cmd_nm"][:, j]
    out["gait/state"] = log["gait_state"]
    out["qp/status"] = log["qp_status"]
    return {name: np.asarray(values, dtype=float) for name, values in out.items()}

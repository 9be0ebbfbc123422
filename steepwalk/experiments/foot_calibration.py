"""``steepwalk identify-foot``: how far the feet sink into the ground per unit load.

A bench calibration, as one would measure a real foot's deflection under a load cell: from a
finished run (``steepwalk run``'s ``log.npz`` and ``summary.json``) it takes, for every cycle
and every foot in planned stance whose *measured* normal force (the simulator's contact force
along the true terrain normal) is above ``min_force_n``, the foot sphere's penetration
``r - d``, with ``d`` the distance of its true centre from the true terrain, and fits the line

    penetration = offset + compliance * f_n

by least squares (:func:`steepwalk.identification.foot_compliance.fit_foot_compliance`). The
simulator's truth is used because this is a calibration of the hardware (the simulated
contact), not something the controller estimates while walking; the controller then only
believes the number (``controller.foot_compliance_mm_per_kn``), as it believes the foot radius.
"""

from __future__ import annotations

import json
from pathlib import Path

from steepwalk.experiments.run_log import load_log
from steepwalk.identification.foot_compliance import FootCompliance, fit_foot_compliance
from steepwalk.robot.legs import FOOT_RADIUS_M
from steepwalk.shaped_terrain import terrain_from_config
from steepwalk.terrain import TerrainConfig

__all__ = ["FootCompliance", "fit_foot_compliance", "foot_compliance_from_run"]


def foot_compliance_from_run(run_dir: Path | str, min_force_n: float = 30.0) -> FootCompliance:
    """Fit the foot compliance from a run directory's log and its recorded terrain.

    Args:
        run_dir: a ``steepwalk run`` output directory (``log.npz``, ``summary.json``).
        min_force_n: samples with a smaller measured normal force are left out (touchdown and
            lift-off, where the contact is not settled), N.

    Raises:
        FileNotFoundError: ``log.npz`` or ``summary.json`` is missing.
        ValueError: too few loaded samples (see :func:`fit_foot_compliance`).
    """
    run_dir = Path(run_dir)
    for name in ("log.npz", "summary.json"):
        if not (run_dir / name).is_file():
            raise FileNotFoundError(f"{run_dir / name} not found: give a `steepwalk run` directory")
    if not min_force_n >= 0.0:
        raise ValueError(f"--min-force {min_force_n}: must be >= 0 N")
    log, _ = load_log(run_dir / "log.npz")
    t = json.loads((run_dir / "summary.json").read_text())["config"]["terrain"]
    terrain = terrain_from_config(TerrainConfig(**t))  # planar, or the run's shaped terrain
    distance = terrain.signed_distances(log["p_feet_true_in_world"])  # (T, 4), m
    loaded = log["stance_planned"].astype(bool) & (log["fn_meas_n"] > min_force_n)
    return fit_foot_compliance(FOOT_RADIUS_M - distance[loaded], log["fn_meas_n"][loaded])

"""``steepwalk identify-foot``: how far the feet sink into the ground per unit load.

A bench calibration, as one would measure a real foot's deflection under a load cell: from a
finished run (``steepwalk run``'s ``log.npz`` and ``summary.json``) it takes, for every cycle
and every foot in planned stance whose *measured* normal force (the simulator's contact force
along the true terrain normal) is above ``min_force_n``, the foot sphere's penetration
``r - d``, with ``d`` the distance of its true centre from the true terrain, and fits the line

    penetration = offset + compliance * f_n

by least squares. The simulator's truth is used because this is a calibration of the hardware
(the simulated contact), not something the controller estimates while walking; the controller
then only believes the number (``controller.foot_compliance_mm_per_kn``), as it believes the
foot radius. MuJoCo's soft contact is not exactly linear (its impedance depends on the depth
and its stiffness on the leg's configuration): the fit's residual says how far from a line it is.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from steepwalk.experiments.run_log import load_log
from steepwalk.robot.legs import FOOT_RADIUS_M
from steepwalk.terrain import TerrainGeometry


@dataclass(frozen=True)
class FootCompliance:
    """A fitted linear foot compliance.

    Attributes:
        compliance_mm_per_kn: sink per unit normal load, mm/kN (``controller.
            foot_compliance_mm_per_kn``).
        offset_mm: the line's penetration at zero load, mm.
        rms_residual_mm: RMS distance of the samples from the line, mm.
        force_range_n: (min, max) normal force of the samples, N.
        n_samples: foot-cycles used.
    """

    compliance_mm_per_kn: float
    offset_mm: float
    rms_residual_mm: float
    force_range_n: tuple[float, float]
    n_samples: int


def fit_foot_compliance(penetration_m: np.ndarray, normal_force_n: np.ndarray) -> FootCompliance:
    """Least-squares line ``penetration = offset + c f_n`` through paired samples.

    Args:
        penetration_m: (k,) foot penetrations, m.
        normal_force_n: (k,) the normal forces at the same instants, N.

    Raises:
        ValueError: shapes differ, fewer than 10 samples, or the forces do not vary (a line
            through one load is not determined).
    """
    pen = np.asarray(penetration_m, dtype=float).ravel()
    fn = np.asarray(normal_force_n, dtype=float).ravel()
    if pen.shape != fn.shape:
        raise ValueError(f"{pen.size} penetrations but {fn.size} forces: must pair up")
    if pen.size < 10:
        raise ValueError(f"{pen.size} samples: need at least 10 loaded stance-foot samples")
    if np.ptp(fn) < 1e-6 * max(1.0, float(np.abs(fn).max())):
        raise ValueError(f"every sample has the same normal force ({fn[0]:.1f} N): need a range")
    A = np.column_stack([np.ones_like(fn), fn])
    (offset, slope), *_ = np.linalg.lstsq(A, pen, rcond=None)
    resid = pen - A @ np.array([offset, slope])
    return FootCompliance(
        compliance_mm_per_kn=float(slope * 1e6),
        offset_mm=float(offset * 1e3),
        rms_residual_mm=float(np.sqrt(np.mean(resid**2)) * 1e3),
        force_range_n=(float(fn.min()), float(fn.max())),
        n_samples=int(pen.size),
    )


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
    terrain = TerrainGeometry.from_degrees(t["kind"], t["theta_deg"], t["length_m"])
    distance = terrain.signed_distances(log["p_feet_true_in_world"])  # (T, 4), m
    loaded = log["stance_planned"].astype(bool) & (log["fn_meas_n"] > min_force_n)
    return fit_foot_compliance(FOOT_RADIUS_M - distance[loaded], log["fn_meas_n"][loaded])

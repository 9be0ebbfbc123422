"""The feet's compliance: a line ``penetration = offset + compliance * f_n`` through samples.

A bench calibration, as one would measure a real foot's deflection under a load cell: paired
samples of a loaded foot's penetration into the ground and its normal force are fitted by least
squares. The samples come from a finished run's log
(:func:`steepwalk.experiments.foot_calibration.foot_compliance_from_run`, ``steepwalk
identify-foot``); the controller then only believes the number
(``controller.foot_compliance_mm_per_kn``), as it believes the foot radius. MuJoCo's soft
contact is not exactly linear (its impedance depends on the depth and its stiffness on the
leg's configuration): the fit's residual says how far from a line it is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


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


__all__ = ["FootCompliance", "fit_foot_compliance"]

"""Friction coefficient from the forces just before a foot slips (paper section 5.1).

A foot sticks while its ground force ``f`` stays in the cone ``|f_t| <= mu f_n`` (``f_n = n.f``,
``f_t = f - f_n n``, ``n`` the unit terrain normal) and slides once ``|f_t|`` reaches ``mu f_n``.
Growing the tangential forces until the first foot slips, the ratio ``|f_t| / f_n`` of that foot
right before the slip is therefore ``mu`` (the paper's ``sqrt(f_x^2 + f_y^2) / f_z`` on flat
ground). While the foot slides, the force stays on the cone's boundary (Coulomb), so a detection
a few samples late still reads ``mu``; an early one reads less.

Slip detection works on foot positions only: the robot's own estimates (kinematics plus leg
odometry, or kinematics alone in the base frame) or, for a label, the simulator's ground truth.
Leg odometry places the base from the stance feet, so a slipping foot also drags the other feet's
estimates by a common amount; the median displacement over the feet is removed before the
threshold (one slipping foot out of four does not move the median).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def _normals(normals: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    n = np.asarray(normals, dtype=float)
    n = np.broadcast_to(n, shape)
    norm = np.linalg.norm(n, axis=-1)
    if not np.allclose(norm, 1.0, atol=1e-6):
        raise ValueError(f"normals must be unit vectors; norms range {norm.min()}..{norm.max()}")
    return n


def tangential_ratio(f_feet: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """``|f_t| / f_n`` of every foot at every sample.

    Args:
        f_feet: (T, c, 3) force of the ground on each foot, N.
        normals: unit terrain normals, (3,), (c, 3) or (T, c, 3).

    Returns:
        (T, c) ratios; ``inf`` where the normal force is not positive (no contact, or pulling).
    """
    f = np.asarray(f_feet, dtype=float)
    if f.ndim != 3 or f.shape[-1] != 3:
        raise ValueError(f"f_feet has shape {f.shape}; expected (T, c, 3)")
    n = _normals(normals, f.shape)
    fn = np.einsum("tci,tci->tc", f, n)
    ft = np.linalg.norm(f - fn[..., None] * n, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(fn > 0, ft / np.where(fn > 0, fn, 1.0), np.inf)


@dataclass(frozen=True)
class SlipEvent:
    """The first slip found in a series of foot positions.

    Attributes:
        index: first sample at which a foot's displacement exceeds the threshold.
        foot: index of that foot.
        displacement_m: its displacement at ``index`` (common motion removed), m.
        onset_index: the last sample before ``index`` at which that foot had moved at most
            ``onset_fraction`` of the threshold: where the slide began (the threshold is
            crossed a few samples later; the ratio is read at the onset).
    """

    index: int
    foot: int
    displacement_m: float
    onset_index: int


def detect_slip(
    p_feet: np.ndarray,
    threshold_m: float = 0.002,
    reference_index: int = 0,
    onset_fraction: float = 0.1,
) -> SlipEvent | None:
    """First sample at which a foot has moved ``threshold_m`` relative to the others.

    Args:
        p_feet: (T, c, 3) foot positions, m (world frame, estimated or true).
        threshold_m: displacement that counts as a slip, m.
        reference_index: sample of the reference positions (the start of the push).
        onset_fraction: the slide's onset is the last sample with a displacement at most this
            fraction of ``threshold_m``, in [0, 1).

    Returns:
        The :class:`SlipEvent`, or None if no foot moved that far.
    """
    p = np.asarray(p_feet, dtype=float)
    if p.ndim != 3 or p.shape[-1] != 3:
        raise ValueError(f"p_feet has shape {p.shape}; expected (T, c, 3)")
    if not threshold_m > 0:
        raise ValueError(f"threshold_m = {threshold_m}: must be > 0")
    if not 0 <= onset_fraction < 1:
        raise ValueError(f"onset_fraction = {onset_fraction}: must be in [0, 1)")
    d = p[reference_index:] - p[reference_index]
    d = d - np.median(d, axis=1, keepdims=True)
    dist = np.linalg.norm(d, axis=-1)
    hit = np.argwhere(dist > threshold_m)
    if hit.size == 0:
        return None
    t, foot = hit[0]
    below = np.flatnonzero(dist[: t + 1, foot] <= onset_fraction * threshold_m)
    onset = int(below[-1]) if below.size else 0
    return SlipEvent(
        int(t) + reference_index, int(foot), float(dist[t, foot]), onset + reference_index
    )


def friction_from_forces(
    f_feet: np.ndarray,
    normals: np.ndarray,
    slip_index: int,
    foot: int | None = None,
    lookback: int = 1,
) -> float:
    """The friction coefficient ``|f_t| / f_n`` of the slipping foot just before the slip.

    Read at the slide's onset (:attr:`SlipEvent.onset_index` + 1) rather than at the detection:
    forces estimated from joint torques see the commanded torque, which keeps growing while the
    sliding foot's true force stays on the cone (the surplus accelerates the leg), so a late
    reading overestimates ``mu``.

    Args:
        f_feet: (T, c, 3) force of the ground on each foot, N (estimated from joint torques or
            measured).
        normals: unit terrain normals, (3,), (c, 3) or (T, c, 3).
        slip_index: first sample of the slip (e.g. :attr:`SlipEvent.onset_index` + 1).
        foot: the slipping foot; None takes the foot with the largest ratio at that sample.
        lookback: samples before ``slip_index`` at which the ratio is read (>= 1).

    Raises:
        ValueError: no sample before the slip, or the chosen foot carries no normal force.
    """
    if lookback < 1 or slip_index - lookback < 0:
        raise ValueError(
            f"slip_index = {slip_index}, lookback = {lookback}: need a sample before the slip "
            "(slip_index >= lookback >= 1)"
        )
    r = tangential_ratio(f_feet, normals)[slip_index - lookback]
    if foot is None:
        finite = np.where(np.isfinite(r), r, -np.inf)
        foot = int(np.argmax(finite))
    mu = float(r[foot])
    if not np.isfinite(mu):
        raise ValueError(f"foot {foot} carries no normal force at sample {slip_index - lookback}")
    return mu

"""Leg and joint naming, defined once for the whole package.

The order is the URDF's (and so Pinocchio's and the generated MJCF's): LF, LH, RF, RH, and
within a leg HAA, HFE, KFE. Every 12-vector of joint quantities in steepwalk uses this order;
code looks legs up by name through :data:`LEG_INDEX`, never by a bare number.
"""

from __future__ import annotations

LEGS: tuple[str, ...] = ("LF", "LH", "RF", "RH")
"""Leg names in steepwalk's canonical order (the URDF's)."""

JOINTS_PER_LEG: tuple[str, ...] = ("HAA", "HFE", "KFE")
"""Joint names within a leg, from the trunk outwards."""

N_LEGS = len(LEGS)
N_JOINTS = N_LEGS * len(JOINTS_PER_LEG)

LEG_INDEX: dict[str, int] = {name: i for i, name in enumerate(LEGS)}
"""Position of each leg in :data:`LEGS`."""

JOINT_NAMES: tuple[str, ...] = tuple(f"{leg}_{j}" for leg in LEGS for j in JOINTS_PER_LEG)
"""The 12 joint names, e.g. ``LF_HAA``, in the order of every joint vector."""

URDF_JOINT_NAMES: tuple[str, ...] = tuple(
    f"{leg.lower()}_{j.lower()}_joint" for leg in LEGS for j in JOINTS_PER_LEG
)
"""The same joints as the URDF names them (``lf_haa_joint`` ...)."""

FOOT_LINKS: dict[str, str] = {leg: f"{leg.lower()}_foot" for leg in LEGS}
"""URDF link name of each foot (its origin is the centre of the foot sphere)."""

FOOT_RADIUS_M = 0.02175
"""Radius of HyQ's spherical feet, m (from the URDF)."""


def is_front(leg: str) -> bool:
    """Return True for a front leg (LF, RF)."""
    return check_leg(leg)[1] == "F"


def is_left(leg: str) -> bool:
    """Return True for a left leg (LF, LH)."""
    return check_leg(leg)[0] == "L"


def check_leg(leg: str) -> str:
    """Return ``leg`` unchanged if it names a leg, else raise a ValueError naming the valid ones."""
    if leg not in LEG_INDEX:
        raise ValueError(f"unknown leg {leg!r}; valid legs are {', '.join(LEGS)}")
    return leg


def leg_joint_slice(leg: str) -> slice:
    """Slice of a 12-vector of joint quantities that belongs to ``leg``."""
    i = LEG_INDEX[check_leg(leg)]
    return slice(3 * i, 3 * i + 3)

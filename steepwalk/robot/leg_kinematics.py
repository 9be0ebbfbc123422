"""Analytic kinematics of three-joint legs (HAA, HFE, KFE) in the base frame: FK, Jacobian, IK.

One closed form for every robot of :data:`steepwalk.robot.description.ROBOTS` (HyQ's included:
it is the same code, with HyQ's constants); the tests check it against Pinocchio for each.

Every quantity here is the centre of a foot sphere relative to the trunk (base) frame, in base
axes, m; joint vectors are 12-vectors in :data:`steepwalk.robot.legs.JOINT_NAMES` order, rad.

Geometry, read from the URDF through Pinocchio at construction (nothing is typed in by hand).
At zero joint angles, with the base at the identity, each leg has:

* ``h``: the HAA joint origin; ``a``: the HAA axis (unit; along base +-x for every robot here,
  though only ``a`` perpendicular to ``b`` is assumed);
* ``b``: the HFE axis (unit, perpendicular to ``a``); the KFE axis is parallel to ``b``;
* ``d1 = p_HFE - h``, ``l2 = p_KFE - p_HFE``, ``l3 = p_foot - p_KFE`` (base axes at q = 0).

With ``c = a x b`` the leg's frame ``(a, b, c)`` is orthonormal. Rotating about ``b`` by an
angle is a plain counter-clockwise rotation ``R2(angle)`` of the 2-D coordinates ``(c., a.)``
(because ``b x c = a`` and ``b x a = -c``), and rotating about ``a`` is ``R2(angle)`` of the
coordinates ``(b., c.)`` (because ``a x b = c``, ``a x c = -b``). So, with ``L2 = (l2.c, l2.a)``
and ``L3 = (l3.c, l3.a)``::

    (u, w)   = R2(q_HFE) (L2 + R2(q_KFE) L3)          planar leg, in the (c, a) plane
    A        = d1.a + w                               along a (unchanged by HAA)
    y0       = (d1 + l2 + l3).b                       along b before HAA: a constant
    z0       = d1.c + u                               along c before HAA
    (B, C)   = R2(q_HAA) (y0, z0)
    p_foot   = h + A a + B b + C c                    (forward kinematics)

Inverse kinematics inverts these three lines in turn: ``A = r.a`` gives the planar ``w``;
``|(B, C)| = |(y0, z0)|`` gives ``z0`` (on the side of ``c`` where the foot hangs at q = 0, i.e.
below the hip), then ``q_HAA`` from the two angles; the law of cosines gives ``q_KFE`` on the
branch that points each knee as the robot's description says (HyQ and ANYmal: front knees
backward, hind knees forward; Unitree: every knee backward), which for a KFE range of one sign
is that sign (HyQ: front legs KFE < 0, hind legs KFE > 0), and ``q_HFE`` follows. A target out
of reach is projected onto the workspace boundary (the leg points at it, fully stretched or
folded) and flagged in :attr:`IkResult.reachable`; ``strict=True`` raises
:class:`UnreachableFootTargetError` instead.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from steepwalk.errors import KinematicsError
from steepwalk.robot.description import RobotDescription, hyq_description
from steepwalk.robot.legs import FOOT_RADIUS_M, LEGS, N_JOINTS
from steepwalk.terrain import TerrainGeometry

_TOL_AXIS = 1e-6


class UnreachableFootTargetError(KinematicsError, ValueError):
    """A foot target that no joint configuration reaches (``strict=True`` IK).

    Attributes:
        legs: names of the legs whose targets are out of reach.
        p_feet_in_base: the (4, 3) targets that were asked for, m, base frame.
    """

    def __init__(self, legs: tuple[str, ...], p_feet_in_base: np.ndarray) -> None:
        self.legs = legs
        self.p_feet_in_base = np.array(p_feet_in_base, dtype=float)
        super().__init__(
            f"foot target out of the leg's workspace for {', '.join(legs)}: "
            f"{np.array2string(self.p_feet_in_base, precision=4)}"
        )


@dataclass
class IkResult:
    """Result of :meth:`LegKinematics.inverse`.

    Attributes:
        q_joints_rad: the 12 joint angles, rad (for unreachable legs: the closest configuration
            on the workspace boundary, pointing at the target).
        reachable: (4,) bool per leg in :data:`LEGS` order: the target is in the workspace.
        within_limits: (4,) bool per leg: the solution lies inside the URDF joint limits.
    """

    q_joints_rad: np.ndarray
    reachable: np.ndarray
    within_limits: np.ndarray

    @property
    def ok(self) -> bool:
        """True when every leg reached its target inside its joint limits."""
        return bool(np.all(self.reachable) and np.all(self.within_limits))


class _LegConst(NamedTuple):
    """One leg's geometry as Python floats (unpacked at the top of the scalar fast paths)."""

    hx: float
    hy: float
    hz: float
    ax: float
    ay: float
    az: float
    bx: float
    by: float
    bz: float
    cx: float
    cy: float
    cz: float
    d1a: float
    d1b: float
    d1c: float
    y0: float
    l2b: float
    L2u: float
    L2w: float
    L3u: float
    L3w: float
    len2: float
    len3: float
    dphi: float  # phi3 - phi2
    z0s: float
    knee: float
    rmin: float
    rmax: float
    lo0: float  # joint limits with the 1e-9 rad slack
    lo1: float
    lo2: float
    hi0: float
    hi1: float
    hi2: float


_TWO_PI = 2.0 * math.pi


def _ik_branch(k: _LegConst, px: float, py: float, pz: float, z0s: float) -> tuple:
    """Scalar IK of one leg on one side of ``c``: ``(q0, q1, q2, reachable)``, as ``_solve``."""
    rx, ry, rz = px - k.hx, py - k.hy, pz - k.hz
    r_a = rx * k.ax + ry * k.ay + rz * k.az
    r_b = rx * k.bx + ry * k.by + rz * k.bz
    r_c = rx * k.cx + ry * k.cy + rz * k.cz
    y0 = k.y0
    z0_sq = r_b * r_b + r_c * r_c - y0 * y0
    reachable = z0_sq >= 0.0
    z0 = z0s * math.sqrt(z0_sq) if reachable else 0.0 * z0s
    q0 = math.atan2(r_c, r_b) - math.atan2(z0, y0)
    u = z0 - k.d1c
    w = r_a - k.d1a
    dist = math.hypot(u, w)
    rmin, rmax = k.rmin, k.rmax
    reachable = reachable and rmin - 1e-12 <= dist <= rmax + 1e-12
    dist_c = min(max(dist, rmin), rmax)
    len2, len3 = k.len2, k.len3
    cos_rel = (dist_c * dist_c - len2 * len2 - len3 * len3) / (2.0 * len2 * len3)
    rel = k.knee * math.acos(min(max(cos_rel, -1.0), 1.0))
    q2 = rel - k.dphi
    c2, s2 = math.cos(q2), math.sin(q2)
    k_u = c2 * k.L3u - s2 * k.L3w
    k_w = s2 * k.L3u + c2 * k.L3w
    q1 = math.atan2(w, u) - math.atan2(k.L2w + k_w, k.L2u + k_u)
    pi = math.pi
    return (q0 + pi) % _TWO_PI - pi, (q1 + pi) % _TWO_PI - pi, (q2 + pi) % _TWO_PI - pi, reachable


def _ik_leg(k: _LegConst, px: float, py: float, pz: float) -> tuple:
    """Scalar IK of one leg, both branches as :meth:`LegKinematics.inverse`.

    Returns:
        ``(q0, q1, q2, reachable, within_limits)``.
    """
    q0, q1, q2, reach = _ik_branch(k, px, py, pz, k.z0s)
    if k.lo0 <= q0 <= k.hi0 and k.lo1 <= q1 <= k.hi1 and k.lo2 <= q2 <= k.hi2:
        return q0, q1, q2, reach, True
    a0, a1, a2, reach_alt = _ik_branch(k, px, py, pz, -k.z0s)
    if reach_alt and k.lo0 <= a0 <= k.hi0 and k.lo1 <= a1 <= k.hi1 and k.lo2 <= a2 <= k.hi2:
        return a0, a1, a2, True, True
    return q0, q1, q2, reach, False


def _fk_leg(k: _LegConst, q0: float, q1: float, q2: float) -> tuple[float, float, float]:
    """Scalar FK of one leg: the foot centre (x, y, z), base frame."""
    c1, s1 = math.cos(q1), math.sin(q1)
    c12, s12 = math.cos(q1 + q2), math.sin(q1 + q2)
    cos0, sin0 = math.cos(q0), math.sin(q0)
    A = k.d1a + (s1 * k.L2u + c1 * k.L2w) + (s12 * k.L3u + c12 * k.L3w)
    C = k.d1c + (c1 * k.L2u - s1 * k.L2w) + (c12 * k.L3u - s12 * k.L3w)
    B = cos0 * k.y0 - sin0 * C
    C = sin0 * k.y0 + cos0 * C
    return (
        k.hx + A * k.ax + B * k.bx + C * k.cx,
        k.hy + A * k.ay + B * k.by + C * k.cy,
        k.hz + A * k.az + B * k.bz + C * k.cz,
    )


def _jac_leg(k: _LegConst, q0: float, q1: float, q2: float) -> tuple[float, ...]:
    """Scalar foot Jacobian of one leg, row-major ``(J00, J01, ..., J22)``, m/rad.

    In the leg frame ``(a, b, c)`` the cross products are closed form: with the foot at
    ``A a + B b + C c`` from the hip, ``a x (p - h) = B c - C b``; with ``e = sin0 b - cos0 c``
    (``b_rot x a``), ``b_rot x (p - p_HFE) = (k_u + t_u) a + (k_w + t_w) e`` and
    ``b_rot x (p - p_KFE) = t_u a + t_w e``.
    """
    c1, s1 = math.cos(q1), math.sin(q1)
    c12, s12 = math.cos(q1 + q2), math.sin(q1 + q2)
    cos0, sin0 = math.cos(q0), math.sin(q0)
    k_u, k_w = c1 * k.L2u - s1 * k.L2w, s1 * k.L2u + c1 * k.L2w
    t_u, t_w = c12 * k.L3u - s12 * k.L3w, s12 * k.L3u + c12 * k.L3w
    C0 = k.d1c + k_u + t_u
    B = cos0 * k.y0 - sin0 * C0
    C = sin0 * k.y0 + cos0 * C0
    bx, by, bz, cx, cy, cz = k.bx, k.by, k.bz, k.cx, k.cy, k.cz
    ex, ey, ez = sin0 * bx - cos0 * cx, sin0 * by - cos0 * cy, sin0 * bz - cos0 * cz
    u1, w1 = k_u + t_u, k_w + t_w
    ax, ay, az = k.ax, k.ay, k.az
    return (
        B * cx - C * bx,
        u1 * ax + w1 * ex,
        t_u * ax + t_w * ex,
        B * cy - C * by,
        u1 * ay + w1 * ey,
        t_u * ay + t_w * ey,
        B * cz - C * bz,
        u1 * az + w1 * ez,
        t_u * az + t_w * ez,
    )


def damped_inverse_3x3(J: tuple[float, ...], lam2: float) -> tuple[float, ...]:
    """``(J J^T + lam2 I)^-1`` of a 3x3 ``J`` (row-major), by the adjugate: 6 unique entries."""
    j0, j1, j2, j3, j4, j5, j6, j7, j8 = J
    m00 = j0 * j0 + j1 * j1 + j2 * j2 + lam2
    m01 = j0 * j3 + j1 * j4 + j2 * j5
    m02 = j0 * j6 + j1 * j7 + j2 * j8
    m11 = j3 * j3 + j4 * j4 + j5 * j5 + lam2
    m12 = j3 * j6 + j4 * j7 + j5 * j8
    m22 = j6 * j6 + j7 * j7 + j8 * j8 + lam2
    a00 = m11 * m22 - m12 * m12
    a01 = m02 * m12 - m01 * m22
    a02 = m01 * m12 - m02 * m11
    inv = 1.0 / (m00 * a00 + m01 * a01 + m02 * a02)
    return (
        a00 * inv,
        a01 * inv,
        a02 * inv,
        (m00 * m22 - m02 * m02) * inv,
        (m01 * m02 - m00 * m12) * inv,
        (m00 * m11 - m01 * m01) * inv,
    )


def damped_rates_3x3(J: tuple[float, ...], M: tuple[float, ...], vx: float, vy: float, vz: float):
    """``J^T M v`` for ``M`` from :func:`damped_inverse_3x3`: the damped joint rates (3 floats)."""
    m00, m01, m02, m11, m12, m22 = M
    x0 = m00 * vx + m01 * vy + m02 * vz
    x1 = m01 * vx + m11 * vy + m12 * vz
    x2 = m02 * vx + m12 * vy + m22 * vz
    return (
        J[0] * x0 + J[3] * x1 + J[6] * x2,
        J[1] * x0 + J[4] * x1 + J[7] * x2,
        J[2] * x0 + J[5] * x1 + J[8] * x2,
    )


def _min_singular_value(J: tuple[float, ...]) -> float:
    """Lowest singular value of a 3x3 ``J`` (row-major): closed-form eigenvalues of ``J^T J``.

    The trigonometric solution of the characteristic cubic, refined by one Newton step on
    ``det(J^T J - lambda I)`` (which restores full precision near repeated eigenvalues).
    """
    j0, j1, j2, j3, j4, j5, j6, j7, j8 = J
    n00 = j0 * j0 + j3 * j3 + j6 * j6
    n11 = j1 * j1 + j4 * j4 + j7 * j7
    n22 = j2 * j2 + j5 * j5 + j8 * j8
    n01 = j0 * j1 + j3 * j4 + j6 * j7
    n02 = j0 * j2 + j3 * j5 + j6 * j8
    n12 = j1 * j2 + j4 * j5 + j7 * j8
    q = (n00 + n11 + n22) / 3.0
    p1 = n01 * n01 + n02 * n02 + n12 * n12
    d0, d1, d2 = n00 - q, n11 - q, n22 - q
    p = math.sqrt((d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1) / 6.0)
    if p == 0.0:
        return math.sqrt(max(q, 0.0))
    det_b = (d0 * (d1 * d2 - n12 * n12) - n01 * (n01 * d2 - n12 * n02)
             + n02 * (n01 * n12 - d1 * n02)) / (p * p * p)  # fmt: skip
    r = min(max(0.5 * det_b, -1.0), 1.0)
    lam = q + 2.0 * p * math.cos(math.acos(r) / 3.0 + _TWO_PI / 3.0)
    # One Newton step on f(lam) = det(N - lam I); f' = -(sum of the principal 2x2 minors).
    e0, e1, e2 = n00 - lam, n11 - lam, n22 - lam
    m0, m1, m2 = e1 * e2 - n12 * n12, e0 * e2 - n02 * n02, e0 * e1 - n01 * n01
    f = e0 * m0 - n01 * (n01 * e2 - n12 * n02) + n02 * (n01 * n12 - e1 * n02)
    df = m0 + m1 + m2
    if df != 0.0:
        step = f / df
        if abs(step) < 0.5 * abs(lam) + 1e-300:
            lam += step
    return math.sqrt(max(lam, 0.0))


class LegKinematics:
    """Forward/inverse kinematics and foot Jacobians of the four legs, in the base frame.

    Any robot whose legs are three revolute joints (HAA, HFE, KFE) with the HFE axis
    perpendicular to the HAA axis and the KFE axis parallel to the HFE axis (same direction),
    whatever the link offsets: the constants of the module docstring are read from the model's
    joint placements at q = 0.

    Args:
        model: a ``pinocchio.Model`` with a free-flyer root whose leg joints are revolute-z, in
            steepwalk's order (``HyqModel(...).model``,
            :func:`~steepwalk.robot.model.build_pinocchio_model`); only its kinematic tree
            (joint placements, foot frames, joint limits) is used.
        description: the robot (joint and foot frame names, knee directions); HyQ's if None.

    Attributes:
        hip_in_base: (4, 3) HAA joint origins, m, base frame (the "hips"/"shoulders").
        haa_axis, hfe_axis: (4, 3) unit joint axes at q = 0, base frame.
        q_lower_rad, q_upper_rad: (12,) URDF joint limits, rad.
        knee_sign: (4,) the sign of the knee's relative angle on the IK branch: the one that
            puts each knee on the side :meth:`RobotDescription.knee_points_forward` says (HyQ:
            front KFE < 0, hind KFE > 0, which is also the sign of its KFE joint range).

    Raises:
        ValueError: if a leg's joints are not RZ, the HFE axis is not perpendicular to the HAA
            axis, the KFE axis not parallel to the HFE axis, or a knee direction contradicts a
            KFE joint range that excludes the other branch.
    """

    def __init__(self, model: pin.Model, description: RobotDescription | None = None) -> None:
        desc = description if description is not None else hyq_description()
        self.description = desc
        data = model.createData()
        pin.forwardKinematics(model, data, pin.neutral(model))
        pin.updateFramePlacements(model, data)
        n = len(LEGS)
        self.hip_in_base = np.zeros((n, 3))
        self.haa_axis = np.zeros((n, 3))
        self.hfe_axis = np.zeros((n, 3))
        self._c = np.zeros((n, 3))
        d1, l2, l3 = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3))
        joint_names = desc.urdf_joint_names
        for i, leg in enumerate(LEGS):
            ids = [model.getJointId(joint_names[3 * i + k]) for k in range(3)]
            haa, hfe, kfe = (data.oMi[j] for j in ids)
            for j, name in zip(ids, joint_names[3 * i : 3 * i + 3], strict=True):
                if model.joints[j].shortname() != "JointModelRZ":
                    raise ValueError(f"joint {name} is {model.joints[j].shortname()}; need RZ")
            a, b, b2 = haa.rotation[:, 2], hfe.rotation[:, 2], kfe.rotation[:, 2]
            if abs(a @ b) > _TOL_AXIS:
                raise ValueError(f"{leg}: HFE axis {b} is not perpendicular to the HAA axis {a}")
            if np.linalg.norm(np.cross(b, b2)) > _TOL_AXIS or b @ b2 < 0:
                raise ValueError(f"{leg}: KFE axis {b2} must be parallel to the HFE axis {b}")
            foot = data.oMf[model.getFrameId(desc.foot_frames[leg])].translation
            self.hip_in_base[i] = haa.translation
            self.haa_axis[i], self.hfe_axis[i] = a, b
            self._c[i] = np.cross(a, b)
            d1[i] = hfe.translation - haa.translation
            l2[i] = kfe.translation - hfe.translation
            l3[i] = foot - kfe.translation
        self.q_lower_rad = np.array(model.lowerPositionLimit[7 : 7 + N_JOINTS], dtype=float)
        self.q_upper_rad = np.array(model.upperPositionLimit[7 : 7 + N_JOINTS], dtype=float)
        a, b, c = self.haa_axis, self.hfe_axis, self._c
        dot = lambda u, v: np.einsum("ij,ij->i", u, v)  # noqa: E731 - row-wise dot product
        self._d1 = d1
        self._d1_a, self._d1_c = dot(d1, a), dot(d1, c)
        self._d1_b, self._l2_b = dot(d1, b), dot(l2, b)
        self._y0 = dot(d1 + l2 + l3, b)  # b-components are constant along the chain
        self._L2 = np.stack([dot(l2, c), dot(l2, a)], axis=1)  # (c, a) coordinates
        self._L3 = np.stack([dot(l3, c), dot(l3, a)], axis=1)
        self._len2 = np.linalg.norm(self._L2, axis=1)
        self._len3 = np.linalg.norm(self._L3, axis=1)
        self._phi2 = np.arctan2(self._L2[:, 1], self._L2[:, 0])
        self._phi3 = np.arctan2(self._L3[:, 1], self._L3[:, 0])
        # The foot hangs on the side of c where it is at q = 0: z0 keeps that sign.
        self._z0_sign = np.sign(self._d1_c + self._L2[:, 0] + self._L3[:, 0])
        self.knee_sign = np.array([self._knee_sign(i, desc) for i in range(n)])
        self._r_min = np.abs(self._len2 - self._len3)
        self._r_max = self._len2 + self._len3
        # Per-leg constants as Python floats for the scalar fast paths (no NumPy per call).
        self._k = tuple(
            _LegConst(
                *self.hip_in_base[i].tolist(),
                *a[i].tolist(),
                *b[i].tolist(),
                *c[i].tolist(),
                *(float(x[i]) for x in (self._d1_a, self._d1_b, self._d1_c, self._y0)),
                float(self._l2_b[i]),
                *self._L2[i].tolist(),
                *self._L3[i].tolist(),
                float(self._len2[i]),
                float(self._len3[i]),
                float(self._phi3[i] - self._phi2[i]),
                float(self._z0_sign[i]),
                float(self.knee_sign[i]),
                float(self._r_min[i]),
                float(self._r_max[i]),
                *(self.q_lower_rad[3 * i : 3 * i + 3] - 1e-9).tolist(),
                *(self.q_upper_rad[3 * i : 3 * i + 3] + 1e-9).tolist(),
            )
            for i in range(n)
        )

    def _knee_sign(self, i: int, desc: RobotDescription) -> float:
        """The sign of leg i's relative knee angle that points its knee as ``desc`` says.

        For a foot straight out of the hip along c (at 0.8 of the reach), each sign of the
        law-of-cosines angle puts the knee on one side of the hip-foot line; the chosen one puts
        it ahead of the foot (base +x) for a knee that points forward, behind it otherwise. A
        KFE range of one sign (HyQ's, Unitree's) must agree, else the robot's knee direction in
        :data:`~steepwalk.robot.description.ROBOTS` is wrong.
        """
        L2u, L2w = self._L2[i]
        L3u, L3w = self._L3[i]
        len2, len3 = self._len2[i], self._len3[i]
        r = 0.8 * (len2 + len3)
        u, w = self._z0_sign[i] * r, 0.0
        cos_rel = (r * r - len2 * len2 - len3 * len3) / (2.0 * len2 * len3)
        forward = desc.knee_points_forward(LEGS[i])
        lo, hi = self.q_lower_rad[3 * i + 2], self.q_upper_rad[3 * i + 2]
        for sign in (1.0, -1.0):
            q2 = sign * math.acos(min(max(cos_rel, -1.0), 1.0)) - (self._phi3[i] - self._phi2[i])
            q2 = (q2 + math.pi) % _TWO_PI - math.pi
            k_u = math.cos(q2) * L3u - math.sin(q2) * L3w
            k_w = math.sin(q2) * L3u + math.cos(q2) * L3w
            q1 = math.atan2(w, u) - math.atan2(L2w + k_w, L2u + k_u)
            knee_u = math.cos(q1) * L2u - math.sin(q1) * L2w
            knee_w = math.sin(q1) * L2u + math.cos(q1) * L2w
            ahead = (knee_u - u) * self._c[i, 0] + (knee_w - w) * self.haa_axis[i, 0]
            if (ahead > 0.0) == forward:
                if not lo <= q2 <= hi:
                    raise ValueError(
                        f"{LEGS[i]}: a knee pointing {'forward' if forward else 'backward'} "
                        f"needs KFE = {q2:.3f} rad, outside its range [{lo:.3f}, {hi:.3f}] rad"
                    )
                return sign
        raise ValueError(f"{LEGS[i]}: no knee branch points its knee as asked")  # pragma: no cover

    # -- scalar fast paths (Python floats per leg; NumPy only to take inputs and give outputs) ---
    def forward(self, q_joints: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Foot-centre positions (4, 3), m, base frame, in :data:`LEGS` order.

        Args:
            q_joints: the 12 joint angles, rad.
            out: optional (4, 3) array to write into.
        """
        q = np.asarray(q_joints, dtype=float).reshape(-1).tolist()
        rows = [_fk_leg(k, *q[3 * i : 3 * i + 3]) for i, k in enumerate(self._k)]
        if out is None:
            return np.array(rows)
        out[:] = rows
        return out

    def foot_jacobians(self, q_joints: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Foot Jacobians (4, 3, 3): d p_foot_in_base / d (q_HAA, q_HFE, q_KFE) per leg.

        Columns are ``axis x (p_foot - p_joint)`` for each revolute joint (base frame), m/rad.

        Args:
            q_joints: the 12 joint angles, rad.
            out: optional (4, 3, 3) array to write into.
        """
        q = np.asarray(q_joints, dtype=float).reshape(-1).tolist()
        flat = [_jac_leg(k, *q[3 * i : 3 * i + 3]) for i, k in enumerate(self._k)]
        if out is None:
            return np.array(flat).reshape(len(LEGS), 3, 3)
        out.reshape(len(LEGS), 9)[:] = flat
        return out

    def joint_velocities(
        self,
        q_joints: np.ndarray,
        v_feet_in_base: np.ndarray,
        min_singular_value: float = 1e-6,
        out: np.ndarray | None = None,
    ) -> np.ndarray:
        """Joint rates (12,), rad/s, that move the feet at ``v_feet_in_base`` (4, 3), m/s.

        Uses a damped inverse near singularities (damping ``min_singular_value``, m):
        ``qd = J^T (J J^T + lambda^2 I)^-1 v`` per leg, the 3x3 inverse by its adjugate.

        Args:
            q_joints: the 12 joint angles, rad.
            v_feet_in_base: (4, 3) foot velocities relative to the base, base axes, m/s.
            min_singular_value: the damping lambda, m.
            out: optional (12,) array to write into.
        """
        q = np.asarray(q_joints, dtype=float).reshape(-1).tolist()
        v = np.asarray(v_feet_in_base, dtype=float).reshape(-1).tolist()
        lam2 = min_singular_value * min_singular_value
        qd = []
        for i, k in enumerate(self._k):
            J = _jac_leg(k, *q[3 * i : 3 * i + 3])
            qd.extend(damped_rates_3x3(J, damped_inverse_3x3(J, lam2), *v[3 * i : 3 * i + 3]))
        if out is None:
            return np.array(qd)
        out[:] = qd
        return out

    def inverse(self, p_feet_in_base: np.ndarray, strict: bool = False) -> IkResult:
        """Joint angles that put the four foot centres at ``p_feet_in_base`` (4, 3), m.

        The branch is :attr:`knee_sign`'s (HyQ: front KFE < 0, hind KFE > 0; the foot below
        the hip). Targets out of
        reach are handled as the module docstring says: flagged in ``reachable`` and replaced by
        the closest boundary configuration, or (``strict``) an exception.

        Raises:
            UnreachableFootTargetError: with ``strict=True``, if any target is out of reach.
        """
        p = np.asarray(p_feet_in_base, dtype=float).reshape(len(LEGS), 3)
        flat = p.reshape(-1).tolist()
        q, reach, within = [], [], []
        for i, k in enumerate(self._k):
            q0, q1, q2, ok, inside = _ik_leg(k, *flat[3 * i : 3 * i + 3])
            q += (q0, q1, q2)
            reach.append(ok)
            within.append(inside)
        if strict and not all(reach):
            legs = tuple(leg for leg, ok in zip(LEGS, reach, strict=True) if not ok)
            raise UnreachableFootTargetError(legs, p)
        return IkResult(
            q_joints_rad=np.array(q), reachable=np.array(reach), within_limits=np.array(within)
        )

    def leg_inverse(self, leg_index: int, x: float, y: float, z: float) -> tuple:
        """IK of one leg for a foot target ``(x, y, z)`` in the base frame (Python floats).

        The same solution as :meth:`inverse` for that leg, without any array.

        Returns:
            ``(q_HAA, q_HFE, q_KFE, reachable, within_limits)``.
        """
        return _ik_leg(self._k[leg_index], x, y, z)

    def leg_forward(self, leg_index: int, q0: float, q1: float, q2: float) -> tuple:
        """FK of one leg: the foot centre ``(x, y, z)``, m, base frame (Python floats)."""
        return _fk_leg(self._k[leg_index], q0, q1, q2)

    def leg_jacobian(self, leg_index: int, q0: float, q1: float, q2: float) -> tuple:
        """Foot Jacobian of one leg as 9 floats, row-major (one leg of :meth:`foot_jacobians`)."""
        return _jac_leg(self._k[leg_index], q0, q1, q2)

    def leg_min_singular_value(self, leg_index: int, q0: float, q1: float, q2: float) -> float:
        """Lowest singular value of one leg's foot Jacobian, m/rad (closed form, no SVD)."""
        return _min_singular_value(_jac_leg(self._k[leg_index], q0, q1, q2))

    def foot_velocities(self, q_joints: np.ndarray, qd_joints: np.ndarray) -> np.ndarray:
        """Foot-centre velocities (4, 3) relative to the base, base axes, m/s."""
        J = self.foot_jacobians(q_joints)
        return np.einsum("lij,lj->li", J, np.asarray(qd_joints, dtype=float).reshape(-1, 3))

    def min_singular_values(self, q_joints: np.ndarray) -> np.ndarray:
        """Lowest singular value (4,) of each leg's foot Jacobian, m/rad (0 at a singularity).

        The closed form of :meth:`leg_min_singular_value` for every leg (the tests check it
        against an SVD).
        """
        q = np.asarray(q_joints, dtype=float).reshape(-1).tolist()
        return np.array(
            [_min_singular_value(_jac_leg(k, *q[3 * i : 3 * i + 3])) for i, k in enumerate(self._k)]
        )


@dataclass
class NominalStance:
    """The standing configuration the robot starts from.

    Attributes:
        p_base_in_world: base position (3,), m.
        R_base_to_world: base orientation (3, 3) (level: identity).
        q_joints_rad: the 12 joint angles, rad.
        p_feet_in_world: foot-sphere centres (4, 3), m, world frame.
        com_in_world: whole-body CoM (3,), m, world frame.
    """

    p_base_in_world: np.ndarray
    R_base_to_world: np.ndarray
    q_joints_rad: np.ndarray
    p_feet_in_world: np.ndarray
    com_in_world: np.ndarray


def pitch_rotation(pitch_rad: float) -> np.ndarray:
    """Rotation base to world of a trunk pitched nose up by ``pitch_rad`` (about world -y)."""
    c, s = np.cos(pitch_rad), np.sin(pitch_rad)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def nominal_stance(
    kinematics: LegKinematics,
    terrain: TerrainGeometry,
    *,
    foot_x_offset_m: float,
    stance_width_m: float,
    height_m: float,
    foot_penetration_m: float,
    com_in_base: Callable[[np.ndarray], np.ndarray] | None = None,
    base_x_m: float = 0.0,
    foot_radius_m: float = FOOT_RADIUS_M,
    iterations: int = 50,
    trunk_pitch_rad: float = 0.0,
) -> NominalStance:
    """Standing configuration: trunk level (or pitched), four feet resting on the terrain.

    Foot centres at ``x = base_x +- (hip_x + foot_x_offset_m)`` (front +, hind -; ``hip_x`` is
    the HAA origin's x, 0.3735 m), ``y = +- stance_width_m`` (left +), and along the local terrain
    normal ``n`` at ``foot_radius_m - foot_penetration_m`` from the surface (the resting
    penetration, see ``SimConfig.foot_penetration_m``): for a face ``n.p = offset``, the centre
    height is the ``z`` solving ``n.p = offset + radius - penetration``. The base is at
    ``(base_x, 0, z_b)`` with ``z_b`` chosen so that the whole-body CoM is ``height_m`` above the
    feet's mean plane at the CoM's horizontal position
    (:meth:`~steepwalk.terrain.TerrainGeometry.footing_height_at`, the planner's measure; the
    feet's mean height on flat ground and on the groove) (a few fixed-point iterations, the CoM
    moves with the legs).

    Args:
        kinematics: the leg kinematics.
        terrain: the terrain to stand on.
        foot_x_offset_m: ``GaitConfig.foot_x_offset_m``, m.
        stance_width_m: ``GaitConfig.stance_width_m``, m.
        height_m: ``GaitConfig.height_m``, CoM above the feet's mean plane, m (vertical).
        foot_penetration_m: ``SimConfig.foot_penetration_m``, m.
        com_in_base: callable ``q_joints -> CoM (3,) in the base frame, m``; None: the CoM is
            taken at the base origin.
        base_x_m: base x in world, m.
        foot_radius_m: foot sphere radius, m.
        iterations: most fixed-point iterations on the base height (stops at 1e-12 m).
        trunk_pitch_rad: trunk pitch, rad, nose up positive (a rotation of -pitch about the
            world y axis); the feet keep their world x, the hips move with the trunk.

    Raises:
        UnreachableFootTargetError: if the stance cannot be reached.
    """
    p_feet = np.zeros((len(LEGS), 3))
    hip_x = np.abs(kinematics.hip_in_base[:, 0])
    for i, leg in enumerate(LEGS):
        sx = 1.0 if leg[1] == "F" else -1.0
        sy = 1.0 if leg[0] == "L" else -1.0
        x = base_x_m + sx * (hip_x[i] + foot_x_offset_m)
        y = sy * stance_width_m
        probe = np.array([x, y, terrain.height_at(x, y)])
        face = terrain.face_at(probe)
        n = face.normal
        target = face.offset_m + foot_radius_m - foot_penetration_m
        z = (target - n[0] * x - n[1] * y) / n[2]
        p_feet[i] = (x, y, z)
    R = pitch_rotation(trunk_pitch_rad)
    com_b = np.zeros(3)
    for _ in range(max(1, iterations)):
        com_w = R @ com_b
        ground_z = terrain.footing_height_at(p_feet, base_x_m + com_w[0], com_w[1])
        p_base = np.array([base_x_m, 0.0, ground_z + height_m - com_w[2]])
        q = kinematics.inverse((p_feet - p_base) @ R, strict=True).q_joints_rad
        if com_in_base is None:
            break
        com_new = np.asarray(com_in_base(q), dtype=float)
        converged = np.max(np.abs(com_new - com_b)) < 1e-12
        com_b = com_new
        if converged:
            break
    return NominalStance(
        p_base_in_world=p_base,
        R_base_to_world=R,
        q_joints_rad=q,
        p_feet_in_world=p_feet,
        com_in_world=p_base + R @ com_b,
    )

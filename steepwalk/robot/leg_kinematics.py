"""Analytic kinematics of HyQ's 3-DoF legs in the base frame: FK, foot Jacobian, IK.

Every quantity here is the centre of a foot sphere relative to the trunk (base) frame, in base
axes, m; joint vectors are 12-vectors in :data:`steepwalk.robot.legs.JOINT_NAMES` order, rad.

Geometry, read from the URDF through Pinocchio at construction (nothing is typed in by hand).
At zero joint angles, with the base at the identity, each leg has:

* ``h``: the HAA joint origin; ``a``: the HAA axis (unit, along base +-x);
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
branch HyQ uses (the sign of the KFE joint range: front legs KFE < 0, hind legs KFE > 0) and
``q_HFE`` follows. A target out of reach is projected onto the workspace boundary (the leg
points at it, fully stretched or folded) and flagged in :attr:`IkResult.reachable`;
``strict=True`` raises :class:`UnreachableFootTargetError` instead.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from steepwalk.robot.legs import FOOT_LINKS, FOOT_RADIUS_M, LEGS, N_JOINTS, URDF_JOINT_NAMES
from steepwalk.terrain import TerrainGeometry

_TOL_AXIS = 1e-6


class UnreachableFootTargetError(ValueError):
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


def _r2(angle: np.ndarray, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotate the 2-D vectors ``(x, y)`` counter-clockwise by ``angle`` (all (4,) arrays)."""
    c, s = np.cos(angle), np.sin(angle)
    return c * x - s * y, s * x + c * y


class LegKinematics:
    """Forward/inverse kinematics and foot Jacobians of the four legs, in the base frame.

    Args:
        model: a ``pinocchio.Model`` of HyQ with a free-flyer root (e.g. ``HyqModel().model``);
            only its kinematic tree (joint placements, foot frames, joint limits) is used.

    Attributes:
        hip_in_base: (4, 3) HAA joint origins, m, base frame (the "hips"/"shoulders").
        haa_axis, hfe_axis: (4, 3) unit joint axes at q = 0, base frame.
        q_lower_rad, q_upper_rad: (12,) URDF joint limits, rad.
        knee_sign: (4,) +1 (hind: KFE > 0) or -1 (front: KFE < 0), the IK branch.

    Raises:
        ValueError: if the model's legs are not HAA about base x with parallel HFE/KFE axes.
    """

    def __init__(self, model: pin.Model) -> None:
        data = model.createData()
        pin.forwardKinematics(model, data, pin.neutral(model))
        pin.updateFramePlacements(model, data)
        n = len(LEGS)
        self.hip_in_base = np.zeros((n, 3))
        self.haa_axis = np.zeros((n, 3))
        self.hfe_axis = np.zeros((n, 3))
        self._c = np.zeros((n, 3))
        d1, l2, l3 = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3))
        for i, leg in enumerate(LEGS):
            ids = [model.getJointId(URDF_JOINT_NAMES[3 * i + k]) for k in range(3)]
            haa, hfe, kfe = (data.oMi[j] for j in ids)
            for j, name in zip(ids, URDF_JOINT_NAMES[3 * i : 3 * i + 3], strict=True):
                if model.joints[j].shortname() != "JointModelRZ":
                    raise ValueError(f"joint {name} is {model.joints[j].shortname()}; need RZ")
            a, b, b2 = haa.rotation[:, 2], hfe.rotation[:, 2], kfe.rotation[:, 2]
            if abs(abs(a[0]) - 1.0) > _TOL_AXIS:
                raise ValueError(f"{leg}: HAA axis {a} is not along base x")
            if abs(a @ b) > _TOL_AXIS or np.linalg.norm(np.cross(b, b2)) > _TOL_AXIS or b @ b2 < 0:
                raise ValueError(
                    f"{leg}: HFE axis {b} and KFE axis {b2} must be parallel and ⟂ HAA"
                )
            foot = data.oMf[model.getFrameId(FOOT_LINKS[leg])].translation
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
        kfe_mid = 0.5 * (self.q_lower_rad[2::3] + self.q_upper_rad[2::3])
        self.knee_sign = np.where(kfe_mid >= 0.0, 1.0, -1.0)
        self._r_min = np.abs(self._len2 - self._len3)
        self._r_max = self._len2 + self._len3

    # -- forward kinematics ---------------------------------------------------------------------
    def _chain(self, q_joints: np.ndarray) -> tuple[np.ndarray, ...]:
        """Foot, HFE and KFE positions (4, 3) and the rotated HFE axis (4, 3), base frame."""
        q = np.asarray(q_joints, dtype=float).reshape(len(LEGS), 3)
        q0, q1, q2 = q[:, 0], q[:, 1], q[:, 2]
        a, b, c, h = self.haa_axis, self.hfe_axis, self._c, self.hip_in_base
        # Knee in the (c, a) plane relative to HFE, then the foot.
        k_u, k_w = _r2(q1, self._L2[:, 0], self._L2[:, 1])
        t_u, t_w = _r2(q1 + q2, self._L3[:, 0], self._L3[:, 1])
        cos0, sin0 = np.cos(q0), np.sin(q0)

        def place(along_a, along_b, along_c):
            bb, cc = cos0 * along_b - sin0 * along_c, sin0 * along_b + cos0 * along_c
            return h + along_a[:, None] * a + bb[:, None] * b + cc[:, None] * c

        p_hfe = place(self._d1_a, self._d1_b, self._d1_c)
        p_kfe = place(self._d1_a + k_w, self._d1_b + self._l2_b, self._d1_c + k_u)
        p_foot = place(self._d1_a + k_w + t_w, self._y0, self._d1_c + k_u + t_u)
        b_rot = cos0[:, None] * b + sin0[:, None] * c
        return p_foot, p_hfe, p_kfe, b_rot

    def forward(self, q_joints: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Foot-centre positions (4, 3), m, base frame, in :data:`LEGS` order.

        Args:
            q_joints: the 12 joint angles, rad.
            out: optional (4, 3) array to write into.
        """
        p = self._chain(q_joints)[0]
        if out is None:
            return p
        out[:] = p
        return out

    def foot_jacobians(self, q_joints: np.ndarray) -> np.ndarray:
        """Foot Jacobians (4, 3, 3): d p_foot_in_base / d (q_HAA, q_HFE, q_KFE) per leg.

        Columns are ``axis x (p_foot - p_joint)`` for each revolute joint (base frame), m/rad.
        """
        p, p_hfe, p_kfe, b_rot = self._chain(q_joints)
        J = np.empty((len(LEGS), 3, 3))
        J[:, :, 0] = np.cross(self.haa_axis, p - self.hip_in_base)
        J[:, :, 1] = np.cross(b_rot, p - p_hfe)
        J[:, :, 2] = np.cross(b_rot, p - p_kfe)
        return J

    def foot_velocities(self, q_joints: np.ndarray, qd_joints: np.ndarray) -> np.ndarray:
        """Foot-centre velocities (4, 3) relative to the base, base axes, m/s."""
        J = self.foot_jacobians(q_joints)
        return np.einsum("lij,lj->li", J, np.asarray(qd_joints, dtype=float).reshape(-1, 3))

    def joint_velocities(
        self, q_joints: np.ndarray, v_feet_in_base: np.ndarray, min_singular_value: float = 1e-6
    ) -> np.ndarray:
        """Joint rates (12,), rad/s, that move the feet at ``v_feet_in_base`` (4, 3), m/s.

        Uses a damped inverse near singularities (damping ``min_singular_value``, m).
        """
        J = self.foot_jacobians(q_joints)
        v = np.asarray(v_feet_in_base, dtype=float).reshape(-1, 3)
        lam2 = min_singular_value**2
        JJt = np.einsum("lij,lkj->lik", J, J) + lam2 * np.eye(3)
        x = np.linalg.solve(JJt, v[:, :, None])[:, :, 0]
        return np.einsum("lji,lj->li", J, x).reshape(-1)

    def min_singular_values(self, q_joints: np.ndarray) -> np.ndarray:
        """Lowest singular value (4,) of each leg's foot Jacobian, m/rad (0 at a singularity)."""
        return np.linalg.svd(self.foot_jacobians(q_joints), compute_uv=False)[:, -1]

    # -- inverse kinematics ---------------------------------------------------------------------
    def inverse(self, p_feet_in_base: np.ndarray, strict: bool = False) -> IkResult:
        """Joint angles that put the four foot centres at ``p_feet_in_base`` (4, 3), m.

        The branch is HyQ's (front KFE < 0, hind KFE > 0; the foot below the hip). Targets out of
        reach are handled as the module docstring says: flagged in ``reachable`` and replaced by
        the closest boundary configuration, or (``strict``) an exception.

        Raises:
            UnreachableFootTargetError: with ``strict=True``, if any target is out of reach.
        """
        p = np.asarray(p_feet_in_base, dtype=float).reshape(len(LEGS), 3)
        q, reachable = self._solve(p, self._z0_sign)
        within = self._within_limits(q)
        if not within.all():
            # The foot above the HFE level in the leg plane: the other HAA solution.
            q_alt, reach_alt = self._solve(p, -self._z0_sign)
            use = ~within & self._within_limits(q_alt) & reach_alt
            if use.any():
                q = np.where(np.repeat(use, 3), q_alt, q)
                reachable = np.where(use, reach_alt, reachable)
                within = within | use
        if strict and not reachable.all():
            legs = tuple(leg for leg, ok in zip(LEGS, reachable, strict=True) if not ok)
            raise UnreachableFootTargetError(legs, p)
        return IkResult(q_joints_rad=q, reachable=reachable, within_limits=within)

    def _within_limits(self, q: np.ndarray) -> np.ndarray:
        """(4,) bool: every joint of the leg inside its URDF limits (1e-9 rad slack)."""
        inside = (q >= self.q_lower_rad - 1e-9) & (q <= self.q_upper_rad + 1e-9)
        return inside.reshape(len(LEGS), 3).all(axis=1)

    def _solve(self, p: np.ndarray, z0_sign: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """IK for one choice of the side of ``c`` the foot is on; returns (q (12,), reachable)."""
        r = p - self.hip_in_base
        a, b, c = self.haa_axis, self.hfe_axis, self._c
        r_a = np.einsum("ij,ij->i", r, a)
        r_b = np.einsum("ij,ij->i", r, b)
        r_c = np.einsum("ij,ij->i", r, c)
        reachable = np.ones(len(LEGS), dtype=bool)
        # HAA: the foot's distance from the HAA axis fixes |z0|.
        z0_sq = r_b**2 + r_c**2 - self._y0**2
        reachable &= z0_sq >= 0.0
        z0 = z0_sign * np.sqrt(np.maximum(z0_sq, 0.0))
        q0 = np.arctan2(r_c, r_b) - np.arctan2(z0, self._y0)
        # Planar 2-link in the (c, a) plane.
        u = z0 - self._d1_c
        w = r_a - self._d1_a
        dist = np.hypot(u, w)
        reachable &= (dist <= self._r_max + 1e-12) & (dist >= self._r_min - 1e-12)
        dist_c = np.clip(dist, self._r_min, self._r_max)
        cos_rel = (dist_c**2 - self._len2**2 - self._len3**2) / (2.0 * self._len2 * self._len3)
        rel = self.knee_sign * np.arccos(np.clip(cos_rel, -1.0, 1.0))  # angle of L3 w.r.t. L2
        q2 = rel - (self._phi3 - self._phi2)
        k_u, k_w = _r2(q2, self._L3[:, 0], self._L3[:, 1])
        q1 = np.arctan2(w, u) - np.arctan2(self._L2[:, 1] + k_w, self._L2[:, 0] + k_u)
        q = np.stack([q0, q1, q2], axis=1)
        q = (q + np.pi) % (2.0 * np.pi) - np.pi
        return q.reshape(-1), reachable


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
) -> NominalStance:
    """Standing configuration: level trunk, four feet resting on the terrain.

    Foot centres at ``x = base_x +- (hip_x + foot_x_offset_m)`` (front +, hind -; ``hip_x`` is
    the HAA origin's x, 0.3735 m), ``y = +- stance_width_m`` (left +), and along the local terrain
    normal ``n`` at ``foot_radius_m - foot_penetration_m`` from the surface (the resting
    penetration, see ``SimConfig.foot_penetration_m``): for a face ``n.p = offset``, the centre
    height is the ``z`` solving ``n.p = offset + radius - penetration``. The base is at
    ``(base_x, 0, z_b)`` with ``z_b`` chosen so that the whole-body CoM is ``height_m`` above the
    feet's mean height (a few fixed-point iterations, the CoM moves with the legs).

    Args:
        kinematics: the leg kinematics.
        terrain: the terrain to stand on.
        foot_x_offset_m: ``GaitConfig.foot_x_offset_m``, m.
        stance_width_m: ``GaitConfig.stance_width_m``, m.
        height_m: ``GaitConfig.height_m``, CoM above the feet's mean height, m.
        foot_penetration_m: ``SimConfig.foot_penetration_m``, m.
        com_in_base: callable ``q_joints -> CoM (3,) in the base frame, m``; None: the CoM is
            taken at the base origin.
        base_x_m: base x in world, m.
        foot_radius_m: foot sphere radius, m.
        iterations: most fixed-point iterations on the base height (stops at 1e-12 m).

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
        face = terrain.faces[terrain.face_index(probe)]
        n = face.normal
        target = face.offset_m + foot_radius_m - foot_penetration_m
        z = (target - n[0] * x - n[1] * y) / n[2]
        p_feet[i] = (x, y, z)
    R = np.eye(3)
    com_b = np.zeros(3)
    for _ in range(max(1, iterations)):
        p_base = np.array([base_x_m, 0.0, p_feet[:, 2].mean() + height_m - com_b[2]])
        q = kinematics.inverse(p_feet - p_base, strict=True).q_joints_rad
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

"""The planner's per-leg numerics compiled: feet in the desired base frame, IK, damped rates.

Every cycle the static-walk planner places each foot reference in the desired base frame, solves
the analytic IK, takes the foot Jacobian ``J`` and ``M = (J J^T + lambda^2 I)^-1`` and turns the
feet's velocities into damped joint rates ``J^T M v`` (eq. 13, integrated). In Python floats
that was about half of the closed loop's controller cycle; here it is one compiled call
(:func:`legs_kernel`) and, for the CoM's drift in the base, a second (:func:`rates_kernel`).

The formulas stay where they are, in :mod:`steepwalk.robot.leg_kinematics` (its scalar
functions ``_ik_leg``, ``_jac_leg``, :func:`~steepwalk.robot.leg_kinematics.damped_inverse_3x3`,
:func:`~steepwalk.robot.leg_kinematics.damped_rates_3x3`): this module compiles those very
functions (the same code objects) with numba, with one substitution, ``math.hypot`` by
:func:`hypot`. CPython's ``math.hypot`` rounds correctly where the C library's (which numba
calls) is off by one ulp in about 0.5 % of the IK's calls; :func:`hypot` rounds correctly, so
the compiled IK returns the Python IK's numbers to the bit (tested) and every run's log is
unchanged.

Development note: numba's cache of the kernels here is not invalidated by edits to
``robot/leg_kinematics.py``; run ``make clean-cache`` after editing it (``make test`` does).
"""

from __future__ import annotations

import math
import types
from collections.abc import Callable

import numpy as np
from numba import njit

from steepwalk.robot import leg_kinematics as _lk
from steepwalk.robot.leg_chain import ChainCom, leg_chain_kinematics
from steepwalk.robot.legs import LEGS

_N_LEGS = len(LEGS)
LAM2 = 1e-3**2
"""Damping of the joint-rate inverse, m^2: (the smallest singular value kept, 1e-3 m)^2."""


@njit(cache=True, inline="always")
def _two_product(a: float, b: float) -> tuple[float, float]:
    """``(p, e)`` with ``p = fl(a b)`` and ``a b = p + e`` exactly (Dekker's splitting)."""
    p = a * b
    split = 134217729.0  # 2^27 + 1
    ta = split * a
    a_hi = ta - (ta - a)
    a_lo = a - a_hi
    tb = split * b
    b_hi = tb - (tb - b)
    b_lo = b - b_hi
    return p, ((a_hi * b_hi - p) + a_hi * b_lo + a_lo * b_hi) + a_lo * b_lo


@njit(cache=True)
def hypot(x: float, y: float) -> float:
    """``sqrt(x^2 + y^2)`` correctly rounded (as CPython's ``math.hypot``), for finite inputs.

    The sum of squares is formed exactly as a double-double, its square root rounded once and
    then corrected by one Newton step on the exact residual ``x^2 + y^2 - h^2``. Valid while the
    squares neither overflow nor underflow (|x|, |y| within about 1e-150 to 1e150; lengths in
    metres here).
    """
    a, b = abs(x), abs(y)
    if a < b:
        a, b = b, a
    if b == 0.0 or a != a or b != b:
        return a + b
    a2, a2_err = _two_product(a, a)
    b2, b2_err = _two_product(b, b)
    s = a2 + b2
    s_err = ((a2 - s) + b2) + (a2_err + b2_err)  # a2 - s exact as a2 >= b2
    h = math.sqrt(s)
    p, p_err = _two_product(h, h)
    return h + (((s - p) - p_err) + s_err) / (2.0 * h)


# The math module as leg_kinematics' scalar functions see it once compiled: hypot rounded as
# CPython rounds it (numba types math.* by the function objects, so the rest is unchanged).
_MATH = types.ModuleType("steepwalk_leg_math")
for _name in ("acos", "atan2", "cos", "sin", "sqrt", "pi"):
    setattr(_MATH, _name, getattr(math, _name))
_MATH.hypot = hypot


def _compiled(fn, **globals_):
    """``fn`` (a function of leg_kinematics) compiled, with :data:`_MATH` as its ``math``."""
    scope = {**fn.__globals__, "math": _MATH, **globals_}
    clone = types.FunctionType(fn.__code__, scope, fn.__name__, fn.__defaults__, fn.__closure__)
    return njit(inline="always")(clone)


_ik_branch = _compiled(_lk._ik_branch)
_ik_leg = _compiled(_lk._ik_leg, _ik_branch=_ik_branch)
_jac_leg = _compiled(_lk._jac_leg)
_damped_inverse = _compiled(_lk.damped_inverse_3x3)
_damped_rates = _compiled(_lk.damped_rates_3x3)

_N_CONST = len(_lk._LegConst._fields)
# A leg's constants from a row of :func:`leg_constants` (numba builds the NamedTuple itself;
# the source is generated so that it follows _LegConst's fields).
_ns: dict = {"_LegConst": _lk._LegConst}
exec(  # noqa: S102 - a fixed, generated constructor
    "def _leg_const(c):\n    return _LegConst("
    + ", ".join(f"c[{j}]" for j in range(_N_CONST))
    + ")\n",
    _ns,
)
_leg_const = njit(inline="always")(_ns["_leg_const"])


def leg_constants(kinematics: _lk.LegKinematics) -> np.ndarray:
    """The legs' constants of ``kinematics`` as one (n_legs, n_constants) array (the kernels')."""
    return np.array([tuple(k) for k in kinematics._k], dtype=float)


@njit(cache=True)
def rates_kernel(J, M, R, v_swing, swing_leg, vbx, vby, vbz, qd) -> None:
    """Damped joint rates ``J^T M v`` for the feet at rest in world, the swing foot moving.

    ``v`` is each foot's velocity relative to the desired base (translating at ``vb``, not
    rotating), in base axes.

    Args:
        J: (n_legs, 9) foot Jacobians from :func:`legs_kernel`.
        M: (n_legs, 6) their damped inverses from :func:`legs_kernel`.
        R: (9,) desired base-to-world rotation, row-major.
        v_swing: (3,) the swing foot's velocity, m/s, world frame.
        swing_leg: index of the moving foot, or -1 (every foot at rest).
        vbx: the desired base velocity's x, m/s, world frame.
        vby: its y, m/s.
        vbz: its z, m/s.
        qd: (3 n_legs,) written: joint rates, rad/s.
    """
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = (
        R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8]
    )  # fmt: skip
    for k in range(J.shape[0]):
        if k == swing_leg:
            d0, d1, d2 = v_swing[0] - vbx, v_swing[1] - vby, v_swing[2] - vbz
        else:
            d0, d1, d2 = 0.0 - vbx, 0.0 - vby, 0.0 - vbz
        Jk = (J[k, 0], J[k, 1], J[k, 2], J[k, 3], J[k, 4], J[k, 5], J[k, 6], J[k, 7], J[k, 8])
        Mk = (M[k, 0], M[k, 1], M[k, 2], M[k, 3], M[k, 4], M[k, 5])
        w0, w1, w2 = _damped_rates(
            Jk,
            Mk,
            d0 * r00 + d1 * r10 + d2 * r20,
            d0 * r01 + d1 * r11 + d2 * r21,
            d0 * r02 + d1 * r12 + d2 * r22,
        )
        qd[3 * k], qd[3 * k + 1], qd[3 * k + 2] = w0, w1, w2


@njit(cache=True)
def legs_kernel(
    consts, R, base, feet, lam2, v_swing, swing_leg, vbx, vby, vbz, in_base, q, ok, J, M, qd
) -> None:
    """Feet in the desired base frame, IK, Jacobians, damped inverses and rates, every leg.

    The joint rates are :func:`rates_kernel`'s for the base velocity ``vb``.

    Args:
        consts: (n_legs, n_constants) :func:`leg_constants`.
        R: (9,) desired base-to-world rotation, row-major.
        base: (3,) desired base position, m, world frame.
        feet: (n_legs, 3) foot references, m, world frame.
        lam2: damping of the joint-rate inverse, m^2.
        v_swing: (3,) the swing foot's velocity, m/s, world frame.
        swing_leg: index of the moving foot, or -1 (every foot at rest).
        vbx: the desired base velocity's x, m/s, world frame.
        vby: its y, m/s.
        vbz: its z, m/s.
        in_base: (3 n_legs,) written: the feet in the desired base frame, m.
        q: (3 n_legs,) written: the IK's joint angles, rad.
        ok: (n_legs,) written: the IK reached the foot inside the joint limits.
        J: (n_legs, 9) written: foot Jacobians, row-major, m/rad.
        M: (n_legs, 6) written: ``(J J^T + lam2 I)^-1``, its 6 unique entries.
        qd: (3 n_legs,) written: joint rates, rad/s.
    """
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = (
        R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8]
    )  # fmt: skip
    bx, by, bz = base[0], base[1], base[2]
    for k in range(feet.shape[0]):
        d0, d1, d2 = feet[k, 0] - bx, feet[k, 1] - by, feet[k, 2] - bz
        x = d0 * r00 + d1 * r10 + d2 * r20
        y = d0 * r01 + d1 * r11 + d2 * r21
        z = d0 * r02 + d1 * r12 + d2 * r22
        in_base[3 * k], in_base[3 * k + 1], in_base[3 * k + 2] = x, y, z
        kc = _leg_const(consts[k])
        q0, q1, q2, reach, within = _ik_leg(kc, x, y, z)
        q[3 * k], q[3 * k + 1], q[3 * k + 2] = q0, q1, q2
        ok[k] = reach and within
        Jk = _jac_leg(kc, q0, q1, q2)
        for j in range(9):
            J[k, j] = Jk[j]
        Mk = _damped_inverse(Jk, lam2)
        for j in range(6):
            M[k, j] = Mk[j]
    rates_kernel(J, M, R, v_swing, swing_leg, vbx, vby, vbz, qd)


@njit(cache=True)
def legs_drift_kernel(
    consts, R, base, feet, lam2, v_swing, swing_leg, vcx, vcy, vcz, chain, inertias,
    in_base, q, ok, J, M, qd, com_b, p_feet_b, J_v, J_w, mJ_com,
) -> None:  # fmt: skip
    """:func:`legs_kernel` with the base following the CoM as the legs move, in one call.

    The first pass's rates are for the base at the CoM's velocity ``vc``; then the CoM in the
    base and its Jacobian at the IK's joint angles (:func:`leg_chain_kinematics`) give the CoM's
    drift ``dc = J_com qd``, and the rates are taken again for ``v_base = vc - R dc`` (the
    planner's fixed-point correction; ``R`` the desired base rotation).

    Args:
        consts: (n_legs, n_constants) :func:`leg_constants`.
        R: (9,) desired base-to-world rotation, row-major.
        base: (3,) desired base position, m, world frame.
        feet: (n_legs, 3) foot references, m, world frame.
        lam2: damping of the joint-rate inverse, m^2.
        v_swing: (3,) the swing foot's velocity, m/s, world frame.
        swing_leg: index of the moving foot, or -1 (every foot at rest).
        vcx: the desired CoM velocity's x, m/s, world frame.
        vcy: its y, m/s.
        vcz: its z, m/s.
        chain: (n_legs, 4, 3, 4) the model's joint placements (:attr:`HyqModel.leg_chain`).
        inertias: (13, 4) its bodies' masses and levers (:attr:`HyqModel.body_inertias`).
        in_base: (3 n_legs,) written: the feet in the desired base frame, m.
        q: (3 n_legs,) written: the IK's joint angles, rad.
        ok: (n_legs,) written: the IK reached the foot inside the joint limits.
        J: (n_legs, 9) written: foot Jacobians, row-major, m/rad.
        M: (n_legs, 6) written: ``(J J^T + lam2 I)^-1``, its 6 unique entries.
        qd: (3 n_legs,) written: the corrected joint rates, rad/s.
        com_b: (3,) written: the CoM in the base at ``q``, m.
        p_feet_b: (n_legs, 3) scratch.
        J_v: (n_legs, 3, 3) scratch.
        J_w: (n_legs, 3, 3) scratch.
        mJ_com: (3, 3 n_legs) scratch.
    """
    legs_kernel(consts, R, base, feet, lam2, v_swing, swing_leg, vcx, vcy, vcz,
                in_base, q, ok, J, M, qd)  # fmt: skip
    m_total = leg_chain_kinematics(chain, inertias, q, p_feet_b, J_v, J_w, com_b, mJ_com)
    d0, d1, d2 = 0.0, 0.0, 0.0
    for j in range(qd.shape[0]):
        d0 += mJ_com[0, j] * qd[j]
        d1 += mJ_com[1, j] * qd[j]
        d2 += mJ_com[2, j] * qd[j]
    drift_rates_kernel(J, M, R, v_swing, swing_leg, vcx, vcy, vcz,
                       d0 / m_total, d1 / m_total, d2 / m_total, qd)  # fmt: skip


@njit(cache=True)
def drift_rates_kernel(J, M, R, v_swing, swing_leg, vcx, vcy, vcz, dcx, dcy, dcz, qd) -> None:
    """:func:`rates_kernel` for the base at ``v_base = v_com - R dc``: the CoM's drift removed.

    ``J``, ``M``, ``R``, ``v_swing``, ``swing_leg`` and ``qd`` are :func:`rates_kernel`'s;
    ``vcx, vcy, vcz`` the desired CoM velocity (m/s, world frame) and ``dcx, dcy, dcz`` the
    CoM's drift in the base, ``dc_b/dq qd`` (m/s, base axes).
    """
    rates_kernel(
        J, M, R, v_swing, swing_leg,
        vcx - (R[0] * dcx + R[1] * dcy + R[2] * dcz),
        vcy - (R[3] * dcx + R[4] * dcy + R[5] * dcz),
        vcz - (R[6] * dcx + R[7] * dcy + R[8] * dcz),
        qd,
    )  # fmt: skip


class LegScratch:
    """The compiled leg numerics' inputs and outputs, allocated once per planner.

    Args:
        kinematics: the legs' closed-form kinematics (their constants).
        com: the model's compiled CoM (:class:`~steepwalk.robot.leg_chain.ChainCom`) when the
            base follows the CoM's drift in the same call (:func:`legs_drift_kernel`), or None.
    """

    def __init__(self, kinematics: _lk.LegKinematics, com: ChainCom | None = None) -> None:
        self.com_tables = None if com is None else (com.chain, com.inertias)
        self.com_b = np.zeros(3)
        self.drift_scratch = (
            np.zeros((_N_LEGS, 3)), np.zeros((_N_LEGS, 3, 3)), np.zeros((_N_LEGS, 3, 3)),
            np.zeros((3, 3 * _N_LEGS)),
        )  # fmt: skip
        self.consts = leg_constants(kinematics)
        self.R = np.eye(3).reshape(-1).copy()  # R_des, row-major
        self.base = np.zeros(3)
        self.feet = np.zeros((_N_LEGS, 3))
        self.v_swing = np.zeros(3)
        self.in_base = np.zeros(3 * _N_LEGS)
        self.q = np.zeros(3 * _N_LEGS)
        self.qd = np.zeros(3 * _N_LEGS)
        self.ok = np.zeros(_N_LEGS, dtype=bool)
        self.J = np.zeros((_N_LEGS, 9))
        self.M = np.zeros((_N_LEGS, 6))

    def bind(self, in_base: np.ndarray, q: np.ndarray, qd: np.ndarray, ok: np.ndarray) -> None:
        """Write the kernels' outputs into these arrays (views of a reference's buffers)."""
        for name, a, like in (("in_base", in_base, self.in_base), ("q", q, self.q),
                              ("qd", qd, self.qd), ("ok", ok, self.ok)):  # fmt: skip
            if a.shape != like.shape or a.dtype != like.dtype or not a.flags.c_contiguous:
                raise ValueError(f"{name}: needs a contiguous {like.dtype} array of {like.shape}")
            setattr(self, name, a)


class LegReferences:
    """The legs' part of a planning cycle: IK, Jacobians and the damped rates of eq. (13).

    The base follows the CoM; as the legs move, the CoM moves in the base and the base's
    velocity is corrected by that drift, ``v_base = v_com - R dc_b/dq qd`` (one fixed-point
    step). With a :class:`~steepwalk.robot.leg_chain.ChainCom` the whole cycle is one compiled
    call (:func:`legs_drift_kernel`); with another callable the drift is taken in NumPy (its
    ``with_jacobian`` companion, else a directional finite difference); with a constant CoM
    there is no drift.

    Args:
        kinematics: the legs' closed-form kinematics.
        com_in_base: the CoM in the base frame, a constant (3,) or ``q_joints -> (3,)``, m.
        com_with_jacobian: ``q_joints -> (CoM, dCoM/dq)``; None takes
            ``com_in_base.with_jacobian`` when there is one.

    Attributes:
        com_in_base: ``q_joints -> (3,)`` (a constant CoM wrapped as a function).
        com_varies: ``com_in_base`` depends on the joint angles.
        scratch: the kernels' :class:`LegScratch` (``R`` the desired base rotation, row-major).
    """

    def __init__(
        self,
        kinematics: _lk.LegKinematics,
        com_in_base: np.ndarray | Callable[[np.ndarray], np.ndarray],
        com_with_jacobian: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]] | None = None,
    ) -> None:
        self.com_varies = callable(com_in_base)
        if self.com_varies:
            self.com_in_base = com_in_base
        else:
            c = np.array(com_in_base, dtype=float)
            self.com_in_base = lambda _q: c
        if com_with_jacobian is None and self.com_varies:
            com_with_jacobian = getattr(com_in_base, "with_jacobian", None)
        self._com_with_jacobian = com_with_jacobian if self.com_varies else None
        self._cb_key: list[float] | None = None  # joint angles of the cached CoM in the base
        self._cb_val = (0.0, 0.0, 0.0) if self.com_varies else tuple(
            np.asarray(self.com_in_base(None), dtype=float).tolist())  # fmt: skip
        chain_com = com_in_base if isinstance(com_in_base, ChainCom) else None
        self.scratch = LegScratch(kinematics, chain_com)
        self._q = np.zeros(3 * _N_LEGS)
        self._qd = np.zeros(3 * _N_LEGS)

    def bind(self, in_base: np.ndarray, q: np.ndarray, qd: np.ndarray, ok: np.ndarray) -> None:
        """Write the feet in the base, ``q``, ``qd`` and the IK flags into these arrays."""
        self.scratch.bind(in_base, q, qd, ok)

    def com_b(self, q_joints: np.ndarray) -> tuple[float, float, float]:
        """CoM in the base at ``q_joints`` (3 floats), from the cache when ``q`` is unchanged."""
        if not self.com_varies:
            return self._cb_val
        key = q_joints.tolist()
        if key != self._cb_key:
            self._cb_val = tuple(np.asarray(self.com_in_base(q_joints), dtype=float).tolist())
            self._cb_key = key
        return self._cb_val

    def solve(self, feet_stance, swing_foot, base, v_sw, i: int, com_v) -> None:
        """One cycle's legs: IK, Jacobians, damped inverses and rates, into the bound arrays.

        Args:
            feet_stance: (4, 3) the stance feet, m, world frame.
            swing_foot: the swing foot's reference (3 floats, m, world), used with ``v_sw``.
            base: the desired base position (3 floats, m, world).
            v_sw: the swing foot's velocity (3 floats, m/s, world), None: every foot at rest.
            i: the swing leg's index.
            com_v: the desired CoM velocity (3 floats, m/s, world).

        The desired base rotation is ``scratch.R`` (9 floats, row-major), set by the planner.
        """
        s = self.scratch
        s.feet[:] = feet_stance
        if v_sw is not None:
            s.feet[i] = swing_foot
            s.v_swing[:] = v_sw
        s.base[:] = base
        swing = -1 if v_sw is None else i
        if s.com_tables is not None:
            legs_drift_kernel(
                s.consts, s.R, s.base, s.feet, LAM2, s.v_swing, swing, com_v[0], com_v[1],
                com_v[2], *s.com_tables, s.in_base, s.q, s.ok, s.J, s.M, s.qd, s.com_b,
                *s.drift_scratch,
            )  # fmt: skip
            self._cb_key, self._cb_val = s.q.tolist(), tuple(s.com_b.tolist())
            return
        legs_kernel(
            s.consts, s.R, s.base, s.feet, LAM2, s.v_swing, swing,
            com_v[0], com_v[1], com_v[2], s.in_base, s.q, s.ok, s.J, s.M, s.qd,
        )  # fmt: skip
        if self.com_varies:
            self._numpy_drift(swing, com_v)

    def _numpy_drift(self, swing: int, com_v) -> None:
        """The rates again for the base corrected by the CoM's drift (a Python ``com_in_base``)."""
        s = self.scratch
        q_arr, qd_arr = self._q, self._qd
        q_arr[:] = s.q
        q = q_arr.tolist()
        if self._com_with_jacobian is not None:
            c_now, J_com = self._com_with_jacobian(q_arr)
            qd_arr[:] = s.qd
            dc = (np.asarray(J_com, dtype=float) @ qd_arr).tolist()
            c_now = np.asarray(c_now, dtype=float).tolist()
        else:
            eps = 1e-6
            np.multiply(s.qd, eps, out=qd_arr)  # the rates of the first pass
            qd_arr += q_arr  # q + eps qd
            c_plus = np.array(self.com_in_base(qd_arr), dtype=float)  # a copy
            c_now = np.asarray(self.com_in_base(q_arr), dtype=float)
            dc = ((c_plus - c_now) / eps).tolist()
            c_now = c_now.tolist()
        self._cb_key, self._cb_val = q, tuple(c_now)  # c_b at these q for the next cycle
        drift_rates_kernel(s.J, s.M, s.R, s.v_swing, swing, com_v[0], com_v[1], com_v[2],
                           dc[0], dc[1], dc[2], s.qd)  # fmt: skip


__all__ = [
    "LAM2",
    "LegReferences",
    "LegScratch",
    "drift_rates_kernel",
    "hypot",
    "leg_constants",
    "legs_drift_kernel",
    "legs_kernel",
    "rates_kernel",
]

"""Tests of the planner's compiled leg numerics (steepwalk.planning.leg_references)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from steepwalk.planning.leg_references import hypot, leg_constants, legs_kernel, rates_kernel
from steepwalk.robot.leg_kinematics import LegKinematics, damped_inverse_3x3, damped_rates_3x3
from steepwalk.robot.model import HyqModel

LAM2 = 1e-6


@pytest.fixture(scope="module")
def kin() -> LegKinematics:
    return LegKinematics(HyqModel().model)


def _rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    return q * np.sign(np.diag(r))


def test_hypot_rounds_as_cpython():
    """hypot equals math.hypot to the bit (CPython rounds it correctly) over 10^5 pairs."""
    rng = np.random.default_rng(0)
    x = rng.normal(size=(100_000, 2)) * rng.choice([1e-4, 1e-2, 1.0, 10.0], size=(100_000, 1))
    x[:20_000, 1] *= 1e-6  # very unequal legs
    for a, b in x.tolist():
        assert hypot(a, b) == math.hypot(a, b), (a, b)
    assert hypot(0.0, -2.5) == 2.5 and hypot(3.0, 4.0) == 5.0


def test_legs_kernel_equals_the_python_kinematics_to_the_bit(kin):
    """IK, Jacobians, damped inverses and base-frame feet equal leg_kinematics' Python floats."""
    rng = np.random.default_rng(1)
    consts = leg_constants(kin)
    in_base, q, qd = np.zeros(12), np.zeros(12), np.zeros(12)
    ok, J, M = np.zeros(4, dtype=bool), np.zeros((4, 9)), np.zeros((4, 6))
    for _ in range(300):
        R = _rotation(rng)
        base = rng.normal(size=3)
        # Feet near their nominal place (some out of reach: the projection branch too).
        q_rand = rng.uniform(kin.q_lower_rad, kin.q_upper_rad)
        feet_b = kin.forward(q_rand) * rng.uniform(0.9, 1.3)
        feet = base + feet_b @ R.T
        v_sw = rng.normal(size=3)
        vb = rng.normal(size=3).tolist()
        legs_kernel(consts, R.reshape(-1), base, feet, LAM2, v_sw, 2, *vb, in_base, q, ok, J, M, qd)
        qd_legs = qd.copy()
        for k in range(4):
            d = (feet[k] - base).tolist()
            x, y, z = (d[0] * R[0, c] + d[1] * R[1, c] + d[2] * R[2, c] for c in range(3))
            assert in_base[3 * k : 3 * k + 3].tolist() == [x, y, z]
            q0, q1, q2, reach, within = kin.leg_inverse(k, x, y, z)
            assert q[3 * k : 3 * k + 3].tolist() == [q0, q1, q2]
            assert bool(ok[k]) == (reach and within)
            Jk = kin.leg_jacobian(k, q0, q1, q2)
            assert J[k].tolist() == list(Jk)
            assert M[k].tolist() == list(damped_inverse_3x3(Jk, LAM2))
        rates_kernel(J, M, R.reshape(-1), v_sw, 2, *vb, qd)
        assert qd.tolist() == qd_legs.tolist()  # legs_kernel's rates are rates_kernel's
        for k in range(4):
            d = [(v_sw[c] if k == 2 else 0.0) - vb[c] for c in range(3)]
            v = (d[0] * R[0, c] + d[1] * R[1, c] + d[2] * R[2, c] for c in range(3))
            expected = damped_rates_3x3(tuple(J[k]), tuple(M[k]), *v)
            assert qd[3 * k : 3 * k + 3].tolist() == list(expected)


def test_rates_are_the_damped_least_squares_joint_rates(kin):
    """J qd reproduces the feet's velocity relative to the base (damping 1e-6 m^2, well posed)."""
    consts = leg_constants(kin)
    feet = kin.forward(0.5 * (kin.q_lower_rad + kin.q_upper_rad))
    in_base, q, qd = np.zeros(12), np.zeros(12), np.zeros(12)
    ok, J, M = np.zeros(4, dtype=bool), np.zeros((4, 9)), np.zeros((4, 6))
    eye, zero = np.eye(3).reshape(-1), np.zeros(3)
    legs_kernel(consts, eye, zero, feet, 1e-12, zero, -1, 0.0, 0.0, 0.0, in_base, q, ok, J, M, qd)
    assert ok.all()
    np.testing.assert_allclose(kin.forward(q), feet, atol=1e-9)
    vb = (0.05, -0.02, 0.01)
    rates_kernel(J, M, eye, zero, -1, *vb, qd)
    Jt = kin.foot_jacobians(q)
    for k in range(4):
        np.testing.assert_allclose(Jt[k] @ qd[3 * k : 3 * k + 3], -np.array(vb), atol=1e-9)

"""The fused estimator: a resting robot's estimate holds, low-pass, hysteresis, attitude."""

import math

import numpy as np
import pinocchio as pin
import pytest

from steepwalk.estimation.config import EstimatorConfig
from steepwalk.estimation.fused import FusedStateEstimator
from steepwalk.estimation.state_estimator import StateEstimator
from steepwalk.robot.model import HyqModel

MODEL = HyqModel()
Q0 = np.array([-0.2, 0.695, -1.399, -0.2, -0.695, 1.399] * 2)
P0 = np.array([0.1, 0.0, 0.6])
UP = np.array([[0.0, 0.0, 1.0]] * 4)
G = 9.81


def _fused(**kw):
    return FusedStateEstimator(MODEL, P0, Q0, np.eye(3), EstimatorConfig(estimator="fused", **kw))


def _rest(est, n, R_m=None, tau=None, acc=None, gyro=None, t0=0.0):
    """``n`` periods of a resting robot's readings; the last estimate."""
    R_m = np.eye(3) if R_m is None else R_m
    tau = np.zeros(12) if tau is None else tau
    acc = np.array([0.0, 0.0, G]) if acc is None else acc
    gyro = np.zeros(3) if gyro is None else gyro
    for k in range(n):
        s = est.update(t0 + 0.001 * k, Q0, np.zeros(12), tau, R_m, gyro, acc, np.ones(4, bool), UP)
    return s


def test_a_resting_robot_stays_where_it_was_put():
    """With exact readings at rest the base estimate stays at its start and its velocity at 0."""
    s = _rest(_fused(), 2000)
    np.testing.assert_allclose(s.p_base_in_world, P0, atol=1e-9)
    np.testing.assert_allclose(s.v_base_in_world, 0.0, atol=1e-9)


def test_feet_and_com_agree_with_the_kinematic_estimator_at_rest():
    """Resting, the fused feet, CoM and base equal the kinematic estimator's (same kinematics)."""
    kin = StateEstimator(MODEL, P0, Q0, np.eye(3), 30.0)
    fused = _fused()
    a = kin.update(0.0, Q0, np.zeros(12), np.zeros(12), np.eye(3), np.zeros(3), np.ones(4, bool),
                   UP)  # fmt: skip
    b = _rest(fused, 1)
    for name in ("p_base_in_world", "com_in_world", "p_feet_in_world", "p_contacts_in_world"):
        np.testing.assert_allclose(getattr(b, name), getattr(a, name), atol=1e-12)


def test_accelerometer_bias_moves_the_velocity_only_as_the_feet_allow():
    """An accelerometer bias of 0.1 m/s^2 (attitude from R_m alone) moves the base < 0.1 mm."""
    est = _fused(fused_gravity_gain_hz=0.0)
    s = _rest(est, 2000, acc=np.array([0.1, 0.0, G]))
    assert np.linalg.norm(s.p_base_in_world - P0) < 1e-4


def test_torques_are_low_passed_with_the_configured_cutoff():
    """After a torque step, one period later the filter holds a = 1 - exp(-2 pi fc dt) of it."""
    est = _fused(fused_torque_cutoff_hz=50.0)
    _rest(est, 1)
    _rest(est, 1, tau=np.ones(12), t0=0.001)
    a = 1 - math.exp(-2 * math.pi * 50.0 * 0.001)
    np.testing.assert_allclose(est.tau_filtered_nm, a, rtol=1e-12)


def test_contact_has_hysteresis():
    """A foot enters contact above threshold + hysteresis and leaves it below the threshold."""
    est = _fused(contact_threshold_n=30.0, contact_hysteresis_n=20.0)
    fn = est.kinematic.contacts.normal_force_n
    seen = []
    for f in (40.0, 60.0, 40.0, 31.0, 29.0, 45.0):
        fn[:] = f
        seen.append(bool(est._stance(np.ones(4, bool))[0]) and bool(est.contact[0]))
    assert seen == [False, True, True, True, False, False]


def test_a_tilted_orientation_reading_is_low_passed():
    """A 1 deg step of the IMU orientation reaches the estimate with time constant 1/(kR+ka)."""
    est = _fused(fused_attitude_gain_hz=1.0, fused_gravity_gain_hz=0.0, fused_gyro_bias_gain=0.0)
    R_m = pin.exp3(np.array([math.radians(1.0), 0.0, 0.0]))
    s = _rest(est, 1000, R_m=R_m, acc=R_m.T @ np.array([0.0, 0.0, G]))
    angle = np.linalg.norm(pin.log3(s.R_base_to_world))
    assert angle == pytest.approx(math.radians(1.0) * (1 - math.exp(-1.0)), rel=0.01)


def test_config_rejects_an_unknown_estimator():
    """controller.estimator takes kinematic or fused only, and says so."""
    from steepwalk.errors import ConfigError

    with pytest.raises(ConfigError, match=r"controller.estimator = 'ekf' is invalid: must be one"):
        EstimatorConfig(estimator="ekf")


def _slide_leg0(est, n=200, rate_rad_s=0.5):
    """Leg 0's foot sliding while declared in stance; the last estimate.

    0.1 s of rest, then ``n`` ms of leg 0's HFE turning at ``rate_rad_s`` (the other three feet
    hold the base still), then 0.2 s of rest.
    """
    _rest(est, 100)
    q, qd = Q0.copy(), np.zeros(12)
    acc, planned = np.array([0.0, 0.0, G]), np.ones(4, bool)
    t = 0.1
    for k in range(n + 200):
        qd[1] = rate_rad_s if k < n else 0.0
        q[1] += qd[1] * 0.001
        s = est.update(t, q, qd, np.zeros(12), np.eye(3), np.zeros(3), acc, planned, UP)
        t += 0.001
    return s


def test_a_sliding_stance_foot_drags_the_base_estimate_without_the_slip_gate():
    """Leg 0's foot slides ~4 cm while declared in stance: the ungated estimate follows it."""
    s = _slide_leg0(_fused())
    assert np.linalg.norm(s.p_base_in_world - P0) > 5e-3


def test_the_slip_gate_keeps_the_base_and_re_anchors_the_sliding_foot():
    """With the gate the base estimate stays within 1 mm; the foot's state is where it stopped."""
    est = _fused(fused_slip_gate_m_s=0.1)
    s = _slide_leg0(est)
    np.testing.assert_allclose(s.p_base_in_world, P0, atol=1e-3)
    assert est.gated_cycles[0] > 100 and not est.gated_cycles[1:].any()
    # The filter's foot state (x[6:9]) is the foot's kinematic position where it came to rest.
    np.testing.assert_allclose(est.kf.x[6:9], s.p_feet_in_world[0], atol=1e-3)

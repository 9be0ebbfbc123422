"""The MuJoCo backend: observations, ground truth, torque limits, contact forces, noise."""

import math

import mujoco
import numpy as np
import pytest
from numba import njit

from steepwalk.robot.config import RobotConfig
from steepwalk.robot.legs import FOOT_RADIUS_M, N_JOINTS
from steepwalk.robot.model import HyqModel
from steepwalk.sim.config import NuisanceConfig, SimConfig
from steepwalk.sim.frames import (
    mujoco_qpos_from_pinocchio,
    mujoco_qvel_from_pinocchio,
    pinocchio_q_from_mujoco,
    pinocchio_v_from_mujoco,
)
from steepwalk.sim.mujoco_backend import MujocoBackend, quat_wxyz_to_matrix
from steepwalk.sim.nuisance import random_push
from steepwalk.terrain import TerrainGeometry

FLAT = TerrainGeometry.from_degrees("flat", 0.0)
GROOVE = TerrainGeometry.from_degrees("groove", 50.0)
Q_STAND = np.array([-0.2, 0.695, -1.399, -0.2, -0.695, 1.399] * 2)


def _stance_height(terrain, pen=0.002):
    """Base height that puts the nominal stance's feet at ``pen`` penetration."""
    hyq = HyqModel()
    hyq.update(hyq.configuration(np.zeros(3), np.eye(3), Q_STAND), with_jacobians=False)
    dist = np.mean([terrain.signed_distance(p) for p in hyq.foot_positions_in_world()])
    c = math.cos(terrain.theta_rad)
    return (FOOT_RADIUS_M - pen - dist) / c, hyq.mass_kg


def _backend(terrain=FLAT, **kw):
    return MujocoBackend(
        terrain, 1.0, SimConfig(), kw.pop("robot", RobotConfig()), **kw, visual_meshes=False
    )


def _hold(backend, n, kp=300.0, kd=5.0):
    for _ in range(n):
        obs = backend.observe()
        backend.step(kp * (Q_STAND - obs.q_joints_rad) - kd * obs.qd_joints_rad_s)


def test_reset_observation_matches_ground_truth():
    """After reset, observed joints/orientation equal the pose set and ground truth agrees."""
    b = _backend()
    R = mujoco.mju_quat2Mat
    Rz = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    obs = b.reset(np.array([0.1, 0.2, 1.5]), Rz, Q_STAND)
    gt = b.ground_truth()
    assert obs.time_s == 0.0 and gt.time_s == 0.0
    np.testing.assert_allclose(obs.q_joints_rad, Q_STAND, atol=1e-12)
    np.testing.assert_allclose(obs.R_base_to_world, Rz, atol=1e-12)
    np.testing.assert_allclose(gt.R_base_to_world, Rz, atol=1e-12)
    np.testing.assert_allclose(gt.p_base_in_world, [0.1, 0.2, 1.5])
    assert R is not None


def test_free_fall_observation_and_truth_are_consistent():
    """In free fall: time advances 1 ms per step, v_z = -g t, accelerometer ~ 0, no contacts."""
    b = _backend()
    b.reset(np.array([0.0, 0.0, 3.0]), np.eye(3), Q_STAND)
    for _ in range(100):
        b.step(np.zeros(N_JOINTS))
    obs, gt = b.observe(), b.ground_truth()
    assert obs.time_s == pytest.approx(0.1) and gt.time_s == pytest.approx(0.1)
    assert gt.v_base_in_world[2] == pytest.approx(-9.81 * 0.1, rel=1e-2)
    np.testing.assert_allclose(obs.acc_base_in_base_m_s2, 0.0, atol=0.05)
    assert not gt.foot_in_contact.any() and gt.other_terrain_contacts == 0
    np.testing.assert_allclose(gt.f_feet_in_world, 0.0)


def test_accelerometer_and_orientation_at_rest():
    """Standing, the accelerometer averages +g along world z and the IMU's R is the true one."""
    b = _backend()
    z, _ = _stance_height(FLAT)
    b.reset(np.array([0.0, 0.0, z]), np.eye(3), Q_STAND)
    _hold(b, 1000)
    acc = np.zeros(3)
    for _ in range(500):
        _hold(b, 1)
        obs = b.observe()
        acc += obs.R_base_to_world @ obs.acc_base_in_base_m_s2 / 500
    gt = b.ground_truth()
    np.testing.assert_allclose(obs.R_base_to_world, gt.R_base_to_world, atol=1e-9)
    np.testing.assert_allclose(acc, [0, 0, 9.81], atol=0.05)
    np.testing.assert_allclose(
        obs.R_base_to_world @ obs.omega_base_in_base_rad_s, gt.omega_base_in_world, atol=1e-9
    )


@pytest.mark.parametrize("terrain", [FLAT, GROOVE], ids=["flat", "groove"])
def test_resting_foot_forces_carry_the_weight(terrain):
    """Standing, the ground's forces on the feet sum to m g upward (the force ON the robot)."""
    b = _backend(terrain)
    z, mass = _stance_height(terrain)
    b.reset(np.array([0.0, 0.0, z]), np.eye(3), Q_STAND)
    _hold(b, 1500)
    gt = b.ground_truth()
    assert gt.foot_in_contact.all() and gt.other_terrain_contacts == 0
    np.testing.assert_allclose(gt.f_feet_in_world.sum(axis=0), [0, 0, mass * 9.81], atol=5.0)
    for i, p in enumerate(gt.p_feet_in_world):
        assert terrain.normal_at(p) @ gt.f_feet_in_world[i] > 100.0  # pushes out of the terrain


@pytest.mark.parametrize("limits", ["on", "off"])
def test_torque_clipping(limits):
    """Limits on: applied and measured torques saturate at 150 Nm; limits off: they do not."""
    b = _backend(robot=RobotConfig(torque_limits=limits))
    b.reset(np.array([0.0, 0.0, 3.0]), np.eye(3), Q_STAND)
    tau = np.full(N_JOINTS, 400.0)
    tau[::2] = -400.0
    b.step(tau)
    measured = b.observe().tau_joints_measured_nm
    expected = np.clip(tau, -150, 150) if limits == "on" else tau
    np.testing.assert_allclose(measured, expected)
    np.testing.assert_allclose(b.data.actuator_force, expected)


def test_nonfinite_torques_are_rejected():
    """NaN torques raise a ValueError instead of corrupting the simulation."""
    b = _backend()
    b.reset(np.zeros(3) + [0, 0, 3], np.eye(3), Q_STAND)
    with pytest.raises(ValueError, match="finite"):
        b.step(np.full(N_JOINTS, np.nan))


def test_torques_of_other_types_and_wrong_shapes():
    """A list of torques is applied like the array; a wrong number of torques raises."""
    b = _backend()
    b.reset(np.zeros(3) + [0, 0, 3], np.eye(3), Q_STAND)
    tau = np.linspace(-5.0, 5.0, N_JOINTS)
    b.step(list(tau))
    np.testing.assert_array_equal(b.data.ctrl, tau)
    b.step(tau.astype(np.float32))
    np.testing.assert_array_equal(b.data.ctrl, tau.astype(np.float32))
    with pytest.raises(ValueError):
        b.step(np.zeros(N_JOINTS + 1))


def test_quaternion_matrix_is_mujocos():
    """quat_wxyz_to_matrix equals mju_quat2Mat to 1 ulp (unit, non-unit and null quaternions).

    With MuJoCo 4.0.1 the two are bit for bit equal (the logs' identity rests on it); MuJoCo
    3.x rounds the diagonal 1 ulp differently, which this test allows.
    """
    kernel = njit(lambda q, R: quat_wxyz_to_matrix(q[0], q[1], q[2], q[3], R))
    rng = np.random.default_rng(3)
    quats = rng.normal(size=(4000, 4))
    quats[::2] /= np.linalg.norm(quats[::2], axis=1, keepdims=True)
    quats[0] = [1.0, 0.0, 0.0, 0.0]
    ours, theirs = np.empty((3, 3)), np.empty(9)
    for q in quats:
        kernel(q, ours)
        mujoco.mju_quat2Mat(theirs, q)
        np.testing.assert_allclose(ours.ravel(), theirs, rtol=4.5e-16, atol=4.5e-16, err_msg=str(q))


def test_noise_is_seeded_and_push_moves_the_trunk():
    """Torque noise has the configured spread and repeats with the seed; a push accelerates."""
    nz = NuisanceConfig(
        seed=3,
        torque_noise_nm=2.0,
        push_force_n=(500.0, 0.0, 0.0),
        push_time_s=0.0,
        push_duration_s=0.05,
    )
    runs = []
    for _ in range(2):
        b = _backend(nuisance=nz)
        b.reset(np.array([0.0, 0.0, 3.0]), np.eye(3), Q_STAND)
        taus = []
        for _ in range(50):
            b.step(np.zeros(N_JOINTS))
            taus.append(b.observe().tau_joints_measured_nm.copy())
        runs.append(np.array(taus))
    np.testing.assert_array_equal(runs[0], runs[1])
    assert np.std(runs[0]) == pytest.approx(2.0, rel=0.15)
    mujoco.mj_subtreeVel(b.model, b.data)  # whole-robot CoM velocity: F t / m exactly
    v_com = b.data.subtree_linvel[b.model.body("trunk").id]
    assert v_com[0] == pytest.approx(500.0 / HyqModel().mass_kg * 0.05, rel=1e-3)


def test_convention_round_trips():
    """qpos/q and qvel/v conversions invert each other (wxyz vs xyzw, world vs base axes)."""
    rng = np.random.default_rng(0)
    q = np.concatenate([rng.normal(size=3), [0.1, -0.2, 0.3, 0.9], rng.normal(size=12)])
    q[3:7] /= np.linalg.norm(q[3:7])
    qpos = mujoco_qpos_from_pinocchio(q)
    assert qpos[3] == q[6]
    np.testing.assert_allclose(pinocchio_q_from_mujoco(qpos), q)
    R = np.empty(9)
    mujoco.mju_quat2Mat(R, qpos[3:7])
    v = rng.normal(size=18)
    qvel = mujoco_qvel_from_pinocchio(R.reshape(3, 3), v)
    np.testing.assert_allclose(pinocchio_v_from_mujoco(R.reshape(3, 3), qvel), v)


@pytest.mark.parametrize("cone", ["elliptic", "pyramidal"])
def test_ground_truth_matches_mujocos_own_functions(cone):
    """Foot forces are mj_contactForce's, rotated; slip is mj_objectVelocity's tangential part."""
    b = MujocoBackend(GROOVE, 1.0, SimConfig(cone=cone), RobotConfig(), visual_meshes=False)
    z, _ = _stance_height(GROOVE)
    b.reset(np.array([0.0, 0.0, z]), np.eye(3), Q_STAND)
    rng = np.random.default_rng(0)
    m, d = b.model, b.data
    feet = [m.geom(i).id for i in b._foot_geoms]
    checked = 0
    for _ in range(300):
        obs = b.observe()
        tau = 300.0 * (Q_STAND - obs.q_joints_rad) - 5.0 * obs.qd_joints_rad_s
        # The contact list read after the step is the one of the period's forces (split step).
        b.step(tau + rng.normal(0.0, 20.0, N_JOINTS))
        gt = b.ground_truth()
        v6 = np.zeros(6)
        for i, g in enumerate(feet):
            if not gt.foot_in_contact[i]:
                np.testing.assert_array_equal(gt.v_feet_slip_in_world[i], 0.0)
                continue
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_GEOM, g, v6, 0)
            n = GROOVE.normal_at(gt.p_feet_in_world[i])
            vc = v6[3:] + np.cross(v6[:3], -FOOT_RADIUS_M * n)
            np.testing.assert_allclose(gt.v_feet_slip_in_world[i], vc - (vc @ n) * n, atol=1e-12)
            checked += 1
    assert checked > 1000
    # Forces: recompute from a fresh forward pass of the same state (mj_contactForce).
    f = np.zeros((4, 3))
    mujoco.mj_forward(m, d)
    f6 = np.zeros(6)
    for c in range(d.ncon):
        g1, g2 = d.contact.geom[c]
        mujoco.mj_contactForce(m, d, c, f6)
        world = d.contact.frame[c].reshape(3, 3).T @ f6[:3]
        if g2 in feet:
            f[feet.index(g2)] += world
        elif g1 in feet:
            f[feet.index(g1)] -= world
    b._contact_forces()
    np.testing.assert_allclose(b.ground_truth().f_feet_in_world, f, atol=1e-9)
    assert np.linalg.norm(f, axis=1).min() > 1.0  # every foot carries some load


def test_latency_hook_delays_the_applied_torques():
    """With nuisance.delay_ms = 2 the actuators apply the command of two steps earlier."""
    b = _backend(nuisance=NuisanceConfig(delay_ms=2))
    b.reset(np.array([0.0, 0.0, 3.0]), np.eye(3), Q_STAND)
    applied = []
    for k in range(5):
        b.step(np.full(N_JOINTS, float(k + 1)))
        applied.append(float(b.data.ctrl[0]))
    assert applied == [1.0, 1.0, 1.0, 2.0, 3.0]


def test_sensor_hook_off_is_bit_identical_and_on_changes_the_readings():
    """All new nuisances at 0 build no hook; a torque bias shifts the measured torques."""
    plain = _backend()
    assert plain._nuisances is None
    biased = _backend(nuisance=NuisanceConfig(torque_bias_nm=1.0))
    for b in (plain, biased):
        b.reset(np.array([0.0, 0.0, 3.0]), np.eye(3), Q_STAND)
        b.step(np.zeros(N_JOINTS))
    diff = biased.observe().tau_joints_measured_nm - plain.observe().tau_joints_measured_nm
    np.testing.assert_allclose(diff, biased._nuisances.torque_bias_nm, atol=1e-9)


def test_a_random_push_acts_at_its_drawn_time_with_its_drawn_direction():
    """A random push's impulse has the drawn horizontal direction and starts at the drawn time."""
    nz = NuisanceConfig(
        seed=5,
        push_force_n=(500.0, 0.0, 0.0),
        push_time_s=0.01,
        push_duration_s=0.02,
        push_random_window_s=0.02,
        push_random_direction=True,
    )
    force, t0 = random_push(nz)
    b = _backend(nuisance=nz)
    b.reset(np.array([0.0, 0.0, 3.0]), np.eye(3), Q_STAND)
    trunk = b.model.body("trunk").id
    started = None
    for k in range(60):
        b.step(np.zeros(N_JOINTS))
        if started is None and np.any(b.data.xfrc_applied[trunk, :3] != 0.0):
            started = k * 1e-3  # the push is set at the start of the step at time k ms
    assert started == pytest.approx(math.ceil(t0 * 1e3 - 1e-9) * 1e-3)
    mujoco.mj_subtreeVel(b.model, b.data)
    v_com = b.data.subtree_linvel[trunk]
    expected = force / HyqModel().mass_kg * 0.02 + np.array([0.0, 0.0, -9.81 * 0.06])
    np.testing.assert_allclose(v_com, expected, atol=1e-3)
    assert abs(force[2]) == 0.0 and np.linalg.norm(force) == pytest.approx(500.0)

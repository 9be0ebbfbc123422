"""Leg odometry recovers the base motion from fixed, sinking and rolling stance feet.

Fixed feet: the paper's odometry. Sinking and rolling: its contact model's corrections.
"""

import numpy as np
import pinocchio as pin

from steepwalk.estimation.leg_odometry import LegOdometry, foot_contact_motion


def test_base_pose_and_velocity_from_fixed_feet():
    """Moving the base over fixed feet: odometry returns the true base position and velocity."""
    rng = np.random.default_rng(0)
    feet_w = rng.normal(size=(4, 3))
    p0, R0 = np.zeros(3), np.eye(3)
    odo = LegOdometry(p0, R0, feet_w - p0)
    v_true, w_true = np.array([0.1, -0.05, 0.02]), np.array([0.0, 0.1, 0.2])
    dt = 1e-3
    p, R = p0.copy(), R0.copy()
    for _ in range(200):
        p = p + v_true * dt
        R = pin.exp3(w_true * dt) @ R
        p_b = (feet_w - p) @ R  # R^T (a - p), per row
        # Relative foot velocity in the base frame for fixed feet: R^T(-v - w x (a - p)).
        v_b = (-(v_true + np.cross(w_true, feet_w - p))) @ R
        odo.update(R, w_true, p_b, v_b, np.ones(4, dtype=bool))
    np.testing.assert_allclose(odo.p_base_in_world, p, atol=1e-12)
    np.testing.assert_allclose(odo.v_base_in_world, v_true, atol=1e-12)


def test_swing_foot_anchor_follows_and_lands_where_the_foot_is():
    """A foot out of stance drags its anchor with it, so its touchdown point is its position."""
    feet_b = np.array([[0.4, 0.3, -0.6], [-0.4, 0.3, -0.6], [0.4, -0.3, -0.6], [-0.4, -0.3, -0.6]])
    odo = LegOdometry(np.zeros(3), np.eye(3), feet_b)
    stance = np.array([True, True, True, False])
    moved = feet_b.copy()
    moved[3] += [0.1, 0.0, 0.05]
    odo.update(np.eye(3), np.zeros(3), moved, np.zeros((4, 3)), stance)
    np.testing.assert_allclose(odo.anchors_in_world[3], moved[3])
    np.testing.assert_allclose(odo.p_base_in_world, 0.0, atol=1e-12)


def _reference_step(anchors, p_base, v_base, R, omega_w, p_b, v_b, stance, sink, roll):
    """Leg odometry as plain NumPy: roll the stance anchors, the mean, then the free anchors."""
    pw = p_b @ R.T
    anchors = anchors.copy()
    anchors[stance] += roll[stance]
    if stance.any():
        p_base = (anchors[stance] - pw[stance] - sink[stance]).mean(axis=0)
        v_base = -(v_b @ R.T + np.cross(omega_w, pw))[stance].mean(axis=0)
    anchors[~stance] = p_base + pw[~stance] + sink[~stance]
    return anchors, p_base, v_base


def test_compiled_update_equals_the_numpy_formulas():
    """Over random motion and stance sets (none included) the update is the NumPy mean (1e-12)."""
    rng = np.random.default_rng(4)
    feet_b = rng.normal(size=(4, 3))
    odo = LegOdometry(np.array([0.1, 0.2, 0.6]), np.eye(3), feet_b)
    anchors, p, v = odo.anchors_in_world.copy(), odo.p_base_in_world.copy(), np.zeros(3)
    for k in range(100):
        R, w = pin.exp3(rng.normal(0, 0.3, 3)), rng.normal(size=3)
        p_b, v_b = feet_b + 0.05 * rng.normal(size=(4, 3)), rng.normal(size=(4, 3))
        stance = rng.random(4) < 0.6 if k % 10 else np.zeros(4, dtype=bool)
        sink, roll = 1e-3 * rng.normal(size=(4, 3)), 1e-4 * rng.normal(size=(4, 3))
        odo.update(R, w, p_b, v_b, stance, sink, roll)
        anchors, p, v = _reference_step(anchors, p, v, R, w, p_b, v_b, stance, sink, roll)
        np.testing.assert_allclose(odo.p_base_in_world, p, rtol=0, atol=1e-12)
        np.testing.assert_allclose(odo.v_base_in_world, v, rtol=0, atol=1e-12)
        np.testing.assert_allclose(odo.anchors_in_world, anchors, rtol=0, atol=1e-12)


FEET_B = np.array([[0.4, 0.3, -0.6], [0.4, -0.3, -0.6], [-0.4, 0.3, -0.6], [-0.4, -0.3, -0.6]])
UP = np.tile([0.0, 0.0, 1.0], (4, 1))


def _walk_on_compliant_feet(compliance_believed, compliance=1e-5, steps=12, n=200):
    """A static walk on flat ground with feet that sink ``compliance * f_n``.

    Each step moves the load off one foot, lifts it 0.1 m forward and loads it again. Returns the
    largest error of the odometry's base position (believing ``compliance_believed``) and its
    final error, m.
    """
    weight = 800.0
    # Anchors start where the odometry believes the unloaded centres are (its belief of the sink).
    odo = LegOdometry(
        np.zeros(3), np.eye(3), FEET_B - (compliance - compliance_believed) * 200 * UP
    )
    unloaded = FEET_B.copy()  # where each foot centre would be without load, world frame
    worst, base = 0.0, np.zeros(3)
    for k in range(steps):
        leg = k % 4
        # Unload the stepping foot, lift and move it, load it: its share goes 1/4 -> 0 -> 1/4.
        for share in np.concatenate([np.linspace(1, 0, n), np.linspace(0, 1, n)]):
            if share == 0:
                unloaded[leg, 0] += 0.1
            f_n = np.full(4, weight / (3 + share))
            f_n[leg] *= share
            centres = unloaded - compliance * f_n[:, None] * UP
            base = base + [0.1 / (2 * n), 0.0, 0.0]  # the base moves on meanwhile
            stance = f_n > 30.0
            sink = compliance_believed * f_n[:, None] * UP
            odo.update(np.eye(3), np.zeros(3), centres - base, np.zeros((4, 3)), stance, sink)
            worst = max(worst, float(np.abs(odo.p_base_in_world - base).max()))
    return worst, odo.p_base_in_world - base


def test_sinking_feet_make_rigid_anchors_drift_and_the_compliance_model_removes_it():
    """Rigid anchors on sinking feet drift up by about half the sink per step; the model removes it.

    Each foot is anchored at the 30 N threshold and loaded afterwards (2.4 mm more sink), and the
    next foot is anchored to the biased estimate.
    """
    worst, _ = _walk_on_compliant_feet(compliance_believed=1e-5)
    assert worst < 1e-12
    _, err = _walk_on_compliant_feet(compliance_believed=0.0)
    sink = 1e-5 * (800 / 3 - 30)  # from the contact threshold to a full share of the weight
    assert 0.3 * sink * 12 < err[2] < 0.7 * sink * 12  # about half the sink per step, upward
    assert abs(err[0]) < 1e-12 and abs(err[1]) < 1e-12


def test_foot_contact_motion_sink_and_rolling_formulas():
    """Sink c f_n n (none for a pulling foot); rolling dt (omega + R J_w qd) x r n."""
    rng = np.random.default_rng(1)
    R, omega = pin.exp3(rng.normal(0, 0.3, 3)), rng.normal(size=3)
    J_w, qd = rng.normal(size=(4, 3, 3)), rng.normal(size=12)
    normals = rng.normal(size=(4, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    f_n = np.array([100.0, -5.0, 300.0, 0.0])
    sink, roll = np.empty((4, 3)), np.empty((4, 3))
    foot_contact_motion(R, omega, J_w, qd, normals, f_n, 0.02, 1e-5, True, 1e-3, sink, roll)
    np.testing.assert_allclose(sink, 1e-5 * np.maximum(f_n, 0)[:, None] * normals, atol=1e-15)
    w_feet = omega + (R @ np.einsum("lij,lj->li", J_w, qd.reshape(4, 3)).T).T
    np.testing.assert_allclose(roll, 1e-3 * np.cross(w_feet, 0.02 * normals), atol=1e-15)
    foot_contact_motion(R, omega, J_w, qd, normals, f_n, 0.02, 0.0, False, 1e-3, sink, roll)
    assert not sink.any() and not roll.any()


def test_rolling_feet_are_tracked_when_the_anchors_roll():
    """Rolling spheres carry the base: the rolling anchors track it exactly, fixed ones miss it.

    Synthetic inputs in which only rolling moves the base: the shanks turn at 0.5 rad/s about y
    while the feet stay put in the base frame, so four spheres rolling without slip carry the
    base forward at r * 0.5 m/s.
    """
    r, rate, dt, n = 0.02, 0.5, 1e-3, 400
    J_w, qd = np.tile(np.eye(3), (4, 1, 1)), np.tile([0.0, rate, 0.0], 4)
    sink, roll = np.empty((4, 3)), np.empty((4, 3))
    stance = np.ones(4, dtype=bool)
    rolling, fixed = (LegOdometry(np.zeros(3), np.eye(3), FEET_B) for _ in range(2))
    for _ in range(n):
        foot_contact_motion(np.eye(3), np.zeros(3), J_w, qd, UP, np.zeros(4), r, 0.0, True, dt,
                            sink, roll)  # fmt: skip
        rolling.update(np.eye(3), np.zeros(3), FEET_B, np.zeros((4, 3)), stance, None, roll)
        fixed.update(np.eye(3), np.zeros(3), FEET_B, np.zeros((4, 3)), stance)
    travelled = r * rate * dt * n  # rolling distance of each centre: r * angle
    np.testing.assert_allclose(rolling.p_base_in_world, [travelled, 0, 0], atol=1e-15)
    np.testing.assert_allclose(fixed.p_base_in_world, 0.0, atol=1e-15)

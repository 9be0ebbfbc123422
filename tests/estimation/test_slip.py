"""Slip detection (eq. S1, the median, the filter, the hold) and the online friction estimate."""

import math

import numpy as np
import pytest

from steepwalk.errors import ConfigError
from steepwalk.estimation.slip import FrictionBelief, SlipConfig, SlipDetector

DT = 1e-3
UP = np.tile([0.0, 0.0, 1.0], (4, 1))
FEET = np.array([[0.4, 0.3, -0.6], [-0.4, 0.3, -0.6], [0.4, -0.3, -0.6], [-0.4, -0.3, -0.6]])
ALL = np.ones(4, dtype=bool)


def _inputs(v_feet, f_feet=None, v_base=(0.0, 0.0, 0.0)):
    """Detector inputs where foot i's leg Jacobian is I and its joint rates are v_feet[i]."""
    J = np.tile(np.eye(3), (4, 1, 1))
    qd = np.asarray(v_feet, dtype=float).reshape(12)
    if f_feet is None:  # 200 N down with a tangential force opposing each foot's motion
        f_feet = np.tile([0.0, 0.0, 200.0], (4, 1))
        f_feet[:, :2] -= 60.0 * np.sign(np.asarray(v_feet)[:, :2])
    return (np.asarray(v_base, float), np.zeros(3), np.zeros(3), FEET, J, qd, f_feet, UP)


def _run(det, n, v_feet, **kw):
    args = _inputs(v_feet, **kw)
    first = None
    for k in range(n):
        det.update(*args, ALL, ALL)
        if first is None and det.slipping.any():
            first = k
    return first


def test_a_sliding_foot_is_detected_after_settle_filter_and_hold():
    """One foot sliding at 0.1 m/s along x is flagged, alone, after settle + filter + hold."""
    cfg = SlipConfig()
    det = SlipDetector(cfg, 4, DT)
    v = np.zeros((4, 3))
    v[0] = [0.1, 0.0, 0.0]
    first = _run(det, 300, v)
    np.testing.assert_array_equal(det.slipping, [True, False, False, False])
    assert det.speed_m_s[0] == pytest.approx(0.1, rel=1e-3)
    # the filter starts at the raw speed after the settle, so the hold is what delays it
    settle, hold = round(cfg.slip_settle_s / DT), round(cfg.slip_hold_s / DT)
    assert settle + hold - 1 <= first <= settle + hold + 1
    assert det.alignment[0] == pytest.approx(1.0)


def test_motion_along_the_normal_is_not_slip():
    """A foot moving along the terrain normal (sinking) at 0.1 m/s is never flagged."""
    det = SlipDetector(SlipConfig(), 4, DT)
    v = np.zeros((4, 3))
    v[0] = [0.0, 0.0, -0.1]
    assert _run(det, 300, v) is None


def test_a_common_motion_of_all_feet_is_the_base_estimate_error():
    """Every foot seeming to move together (a base-velocity error) is not a slip."""
    det = SlipDetector(SlipConfig(), 4, DT)
    assert _run(det, 300, np.zeros((4, 3)), v_base=(0.2, 0.1, 0.0)) is None
    assert np.all(det.speed_m_s < 1e-12)


def test_one_foot_among_biased_others_is_found_by_the_median():
    """Leg odometry spreads one foot's slide over the others; the median finds the slider."""
    det = SlipDetector(SlipConfig(), 4, DT)
    v = np.tile([-0.025, 0.0, 0.0], (4, 1))  # what odometry makes of a 0.1 m/s slide
    v[0] = [0.075, 0.0, 0.0]
    f = np.tile([0.0, 0.0, 200.0], (4, 1))
    f[0, 0] = -60.0
    _run(det, 300, v, f_feet=f)
    np.testing.assert_array_equal(det.slipping, [True, False, False, False])
    assert det.speed_m_s[0] == pytest.approx(0.1, rel=1e-3)


def test_motion_the_force_does_not_oppose_is_not_slip():
    """A foot moving along its tangential force (not kinetic friction) is not flagged."""
    det = SlipDetector(SlipConfig(), 4, DT)
    v = np.zeros((4, 3))
    v[0] = [0.1, 0.0, 0.0]
    f = np.tile([0.0, 0.0, 200.0], (4, 1))
    f[0, 0] = +60.0
    assert _run(det, 300, v, f_feet=f) is None
    assert det.alignment[0] == pytest.approx(-1.0)


def test_swing_resets_the_foot():
    """A foot leaving the planned stance loses its flag and its speed at once."""
    det = SlipDetector(SlipConfig(), 4, DT)
    v = np.zeros((4, 3))
    v[0] = [0.1, 0.0, 0.0]
    _run(det, 300, v)
    swing = np.array([False, True, True, True])
    det.update(*_inputs(v), swing, swing)
    assert not det.slipping[0] and det.speed_m_s[0] == 0.0


def test_force_ratio_is_tangential_over_normal_about_the_believed_normal():
    """force_ratio = |f_t| / f_n about the normal; NaN below slip_min_normal_n."""
    det = SlipDetector(SlipConfig(slip_min_normal_n=50.0), 4, DT)
    f = np.array([[30.0, 40.0, 100.0], [0.0, 0.0, 40.0], [0.0, 0.0, 200.0], [10.0, 0, 100.0]])
    det.update(*_inputs(np.zeros((4, 3)), f_feet=f), ALL, ALL)
    np.testing.assert_allclose(det.force_ratio[[0, 2, 3]], [0.5, 0.0, 0.1])
    assert math.isnan(det.force_ratio[1])


def test_a_cell_keeps_the_lowest_of_its_slips_estimates():
    """Two slips in one cell, estimated 0.35 then 0.5: the cell keeps 0.35."""
    from types import SimpleNamespace

    from steepwalk.estimation.slip import SlipMonitor

    mon = SlipMonitor(SlipConfig(), 0.5, 4, DT)
    v = np.zeros((4, 3))
    v[0] = [0.1, 0.0, 0.0]
    for ratio in (0.35, 0.5):
        f = np.tile([0.0, 0.0, 200.0], (4, 1))
        f[0, 0] = -200.0 * ratio
        est = SimpleNamespace(
            v_base_in_world=np.zeros(3), omega_base_in_world=np.zeros(3),
            p_base_in_world=np.zeros(3), p_contacts_in_world=FEET,
            J_legs_in_world=np.tile(np.eye(3), (4, 1, 1)), qd_joints_rad_s=v.reshape(12),
            f_feet_in_world=f, contact=ALL,
        )  # fmt: skip
        for _ in range(200):
            mon.update(est, ALL, UP)
        assert mon.mu_estimate[0] == pytest.approx(ratio)
        mon.update(est, np.array([False, True, True, True]), UP)  # the foot lifts: slip ends
    assert mon.belief.estimate_at(FEET[0]) == pytest.approx(0.35)


def test_belief_lowers_mu_only_in_the_measured_cell_and_side():
    """A measurement at x = 1.03, y > 0 lowers that cell's mu (times the safety), nowhere else."""
    cfg = SlipConfig(slip_mu_safety=0.8, slip_cell_m=0.1)
    b = FrictionBelief(cfg, 0.5)
    b.observe(np.array([1.03, 0.4, 0.3]), 0.35)
    feet = np.array([[1.07, 0.4, 0.3], [1.13, 0.4, 0.3], [1.05, -0.4, 0.3], [0.5, 0.4, 0.3]])
    np.testing.assert_allclose(b.mu_for_feet(feet), [0.28, 0.5, 0.5, 0.5])
    b.observe(np.array([1.03, 0.4, 0.3]), 0.05)  # the floor
    assert b.mu_for_feet(feet)[0] == cfg.slip_mu_min
    b.observe(np.array([1.03, 0.4, 0.3]), 0.9)  # never above the controller's mu
    assert b.mu_for_feet(feet)[0] == 0.5


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        (
            "slip_recovery",
            "yes",
            "controller.slip_recovery = 'yes' is invalid: must be one of 'off', 'on'",
        ),
        ("slip_speed_threshold_m_s", 0.0, "controller.slip_speed_threshold_m_s = 0.0"),
        ("slip_mu_safety", 1.5, r"controller.slip_mu_safety = 1.5 is invalid: .*\(0, 1\]"),
        ("slip_alignment_min", 2.0, "controller.slip_alignment_min = 2.0"),
    ],
)
def test_bad_slip_keys_are_rejected(key, value, message):
    """Bad slip settings raise a ConfigError naming the key and what is valid."""
    with pytest.raises(ConfigError, match=message):
        SlipConfig(**{key: value})


# -- in the simulator ------------------------------------------------------------------------


def _stand(overrides, seconds, script=None):
    """Run stand50's stack for ``seconds`` (script(stack, t) before each period); the log."""
    from steepwalk.experiments.config import load_scenario
    from steepwalk.experiments.runner import build_stack

    stack = build_stack(load_scenario("stand50", overrides))
    rows = []
    try:
        for k in range(int(round(seconds / DT))):
            if script is not None:
                script(stack, k * DT)
            _, _, tau = stack.control()
            stack.backend.step(tau)
            gt = stack.backend.ground_truth()
            s = stack.slip
            rows.append(
                (
                    k * DT,
                    s.detector.slipping.copy(),
                    np.linalg.norm(gt.v_feet_slip_in_world, axis=1),
                    s.mu_estimate.copy(),
                    s.mu_assumed.copy(),
                )
            )
    finally:
        stack.backend.close()
    return stack, rows


def test_a_foot_pushed_along_the_wall_is_detected_alone():
    """LF pushed along the groove (60 N, true mu 0.5) slides; only LF is flagged, within 0.1 s."""

    def push(stack, t):
        b = stack.backend
        body = b.model.geom_bodyid[b._foot_geoms[0]]
        b.data.xfrc_applied[body, :3] = [60.0, 0.0, 0.0] if 0.6 <= t < 1.0 else 0.0

    _, rows = _stand(["terrain.mu=0.5"], 1.2, push)
    detected = np.array([r[1] for r in rows])
    v_true = np.array([r[2] for r in rows])
    t = np.array([r[0] for r in rows])
    assert detected[:, 0].any() and not detected[:, 1:].any()
    assert not detected[t < 0.6].any()
    t_slide = t[np.argmax(v_true[:, 0] > 0.01)]  # the truth: LF slides faster than 1 cm/s
    t_detect = t[np.argmax(detected[:, 0])]
    assert 0.0 <= t_detect - t_slide < 0.1


def test_no_detection_on_a_standing_robot_under_sensor_noise():
    """Standing 1.5 s under the campaign's torque and IMU noise (fused): no slip is flagged."""
    noise = [
        "controller.estimator=fused",
        "nuisance.torque_noise_nm=2.0",
        "nuisance.imu_orientation_noise_rad=0.0087",
        "nuisance.imu_gyro_noise_rad_s=0.01",
    ]
    _, rows = _stand(noise, 1.5)
    assert not np.array([r[1] for r in rows]).any()


def test_friction_estimate_converges_on_a_known_patch():
    """Front feet on a mu 0.35 patch slide at the start; estimated 0.35 +- 0.05, they stop."""
    patch = ["terrain.patch_mu=0.35", "terrain.patch_from_m=0", "terrain.patch_to_m=1"]
    stack, rows = _stand([*patch, "controller.slip_recovery=on"], 0.6)
    est = np.array([r[3] for r in rows])
    front = [0, 2]  # LF, RF (x = +0.37 m, on the patch); the hind feet are off it
    for i in front:
        vals = est[:, i][np.isfinite(est[:, i])]
        assert vals.size and abs(vals[-1] - 0.35) < 0.05
    assumed = rows[-1][4]
    assert np.all((assumed[front] > 0.3) & (assumed[front] < 0.4))  # the QP assumes ~ the patch
    assert np.all(assumed[[1, 3]] == 0.5)
    # with the lowered mu the front feet stop: no true sliding in the last 0.3 s
    v_true = np.array([r[2] for r in rows])
    assert np.all(v_true[-300:, front] < 0.005)

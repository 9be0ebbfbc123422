"""Ground-truth metrics: slip from stance start, tangential ratio, fall and slip outcomes."""

import numpy as np
import pytest

from steepwalk.experiments.metrics import RunMetrics
from steepwalk.shaped_terrain import terrain_from_config
from steepwalk.terrain import TerrainConfig, TerrainGeometry

FEET = np.array([[0.37, 0.33, 0.4], [-0.37, 0.33, 0.4], [0.37, -0.33, 0.4], [-0.37, -0.33, 0.4]])


def _metrics():
    return RunMetrics(TerrainGeometry.from_degrees("groove", 50), 850.0, np.array([0, 0, 1.0]))


def _step(m, t, feet, f, stance=None, p_base=(0.0, 0.0, 1.0)):
    stance = np.ones(4, dtype=bool) if stance is None else stance
    return m.update(t, np.array(p_base), np.eye(3), feet, f, np.ones(4, dtype=bool), stance)


def test_slip_is_measured_from_where_the_stance_began():
    """A foot moving 1 cm in stance is a 1 cm slip; a foot moving in swing is not."""
    m = _metrics()
    f = np.zeros((4, 3))
    _step(m, 0.0, FEET, f)
    moved = FEET.copy()
    moved[0, 0] += 0.01
    moved[3, 0] += 0.2
    swing = np.array([True, True, True, False])
    assert _step(m, 0.001, moved, f, swing) is None
    np.testing.assert_allclose(m.slip_per_foot_m, [0.01, 0, 0, 0], atol=1e-12)


def test_tangential_ratio_uses_the_true_normal_and_only_loaded_feet():
    """|f_t|/f_n about the wall normal, for feet carrying at least 5 % of the weight."""
    m = _metrics()
    T = TerrainGeometry.from_degrees("groove", 50)
    f = np.zeros((4, 3))
    n0 = T.normal_at(FEET[0])
    t2 = np.cross(n0, [1.0, 0, 0])
    f[0] = 200 * n0 + 60 * t2  # ratio 0.3
    f[1] = 20 * T.normal_at(FEET[1]) + 20 * np.array([1.0, 0, 0])  # unloaded: ignored
    _step(m, 0.0, FEET, f)
    assert abs(m.max_tangential_ratio - 0.3) < 1e-12


def test_fall_and_slip_outcomes():
    """A 0.15 m drop is a fall; a 5 cm stance slip is a slip."""
    m = _metrics()
    f = np.zeros((4, 3))
    _step(m, 0.0, FEET, f)
    assert _step(m, 1.0, FEET, f, p_base=(0, 0, 0.84)) == "fell"
    m = _metrics()
    _step(m, 0.0, FEET, f)
    moved = FEET.copy()
    moved[2, 1] -= 0.06
    assert _step(m, 1.0, moved, f) == "slipped"


def test_rolling_is_not_slip():
    """A foot centre that moves while its contact does not slide is displacement, not slip."""
    m = _metrics()
    f = np.zeros((4, 3))
    _step(m, 0.0, FEET, f)
    moved = FEET.copy()
    moved[0, 0] += 0.004  # rolled 4 mm
    m.update(
        0.001,
        np.array([0, 0, 1.0]),
        np.eye(3),
        moved,
        f,
        np.ones(4, dtype=bool),
        np.ones(4, dtype=bool),
        np.zeros((4, 3)),
    )
    assert m.max_stance_slip_m == 0.0
    assert abs(m.max_stance_foot_displacement_m - 0.004) < 1e-12
    v = np.zeros((4, 3))
    v[1] = [0.0, 0.0, 2.0]  # sliding 2 m/s for 1 ms = 2 mm
    m.update(
        0.002,
        np.array([0, 0, 1.0]),
        np.eye(3),
        moved,
        f,
        np.ones(4, dtype=bool),
        np.ones(4, dtype=bool),
        v,
    )
    assert abs(m.slip_per_foot_m[1] - 0.002) < 1e-12


def test_tilt_is_measured_from_the_desired_trunk_axis():
    """A trunk held at its planned pitch has no tilt; 10 deg off it, 10 deg."""
    from steepwalk.robot.leg_kinematics import pitch_rotation

    R_des = pitch_rotation(np.deg2rad(20.0))
    m = RunMetrics(
        TerrainGeometry.from_degrees("slope", 20), 850.0, np.array([0, 0, 1.0]), R_des[:, 2]
    )
    f = np.zeros((4, 3))
    ones = np.ones(4, dtype=bool)
    m.update(0.0, np.array([0, 0, 1.0]), R_des, FEET, f, ones, ones)
    assert m.max_base_tilt_deg < 1e-6
    m.update(0.001, np.array([0, 0, 1.0]), pitch_rotation(np.deg2rad(30.0)), FEET, f, ones, ones)
    assert abs(m.max_base_tilt_deg - 10.0) < 1e-9


def test_rejects_a_non_unit_desired_axis():
    """The desired trunk axis must be a unit vector."""
    import pytest

    with pytest.raises(ValueError, match="z_base_des_in_world"):
        RunMetrics(TerrainGeometry.from_degrees("flat", 0), 850.0, np.zeros(3), (0, 0, 2.0))


def test_distance_is_measured_along_a_turning_grooves_axis():
    """On a 30 deg turn of radius 2 m the distance is the arc length along the axis."""
    turn = terrain_from_config(TerrainConfig(turn_deg=30.0, turn_radius_m=2.0))
    start = np.array([0.0, 0.0, 1.0])
    m = RunMetrics(turn, 850.0, start)
    for s in (0.3, 1.0, 1.8, 2.5):
        x, y = turn.point_from_axis(s, 0.05)
        p = np.array([x, y, 1.0 + turn.height_at(*turn.point_from_axis(s, 0.0))])
        _step(m, s, FEET, np.zeros((4, 3)), p_base=p)
        assert m.distance_m == pytest.approx(s, abs=1e-12)
    assert m.max_height_drop_m < 1e-12  # the height is taken on the axis, not at y = 0

"""The scaling rules: HyQ's Table 1 reproduced exactly, every other robot scaled by dimension."""

import math

import pytest

from steepwalk.errors import ConfigError
from steepwalk.experiments import scaling
from steepwalk.experiments.config import available_scenarios, load_scenario
from steepwalk.experiments.scaling import RULES, Scale, scale_to_robot
from steepwalk.robot.description import ROBOT_NAMES, robot_description


def _parts(s):
    return {"gait": s.gait, "controller": s.controller, "task": s.task}


@pytest.mark.parametrize("scenario", list(available_scenarios()))
def test_the_rules_give_hyq_its_own_values_exactly(scenario):
    """For HyQ every factor is exactly 1: each scenario's values come back bit-identical."""
    assert Scale.of(robot_description("hyq")).length == 1.0
    assert Scale.of(robot_description("hyq")).mass == 1.0
    s = load_scenario(scenario)
    assert scale_to_robot(_parts(s), "hyq") == _parts(s)
    assert load_scenario(scenario, ["robot.name=hyq"]) == s


def test_table_1_values_are_hyqs_defaults_through_the_rules():
    """Table 1 (gains, step, margin, timings, height) passes through the rules unchanged."""
    s = scale_to_robot(_parts(load_scenario("groove50")), "hyq")
    g, c = s["gait"], s["controller"]
    assert (g.t_move_com_s, g.t_load_s, g.t_swing_s) == (4.0, 2.5, 2.0)
    assert (g.step_length_offset_m, g.step_height_m, g.stability_margin_m, g.height_m) == (
        0.11, 0.1, 0.09, 0.6,
    )  # fmt: skip
    assert c.kp_com_n_m == (1000.0, 1000.0, 500.0) and c.kd_com_ns_m == (200.0, 200.0, 0.0)
    assert c.kp_base_nm_rad == (1000.0,) * 3 and c.kd_base_nms_rad == (200.0,) * 3
    assert (c.kp_swing_nm_rad, c.kd_swing_nms_rad) == (300.0, 6.0)
    assert c.wrench_weights == (5, 5, 10, 10, 10, 10) and c.alpha == 0.01


def test_go2_is_scaled_by_dimension(monkeypatch, tmp_path):
    """Go2: lengths by kL, times by kL^1/2, forces by kM, gains as m w^2, m w, I w^2, I w."""
    monkeypatch.setattr(scaling, "ROBOT_OVERRIDES_DIR", tmp_path)  # the rules alone
    hyq, go2 = load_scenario("groove50"), load_scenario("groove50", ["robot.name=go2"])
    k = Scale.of(robot_description("go2"))
    kl, km = k.length, k.mass
    assert kl == pytest.approx(0.4366 / 0.776, rel=1e-3) and km == pytest.approx(16.085 / 86.774)
    assert go2.gait.step_height_m == pytest.approx(0.1 * kl)
    assert go2.gait.t_swing_s == pytest.approx(2.0 * math.sqrt(kl))
    assert go2.controller.f_max_n == pytest.approx(hyq.controller.f_max_n * km)
    assert go2.controller.kp_com_n_m[0] == pytest.approx(1000.0 * km / kl)
    assert go2.controller.kd_com_ns_m[0] == pytest.approx(200.0 * km / math.sqrt(kl))
    assert go2.controller.kp_base_nm_rad[0] == pytest.approx(1000.0 * km * kl)
    assert go2.controller.kd_swing_nms_rad == pytest.approx(6.0 * km * kl**1.5)
    assert go2.task.distance_goal_m == pytest.approx(2.5 * kl)
    assert (go2.gait.stance_width_m, go2.gait.height_m) == pytest.approx((0.2684, 0.2935), abs=1e-4)
    assert go2.controller.mu == hyq.controller.mu and go2.terrain == hyq.terrain


@pytest.mark.parametrize(("name", "height_m"), [("go2", 0.25), ("go1", 0.25), ("a1", 0.23)])
def test_the_shipped_overrides_lower_the_unitree_robots(name, height_m):
    """configs/robots/ sets the Unitree trunk heights; the other scaled values stay the rules'."""
    s = load_scenario("groove50", [f"robot.name={name}"])
    assert s.gait.height_m == height_m
    assert scaling.robot_overrides(name) == {"gait": {"height_m": height_m}}
    assert (
        load_scenario("groove50", [f"robot.name={name}", "gait.height_m=0.2"]).gait.height_m == 0.2
    )


def _load_for(scenario: str, name: str):
    """The scenario for robot ``name``, or None if its walls leave that robot's legs' reach.

    ``groove50-diverging``'s walls (2 deg over 4 m) are beyond the smaller robots' reach: the
    terrain check refuses them by design, naming ``terrain.divergence_deg``.
    """
    try:
        return load_scenario(scenario, [f"robot.name={name}"])
    except ConfigError as exc:
        if exc.key != "terrain.divergence_deg":
            raise
        return None


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_every_robot_loads_every_scenario(name):
    """--set robot.name=NAME gives valid gait, controller and task sections for each scenario."""
    for scenario in available_scenarios():
        s = _load_for(scenario, name)
        if s is None:
            continue
        assert s.robot.name == name and s.gait.height_m > 0


def test_the_command_line_wins_over_the_rules_and_the_robot_file(tmp_path, monkeypatch):
    """A robot file replaces scaled values; --set replaces both; a bad section is refused."""
    monkeypatch.setattr(scaling, "ROBOT_OVERRIDES_DIR", tmp_path)
    (tmp_path / "go2.toml").write_text("[gait]\nheight_m = 0.3\nstep_height_m = 0.05\n")
    s = load_scenario("stand50", ["robot.name=go2", "gait.step_height_m=0.04"])
    assert s.gait.height_m == 0.3 and s.gait.step_height_m == 0.04
    (tmp_path / "go2.toml").write_text("[terrain]\ntheta_deg = 10.0\n")
    with pytest.raises(ConfigError, match="unknown section.*terrain.*gait, controller, task"):
        load_scenario("stand50", ["robot.name=go2"])


def test_every_rule_names_a_real_setting():
    """Each scaled key is a field of its section (a typo would silently never scale)."""
    s = load_scenario("groove50")
    for section, keys in RULES.items():
        for key in keys:
            assert hasattr(getattr(s, section), key), (section, key)


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_the_posture_rule_keeps_hyqs_haa_angle_and_reach_fraction(name):
    """The scaled stance puts every robot's foot where HyQ's leg angle and reach fraction say."""
    k = Scale.of(robot_description(name))
    w, h = k.posture(0.45, 0.6)
    hip_y, y0, drop = k.leg
    phi, frac = math.atan2(0.45 - 0.207, 0.6), math.hypot(0.45 - 0.207, 0.6) / 0.776
    c = frac * drop
    assert w - hip_y == pytest.approx(y0 * math.cos(phi) + c * math.sin(phi), rel=1e-9)
    assert h == pytest.approx(c * math.cos(phi) - y0 * math.sin(phi), rel=1e-9)


@pytest.mark.parametrize("name", [n for n in ROBOT_NAMES if n != "hyq"])
def test_every_robots_scaled_stance_is_inside_its_joint_limits(name):
    """The nominal stance of every scenario, scaled to the robot, is reachable within limits."""
    import numpy as np

    from steepwalk.experiments.runner import true_terrain
    from steepwalk.robot.leg_kinematics import LegKinematics, nominal_stance
    from steepwalk.robot.model import HyqModel

    model = HyqModel(description=robot_description(name))
    kin = LegKinematics(model.model, model.description)
    d = model.description
    for scenario in available_scenarios():
        s = _load_for(scenario, name)
        if s is None:
            continue
        st = nominal_stance(
            kin,
            true_terrain(s),
            foot_x_offset_m=s.gait.foot_x_offset_m,
            trunk_pitch_rad=np.deg2rad(s.gait.trunk_pitch_deg),
            stance_width_m=s.gait.stance_width_m,
            height_m=s.gait.height_m,
            foot_penetration_m=s.sim.foot_penetration_m,
            com_in_base=model.com_in_base,
            foot_radius_m=d.foot_radius_m,
        )
        q = st.q_joints_rad
        assert np.all((q >= d.q_lower_rad) & (q <= d.q_upper_rad)), (scenario, q)

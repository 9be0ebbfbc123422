"""Scenario configuration: Table 1 defaults, overrides, and clear errors for bad input."""

import dataclasses
import typing

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from steepwalk.control.config import BaselineGains, ControlConfig, WbcConfig
from steepwalk.estimation.config import EstimatorConfig, TerrainBeliefConfig
from steepwalk.estimation.slip import SlipConfig
from steepwalk.experiments.beliefs import BeliefErrors
from steepwalk.experiments.config import (
    SECTIONS,
    ConfigError,
    ControllerConfig,
    GaitConfig,
    Scenario,
    apply_overrides,
    available_scenarios,
    load_scenario,
    scenario_from_dict,
)


def test_defaults_are_table_1():
    """The dataclass defaults are the paper's Table 1 values."""
    c, g = ControllerConfig(), GaitConfig()
    assert c.mu == 0.5
    assert c.kp_com_n_m == (1000.0, 1000.0, 500.0)
    assert c.kd_com_ns_m == (200.0, 200.0, 0.0)
    assert c.kp_base_nm_rad == (1000.0, 1000.0, 1000.0)
    assert c.kd_base_nms_rad == (200.0, 200.0, 200.0)
    assert c.kp_swing_nm_rad == 300.0 and c.kd_swing_nms_rad == 6.0
    assert c.wrench_weights == (5, 5, 10, 10, 10, 10)
    assert c.w_tau == (5e-3, 50e-3, 2e-3)
    assert c.alpha == 0.01
    assert g.sequence == ("RH", "RF", "LH", "LF")
    assert (g.t_move_com_s, g.t_load_s, g.t_swing_s) == (4.0, 2.5, 2.0)
    assert g.step_length_offset_m == 0.11 and g.step_height_m == 0.1
    assert g.stability_margin_m == 0.09 and g.height_m == 0.6


def test_every_scenario_file_loads():
    """Every TOML file under configs/ is a valid scenario."""
    names = available_scenarios()
    for required in ("groove50", "stand50", "flat", "slope20", "groove60", "groove60-nolimits"):
        assert required in names
    for name in names:
        assert isinstance(load_scenario(name), Scenario)


def test_overrides_apply_and_convert_types():
    """--set values are converted to the field's type, tuples and booleans included."""
    s = load_scenario(
        "groove50",
        [
            "terrain.theta_deg=40",
            "controller.mu=0.7",
            "robot.torque_limits=off",
            "gait.sequence=LF,RF,LH,RH",
            "controller.torque_limit_rows=true",
            "gait.n_cycles=2",
        ],
    )
    assert s.terrain.theta_deg == 40.0
    assert s.controller.mu == 0.7
    assert s.robot.torque_limits == "off"
    assert s.gait.sequence == ("LF", "RF", "LH", "RH")
    assert s.controller.torque_limit_rows is True
    assert s.gait.n_cycles == 2


@pytest.mark.parametrize(
    ("override", "names"),
    [
        ("terrain.mu=-0.5", ["terrain.mu", "-0.5"]),
        ("controller.mu=0", ["controller.mu", "0.0"]),
        ("terrain.theta_deg=90", ["terrain.theta_deg", "90"]),
        ("terrain.theta_deg=95", ["terrain.theta_deg", "[0, 90)"]),
        ("gait.sequence=LF,XX", ["gait.sequence", "XX", "LF"]),
        ("controller.f_min_n=9000", ["controller.f_min_n", "f_max_n"]),
        ("terrain.colour=red", ["terrain.colour", "valid keys", "theta_deg"]),
        ("ground.mu=1", ["ground", "valid sections", "terrain"]),
        ("terrain.kind=stairs", ["terrain.kind", "stairs", "groove"]),
        ("robot.torque_limits=maybe", ["robot.torque_limits", "'on'", "'off'"]),
        ("gait.foothold_hip_projection=up", ["gait.foothold_hip_projection", "'vertical'"]),
        ("controller.normal_error_deg=50", ["controller.normal_error_deg", "50"]),
        ("terrain.mu=abc", ["terrain.mu", "abc", "number"]),
        ("gait.n_cycles=1.5", ["gait.n_cycles", "integer"]),
        ("terrain.mu", ["section.key=value"]),
    ],
)
def test_bad_values_are_rejected_with_a_clear_message(override, names):
    """Each invalid value raises ConfigError naming the key, the value and what is valid."""
    with pytest.raises(ConfigError) as info:
        load_scenario("groove50", [override])
    for name in names:
        assert name in str(info.value)


def test_malformed_toml_is_rejected(tmp_path):
    """A malformed scenario file raises ConfigError naming the file."""
    bad = tmp_path / "bad.toml"
    bad.write_text("[terrain\nkind = 'groove'\n")
    with pytest.raises(ConfigError, match="malformed TOML"):
        load_scenario(str(bad))


def test_unknown_section_and_scenario_are_rejected(tmp_path):
    """Unknown sections in a file and unknown scenario names are named in the error."""
    f = tmp_path / "x.toml"
    f.write_text("[terrian]\nmu = 1.0\n")
    with pytest.raises(ConfigError, match="terrian"):
        load_scenario(str(f))
    with pytest.raises(ConfigError, match="groove50"):
        load_scenario("no-such-scenario")


def test_apply_overrides_leaves_the_original_untouched():
    """Scenarios are frozen: overrides return a new scenario."""
    base = Scenario()
    new = apply_overrides(base, ["terrain.mu=0.8"])
    assert base.terrain.mu == 1.0 and new.terrain.mu == 0.8


CONTROLLER_KEYS = (
    "kind mu rate_hz slope_error_deg normal_error_deg com_offset_x_m com_offset_y_m kp_com_n_m "
    "kd_com_ns_m kp_base_nm_rad kd_base_nms_rad wrench_weights alpha regulariser w_tau "
    "tangential_weights transition_tangential_weight torque_limit_rows torque_limit_rows_gravity "
    "torque_limit_margin_nm f_min_n f_max_n f_max_reading solver kp_stance_nm_rad "
    "kd_stance_nms_rad kp_swing_nm_rad kd_swing_nms_rad "
    "pd_load_ramp_n kp_joint_pd_nm_rad kd_joint_pd_nms_rad kp_pd_gravity_nm_rad "
    "kd_pd_gravity_nms_rad contact_threshold_n foot_compliance_mm_per_kn foot_rolling "
    "friction_pyramid friction_facets leg_gravity estimator contact_hysteresis_n "
    "fused_attitude_gain_hz fused_gravity_gain_hz fused_gyro_bias_gain fused_torque_cutoff_hz "
    "fused_accel_noise_m_s2 fused_foot_position_noise_m fused_foot_velocity_noise_m_s "
    "fused_foot_drift_m_sqrt_s fused_slip_gate_m_s stance_from_contact terrain_model "
    "map_resolution_m map_noise_m "
    "map_fit_radius_m touch_prior_weight_m2 touch_fit_radius_m touch_explore_m touch_bottom_anchor "
    "touch_fit_same_leg "
    "slip_recovery slip_speed_threshold_m_s slip_filter_hz slip_hold_s "
    "slip_settle_s slip_min_normal_n slip_mu_safety slip_cell_m slip_alignment_min slip_mu_min"
).split()


def test_controller_section_is_flat_in_its_order_and_split_by_concern():
    """[controller] keeps its 70 keys in order; each is a field of one part, same type/default."""
    flat = ControllerConfig()
    assert [f.name for f in dataclasses.fields(flat)] == CONTROLLER_KEYS
    assert list(Scenario().to_dict()["controller"]) == CONTROLLER_KEYS
    hints = typing.get_type_hints(ControllerConfig)
    owners = {"kind": ControlConfig}
    for part in (
        WbcConfig,
        BaselineGains,
        EstimatorConfig,
        BeliefErrors,
        TerrainBeliefConfig,
        SlipConfig,
    ):
        part_hints = typing.get_type_hints(part)
        for f in dataclasses.fields(part):
            assert f.name not in owners, f"{f.name} is in two parts"
            owners[f.name] = part
            assert hints[f.name] == part_hints[f.name]
            assert getattr(flat, f.name) == f.default
    assert sorted(owners) == sorted(CONTROLLER_KEYS)
    c = ControllerConfig(kind="joint_pd", mu=0.7, foot_rolling=True, slope_error_deg=2.0)
    assert c.control.kind == "joint_pd" and c.control.wbc is c.wbc and c.wbc.mu == 0.7
    assert c.estimation.foot_rolling is True and c.beliefs.slope_error_deg == 2.0


def test_controller_parts_name_their_flat_keys():
    """A bad value of any part is reported with the flat controller.<key>, as in the files."""
    for key, value in [("mu", "-1"), ("kind", "x"), ("contact_threshold_n", "-3")]:
        with pytest.raises(ConfigError, match=rf"^controller\.{key} = "):
            load_scenario("groove50", [f"controller.{key}={value}"])
    with pytest.raises(ConfigError, match="valid keys of \\[controller\\] are kind, mu, rate_hz,"):
        load_scenario("groove50", ["controller.nope=1"])


# -- fuzzing: any input gets a ConfigError with a message, never another exception -------------

_FUZZ = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
_SECTION_KEYS = [(s, f.name) for s, cls in SECTIONS.items() for f in dataclasses.fields(cls)]
_VALUE_TEXT = st.one_of(
    st.text(max_size=12),
    st.sampled_from(["nan", "inf", "-inf", "1e400", "-0", "", "[]", "[1,2", "1,2,3", "true", "on"]),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(min_value=-(10**30), max_value=10**30).map(str),
)
_TOML_VALUE = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(), st.floats(), st.text(max_size=8)),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=5), inner, max_size=3)
    ),
    max_leaves=8,
)


def _valid_or_config_error(build) -> None:
    try:
        build()
    except ConfigError as exc:
        assert str(exc), "a ConfigError must say what is wrong"


@_FUZZ
@given(key=st.sampled_from(_SECTION_KEYS), value=_VALUE_TEXT)
def test_fuzzed_set_values_give_a_scenario_or_a_config_error(key, value):
    """Any value for any real section.key builds a scenario or raises a ConfigError."""
    section, name = key
    _valid_or_config_error(lambda: apply_overrides(Scenario(), [f"{section}.{name}={value}"]))


@_FUZZ
@given(text=st.text(max_size=40))
def test_fuzzed_set_text_gives_a_scenario_or_a_config_error(text):
    """Any --set text at all builds a scenario or raises a ConfigError."""
    _valid_or_config_error(lambda: apply_overrides(Scenario(), [text]))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    data=st.dictionaries(
        st.sampled_from([*SECTIONS, "name", "bogus"]),
        st.one_of(
            st.dictionaries(st.sampled_from([k for _, k in _SECTION_KEYS] + ["x"]), _TOML_VALUE),
            _TOML_VALUE,
        ),
        max_size=4,
    )
)
def test_fuzzed_scenario_tables_give_a_scenario_or_a_config_error(data):
    """Any TOML-shaped table builds a scenario or raises a ConfigError."""
    _valid_or_config_error(lambda: scenario_from_dict(data))


def test_terrain_model_keys_and_normal_error_only_with_given():
    """controller.terrain_model and its keys load; normal_error_deg is refused unless given."""
    from steepwalk.errors import ConfigError
    from steepwalk.experiments.config import load_scenario

    s = load_scenario("groove50", ["controller.terrain_model=touch", "controller.map_noise_m=0"])
    assert s.controller.terrain_belief.terrain_model == "touch"
    assert load_scenario("groove50").controller.terrain_belief.terrain_model == "given"
    with pytest.raises(ConfigError, match=r"controller.normal_error_deg = 5.0.*terrain_model"):
        load_scenario("groove50", ["controller.terrain_model=map", "controller.normal_error_deg=5"])


def test_the_touch_bottom_anchor_is_refused_without_a_groove():
    """controller.touch_bottom_anchor on a slope: refused at load, naming the key and the kind."""
    with pytest.raises(ConfigError, match="controller.touch_bottom_anchor.*'slope'"):
        load_scenario("slope20", ["controller.touch_bottom_anchor=true"])
    assert load_scenario(
        "groove50", ["controller.touch_bottom_anchor=true"]
    ).controller.touch_bottom_anchor

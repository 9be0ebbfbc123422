"""The controllers' settings: WBC gains and QP, baselines' gains, the kind that picks one."""

import pytest

from steepwalk.control.config import CONTROLLER_KINDS, BaselineGains, ControlConfig, WbcConfig
from steepwalk.errors import ConfigError


def test_wbc_defaults_are_table_1():
    """mu 0.5, Kp_com (1000, 1000, 500), S (5, 5, 10, 10, 10, 10), alpha 0.01."""
    w = WbcConfig()
    assert w.mu == 0.5 and w.kp_com_n_m == (1000.0, 1000.0, 500.0)
    assert w.wrench_weights == (5, 5, 10, 10, 10, 10) and w.alpha == 0.01


def test_wbc_checks_name_controller_keys():
    """The WBC's checks name controller.<key>, f_min above f_max included."""
    with pytest.raises(ConfigError, match=r"controller.f_min_n = 100.0 is invalid: must not"):
        WbcConfig(f_min_n=100.0, f_max_n=50.0)
    with pytest.raises(ConfigError, match=r"controller.friction_facets = 2 is invalid"):
        WbcConfig(friction_facets=2)


def test_kind_and_baseline_gains_are_checked():
    """An unknown kind lists the four kinds; a negative baseline gain is refused."""
    assert ControlConfig().kind == "wbc" and "pd_gravity" in CONTROLLER_KINDS
    with pytest.raises(ConfigError, match=r"controller.kind = 'mpc' is invalid: must be one of"):
        ControlConfig(kind="mpc")
    with pytest.raises(ConfigError, match=r"controller.kp_joint_pd_nm_rad = -1.0 is invalid"):
        BaselineGains(kp_joint_pd_nm_rad=-1.0)


def test_f_max_reading_gives_the_nominal_bound():
    """10mg keeps f_max_n; 10m is ten times the model's mass in kg read as newtons."""
    assert WbcConfig().nominal_f_max_n(86.8) == 8500.0
    assert WbcConfig(f_max_reading="10m").nominal_f_max_n(86.8) == pytest.approx(868.0)
    with pytest.raises(ConfigError, match=r"controller.f_max_reading = '10g' is invalid: must be"):
        WbcConfig(f_max_reading="10g")

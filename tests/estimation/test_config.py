"""The estimator's settings: the contact threshold and the odometry's foot model."""

import pytest

from steepwalk.errors import ConfigError
from steepwalk.estimation.config import EstimatorConfig


def test_compliance_in_the_estimators_unit():
    """10 mm/kN is 1e-5 m/N (as 1e-6 * 10, bit for bit); the default: rigid feet, 30 N."""
    m_per_n = EstimatorConfig(foot_compliance_mm_per_kn=10.0).foot_compliance_m_per_n
    assert m_per_n == 1e-6 * 10.0 and m_per_n == pytest.approx(1e-5, rel=1e-15)
    e = EstimatorConfig()
    assert (e.contact_threshold_n, e.foot_compliance_mm_per_kn, e.foot_rolling) == (30.0, 0, False)


def test_bad_values_name_controller_keys():
    """A negative compliance is refused with its controller.<key>."""
    with pytest.raises(ConfigError, match=r"controller.foot_compliance_mm_per_kn = -1.0"):
        EstimatorConfig(foot_compliance_mm_per_kn=-1.0)


def test_terrain_model_default_is_given_and_bad_values_are_named():
    """terrain_model defaults to given; a bad mode or map resolution is refused with its key."""
    from steepwalk.estimation.config import TerrainBeliefConfig

    assert TerrainBeliefConfig().terrain_model == "given"
    with pytest.raises(ConfigError, match=r"controller.terrain_model = 'lidar'.*'touch'"):
        TerrainBeliefConfig(terrain_model="lidar")
    with pytest.raises(ConfigError, match=r"controller.map_resolution_m = 0.0"):
        TerrainBeliefConfig(map_resolution_m=0.0)
    with pytest.raises(ConfigError, match=r"controller.map_noise_m = -0.1"):
        TerrainBeliefConfig(map_noise_m=-0.1)

"""The [sim] and [nuisance] sections: defaults that hold a resting load, and their validation."""

import pytest

from steepwalk.errors import ConfigError
from steepwalk.sim.config import NuisanceConfig, SimConfig


def test_defaults_are_the_contact_settings_of_docs_contacts():
    """1 ms steps, elliptic cones, impratio 100, 10 no-slip iterations; no disturbance."""
    s = SimConfig()
    assert (s.timestep_s, s.cone, s.impratio, s.noslip_iterations) == (0.001, "elliptic", 100.0, 10)
    n = NuisanceConfig()
    assert n.torque_noise_nm == 0.0 and n.push_force_n == (0.0, 0.0, 0.0)


def test_bad_values_name_the_key():
    """A too-long step or a push that is not 3 numbers is refused with the section's key."""
    with pytest.raises(ConfigError, match=r"sim.timestep_s = 0.01 is invalid"):
        SimConfig(timestep_s=0.01)
    with pytest.raises(ConfigError, match=r"nuisance.push_force_n = \(1.0,\) is invalid"):
        NuisanceConfig(push_force_n=(1.0,))


def test_new_nuisances_are_off_by_default_and_validated():
    """Every new nuisance is 0 by default; a negative one is refused naming its key."""
    from steepwalk.sim.config import MODEL_ERROR_KEYS, SENSOR_NUISANCE_KEYS

    n = NuisanceConfig()
    assert not n.sensor_nuisances_on and not n.model_errors_on
    for key in SENSOR_NUISANCE_KEYS + MODEL_ERROR_KEYS:
        assert getattr(n, key) == 0.0
        with pytest.raises(ConfigError, match=rf"nuisance.{key} = -1.0 is invalid"):
            NuisanceConfig(**{key: -1.0})
    assert NuisanceConfig(delay_ms=2).delay_steps == 2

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

"""Gravity, defined once: the controller's model and the simulated world use the same value."""

import pinocchio as pin

from steepwalk.physics import GRAVITY_M_S2


def test_pinocchio_models_have_the_shared_gravity():
    """Pinocchio's default gravity (the controller's model) is (0, 0, -GRAVITY_M_S2)."""
    assert list(pin.Model().gravity.linear) == [0.0, 0.0, -GRAVITY_M_S2]

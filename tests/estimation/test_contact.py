"""Contact detection thresholds the normal component of the estimated force."""

import numpy as np
import pytest

from steepwalk.estimation.contact import ContactDetector, odometry_stance


def test_threshold_on_the_normal_component():
    """Only the component along the normal counts, against the threshold."""
    d = ContactDetector(30.0)
    n = np.tile([0.0, 0.0, 1.0], (4, 1))
    f = np.array([[100, 0, 20], [0, 0, 31], [0, 0, -50], [0, 0, 29.9]], dtype=float)
    np.testing.assert_array_equal(d.update(f, n), [False, True, False, False])
    np.testing.assert_allclose(d.normal_force_n, [20, 31, -50, 29.9])


def test_normal_force_is_the_projection_on_a_tilted_normal():
    """normal_force_n = f . n per foot, for arbitrary normals (NumPy's row-wise dot)."""
    rng = np.random.default_rng(2)
    f, n = rng.normal(size=(4, 3)) * 100, rng.normal(size=(4, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    d = ContactDetector(10.0)
    contact = d.update(f, n)
    expect = np.einsum("ij,ij->i", f, n)
    np.testing.assert_allclose(d.normal_force_n, expect, rtol=1e-14)
    np.testing.assert_array_equal(contact, expect > 10.0)


def test_stance_is_planned_and_in_contact():
    """A planned stance foot counts for odometry only while it feels the ground."""
    stance = np.zeros(4, dtype=bool)
    n = odometry_stance(
        np.array([True, True, True, False]), np.array([True, False, True, True]), stance
    )
    np.testing.assert_array_equal(stance, [True, False, True, False])
    assert n == 2


def test_stance_falls_back_to_the_plan_without_any_contact():
    """With no planned foot in contact the plan alone is the stance."""
    stance = np.zeros(4, dtype=bool)
    planned = np.array([True, False, True, True])
    n = odometry_stance(planned, np.array([False, True, False, False]), stance)
    np.testing.assert_array_equal(stance, planned)
    assert n == 3


def test_negative_threshold_is_rejected():
    """A negative threshold is an error naming the argument."""
    with pytest.raises(ValueError, match="threshold_n"):
        ContactDetector(-1.0)

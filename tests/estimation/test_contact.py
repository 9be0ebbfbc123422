"""Contact detection thresholds the normal component of the estimated force."""

import numpy as np
import pytest

from steepwalk.estimation.contact import ContactDetector


def test_threshold_on_the_normal_component():
    """Only the component along the normal counts, against the threshold."""
    d = ContactDetector(30.0)
    n = np.tile([0.0, 0.0, 1.0], (4, 1))
    f = np.array([[100, 0, 20], [0, 0, 31], [0, 0, -50], [0, 0, 29.9]], dtype=float)
    np.testing.assert_array_equal(d.update(f, n), [False, True, False, False])


def test_negative_threshold_is_rejected():
    """A negative threshold is an error naming the argument."""
    with pytest.raises(ValueError, match="threshold_n"):
        ContactDetector(-1.0)

"""The shared config checks: what passes, and the one message format of what does not."""

import math

import pytest

from steepwalk.errors import ConfigError
from steepwalk.validation import check_choice, check_positive_vector, check_range, fail


def _message(fn, *args, **kwargs) -> str:
    with pytest.raises(ConfigError) as info:
        fn(*args, **kwargs)
    return str(info.value)


def test_fail_names_key_value_and_what_is_valid():
    """fail raises ConfigError with ``key = value!r is invalid: valid`` and the three as data."""
    with pytest.raises(ConfigError) as info:
        fail("gait.sequence", ("XX",), "unknown leg")
    err = info.value
    assert str(err) == "gait.sequence = ('XX',) is invalid: unknown leg"
    assert (err.key, err.value, err.valid) == ("gait.sequence", ("XX",), "unknown leg")


def test_check_range_brackets_say_which_bounds_are_open():
    """Closed bounds print [, open ones (, missing ones -inf/inf; NaN and inf always fail."""
    check_range("a.b", 1.0, 0.0, 1.0)
    check_range("a.b", 5.0)
    assert _message(check_range, "a.b", 1.0, 0.0, 1.0, hi_open=True).endswith("in [0, 1)")
    assert _message(check_range, "a.b", 0.0, 0.0, None, lo_open=True).endswith("in (0, inf)")
    assert _message(check_range, "a.b", math.nan).endswith("must be a finite number in (-inf, inf)")
    assert _message(check_range, "a.b", math.inf, 0.0).endswith("in [0, inf)")


def test_check_choice_lists_the_choices():
    """A value outside the choices is refused with every choice quoted."""
    check_choice("sim.cone", "elliptic", ("elliptic", "pyramidal"))
    msg = _message(check_choice, "sim.cone", "round", ("elliptic", "pyramidal"))
    assert msg == "sim.cone = 'round' is invalid: must be one of 'elliptic', 'pyramidal'"


def test_check_positive_vector_counts_and_signs():
    """Wrong length, a negative entry, or a zero (unless allowed) is refused."""
    check_positive_vector("c.k", (1.0, 0.0), 2, allow_zero=True)
    assert _message(check_positive_vector, "c.k", (1.0,), 2).endswith("must have 2 entries")
    assert _message(check_positive_vector, "c.k", (1.0, 0.0), 2).endswith("finite and > 0")
    msg = _message(check_positive_vector, "c.k", (1.0, -1.0), 2, allow_zero=True)
    assert msg.endswith("finite and >= 0")

"""The run log: rows appended beyond the initial capacity, saved with units, read back."""

import numpy as np

from steepwalk.experiments.run_log import RunLog, load_log


def test_rows_grow_and_round_trip_with_units(tmp_path):
    """More rows than the capacity are kept; save/load returns the arrays and their units."""
    log = RunLog({"time_s": ((), "s"), "f": ((4, 3), "N")}, capacity=2)
    for k in range(5):
        log.append(time_s=0.01 * k, f=np.full((4, 3), float(k)))
    assert log.n == 5 and log["f"].shape == (5, 4, 3)
    log.save(tmp_path / "log.npz")
    arrays, units = load_log(tmp_path / "log.npz")
    np.testing.assert_allclose(arrays["time_s"], 0.01 * np.arange(5), rtol=1e-6)
    np.testing.assert_allclose(arrays["f"][4], 4.0)
    assert units == {"time_s": "s", "f": "N"}
    assert not (tmp_path / "log.tmp.npz").exists()


def test_derived_channels_are_filled_after_the_rows():
    """Rows leave a derived channel out; fill() writes all of its rows; undeclared ones fail."""
    import pytest

    log = RunLog({"x": ((), "m"), "x2": ((), "m^2")}, capacity=2, derived=("x2",))
    for k in range(3):
        log.append(x=float(k))
    log.fill("x2", log["x"] ** 2)
    np.testing.assert_array_equal(log["x2"], [0.0, 1.0, 4.0])
    with pytest.raises(ValueError, match="not declared"):
        RunLog({"x": ((), "m")}, derived=("y",))

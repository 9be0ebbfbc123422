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

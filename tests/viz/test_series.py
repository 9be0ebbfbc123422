"""The plots' series carried by the recordings."""

import numpy as np

from steepwalk.viz.scene import read_run
from steepwalk.viz.series import plot_series


def test_series_are_the_logged_channels_in_their_units(short_run):
    """Forces, CoM and slip are the log's arrays; orientation in degrees, slip in mm."""
    _, log = read_run(short_run)
    s = plot_series(log)
    assert len(s) == 9 + 6 + 24 + 8 + 4 + 12 + 2
    np.testing.assert_array_equal(s["force_n/LF/z/measured"], log["f_meas_in_world"][:, 0, 2])
    np.testing.assert_array_equal(s["force_n/RH/x/qp"], log["f_des_in_world"][:, 3, 0])
    np.testing.assert_array_equal(s["com_m/y/desired"], log["com_des_in_world"][:, 1])
    np.testing.assert_allclose(
        s["orientation_deg/pitch/true"], np.degrees(log["rpy_true_rad"][:, 1])
    )
    np.testing.assert_allclose(s["slip_mm/LH"], 1e3 * log["slip_m"][:, 1])
    np.testing.assert_array_equal(s["torque_nm/RF_KFE"], log["tau_cmd_nm"][:, 8])
    assert all(v.shape == log["time_s"].shape for v in s.values())

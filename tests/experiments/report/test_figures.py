"""The report's PNGs: drawn for the data found, stale ones removed."""

from steepwalk.experiments.report.figures import write_figures
from tests.experiments.report.synthetic import full_data


def test_figures_are_written_for_the_sweeps(tmp_path):
    """Sweep data give their PNGs; absent data give none (and stale ones are removed)."""
    (tmp_path / "controller_mu.png").write_bytes(b"stale")
    d = full_data()
    d.sweeps.pop("mu_sweep")
    names = write_figures(d, {}, tmp_path)
    assert set(names) == {"torque_limits_theta", "slope_error", "normal_error"}
    assert (tmp_path / "torque_limits_theta.png").stat().st_size > 1000
    assert not (tmp_path / "controller_mu.png").exists()

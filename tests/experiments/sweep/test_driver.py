"""run_sweep: validation before any run, the records of one invocation."""

import pytest

from steepwalk.experiments import sweep as sw
from steepwalk.experiments.config import ConfigError


def test_every_override_set_is_validated_before_any_run(tmp_path, fake_run):
    """A bad value or key in any run fails before the first run and before the directory."""
    calls = []

    def counting_run(*args, **kwargs):
        calls.append(1)
        return fake_run(*args, **kwargs)

    for grid, message in [
        (["terrain.theta_deg=30,40,90"], r"terrain.theta_deg = 90.0 is invalid"),
        (["terrain.thet=30,40"], "unknown key terrain.thet"),
    ]:
        spec = sw.make_spec("stand50", grid=grid)
        with pytest.raises(ConfigError, match=message):
            sw.run_sweep(spec, tmp_path / "s", workers=0, run_fn=counting_run, progress=False)
    assert not calls and not (tmp_path / "s").exists()


@pytest.mark.parametrize(
    "kwargs, message",
    [({"workers": -1}, "--workers -1 is invalid"), ({"run_timeout_s": 0.0}, "--run-timeout")],
)
def test_bad_execution_settings_fail_before_the_directory(tmp_path, fake_run, kwargs, message):
    """Negative workers or a wall-time limit that is not > 0 are refused with the flag's name."""
    spec = sw.make_spec("stand50", grid=["terrain.theta_deg=30,40"])
    with pytest.raises(ConfigError, match=message):
        sw.run_sweep(spec, tmp_path / "s", run_fn=fake_run, progress=False, **kwargs)
    assert not (tmp_path / "s").exists()


def test_the_result_counts_runs_skipped_and_failed(tmp_path, fake_run):
    """SweepResult: the spec's runs, those skipped as done, those run now and failed."""
    spec = sw.make_spec("stand50", grid=["terrain.theta_deg=30,40"], seeds=2)
    res = sw.run_sweep(spec, tmp_path, workers=0, run_fn=fake_run, progress=False)
    assert (res.n_runs, res.skipped, len(res.records), res.failed) == (4, 0, 4, 0)
    assert res.out_dir == tmp_path and res.wall_time_s > 0
    res = sw.run_sweep(spec, tmp_path, workers=0, run_fn=fake_run, progress=False)
    assert (res.n_runs, res.skipped, len(res.records)) == (4, 4, 0)

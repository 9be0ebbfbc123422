"""One short run shared by the viz tests: 2 s of stand50 (all four feet in stance)."""

import pytest

from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.runner import run_scenario


@pytest.fixture(scope="session")
def short_run(tmp_path_factory):
    """A run directory of stand50 standing for 2 s (200 log rows), without plots."""
    out = tmp_path_factory.mktemp("viz-stand50")
    run_scenario(load_scenario("stand50"), out_dir=out, duration_s=2.0, progress=False, plots=False)
    return out

"""identify-com in closed loop, CI-sized: the wrong model CoM is found and corrected."""

import json

import numpy as np
import pytest

from steepwalk.cli import main
from steepwalk.experiments.config import load_scenario
from steepwalk.identification.com import com_overrides_from_file

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def com_run(tmp_path_factory):
    """stand50 with the paper's 2.7 cm CAD error, three quick poses (about 6 s simulated)."""
    out = tmp_path_factory.mktemp("identify-com")
    rc = main(
        [
            "identify-com",
            "stand50",
            "--quick",
            "--set",
            "controller.com_offset_x_m=0.02",
            "--set",
            "controller.com_offset_y_m=0.018",
            "--out",
            str(out),
        ]
    )
    assert rc == 0
    return json.loads((out / "com.json").read_text()), out


def test_identified_com_is_within_1cm_of_the_truth(com_run):
    """x and y within 1 cm of the URDF's CoM, while the controller's model is 2.7 cm off."""
    r, _ = com_run
    err = np.subtract(r["com_in_base_m"], r["true_com_in_base_m"])
    assert np.abs(err[:2]).max() < 0.01
    assert r["model_error_xy_m"] > 0.02
    assert r["outcome"] is None and r["n_poses"] == 3


def test_level_trunk_leaves_z_unidentified(com_run):
    """The trunk stays level: the 3D problem is ill-conditioned and z is not identified."""
    r, _ = com_run
    assert not r["z_observable"] and r["condition_number_3d"] > r["max_condition"]


def test_com_file_gives_overrides_that_remove_the_error(com_run):
    """The overrides from com.json make the controller's CoM offset about zero (< 5 mm)."""
    _, out = com_run
    overrides = com_overrides_from_file(out / "com.json")
    s = load_scenario("stand50", overrides)
    assert abs(s.controller.com_offset_x_m) < 0.005
    assert abs(s.controller.com_offset_y_m) < 0.005
    assert (out / "com_rls.png").stat().st_size > 0

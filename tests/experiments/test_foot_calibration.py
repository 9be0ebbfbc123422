"""identify-foot: the foot-compliance fit from a run directory's log and recorded terrain."""

import json

import numpy as np
import pytest

from steepwalk.cli import main
from steepwalk.experiments.foot_calibration import foot_compliance_from_run
from steepwalk.robot.legs import FOOT_RADIUS_M
from steepwalk.terrain import TerrainGeometry


def _fake_run(tmp_path, compliance_m_per_n=1e-5, offset_m=1e-4):
    """A run directory on the 50 deg groove whose stance feet sink ``offset + c f_n``."""
    terrain = TerrainGeometry.from_degrees("groove", 50.0)
    rng = np.random.default_rng(1)
    T = 500
    f_n = rng.uniform(0, 400, (T, 4))
    stance = rng.random((T, 4)) < 0.8
    centres = np.empty((T, 4, 3))
    for leg, y in enumerate((0.3, 0.3, -0.3, -0.3)):
        n = terrain.normal_at(np.array([0.0, y, 0.0]))
        z = terrain.height_at(0.0, y)
        surface = np.column_stack([rng.uniform(0, 2, T), np.full(T, y), np.full(T, z)])
        depth = offset_m + compliance_m_per_n * f_n[:, leg]
        centres[:, leg] = surface + (FOOT_RADIUS_M - depth)[:, None] * n
    # Swing feet are in the air: far from the line.
    centres[~stance] += [0.0, 0.0, 0.1]
    np.savez(
        tmp_path / "log.npz",
        units=np.array(json.dumps({})),
        p_feet_true_in_world=centres.astype(np.float32),
        fn_meas_n=np.where(stance, f_n, 0.0).astype(np.float32),
        stance_planned=stance.astype(np.float32),
    )
    config = {"terrain": {"kind": "groove", "theta_deg": 50.0, "mu": 1.0, "length_m": 4.0}}
    (tmp_path / "summary.json").write_text(json.dumps({"config": config}))
    return tmp_path


def test_fit_from_a_run_directory_uses_the_recorded_terrain(tmp_path):
    """Penetrations measured against the groove's walls (not z): 10 mm/kN, 0.1 mm recovered."""
    fit = foot_compliance_from_run(_fake_run(tmp_path))
    assert fit.compliance_mm_per_kn == pytest.approx(10.0, rel=1e-3)
    assert fit.offset_mm == pytest.approx(0.1, abs=1e-3)
    assert fit.force_range_n[0] > 30.0


def test_cli_prints_the_setting_and_names_a_missing_run(tmp_path, capsys):
    """`identify-foot` prints the --set to use and writes the JSON; a missing run exits 2."""
    out = tmp_path / "fit.json"
    assert main(["identify-foot", str(_fake_run(tmp_path)), "--out", str(out)]) == 0
    assert "controller.foot_compliance_mm_per_kn=10.00" in capsys.readouterr().out
    assert json.loads(out.read_text())["compliance_mm_per_kn"] == pytest.approx(10.0, rel=1e-3)
    assert main(["identify-foot", str(tmp_path / "nowhere")]) == 2
    assert "log.npz not found" in capsys.readouterr().err

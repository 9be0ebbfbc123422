"""The loop benchmark: its arithmetic, its contract line, and mj_step timed on a copy."""

import re

import mujoco
import numpy as np
import pytest

from steepwalk.experiments.loop_bench import (
    LoopBench,
    contract_line,
    format_loop_bench,
    rate_label,
    time_mj_step,
)
from steepwalk.experiments.runner import LOOP_PHASES


def _bench(rate_hz: float = 1000.0) -> LoopBench:
    phase_us = np.tile(np.arange(1.0, len(LOOP_PHASES) + 1), (1000, 1))  # 28 us per period
    return LoopBench(
        scenario="groove50",
        rate_hz=rate_hz,
        outcome="timeout",
        phase_us=phase_us,
        loop_wall_s=0.04,  # 40 us per period over 1000 periods
        control_period_s=0.001,
        substeps=1,
        mj_step_us=np.array([9.0, 10.0, 11.0, 50.0]),
        n_contacts=4,
    )


@pytest.mark.parametrize(
    ("rate", "label"), [(1000.0, "1 kHz"), (133.0, "133 Hz"), (500.0, "500 Hz")]
)
def test_rate_label(rate, label):
    """1000 Hz reads 1 kHz; every other rate its number of Hz."""
    assert rate_label(rate) == label


def test_ratios_use_the_mean_loop_period_and_the_median_step():
    """RTF = simulated / wall time; the physics ratio = wall per period / median mj_step."""
    b = _bench()
    assert b.n_periods == 1000 and b.sim_time_s == pytest.approx(1.0)
    assert b.loop_us_per_period == pytest.approx(40.0)
    assert b.realtime_factor == pytest.approx(25.0)
    assert b.physics_us_per_period == pytest.approx(10.5)
    assert b.physics_ratio == pytest.approx(40.0 / 10.5)


def test_the_table_ends_with_the_contract_line():
    """Every phase has a row; the last line is `loop: RTF <x> at <rate>, <y> x physics`."""
    for rate, label in ((1000.0, "1 kHz"), (133.0, "133 Hz")):
        text = format_loop_bench(_bench(rate))
        lines = text.splitlines()
        assert (
            lines[-1] == contract_line(_bench(rate)) == f"loop: RTF 25.00 at {label}, 3.8 x physics"
        )
        assert re.fullmatch(r"loop: RTF \d+\.\d\d at (1 kHz|\d+ Hz), \d+\.\d x physics", lines[-1])
        for name in LOOP_PHASES:
            assert any(line.strip().startswith(name) for line in lines), name


def test_mj_step_is_timed_on_a_copy():
    """time_mj_step steps a copy: the given data keeps its time and state; samples are > 0."""
    m = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><freejoint/><geom size='0.1'/></body></worldbody></mujoco>"
    )
    d = mujoco.MjData(m)
    d.qpos[2] = 1.0
    us = time_mj_step(m, d, 250)
    assert us.shape == (250,) and (us > 0).all()
    assert d.time == 0.0 and d.qpos[2] == 1.0 and d.qvel[2] == 0.0


def test_the_block_column_counts_decimated_work_and_ignores_bursts():
    """A phase costing 10 us every 10th period reads 1 us per period; one burst does not count."""
    phase_us = np.zeros((1200, len(LOOP_PHASES)))
    phase_us[::10, 6] = 10.0  # a log row every 10 periods
    phase_us[5, 0] = 1e6  # another process's burst in one block
    b = LoopBench("groove50", 1000.0, "timeout", phase_us, 1.0, 0.001, 1, np.ones(3), 4)
    block = b.block_us()
    assert block[6] == pytest.approx(1.0) and block[0] == 0.0
    assert np.median(phase_us[:, 6]) == 0.0

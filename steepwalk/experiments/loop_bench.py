"""``steepwalk bench --loop``: where the wall time of a closed-loop run goes, per simulated ms.

The run is the real one: :func:`~steepwalk.experiments.runner.run_timed` runs the runner's loop
(the benchmark's variant of it, which reads ``time.perf_counter_ns`` between the phases of
:data:`~steepwalk.experiments.runner.LOOP_PHASES`; ``steepwalk run`` has no timers) for
``duration_s`` of the scenario (60 s of ``groove50`` by default: 3 s of standing, then walking).
Each phase gets the median and the mean of its wall time per control period (1 simulated ms):
with the controller at 133 Hz the median period holds the torques and the mean carries the
solves; the log row (every 10 ms) is in the mean only. On a shared machine other processes'
bursts inflate means, so a third column, ``block``, is the median over blocks of
:data:`BLOCK_PERIODS` periods of each block's mean: decimated work counted at its rate, bursts
left out.

The physics alone is then timed in the same process on the same model: a copy of the
simulator's data in the state the run ended in (walking: its contacts, the no-slip solver, the
last torques held in ``ctrl``), ``mujoco.mj_step`` called ``mj_steps`` times, restarting from
that state every :data:`MJ_STEP_BLOCK` steps so that the held torques do not walk the robot
out of it. The ratio is the loop's wall time per period (the mean: it is the real-time factor's)
over the physics' (the median ``mj_step`` times the steps per period).

The last line of :func:`format_loop_bench` is a contract (other tools parse it)::

    loop: RTF <x> at <rate>, <y> x physics

with ``<rate>`` ``1 kHz`` at 1000 Hz and ``<n> Hz`` otherwise (``133 Hz``).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import mujoco
import numpy as np

from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.runner import LOOP_PHASES, run_timed

MJ_STEP_BLOCK = 100
"""Steps of ``mj_step`` timed from the saved state before it is restored."""

BLOCK_PERIODS = 120
"""Periods per block of the ``block`` column (120 ms: whole log periods of 10 ms and whole
controller periods at 1 kHz down to 8.3 Hz for every decimation dividing 120, e.g. 8 at 133 Hz)."""


@dataclass(frozen=True)
class LoopBench:
    """The measurements of one ``steepwalk bench --loop``.

    Attributes:
        scenario: the scenario's name.
        rate_hz: the whole-body controller's rate, Hz (``controller.rate_hz``).
        outcome: the run's outcome (``timeout`` when the time limit ended it).
        phase_us: (periods, len(LOOP_PHASES)) wall time of each phase in each period, us.
        loop_wall_s: wall time of the whole loop, s (timers and loop overhead included).
        control_period_s: simulated time of one period, s.
        substeps: ``mj_step`` calls per period.
        mj_step_us: wall time of each timed ``mj_step`` on the copy, us.
        n_contacts: contacts in the copied state.
    """

    scenario: str
    rate_hz: float
    outcome: str
    phase_us: np.ndarray
    loop_wall_s: float
    control_period_s: float
    substeps: int
    mj_step_us: np.ndarray
    n_contacts: int

    @property
    def n_periods(self) -> int:
        """Control periods run."""
        return int(self.phase_us.shape[0])

    @property
    def sim_time_s(self) -> float:
        """Simulated time run, s."""
        return self.n_periods * self.control_period_s

    @property
    def loop_us_per_period(self) -> float:
        """The loop's wall time per control period, us (the mean)."""
        return 1e6 * self.loop_wall_s / max(self.n_periods, 1)

    @property
    def realtime_factor(self) -> float:
        """Simulated time over the loop's wall time."""
        return self.sim_time_s / max(self.loop_wall_s, 1e-12)

    def block_us(self) -> np.ndarray:
        """Each phase's median over blocks of :data:`BLOCK_PERIODS` periods of the block mean, us.

        With fewer periods than a block, the mean of all.
        """
        n_blocks = self.n_periods // BLOCK_PERIODS
        if n_blocks == 0:
            return self.phase_us.mean(axis=0)
        blocks = self.phase_us[: n_blocks * BLOCK_PERIODS].reshape(n_blocks, BLOCK_PERIODS, -1)
        return np.median(blocks.mean(axis=1), axis=0)

    @property
    def physics_us_per_period(self) -> float:
        """``mj_step`` alone per control period, us (median step times the substeps)."""
        return self.substeps * float(np.median(self.mj_step_us))

    @property
    def physics_ratio(self) -> float:
        """The loop's wall time per period over the physics' alone."""
        return self.loop_us_per_period / self.physics_us_per_period


def rate_label(rate_hz: float) -> str:
    """``1 kHz`` for 1000 Hz, else ``<n> Hz`` (``133 Hz``)."""
    return "1 kHz" if rate_hz == 1000.0 else f"{rate_hz:g} Hz"


def time_mj_step(model: mujoco.MjModel, data: mujoco.MjData, n_steps: int) -> np.ndarray:
    """Wall time of ``n_steps`` calls of ``mj_step`` from a copy of ``data``, us each.

    ``data`` itself is not touched; the copy restarts from it every :data:`MJ_STEP_BLOCK`
    steps (the restore is not timed).
    """
    saved = mujoco.MjData(model)
    mujoco.mj_copyData(saved, model, data)
    work = mujoco.MjData(model)
    samples = np.empty(n_steps)
    clock = time.perf_counter_ns
    step = mujoco.mj_step
    for k in range(n_steps):
        if k % MJ_STEP_BLOCK == 0:
            mujoco.mj_copyData(work, model, saved)
        t0 = clock()
        step(model, work)
        samples[k] = clock() - t0
    return samples * 1e-3


def run_loop_bench(
    duration_s: float = 60.0,
    overrides: list[str] | tuple[str, ...] = (),
    scenario: str = "groove50",
    mj_steps: int = 3000,
) -> LoopBench:
    """Run the timed loop, then ``mj_step`` alone on its final state.

    Args:
        duration_s: simulated time of the run, s.
        overrides: ``--set`` overrides (``section.key=value``).
        scenario: the scenario (a name from ``steepwalk list`` or a TOML path).
        mj_steps: ``mj_step`` calls timed on the copy.

    Raises:
        ConfigError: a bad scenario or override.
        RuntimeError: the run crashed (its traceback in the message).
    """
    sc = load_scenario(scenario, list(overrides))
    run, phase_ns = run_timed(sc, duration_s)
    if run.outcome == "error":
        raise RuntimeError(f"the benchmark's run crashed:\n{run.error_text}")
    backend = run.stack.backend
    mj_us = time_mj_step(backend.model, backend.data, mj_steps)
    n_contacts = int(backend.data.ncon)
    backend.close()
    return LoopBench(
        scenario=sc.name,
        rate_hz=float(sc.controller.rate_hz),
        outcome=str(run.outcome),
        phase_us=phase_ns * 1e-3,
        loop_wall_s=run.loop_wall_s,
        control_period_s=backend.control_period_s,
        substeps=int(backend.n_substeps),
        mj_step_us=mj_us,
        n_contacts=n_contacts,
    )


def contract_line(b: LoopBench) -> str:
    """``loop: RTF <x> at <rate>, <y> x physics`` (a contract)."""
    rate = rate_label(b.rate_hz)
    return f"loop: RTF {b.realtime_factor:.2f} at {rate}, {b.physics_ratio:.1f} x physics"


def format_loop_bench(b: LoopBench) -> str:
    """The breakdown table, the physics alone and, last, the contract line."""
    med = np.median(b.phase_us, axis=0)
    mean = b.phase_us.mean(axis=0)
    block = b.block_us()
    loop = b.loop_us_per_period
    lines = [
        f"Closed loop, {b.scenario}, controller at {rate_label(b.rate_hz)}: "
        f"{b.sim_time_s:.1f} s simulated ({b.n_periods} periods, outcome {b.outcome}), "
        f"us of wall time per simulated ms",
        f"  {'phase':42s} {'median':>9s} {'mean':>9s} {'block':>9s} {'share':>7s}",
    ]
    labels = {
        "physics": "physics (backend.step)",
        "observation": "observation (backend.observe)",
        "estimation": "estimation",
        "planning": "planning",
        "control": "control",
        "metrics": "metrics (ground truth + metrics.update)",
        "logging": "logging",
    }
    for k, name in enumerate(LOOP_PHASES):
        lines.append(
            f"  {labels[name]:42s} {med[k]:9.1f} {mean[k]:9.1f} {block[k]:9.1f} "
            f"{100 * mean[k] / loop:6.1f}%"
        )
    total = b.phase_us.sum(axis=1)
    phases = float(total.mean())
    lines += [
        f"  {'sum of the phases':42s} {np.median(total):9.1f} {phases:9.1f} "
        f"{float(block.sum()):9.1f} {100 * phases / loop:6.1f}%",
        f"  {'rest (loop, progress, timers)':42s} {'':9s} {loop - phases:9.1f} {'':9s} "
        f"{100 * (loop - phases) / loop:6.1f}%",
        f"  {'loop (wall time per period)':42s} {'':9s} {loop:9.1f} {'':9s} {100.0:6.1f}%",
        "",
        f"mj_step alone, same model and state ({b.n_contacts} contacts, last torques held), "
        f"{len(b.mj_step_us)} steps: median {np.median(b.mj_step_us):.1f} us, "
        f"mean {b.mj_step_us.mean():.1f} us; x {b.substeps} per period = "
        f"{b.physics_us_per_period:.1f} us",
        f"real-time factor {b.realtime_factor:.2f}; physics alone "
        f"{1e3 / b.physics_us_per_period:.1f} x real time; loop / physics {b.physics_ratio:.1f}",
        contract_line(b),
    ]
    return "\n".join(lines)


__all__ = [
    "BLOCK_PERIODS",
    "MJ_STEP_BLOCK",
    "LoopBench",
    "contract_line",
    "format_loop_bench",
    "rate_label",
    "run_loop_bench",
    "time_mj_step",
]

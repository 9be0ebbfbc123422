"""Timing of the GRF QP beside the paper's 6.34 ms and 9.82 ms.

The paper's QP (12 variables, 20 inequalities) took 6.34 ms with OOQP on a 1 GHz PC104, and
9.82 ms with 12 more rows for joint-torque limits (:mod:`steepwalk.experiments.paper`).

Every row times one call over ``repeats`` repetitions after a warm-up, with
``time.perf_counter_ns``, on the 50 deg groove stance of the 86.8 kg example-robot-data HyQ
(feet at x = +-0.37, y = +-0.33, 0.6 m below the CoM; mu = 0.5, f_min = 10 N, f_max = 8500 N)
with a slowly varying desired wrench, as in a control loop. Rows are dicts
``{name, median_us, p99_us, n}``; :func:`format_table` prints them beside the paper's numbers.

The whole-controller-cycle row and the ``steepwalk bench`` command live elsewhere and call
:func:`qp_bench_rows`.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from steepwalk.control.grf_qp import GrfQp, solve_grf
from steepwalk.control.qp_solvers import DaqpSolver
from steepwalk.experiments.paper import (
    PAPER_BUDGET_MS,
    PAPER_CONTROL_RATE_HZ,
    PAPER_QP_COMPUTER,
    PAPER_QP_MS,
    PAPER_QP_TORQUE_ROWS_MS,
)
from steepwalk.physics import GRAVITY_M_S2
from steepwalk.robot.description import hyq_description

_S50, _C50 = np.sin(np.radians(50.0)), np.cos(np.radians(50.0))
GROOVE_P = np.array([[0.37, 0.33, -0.6], [-0.37, 0.33, -0.6], [0.37, -0.33, -0.6],
                     [-0.37, -0.33, -0.6]])  # fmt: skip
GROOVE_N = np.array([[0, -_S50, _C50], [0, -_S50, _C50], [0, _S50, _C50], [0, _S50, _C50]])
# HyQ-like leg Jacobians at a standing pose (foot ~0.6 m below the hip), for the torque rows.
_J_LEG = np.array([[0.0, -0.6, -0.3], [0.6, 0.0, 0.0], [0.0, 0.15, 0.1]])
GROOVE_J = np.stack([_J_LEG, _J_LEG, _J_LEG, _J_LEG])
TAU_MAX_NM = 150.0


def _wrenches(k: int) -> np.ndarray:
    """(k, 6) slowly varying desired wrenches around the gravity wrench (a control loop)."""
    t = np.arange(k) * 1e-3
    b = np.zeros((k, 6))
    b[:, 0] = 40.0 * np.sin(2 * np.pi * 0.25 * t)
    b[:, 1] = 30.0 * np.cos(2 * np.pi * 0.2 * t)
    b[:, 2] = hyq_description().mass_kg * GRAVITY_M_S2 + 20.0 * np.sin(2 * np.pi * 0.5 * t)
    b[:, 3] = 5.0 * np.sin(2 * np.pi * 0.3 * t)
    b[:, 4] = 5.0 * np.cos(2 * np.pi * 0.3 * t)
    return b


def _com_drift(k: int) -> np.ndarray:
    """(k, 3) CoM positions, m, swaying by a few cm at walking frequencies (1 ms apart)."""
    t = np.arange(k) * 1e-3
    return np.column_stack([0.03 * np.sin(2 * np.pi * 0.5 * t), 0.02 * np.sin(2 * np.pi * 0.7 * t),
                            0.01 * np.cos(2 * np.pi * 1.0 * t)])  # fmt: skip


def time_call(fn: Callable[[int], object], repeats: int, warmup: int = 200) -> dict[str, float]:
    """Median and 99th percentile of ``fn(k)``, microseconds, over ``repeats`` calls."""
    for k in range(warmup):
        fn(k)
    samples = np.empty(repeats)
    clock = time.perf_counter_ns
    for k in range(repeats):
        t0 = clock()
        fn(k)
        samples[k] = clock() - t0
    samples *= 1e-3
    return {"median_us": float(np.median(samples)), "p99_us": float(np.percentile(samples, 99)),
            "n": repeats}  # fmt: skip


def qp_bench_rows(repeats: int = 2000) -> list[dict]:
    """Time the GRF QP: stateless solve_grf (DAQP, quadprog; +- torque rows), controller step.

    Args:
        repeats: timed repetitions per row (after a warm-up of min(200, repeats) calls).

    Returns:
        Rows ``{name, median_us, p99_us, n}``.
    """
    warm = min(200, repeats)
    b = _wrenches(repeats + warm)
    p, n = GROOVE_P, GROOVE_N
    rows = []
    for solver in ("daqp", "quadprog"):
        for torque in (False, True):
            kw = {"J_legs": GROOVE_J, "tau_max": TAU_MAX_NM} if torque else {}

            def call(k, solver=solver, kw=kw):
                return solve_grf(p, n, b[k], 0.5, 10.0, 8500.0, solver=solver, **kw)

            name = f"solve_grf {solver}" + (" + 12 torque rows" if torque else "")
            rows.append({"name": name, **time_call(call, repeats, warm)})
    for mode in ("model", "sense", "dual", "primal", "none"):
        for torque in (False, True):
            qp = GrfQp(solver=DaqpSolver(warm_start_mode=mode))
            kw = {"J_legs": GROOVE_J, "tau_max": TAU_MAX_NM} if torque else {}

            def step(k, qp=qp, kw=kw):
                return qp.solve(p, n, b[k], 0.5, 10.0, 8500.0, **kw)

            suffix = " + 12 torque rows" if torque else ""
            name = f"GrfQp step daqp warm={mode}" + suffix
            rows.append({"name": name, **time_call(step, repeats, warm)})
    # The rows above keep the feet still, so H is built and factorised once; in a gait the CoM
    # moves every cycle and H must be rebuilt and refactorised every cycle, which these show.
    p_moving = GROOVE_P[None] - _com_drift(repeats + warm)[:, None]
    for torque in (False, True):
        qp = GrfQp(solver=DaqpSolver(warm_start_mode="model"))
        kw = {"J_legs": GROOVE_J, "tau_max": TAU_MAX_NM} if torque else {}

        def step_moving(k, qp=qp, kw=kw):
            return qp.solve(p_moving[k], n, b[k], 0.5, 10.0, 8500.0, **kw)

        name = "GrfQp step daqp moving CoM" + (" + 12 torque rows" if torque else "")
        rows.append({"name": name, **time_call(step_moving, repeats, warm)})
    return rows


def format_table(rows: list[dict]) -> str:
    """The rows as a text table beside the paper's 6.34 ms and 9.82 ms (ratio = paper / ours)."""
    lines = [
        f"{'benchmark':48s} {'median us':>10s} {'p99 us':>10s} {'n':>6s} {'paper ms':>9s} "
        f"{'x faster':>9s}",
        "-" * 97,
    ]
    for r in rows:
        paper = PAPER_QP_TORQUE_ROWS_MS if "torque" in r["name"] else PAPER_QP_MS
        ratio = paper * 1e3 / r["median_us"] if r["median_us"] > 0 else float("inf")
        lines.append(
            f"{r['name']:48s} {r['median_us']:10.1f} {r['p99_us']:10.1f} {r['n']:6d} "
            f"{paper:9.2f} {ratio:9.0f}"
        )
    lines.append(
        f"paper: {PAPER_QP_COMPUTER}, 12 variables, 20 inequalities ({PAPER_QP_MS} ms) and "
        f"with 12 torque-limit rows ({PAPER_QP_TORQUE_ROWS_MS} ms)"
    )
    return "\n".join(lines)


class _PlannerBench:
    """The static-walk planner on the 50 deg groove, with what its timing needs.

    Builds the HyQ model, the analytic leg kinematics, the controller's CoM-in-base callable
    (Pinocchio ``centerOfMass``, as the walk task builds it) and the nominal stance of
    :class:`GaitConfig`; :meth:`planner` makes a fresh planner at that stance.
    """

    window = 50
    """Cycles of a timing window (kept inside the phase)."""
    dt_s = 1e-3
    """Control period, s."""
    lower_m = 0.01
    """The searching foot's true wall is this much below the believed one, m."""

    def __init__(self) -> None:
        """Build the model, the kinematics and the stance (see the class docstring)."""
        import pinocchio as pin

        from steepwalk.planning.config import GaitConfig
        from steepwalk.robot.leg_kinematics import LegKinematics, nominal_stance
        from steepwalk.robot.model import HyqModel
        from steepwalk.terrain import TerrainGeometry

        self.hyq = HyqModel()
        self.kin = LegKinematics(self.hyq.model)
        self._center_of_mass = pin.centerOfMass
        self._q_full = self.hyq.neutral()
        self._data = self.hyq.model.createData()
        self.gait = GaitConfig()
        self.terrain = TerrainGeometry.from_degrees("groove", 50.0)
        self.stance = nominal_stance(
            self.kin,
            self.terrain,
            foot_x_offset_m=self.gait.foot_x_offset_m,
            stance_width_m=self.gait.stance_width_m,
            trunk_pitch_rad=np.deg2rad(self.gait.trunk_pitch_deg),
            height_m=self.gait.height_m,
            foot_penetration_m=0.002,
            com_in_base=self.com_in_base,
        )

    def com_in_base(self, q_joints: np.ndarray) -> np.ndarray:
        """The CoM in the base frame at joint angles ``q_joints`` (rad), m."""
        self._q_full[7:] = q_joints
        return self._center_of_mass(self.hyq.model, self._data, self._q_full, False).copy()

    def planner(self):
        """A fresh planner, reset at the nominal stance at t = 0."""
        from steepwalk.planning.static_walk import StaticWalkPlanner

        pl = StaticWalkPlanner(
            self.gait,
            self.terrain,
            self.kin,
            com_in_base=self.com_in_base,
            f_max_nominal_n=10 * self.hyq.mass_kg * GRAVITY_M_S2,
            penetration_m=0.002,
        )
        st = self.stance
        pl.reset(0.0, st.p_base_in_world, st.R_base_to_world, st.com_in_world, st.p_feet_in_world)
        return pl

    @staticmethod
    def feed(pl, t: float, contact: np.ndarray):
        """One planner update at ``t`` (s), fed with its own references as the estimate."""
        r = pl.ref
        return pl.update(
            t, r.p_base_in_world, r.R_base_to_world_des, r.com_in_world,
            r.p_feet_des_in_world, contact,
        )  # fmt: skip

    def time_phase(self, pl, t0: float, repeats: int, warm: int) -> dict[str, float]:
        """Time ``update`` at 1 ms steps from ``t0`` (s) over a window inside the phase."""
        no_contact = np.zeros(4, dtype=bool)
        window, dt = self.window, self.dt_s
        return time_call(lambda k: self.feed(pl, t0 + (k % window) * dt, no_contact), repeats, warm)

    def into_phase(self, phase) -> tuple[object, float]:
        """A planner run open loop into the middle of ``phase`` of the first step (RH).

        Returns:
            The planner and the time reached, s (the search phase: its start, with the true
            wall :attr:`lower_m` below the believed one so that no contact is reported).
        """
        from steepwalk.planning.gait import State
        from steepwalk.robot.legs import LEG_INDEX

        durations = {
            State.MOVE_COM: self.gait.t_move_com_s,
            State.UNLOAD: self.gait.t_load_s,
            State.SWING: self.gait.t_swing_s,
            State.LOAD: self.gait.t_load_s,
        }
        pl = self.planner()
        pl.start(0.0)
        i = LEG_INDEX[pl.machine.swing_leg]
        k = 0
        while True:
            t = k * self.dt_s
            s = pl.machine.state
            tau = t - pl.machine.phase_start_s
            if s is phase and (phase is State.SEARCH or tau >= 0.5 * durations[phase]):
                return pl, t
            contact = np.zeros(4, dtype=bool)
            p = pl.ref.p_feet_des_in_world[i]
            threshold = pl.foot_radius_m - pl.penetration_m + 1e-4
            contact[i] = self.terrain.signed_distance(p) + self.lower_m <= threshold
            self.feed(pl, t, contact)
            k += 1


def planner_bench_rows(repeats: int = 1000) -> list[dict]:
    """Time ``StaticWalkPlanner.update`` in each phase and the analytic leg kinematics.

    The planner walks the 50 deg groove from the nominal stance of :class:`GaitConfig` with the
    controller's CoM-in-base callable (Pinocchio ``centerOfMass``, as the walk task builds it).
    For each phase (stand, move-CoM, unload, swing, search, load) the planner is run open loop
    (1 ms cycles) into the middle of the phase, then ``update`` is timed at 1 ms steps over a
    window that stays inside the phase, fed with its own references as the estimate. The
    search phase uses a true wall 1 cm below the believed one (no contact is reported).

    Args:
        repeats: timed calls per row (after a warm-up of min(200, repeats) calls).

    Returns:
        Rows ``{name, median_us, p99_us, n}``.
    """
    from steepwalk.planning.gait import State

    bench = _PlannerBench()
    warm = min(200, repeats)
    rows = []
    pl = bench.planner()
    rows.append({"name": "planner update: stand", **bench.time_phase(pl, 0.0, repeats, warm)})
    # One walk per phase of the first step (RH): run into the phase's middle, then time.
    for phase in (State.MOVE_COM, State.UNLOAD, State.SWING, State.SEARCH, State.LOAD):
        pl, t = bench.into_phase(phase)
        name = f"planner update: {phase.name.lower().replace('_', '-')}"
        rows.append({"name": name, **bench.time_phase(pl, t, repeats, warm)})
        assert pl.machine.state is phase, (phase, pl.machine.state)
    # The leg kinematics alone, at the stance of the swing phase.
    kin, q = bench.kin, pl.ref.q_joints_des.copy()
    p_b = kin.forward(q)
    v_b = np.full((4, 3), 0.01)
    calls = {
        "LegKinematics.inverse": lambda k: kin.inverse(p_b),
        "LegKinematics.joint_velocities": lambda k: kin.joint_velocities(q, v_b, 1e-3),
        "LegKinematics.forward": lambda k: kin.forward(q),
        "LegKinematics.foot_jacobians": lambda k: kin.foot_jacobians(q),
        "com_in_base (pinocchio centerOfMass)": lambda k: bench.com_in_base(q),
    }
    for name, fn in calls.items():
        rows.append({"name": name, **time_call(fn, repeats, warm)})
    return rows


def cycle_bench_rows(repeats: int = 2000, scenario: str = "stand50") -> list[dict]:
    """Time the closed loop's parts on a real MuJoCo stance (after 0.5 s of settling).

    Rows: the estimator, the planner, the whole-body controller (centroidal PD, QP, torque map,
    joint PD), the whole controller cycle (estimation + PD laws + QP + torque map, the figure
    comparable to the paper's), the closed loop's cycle as a run's summary times it
    (``wbc_cycle_us``: observation, estimation, planning and control), and one MuJoCo step
    with observation and ground truth.
    """
    from steepwalk.experiments.config import load_scenario
    from steepwalk.experiments.runner import build_stack

    stack = build_stack(load_scenario(scenario, ["task.stand_s=0.5"]))
    backend, task, ctrl = stack.backend, stack.task, stack.controller
    names = ("estimation", "planner", "wbc", "cycle", "loop_cycle", "sim")
    samples = {n: [] for n in names}
    clock = time.perf_counter_ns
    for k in range(500 + repeats):
        t0 = clock()
        est = stack.estimate(backend.observe())
        t1 = clock()
        ref = task.update(est.time_s, est)
        t2 = clock()
        tau = ctrl.update(est, ref)
        t3 = clock()
        backend.step(tau)
        backend.ground_truth()
        t4 = clock()
        if k >= 500:
            samples["estimation"].append(t1 - t0)
            samples["planner"].append(t2 - t1)
            samples["wbc"].append(t3 - t2)
            samples["cycle"].append((t1 - t0) + (t3 - t2))
            samples["loop_cycle"].append(t3 - t0)
            samples["sim"].append(t4 - t3)
    backend.close()
    labels = {
        "estimation": "estimator (IMU, leg odometry, foot forces, contacts)",
        "planner": "planner (references, IK)",
        "wbc": "whole-body controller (PD laws, QP, torque map)",
        "cycle": "whole controller cycle (estimation + PD laws + QP + torque map)",
        "loop_cycle": "observe + estimate + plan + control (the summary's wbc_cycle_us)",
        "sim": "MuJoCo step + observation + ground truth",
    }
    rows = []
    for n in names:
        a = np.asarray(samples[n], dtype=float) * 1e-3
        rows.append(
            {
                "name": labels[n],
                "median_us": float(np.median(a)),
                "p99_us": float(np.percentile(a, 99)),
                "n": len(a),
            }
        )
    return rows


TERRAIN_BENCH = (
    ("planar 50 deg groove", {}),
    ("groove50-irregular (1.5 cm, 32 modes)", {"roughness_m": 0.015}),
    ("30 deg turn, 2 deg divergence, 1.5 cm rough", {"turn_deg": 30.0, "divergence_deg": 2.0,
                                                     "roughness_m": 0.015}),
)  # fmt: skip
"""The terrains :func:`terrain_bench_rows` times: ``(name, [terrain] keys)``."""


def terrain_bench_rows(repeats: int = 2000) -> list[dict]:
    """Time the terrain queries of one control cycle, four feet, on planar and shaped terrains.

    A cycle asks the normals under the four feet three times (:meth:`normals_at`: the
    backend's slip velocity and the metrics at the true feet, which a shaped terrain answers
    once, and the planner's contact normals at the desired feet) and the mid-line height under
    the trunk (the metrics).
    """
    from steepwalk.experiments.metrics import RunMetrics
    from steepwalk.shaped_terrain import terrain_from_config
    from steepwalk.terrain import TerrainConfig

    feet = np.array([[0.75, 0.45, 0.6], [-0.75, 0.45, 0.6], [0.75, -0.45, 0.6],
                     [-0.75, -0.45, 0.6]])  # fmt: skip
    base = np.array([0.0, 0.0, 1.1])
    rows = []
    for name, keys in TERRAIN_BENCH:
        terrain = terrain_from_config(TerrainConfig(**keys))
        metrics = RunMetrics(terrain, 850.0, base)
        out = np.empty((4, 3))

        true_feet = [feet + 1e-4 * k for k in range(100)]  # moving feet: no repeated query
        des_feet = [p + 1e-6 for p in true_feet]

        def cycle(k, terrain=terrain, metrics=metrics, out=out, true=true_feet, des=des_feet):
            terrain.normals_at(true[k % 100], out=out)
            terrain.normals_at(true[k % 100], out=out)
            metrics._midline_height(base)
            terrain.normals_at(des[k % 100])  # the planner's: at the desired feet

        rows.append({"name": f"terrain queries of a cycle: {name}", **time_call(cycle, repeats)})
    return rows


def _plain_table(title: str, rows: list[dict]) -> str:
    lines = [title, f"{'':2s}{'benchmark':66s} {'median us':>10s} {'p99 us':>10s} {'n':>6s}"]
    for r in rows:
        lines.append(f"  {r['name']:66s} {r['median_us']:10.1f} {r['p99_us']:10.1f} {r['n']:6d}")
    return "\n".join(lines)


def run_bench(repeats: int = 2000) -> str:
    """Everything ``steepwalk bench`` prints, measured in one run.

    The QP rows beside the paper's timings, the closed-loop cycle on a MuJoCo stance, the
    planner and the terrain beliefs (:mod:`~steepwalk.experiments.belief_bench`): one table
    each.
    """
    qp = qp_bench_rows(repeats)
    cycle = cycle_bench_rows(repeats)
    planner = planner_bench_rows(max(200, repeats // 4))
    from steepwalk.experiments.belief_bench import belief_bench_rows  # it imports this module

    beliefs = belief_bench_rows(repeats)
    whole = next(r for r in cycle if r["name"].startswith("whole controller cycle"))
    lines = [
        "GRF QP (12 variables, 20 inequalities; + 12 rows with torque limits)",
        format_table(qp),
        "",
        _plain_table("Closed loop, 50 deg groove stance (stand50), per 1 ms cycle", cycle),
        f"  paper, whole-body controller budget at {PAPER_CONTROL_RATE_HZ} Hz: "
        f"{PAPER_BUDGET_MS} ms; ours "
        f"{whole['median_us']:.0f} us median",
        "",
        _plain_table("Static-walk planner, per cycle", planner),
        "",
        _plain_table("Terrain beliefs (controller.terrain_model), per cycle", beliefs),
        "",
        _plain_table("Terrain, per control cycle (four feet)", terrain_bench_rows(repeats)),
    ]
    return "\n".join(lines)


__all__ = [
    "TERRAIN_BENCH",
    "terrain_bench_rows",
    "cycle_bench_rows",
    "format_table",
    "planner_bench_rows",
    "qp_bench_rows",
    "run_bench",
    "time_call",
]

"""Open-loop tests of the static-walk planner (steepwalk.planning.static_walk)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from steepwalk.experiments.config import load_scenario
from steepwalk.planning.config import GaitConfig
from steepwalk.planning.gait import Event, State
from steepwalk.planning.open_loop import run_open_loop
from steepwalk.planning.static_walk import StaticWalkPlanner
from steepwalk.planning.support import margin, project_xy, support_triangle
from steepwalk.planning.swing import FootholdOutOfReachError, workspace_limit_reached_xyz
from steepwalk.planning.terrain_steps import (
    RETREAT_MARGIN_STEPS,
    RETREAT_STEP_M,
    down_the_face,
    retreat_into_reach,
)
from steepwalk.robot.leg_chain import ChainCom
from steepwalk.robot.leg_kinematics import LegKinematics, nominal_stance, pitch_rotation
from steepwalk.robot.legs import LEG_INDEX, LEGS
from steepwalk.robot.model import HyqModel
from steepwalk.shaped_terrain import Axis, ShapedTerrain, terrain_from_config
from steepwalk.terrain import Face, TerrainConfig, TerrainGeometry
from tests.planning.reference_fill import reference_fill

DT = 0.01
GROOVE = TerrainGeometry.from_degrees("groove", 50.0)


@pytest.fixture(scope="module")
def setup():
    hyq = HyqModel()
    kin = LegKinematics(hyq.model)

    def com_in_base(q):
        hyq.update(hyq.configuration(np.zeros(3), np.eye(3), q), with_jacobians=False)
        return hyq.com_in_world()

    return hyq, kin, com_in_base


def _planner(setup, gait: GaitConfig, terrain=GROOVE, **kwargs):
    hyq, kin, cib = setup
    st = nominal_stance(
        kin,
        terrain,
        foot_x_offset_m=gait.foot_x_offset_m,
        stance_width_m=gait.stance_width_m,
        height_m=gait.height_m,
        foot_penetration_m=0.002,
        com_in_base=cib,
        trunk_pitch_rad=np.deg2rad(gait.trunk_pitch_deg),
    )
    pl = StaticWalkPlanner(
        gait,
        terrain,
        kin,
        com_in_base=cib,
        f_max_nominal_n=10 * hyq.mass_kg * 9.81,
        penetration_m=0.002,
        **kwargs,
    )
    pl.reset(0.0, st.p_base_in_world, st.R_base_to_world, st.com_in_world, st.p_feet_in_world)
    return pl, st


@pytest.fixture(scope="module")
def walk(setup):
    pl, st = _planner(setup, GaitConfig(n_cycles=2))
    return pl, st, run_open_loop(pl, 200.0, DT)


def test_walk_completes_all_steps(walk):
    """Two cycles: eight touchdowns in the sequence RH, RF, LH, LF, then DONE."""
    pl, _, refs = walk
    assert refs[-1].state is State.DONE
    swings = [h for h in pl.machine.history if h.target is State.SWING]
    assert len(swings) == 8
    assert all(r.ik_ok.all() for r in refs)


def test_pitched_trunk_on_an_incline(setup):
    """trunk_pitch_deg: the planner holds that attitude through a whole cycle."""
    slope = TerrainGeometry.from_degrees("slope", 20.0)
    pl, st = _planner(setup, GaitConfig(n_cycles=1, trunk_pitch_deg=20.0), terrain=slope)
    refs = run_open_loop(pl, 60.0, DT)
    np.testing.assert_allclose(
        refs[0].R_base_to_world_des, pitch_rotation(np.deg2rad(20.0)), atol=1e-12
    )
    np.testing.assert_allclose(refs[-1].R_base_to_world_des, refs[0].R_base_to_world_des)
    assert refs[-1].state is State.DONE


def test_com_target_inside_support_triangle_with_margin(walk):
    """At the end of each move-CoM the CoM is d from the largest edge's midpoint, inside."""
    pl, _, refs = walk
    d = pl.gait.stability_margin_m
    ends = [
        refs[k - 1]
        for k in range(1, len(refs))
        if refs[k - 1].state is State.MOVE_COM and refs[k].state is not State.MOVE_COM
    ]
    assert len(ends) == 8
    for r in ends:
        tri = project_xy(support_triangle(r.p_feet_des_in_world, r.swing_leg))
        np.testing.assert_allclose(r.com_in_world[:2], r.com_target.point_xy, atol=1e-6)
        assert margin(r.com_in_world[:2], tri) > 0.03
        assert r.com_target.distance_m == pytest.approx(d)


def test_com_inside_triangle_whenever_a_leg_is_up(walk):
    """While a leg is unloaded or in the air the CoM projection stays in the support triangle."""
    _, _, refs = walk
    for r in refs:
        if r.state in (State.SWING, State.SEARCH):
            tri = project_xy(support_triangle(r.p_feet_des_in_world, r.swing_leg))
            assert margin(r.com_in_world[:2], tri) > 0.03


def test_f_max_continuous_and_bounded(walk):
    """f_max changes smoothly (no jumps) between 0 and nominal; 0 for the leg in the air."""
    pl, _, refs = walk
    f = np.array([r.f_max_n for r in refs])
    assert np.all(f >= -1e-9) and np.all(f <= pl.f_max_nominal_n + 1e-9)
    max_rate = 1.875 * pl.f_max_nominal_n / pl.gait.t_load_s
    assert np.max(np.abs(np.diff(f, axis=0))) <= max_rate * DT * 1.01 + 1e-9
    for r in refs:
        if r.state in (State.SWING, State.SEARCH):
            assert r.f_max_n[LEG_INDEX[r.swing_leg]] == 0.0 and not r.stance.all()


def test_stance_feet_fixed_and_joint_refs_reach_them(walk):
    """Stance foot references do not move; FK of q_des puts them there from the desired base."""
    pl, _, refs = walk
    for a, b in zip(refs[:-1], refs[1:], strict=True):
        for leg in LEGS:
            i = LEG_INDEX[leg]
            if a.stance[i] and b.stance[i] and a.swing_leg == b.swing_leg:
                np.testing.assert_array_equal(a.p_feet_des_in_world[i], b.p_feet_des_in_world[i])
    for r in refs[::50]:
        feet = pl.kin.forward(r.q_joints_des) @ r.R_base_to_world_des.T + r.p_base_in_world
        np.testing.assert_allclose(feet, r.p_feet_des_in_world, atol=1e-9)


def test_joint_rates_match_finite_differences(walk):
    """qd_joints_des is the time derivative of q_joints_des (eq. 13 and the swing velocity)."""
    _, _, refs = walk
    for k in range(100, len(refs) - 1, 97):
        a, b = refs[k], refs[k + 1]
        if a.state is not b.state:
            continue
        fd = (b.q_joints_des - a.q_joints_des) / DT
        np.testing.assert_allclose(0.5 * (a.qd_joints_des + b.qd_joints_des), fd, atol=2e-3)


def test_forward_progress_per_cycle(walk):
    """In steady state a cycle moves every foot and the CoM forward by the same step, ~0.14 m."""
    pl, st, refs = walk
    feet_end = refs[-1].p_feet_des_in_world
    starts = [h.t_s for h in pl.machine.history if h.target is State.MOVE_COM]
    k1 = int(round(starts[4] / DT))  # start of the second cycle
    steps = feet_end[:, 0] - refs[k1].p_feet_des_in_world[:, 0]
    assert np.all(steps > pl.gait.step_length_offset_m) and np.all(steps < 0.2)
    assert np.ptp(steps) < 0.01
    com_step = refs[-1].com_in_world[0] - refs[k1].com_in_world[0]
    assert com_step == pytest.approx(steps.mean(), abs=0.01)
    # Stance width and height do not drift.
    # (touchdown is detected within 0.1 mm of the target, hence the tolerance)
    np.testing.assert_allclose(np.abs(feet_end[:, 1]), pl.gait.stance_width_m, atol=1e-4)
    z_rel = refs[-1].com_in_world[2] - feet_end[:, 2].mean()
    assert z_rel == pytest.approx(pl.gait.height_m, abs=1e-4)


def test_normals_from_believed_terrain(walk):
    """Each foot's contact normal is the believed wall's normal under it."""
    _, _, refs = walk
    r = refs[len(refs) // 2]
    for i in range(4):
        np.testing.assert_allclose(
            r.normals_in_world[i], GROOVE.normal_at(r.p_feet_des_in_world[i])
        )


def test_normals_terrain_tilts_only_the_normals(setup):
    """With ``normals_terrain`` the normals follow it while every other reference is unchanged."""
    hyq, kin, cib = setup
    tilted = TerrainGeometry.from_degrees("groove", 60.0)
    pl, st = _planner(setup, GaitConfig(n_cycles=1))
    pl_n = StaticWalkPlanner(
        pl.gait, GROOVE, kin, com_in_base=cib, f_max_nominal_n=10 * hyq.mass_kg * 9.81,
        penetration_m=0.002, normals_terrain=tilted,
    )  # fmt: skip
    pl_n.reset(0.0, st.p_base_in_world, st.R_base_to_world, st.com_in_world, st.p_feet_in_world)
    refs, refs_n = run_open_loop(pl, 12.0, DT), run_open_loop(pl_n, 12.0, DT)
    for r, rn in zip(refs[::50], refs_n[::50], strict=True):
        np.testing.assert_array_equal(rn.p_feet_des_in_world, r.p_feet_des_in_world)
        np.testing.assert_array_equal(rn.com_in_world, r.com_in_world)
        for i in range(4):
            n = tilted.normal_at(r.p_feet_des_in_world[i])
            np.testing.assert_allclose(rn.normals_in_world[i], n)
            # 10 deg steeper than the wall under the foot
            c = float(n @ GROOVE.normal_at(r.p_feet_des_in_world[i]))
            assert np.degrees(np.arccos(min(c, 1.0))) == pytest.approx(10.0)
    with pytest.raises(ValueError, match="kinds must match"):
        StaticWalkPlanner(pl.gait, GROOVE, kin, normals_terrain=TerrainGeometry("flat", 0.0))


def test_searching_motion_when_terrain_is_lower(setup):
    """A true wall 1 cm below the believed one: the foot searches along -normal until contact."""
    pl, _ = _planner(setup, GaitConfig(n_cycles=1))

    class Lower(TerrainGeometry):
        @property
        def faces(self):
            return tuple(Face(f.name, f.normal, -0.01) for f in super().faces)

    refs = run_open_loop(pl, 14.0, DT, true_terrain=Lower("groove", GROOVE.theta_rad))
    events = [h.event for h in pl.machine.history]
    k = events.index(Event.SWING_TIME_ELAPSED)
    assert events[k + 1] is Event.TOUCHDOWN
    i = LEG_INDEX["RH"]
    search = [r for r in refs if r.state is State.SEARCH]
    v = search[len(search) // 2].v_feet_des_in_world[i]
    np.testing.assert_allclose(v, -pl.gait.search_speed_m_s * GROOVE.normal_at([0, -1, 0]))


def test_search_stops_at_workspace_limit(setup):
    """Without any wall to find, the search stops at the workspace limit and the leg is loaded."""
    pl, _ = _planner(setup, GaitConfig(n_cycles=1, search_speed_m_s=0.5))
    far = TerrainGeometry.from_degrees("flat", 0.0)  # floor far below the groove's walls
    run_open_loop(pl, 13.0, DT, true_terrain=far)
    assert Event.WORKSPACE_LIMIT in [h.event for h in pl.machine.history]
    assert pl.ref.ik_ok.all()


def test_update_before_reset_raises(setup):
    """Using the planner before reset() fails with a message saying what to do."""
    _, kin, _ = setup
    pl = StaticWalkPlanner(GaitConfig(), GROOVE, kin)
    with pytest.raises(RuntimeError, match="reset"):
        pl.start(0.0)


def test_scalar_fill_equals_reference_fill(setup):
    """The scalar per-cycle references equal the plain NumPy ones (1e-9) over a walk."""
    fast, _ = _planner(setup, GaitConfig(n_cycles=1))
    ref, _ = _planner(setup, GaitConfig(n_cycles=1), fill=reference_fill)
    a, b = run_open_loop(fast, 30.0, 0.02), run_open_loop(ref, 30.0, 0.02)
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        assert x.state is y.state
        for name, v in x.__dict__.items():
            if isinstance(v, np.ndarray):
                np.testing.assert_allclose(v, getattr(y, name), atol=1e-9, err_msg=name)


def test_compiled_com_drift_equals_the_reference_fill(setup):
    """With a ChainCom the drift is in the legs' compiled call: the NumPy references (1e-7).

    The reference's drift is a finite difference (step 1e-6), the compiled one the analytic
    CoM Jacobian: the joint rates differ by about 1e-8 rad/s, everything else to rounding.
    """
    hyq, kin, _ = setup
    chain_com = ChainCom(hyq.leg_chain, hyq.body_inertias)
    fast, _ = _planner((hyq, kin, chain_com), GaitConfig(n_cycles=1))
    assert fast.legs.scratch.com_tables is not None  # the fused path is the one under test
    ref, _ = _planner(setup, GaitConfig(n_cycles=1), fill=reference_fill)
    a, b = run_open_loop(fast, 30.0, 0.02), run_open_loop(ref, 30.0, 0.02)
    assert len(a) == len(b)
    moving = 0
    for x, y in zip(a, b, strict=True):
        assert x.state is y.state
        moving += bool(np.abs(y.qd_joints_des).max() > 1e-3)
        for name, v in x.__dict__.items():
            if isinstance(v, np.ndarray):
                np.testing.assert_allclose(v, getattr(y, name), atol=1e-7, err_msg=name)
    assert moving > len(a) // 4  # the legs move: the drift is exercised


def test_touchdown_joint_reference_is_bumpless(setup):
    """Touchdown is bumpless: the landed leg's reference starts at its measured angles.

    The trunk is 1 cm off its desired pose; the offset is blended out over the load phase.
    """
    _, kin, _ = setup
    gait = GaitConfig(n_cycles=1)
    pl, _ = _planner(setup, gait)
    pl.start(0.0)
    t, dt = 0.0, 0.01
    r = pl.ref
    offset = np.array([0.01, -0.008, 0.005])  # the trunk 1 cm off its desired position
    while r.state is not State.LOAD:
        t += dt
        feet = r.p_feet_des_in_world.copy()
        contact = np.array([GROOVE.signed_distance(p) <= 0.0197 + 1e-4 for p in feet])
        p_base_told = r.p_base_in_world + offset
        pl.update(t, p_base_told, np.eye(3), r.com_in_world + offset, feet, contact)
    i = LEG_INDEX[r.swing_leg]
    q_measured = kin.leg_inverse(i, *(feet[i] - p_base_told))[:3]
    np.testing.assert_allclose(r.q_joints_des[3 * i : 3 * i + 3], q_measured, atol=1e-4)
    for _ in range(int(gait.t_load_s / dt) + 2):
        t += dt
        feet = r.p_feet_des_in_world.copy()
        pl.update(t, r.p_base_in_world, np.eye(3), r.com_in_world, feet, np.ones(4, dtype=bool))
    assert pl._blend is None
    q_ref = kin.leg_inverse(i, *(r.p_feet_des_in_world[i] - r.p_base_in_world))[:3]
    np.testing.assert_allclose(r.q_joints_des[3 * i : 3 * i + 3], q_ref, atol=1e-4)


def _min_joint_margin_rad(kin, q_joints: np.ndarray) -> float:
    return float(np.min(np.minimum(q_joints - kin.q_lower_rad, kin.q_upper_rad - q_joints)))


@pytest.fixture(scope="module")
def slope_walk(setup):
    scenario = load_scenario("slope20")
    slope = TerrainGeometry.from_degrees("slope", scenario.terrain.theta_deg)
    gait = replace(scenario.gait, n_cycles=3)
    pl, st = _planner(setup, gait, terrain=slope)
    return pl, slope, run_open_loop(pl, 200.0, DT)


def test_slope20_references_stay_in_the_workspace(setup, slope_walk):
    """slope20 (trunk parallel, vertical hip projection): three cycles within reach and limits.

    Every foot reference is reached inside the joint limits, away from the singular stretched
    leg (the foot Jacobian's lowest singular value above the searching guard).
    """
    _, kin, _ = setup
    pl, _, refs = slope_walk
    assert refs[-1].state is State.DONE
    assert all(r.ik_ok.all() for r in refs)
    assert min(_min_joint_margin_rad(kin, r.q_joints_des) for r in refs) > 0.0
    sv = min(kin.min_singular_values(r.q_joints_des).min() for r in refs[::5])
    assert sv > pl.gait.min_singular_value


def test_slope20_com_vertical_projection_in_support_and_height_constant(slope_walk):
    """On the slope the CoM stays inside the support triangle, and at height_m after each load.

    Inside: its vertical projection, with a leg up. Height: above the feet's mean plane.
    """
    pl, slope, refs = slope_walk
    for r in refs:
        if r.state in (State.SWING, State.SEARCH):
            tri = project_xy(support_triangle(r.p_feet_des_in_world, r.swing_leg))
            assert margin(r.com_in_world[:2], tri) > 0.02
    loads_end = [
        refs[k] for k in range(1, len(refs)) if refs[k - 1].state is State.LOAD
        and refs[k].state is not State.LOAD
    ]  # fmt: skip
    assert len(loads_end) == 12
    for r in loads_end:
        x, y, z = r.com_in_world
        h = z - slope.footing_height_at(r.p_feet_des_in_world, x, y)
        assert h == pytest.approx(pl.gait.height_m, abs=1e-4)


def test_slope20_stride_and_trailing_feet(setup, slope_walk):
    """Footholds from the hip's vertical projection: flat-ground strides, no foot far behind.

    Each stride is near the flat ground's 0.14 m; no foot is more than 0.3 m (horizontally)
    behind its hip; each touchdown is about stepLoff ahead of its hip.
    """
    _, kin, _ = setup
    pl, _, refs = slope_walk
    starts = [h.t_s for h in pl.machine.history if h.target is State.MOVE_COM]
    a, b = (refs[int(round(starts[k] / DT))] for k in (4, 8))  # second cycle
    steps = b.p_feet_des_in_world[:, 0] - a.p_feet_des_in_world[:, 0]
    assert np.all(steps > 0.08) and np.all(steps < 0.16)
    for r in refs[::10]:
        hips = r.p_base_in_world + kin.hip_in_base @ r.R_base_to_world_des.T
        assert np.all(r.p_feet_des_in_world[:, 0] - hips[:, 0] > -0.3)
    for a, b in zip(refs, refs[1:], strict=False):
        if a.state is State.SWING and b.state is State.LOAD:  # touchdown
            i = LEG_INDEX[a.swing_leg]
            hip = b.p_base_in_world + b.R_base_to_world_des @ kin.hip_in_base[i]
            assert 0.05 < b.p_feet_des_in_world[i, 0] - hip[0] < 0.15


def test_normal_hip_projection_leaves_the_workspace_on_the_slope(setup):
    """The diagnosis: the normal hip projection puts the footholds too far up the slope.

    On the 20 deg slope the hip's normal projection is h_n tan(theta) up the slope from the
    point below the hip, where the balance keeps the feet. So the footholds land some 0.3 m
    ahead of the hips instead of about 0.1 m, the strides grow, and a trailing hind foot leaves
    its leg's workspace within the first cycle.
    """
    _, kin, _ = setup
    scenario = load_scenario("slope20")
    slope = TerrainGeometry.from_degrees("slope", scenario.terrain.theta_deg)
    gait = replace(scenario.gait, n_cycles=1, foothold_hip_projection="normal")
    pl, _ = _planner(setup, gait, terrain=slope)
    refs = run_open_loop(pl, 60.0, DT)
    for a, b in zip(refs, refs[1:], strict=False):
        if a.state is State.SWING and b.state is State.LOAD:  # touchdown
            i = LEG_INDEX[a.swing_leg]
            hip = b.p_base_in_world + b.R_base_to_world_des @ kin.hip_in_base[i]
            assert b.p_feet_des_in_world[i, 0] - hip[0] > 0.25
    bad = [r for r in refs if not r.ik_ok.all()]
    assert bad, "expected a hind leg to leave the workspace"
    assert all(LEGS[k][1] == "H" for k in np.flatnonzero(~bad[0].ik_ok))


def _counting(setup):
    """The setup with a com_in_base that counts its calls (the planner's dearest call)."""
    hyq, kin, cib = setup
    calls = [0]

    def counted(q):
        calls[0] += 1
        return cib(q)

    return (hyq, kin, counted), calls


def test_reference_rate_evaluates_less_and_holds_to_first_order(setup):
    """At 100 Hz: CoM and f_max splines exact every cycle, joints within a first-order hold."""
    dt, duration = 1e-3, 3.5  # move-CoM, unload, into the swing of RH (phases shortened)
    gait = GaitConfig(t_move_com_s=2.0, t_load_s=1.0)
    fast_setup, fast_calls = _counting(setup)
    slow_setup, slow_calls = _counting(setup)
    fast, _ = _planner(fast_setup, gait)
    slow, _ = _planner(slow_setup, replace(gait, reference_rate_hz=100.0))
    fast_calls[0] = slow_calls[0] = 0
    a = run_open_loop(fast, duration, dt)
    b = run_open_loop(slow, duration, dt)
    assert [r.state for r in a] == [r.state for r in b]
    assert State.SWING in {r.state for r in b}
    for ra, rb in zip(a, b, strict=True):
        np.testing.assert_allclose(rb.com_in_world, ra.com_in_world, rtol=0, atol=1e-12)
        np.testing.assert_allclose(rb.com_vel_in_world, ra.com_vel_in_world, rtol=0, atol=1e-12)
        np.testing.assert_allclose(rb.f_max_n, ra.f_max_n, rtol=0, atol=1e-9)
        assert (rb.stance == ra.stance).all()
        # A first-order hold over 10 ms: |q_hold - q| <= qdd dt^2 / 2, well below 1 mrad here.
        np.testing.assert_allclose(rb.q_joints_des, ra.q_joints_des, rtol=0, atol=1e-3)
        np.testing.assert_allclose(rb.p_feet_des_in_world, ra.p_feet_des_in_world, atol=2e-4)
    # com_in_base (the fill's dearest call) about ten times less often.
    assert slow_calls[0] < 0.15 * fast_calls[0]


def test_exploration_alternates_each_foothold_down_the_wall_and_back(setup):
    """explore_across_m: every leg's 1st foothold goes 5 cm down its wall, the 2nd comes back."""
    gait = GaitConfig(n_cycles=2, stance_width_m=0.45)
    plain, _ = _planner(setup, gait)
    explored, _ = _planner(setup, gait, explore_across_m=0.05)
    a, b = run_open_loop(plain, 200.0, DT), run_open_loop(explored, 200.0, DT)
    assert all(r.ik_ok.all() for r in b)  # the lower footholds stay within reach
    starts = [h.t_s for h in explored.machine.history if h.target is State.MOVE_COM]
    s50, c50 = np.sin(np.radians(50.0)), np.cos(np.radians(50.0))
    side = np.sign(a[0].p_feet_des_in_world[:, 1])  # +1 on the left wall
    down_wall = np.column_stack([np.zeros(4), -side * c50, np.full(4, -s50)])
    for cycle, expected in ((1, 0.05), (2, 0.0)):
        k = int(round(starts[4 * cycle] / DT)) if cycle < 2 else -1
        d = b[k].p_feet_des_in_world - a[k].p_feet_des_in_world
        np.testing.assert_allclose(np.einsum("ij,ij->i", d, down_wall), expected, atol=2e-3)


def _shaped_walk(setup, terrain, n_cycles: int, duration_s: float = 120.0):
    """An open-loop walk of groove50's gait on ``terrain``: the planner, stance, references."""
    gait = replace(load_scenario("groove50").gait, n_cycles=n_cycles)
    pl, st = _planner(setup, gait, terrain=terrain)
    return pl, st, run_open_loop(pl, duration_s, DT)


def _touchdowns(pl):
    """The feet's stance positions after each touchdown, from the machine's history."""
    return [h for h in pl.machine.history if h.target is State.LOAD]


def test_footholds_on_a_rough_groove_stay_on_it_within_reach_and_limits(setup):
    """1.5 cm rough walls: each foot lands on the surface; every reference reachable in limits.

    Seed 1 (at seed 0 the LH knee reaches its limit in the fourth move-CoM: docs/terrain.md).
    """
    _, kin, _ = setup
    rough = terrain_from_config(
        TerrainConfig(roughness_m=0.015, roughness_wavelength_m=0.5, seed=1)
    )
    pl, st, refs = _shaped_walk(setup, rough, n_cycles=1)
    assert refs[-1].state is State.DONE and len(_touchdowns(pl)) == 4
    assert all(r.ik_ok.all() for r in refs)
    assert min(_min_joint_margin_rad(kin, r.q_joints_des) for r in refs) > 0.0
    lift = pl.foot_radius_m - pl.penetration_m
    np.testing.assert_allclose(
        rough.signed_distances(pl.plan.feet_stance_in_world), lift, atol=5e-4
    )

    # Each foot kept its place across its wall (the roughness does not push it up or down):
    # the contact points, the centres less their lift along the normal.
    def contacts(feet):
        return feet - lift * rough.normals_at(feet)

    np.testing.assert_allclose(
        np.abs(contacts(pl.plan.feet_stance_in_world)[:, 1]),
        np.abs(contacts(st.p_feet_in_world)[:, 1]),
        atol=1e-3,
    )


def test_feet_follow_diverging_walls(setup):
    """2 deg divergence: each foot keeps its distance from its wall's line, which moves out."""
    div = terrain_from_config(TerrainConfig(divergence_deg=2.0))
    pl, st, _ = _shaped_walk(setup, div, n_cycles=1)
    feet = pl.plan.feet_stance_in_world
    lift = pl.foot_radius_m - pl.penetration_m
    contacts0 = st.p_feet_in_world - lift * div.normals_at(st.p_feet_in_world)
    widened = []
    for p0, p in zip(contacts0, feet - lift * div.normals_at(feet), strict=True):
        s0, d0, _ = div.axis_coordinates(p0[0], p0[1])
        s, d, _ = div.axis_coordinates(p[0], p[1])
        assert s > s0 + 0.05
        w0, w = div.wall_offset_at_s(s0), div.wall_offset_at_s(s)
        assert abs(d) - w == pytest.approx(abs(d0) - w0, abs=1e-3)
        assert abs(d) - abs(d0) == pytest.approx(w - w0, abs=1e-3)  # widened with the walls
        widened.append(w - w0)
    assert max(widened) > 0.003  # the front feet, on the diverging part (s > 0)


def test_walk_ends_with_a_reason_when_the_groove_is_wider_than_the_legs_span(setup):
    """Walls diverging 25 deg: a foothold leaves the leg's reach and the planner says so."""
    wide = terrain_from_config(TerrainConfig(divergence_deg=25.0))
    with pytest.raises(FootholdOutOfReachError, match="wider than the legs span") as info:
        _shaped_walk(setup, wide, n_cycles=3)
    assert info.value.leg in LEGS and "along the axis" in str(info.value)


def test_a_foothold_out_of_reach_retreats_along_its_wall_onto_the_surface(setup):
    """gait.foothold_retreat_m: a foothold far down a rough wall is moved toward the hip.

    From the start stance (feet 0.45 m out), RF's foothold is put 25 cm down its wall, where
    the leg does not reach it; the search moves it back up the wall in 1 cm steps until the
    leg does, plus the 2-step margin: the result is on the surface (its normal the surface's
    there), in reach, nearer the hip, at most the key's distance away; with 0 (the default), or
    too short a search, there is none.
    """
    _, kin, _ = setup
    rough = terrain_from_config(
        TerrainConfig(roughness_m=0.015, roughness_wavelength_m=0.5, seed=1)
    )
    gait = replace(load_scenario("groove50").gait, foothold_retreat_m=0.25)
    pl, st = _planner(setup, gait, terrain=rough)
    i = LEG_INDEX["RF"]
    lift = pl.foot_radius_m - pl.penetration_m
    ref, heading = pl.ref, np.array([1.0, 0.0, 0.0])
    hip = ref.p_base_in_world + ref.R_base_to_world_des @ kin.hip_in_base[i]
    foot = st.p_feet_in_world[i]
    low = foot + 0.25 * down_the_face(rough.normal_at(foot), heading, hip - foot)
    face = rough.face_at(low)
    low = low - (face.normal @ low - face.offset_m - lift) * face.normal

    def out_of_reach(p):
        x, y, z = ref.R_base_to_world_des.T @ (p - ref.p_base_in_world)
        return workspace_limit_reached_xyz(kin, i, x, y, z, gait.min_singular_value)

    assert out_of_reach(low) and not out_of_reach(foot)
    args = (i, low, face.normal, heading, hip - low, lift)
    target, normal, moved = retreat_into_reach(rough, kin, ref, gait, *args)
    assert not out_of_reach(target)
    assert rough.signed_distance(target) == pytest.approx(lift, abs=5e-4)
    np.testing.assert_allclose(normal, rough.normal_at(target), atol=1e-4)
    assert np.linalg.norm(target - hip) < np.linalg.norm(low - hip)
    assert target[2] > low[2]  # back up the wall
    assert 0.0 < moved <= 0.25 and moved / RETREAT_STEP_M == pytest.approx(round(moved * 100))
    # The first step in reach is RETREAT_MARGIN_STEPS before the one taken.
    back = target - RETREAT_MARGIN_STEPS * RETREAT_STEP_M * (target - low) / np.linalg.norm(
        target - low
    )
    assert not out_of_reach(rough.project_to_surface(back) + lift * rough.normal_at(back))
    for retreat_m in (0.0, RETREAT_STEP_M):
        short = replace(gait, foothold_retreat_m=retreat_m)
        assert retreat_into_reach(rough, kin, ref, short, *args) is None


def test_probing_touches_two_points_near_each_foothold_before_landing(setup):
    """gait.probe_touches = 2: each swing touches two points on the surface, then its foothold.

    Open loop on a 1.5 cm rough groove, one cycle: every step has two PROBE_TOUCH transitions
    before its TOUCHDOWN; each probe touch is on the surface, ``probe_radius_m`` from that
    step's foothold (to 1 cm: the search stops where the rough surface is, not on its tangent
    plane), and the three touches of a step span a triangle (they fit a plane); the leg is not
    loaded before its touchdown; the walk ends as without probes, each step later by the probes.
    """
    rough = terrain_from_config(
        TerrainConfig(roughness_m=0.015, roughness_wavelength_m=0.5, seed=1)
    )
    base = replace(load_scenario("groove50").gait, n_cycles=1)
    gait = replace(base, probe_touches=2)
    pl, _, refs = _shaped_walk(setup, rough, n_cycles=1)
    probed, _ = _planner(setup, gait, terrain=rough)
    refs_p = run_open_loop(probed, 200.0, DT)
    assert refs_p[-1].state is State.DONE and all(r.ik_ok.all() for r in refs_p)
    events = [h.event for h in probed.machine.history]
    touches = [k for k, e in enumerate(events) if e in (Event.PROBE_TOUCH, Event.TOUCHDOWN)]
    assert [events[k] for k in touches] == [Event.PROBE_TOUCH] * 2 + [Event.TOUCHDOWN] * 1 + [
        Event.PROBE_TOUCH
    ] * 2 + [Event.TOUCHDOWN] + [Event.PROBE_TOUCH] * 2 + [Event.TOUCHDOWN] + [
        Event.PROBE_TOUCH
    ] * 2 + [Event.TOUCHDOWN]
    lift = probed.foot_radius_m - probed.penetration_m
    t_of = {round(r.t_s, 6): r for r in refs_p}
    for step in range(4):
        ks = touches[3 * step : 3 * step + 3]
        recs = [t_of[round(probed.machine.history[k].t_s, 6)] for k in ks]
        leg = LEG_INDEX[recs[0].swing_leg]
        points = np.array([r.p_feet_des_in_world[leg] for r in recs])
        assert np.abs(rough.signed_distances(points) - lift).max() < 2e-3
        for p in points[:2]:
            assert np.linalg.norm(p - points[2]) == pytest.approx(gait.probe_radius_m, abs=0.01)
        s = np.linalg.svd(points - points.mean(axis=0), compute_uv=False)
        assert s[1] > 0.5 * s[0]  # a triangle, not a line
        # unloaded (f_max 0) from the swing's start until its touchdown
        k0, k1 = int(round(recs[0].t_s / DT)), int(round(recs[2].t_s / DT))
        assert max(r.f_max_n[leg] for r in refs_p[k0 - 50 : k1]) == 0.0
    assert len(probed.machine.history) == len(pl.machine.history) + 8
    assert refs_p[-1].t_s > refs[-1].t_s


def test_the_trunk_heading_follows_a_turning_axis(setup):
    """A groove turning right: the desired yaw follows the axis, the feet keep their place.

    A 60 deg turn of 2 m radius from 0.3 m on: after each move-CoM the desired yaw is the
    axis heading at the CoM; the feet's contacts stay as far from the axis as at the start.
    """
    theta = np.deg2rad(50.0)
    turn = ShapedTerrain("groove", theta, theta, axis=Axis(np.deg2rad(-60.0), 2.0, start_m=0.3))
    pl, st, refs = _shaped_walk(setup, turn, n_cycles=5, duration_s=300.0)
    assert refs[-1].state is State.DONE and all(r.ik_ok.all() for r in refs)
    ends = [
        refs[k - 1] for k in range(1, len(refs))
        if refs[k - 1].state is State.MOVE_COM and refs[k].state is not State.MOVE_COM
    ]  # fmt: skip
    assert len(ends) == 20
    for r in ends:
        _, _, heading = turn.axis_coordinates(r.com_in_world[0], r.com_in_world[1])
        x = r.R_base_to_world_des[:, 0]
        assert np.arctan2(x[1], x[0]) == pytest.approx(heading, abs=1e-3)
    assert np.rad2deg(heading) < -2.0  # it did turn
    lift = pl.foot_radius_m - pl.penetration_m
    contacts = pl.plan.feet_stance_in_world - lift * turn.normals_at(pl.plan.feet_stance_in_world)
    start = st.p_feet_in_world - lift * turn.normals_at(st.p_feet_in_world)
    d = [abs(turn.axis_coordinates(p[0], p[1])[1]) for p in contacts]
    d0 = [abs(turn.axis_coordinates(p[0], p[1])[1]) for p in start]
    np.testing.assert_allclose(d, d0, atol=2e-3)


def test_the_heading_from_the_footholds_follows_a_turning_axis(setup):
    """gait.heading_from_footholds: the yaw comes from the feet's midpoints, not the told axis.

    The same 60 deg turn open loop: after each move-CoM the desired yaw (the chord from the
    hind feet's midpoint to the front feet's) is within 3 deg of the axis heading at the CoM,
    and the trunk does turn (17 deg in these seven cycles, 1 m along the axis).
    """
    theta = np.deg2rad(50.0)
    turn = ShapedTerrain("groove", theta, theta, axis=Axis(np.deg2rad(-60.0), 2.0, start_m=0.3))
    gait = replace(load_scenario("groove50").gait, n_cycles=7, heading_from_footholds=True)
    pl, st = _planner(setup, gait, terrain=turn)
    refs = run_open_loop(pl, 420.0, DT)
    assert refs[-1].state is State.DONE and all(r.ik_ok.all() for r in refs)
    ends = [
        refs[k - 1] for k in range(1, len(refs))
        if refs[k - 1].state is State.MOVE_COM and refs[k].state is not State.MOVE_COM
    ]  # fmt: skip
    errors = []
    for r in ends:
        _, _, heading = turn.axis_coordinates(r.com_in_world[0], r.com_in_world[1])
        x = r.R_base_to_world_des[:, 0]
        errors.append(np.degrees(abs(np.arctan2(x[1], x[0]) - heading)))
    assert max(errors) < 3.0
    x = ends[-1].R_base_to_world_des[:, 0]
    assert np.degrees(np.arctan2(x[1], x[0])) < -10.0


def _walk_with_slid_foot(setup, reanchor_m: float, slide_m: float):
    """The planner at its second move-CoM (RH has stepped) with RF reported slid; RF's place.

    Open loop, the estimate reporting RF ``slide_m`` down the wall from where it stands.
    """
    pl, _ = _planner(setup, GaitConfig(n_cycles=1, stance_reanchor_m=reanchor_m))
    i = LEG_INDEX["RF"]
    down = np.cross(GROOVE.normal_at(pl.plan.feet_stance_in_world[i]), [1.0, 0.0, 0.0])
    down *= -np.sign(down[2])  # along the wall, downward
    slid = pl.plan.feet_stance_in_world[i] + slide_m * down
    pl.start(0.0)
    r, t, moves = pl.ref, 0.0, 0
    while moves < 1:  # start() entered the first move-CoM; this is the second
        t += DT
        feet = r.p_feet_des_in_world.copy()
        feet[i] = slid
        contact = np.array([GROOVE.signed_distance(p) <= 0.03 for p in r.p_feet_des_in_world])
        before = pl.machine.state
        pl.update(t, r.p_base_in_world.copy(), r.R_base_to_world_des.copy(),
                  r.com_in_world.copy(), feet, contact)  # fmt: skip
        moves += before is not State.MOVE_COM and pl.machine.state is State.MOVE_COM
    return pl, i, slid


def test_a_slid_stance_foot_is_re_planned_where_it_stands(setup):
    """gait.stance_reanchor_m: RF reported 5 cm down the wall is re-planned there, once.

    At the next move-CoM; the CoM's support triangle is then the one with RF where it stands.
    """
    pl, i, slid = _walk_with_slid_foot(setup, 0.02, 0.05)
    np.testing.assert_array_equal(pl.plan.feet_stance_in_world[i], slid)
    assert [(leg, round(d, 6)) for _, leg, d in pl.reanchors] == [(i, 0.05)]
    tri = support_triangle(pl.plan.feet_stance_in_world, pl.machine.swing_leg)
    goal_xy = pl.ref.com_target.point_xy
    assert margin(goal_xy, project_xy(tri)) > 0.03


@pytest.mark.parametrize(("reanchor_m", "slide_m"), [(0.0, 0.05), (0.02, 0.01)])
def test_the_plan_keeps_its_footholds_when_off_or_within_the_threshold(setup, reanchor_m, slide_m):
    """Off (0, the paper's planner) or a slide under the threshold: the touchdown point stays."""
    pl, i, slid = _walk_with_slid_foot(setup, reanchor_m, slide_m)
    assert not pl.reanchors
    assert np.linalg.norm(pl.plan.feet_stance_in_world[i] - slid) == pytest.approx(slide_m)

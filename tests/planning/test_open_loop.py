"""The planner run open loop (steepwalk/planning/open_loop.py)."""

import numpy as np

from steepwalk.planning.config import GaitConfig
from steepwalk.planning.open_loop import run_open_loop
from steepwalk.planning.static_walk import StaticWalkPlanner
from steepwalk.robot.leg_kinematics import LegKinematics, nominal_stance
from steepwalk.robot.model import HyqModel
from steepwalk.terrain import TerrainGeometry


def test_one_reference_copy_per_cycle_from_t0():
    """2 s at 10 ms from t0 = 1 s: 201 references, independent copies, times 1.00 ... 3.00 s."""
    model = HyqModel()
    kin = LegKinematics(model.model)
    groove = TerrainGeometry.from_degrees("groove", 50.0)
    gait = GaitConfig()
    cib = model.com_in_base
    st = nominal_stance(
        kin,
        groove,
        foot_x_offset_m=gait.foot_x_offset_m,
        stance_width_m=gait.stance_width_m,
        height_m=gait.height_m,
        foot_penetration_m=0.002,
        com_in_base=cib,
    )
    planner = StaticWalkPlanner(gait, groove, kin, com_in_base=cib)
    planner.reset(1.0, st.p_base_in_world, st.R_base_to_world, st.com_in_world, st.p_feet_in_world)
    refs = run_open_loop(planner, 2.0, 0.01, t0_s=1.0)
    assert len(refs) == 201
    assert refs[0] is not refs[1] and refs[0].p_feet_des_in_world is not refs[1].p_feet_des_in_world
    np.testing.assert_allclose(refs[-1].p_feet_des_in_world, planner.ref.p_feet_des_in_world)

"""What a summary says: survived, stalled, the tolerated band, the saturated joints."""

from steepwalk.experiments.report.outcomes import (
    joint_types,
    saturated_joints,
    stalled,
    survived,
    sweep_reach,
    tolerated_range,
)
from steepwalk.robot.legs import JOINT_NAMES


def test_saturated_joints_are_named_most_cycles_first():
    """Joint names follow JOINT_NAMES; types are HAA/HFE/KFE in order of first appearance."""
    c = [0] * 12
    c[JOINT_NAMES.index("RH_HAA")] = 5
    c[JOINT_NAMES.index("LF_HFE")] = 50
    c[JOINT_NAMES.index("LH_HFE")] = 7
    names = saturated_joints(c)
    assert names == ["LF_HFE", "LH_HFE", "RH_HAA"]
    assert joint_types(names) == ["HFE", "HAA"]
    assert saturated_joints(None) == [] and saturated_joints([0] * 12) == []


def test_tolerated_range_is_the_band_of_survivors_around_zero():
    """The band stops at the first failure on each side; a failure at 0 gives None."""
    mk = lambda o: {"outcome": o}  # noqa: E731
    rows = [(-20.0, mk("fell")), (-10.0, mk("completed")), (0.0, mk("completed")),
            (10.0, mk("completed")), (20.0, mk("slipped")), (25.0, mk("completed"))]  # fmt: skip
    assert tolerated_range(rows, quick=False) == (-10.0, 10.0)
    assert tolerated_range([(0.0, mk("fell"))], quick=False) is None
    assert tolerated_range([(0.0, mk("timeout"))], quick=False) is None
    assert tolerated_range([(0.0, mk("timeout"))], quick=True) == (0.0, 0.0)


def test_a_shortened_run_that_stalled_did_not_survive():
    """A quick timeout counts only if it walked at least STALL_FRACTION of the farthest run."""
    mk = lambda o, d: {"outcome": o, "distance_m": d}  # noqa: E731
    rows = [(-15.0, mk("timeout", 0.022)), (-5.0, mk("timeout", 0.25)), (0.0, mk("timeout", 0.30)),
            (5.0, mk("timeout", 0.16)), (10.0, mk("fell", 0.1))]  # fmt: skip
    reach = sweep_reach(rows)
    assert reach == 0.30
    assert stalled(rows[0][1], reach) and not stalled(rows[1][1], reach)
    assert not stalled(rows[4][1], reach)  # fell is not "stalled": it is a failure already
    assert tolerated_range(rows, quick=True) == (-5.0, 5.0)
    assert not survived(rows[0][1], quick=True, reach_m=reach)
    assert survived(rows[0][1], quick=True)  # no sweep to compare with: the time limit only
    assert survived(mk("completed", 0.0), quick=False, reach_m=reach)
    assert not survived(mk("timeout", 0.3), quick=False, reach_m=reach)


def test_the_sweep_reach_ignores_runs_without_a_distance():
    """The farthest run is taken among the runs that report a distance; none gives None."""
    rows = [(0.0, {"distance_m": None}), (1.0, {"distance_m": 0.2}), (2.0, {})]
    assert sweep_reach(rows) == 0.2
    assert sweep_reach([(0.0, {})]) is None

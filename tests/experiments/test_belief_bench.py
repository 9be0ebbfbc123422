"""The terrain beliefs' benchmark (structure; the 10 us budget is tested with the belief)."""

import numpy as np

from steepwalk.experiments.belief_bench import belief_bench_rows, walk_touchdowns
from steepwalk.terrain import TerrainGeometry


def test_walk_touchdowns_lie_on_the_groove_at_two_heights():
    """72 foot centres 2 cm above the true walls, at two heights per wall (the exploration)."""
    touches = walk_touchdowns()
    assert len(touches) == 72
    p = np.array([q for _, q in touches])
    world = TerrainGeometry.from_degrees("groove", 50.0)
    np.testing.assert_allclose(world.signed_distances(p), 0.02, atol=1e-12)
    assert len(np.unique(np.round(p[:, 2], 6))) == 2


def test_belief_bench_rows_structure():
    """Each row has a name, a positive median <= p99 and its count."""
    rows = belief_bench_rows(repeats=20)
    assert [r["name"].split(":")[0] for r in rows] == ["touch", "touch", "map", "given"]
    for r in rows:
        assert 0 < r["median_us"] <= r["p99_us"] and r["n"] == (
            3 if "touchdown" in r["name"] else 20
        )

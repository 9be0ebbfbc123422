"""Tests of the planner's output record (steepwalk.planning.motion_reference)."""

from __future__ import annotations

import numpy as np

from steepwalk.planning.motion_reference import (
    BOOL_FIELDS,
    FLOAT_FIELDS,
    MotionReference,
    bind_buffers,
)


def test_bind_buffers_makes_views_that_keep_the_values():
    """After bind_buffers every array keeps its value and writing a buffer writes the arrays."""
    ref = MotionReference()
    ref.com_in_world[:] = (1.0, 2.0, 3.0)
    ref.stance[2] = False
    before = {name: getattr(ref, name).copy() for name in FLOAT_FIELDS + BOOL_FIELDS}
    floats, bools = bind_buffers(ref)
    assert floats.size == sum(before[name].size for name in FLOAT_FIELDS)
    for name, value in before.items():
        np.testing.assert_array_equal(getattr(ref, name), value, err_msg=name)
    floats[:] = np.arange(floats.size)
    bools[:] = False
    np.testing.assert_array_equal(ref.com_in_world, [0.0, 1.0, 2.0])  # the first field
    assert ref.R_base_to_world_des.shape == (3, 3)
    assert not ref.stance.any() and not ref.ik_ok.any()


def test_copy_is_deep():
    """A copy does not follow later writes to the planner's buffers."""
    ref = MotionReference()
    floats, _ = bind_buffers(ref)
    snapshot = ref.copy()
    floats[:] = 7.0
    np.testing.assert_array_equal(snapshot.q_joints_des, np.zeros(12))
    np.testing.assert_array_equal(ref.q_joints_des, np.full(12, 7.0))

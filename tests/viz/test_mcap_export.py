"""run.mcap: Foxglove's schemas, read back with the mcap library."""

import collections
import json

import numpy as np
import pytest

from steepwalk.experiments.run_log import load_log

pytest.importorskip("foxglove", reason="foxglove-sdk is the optional extra [viz]")
mcap_reader = pytest.importorskip("mcap.reader", reason="mcap is the optional extra [viz]")

from steepwalk.viz.mcap_export import nested, quat_x_to, write_mcap  # noqa: E402


@pytest.fixture(scope="module")
def exported(short_run):
    return write_mcap(short_run)


def _messages(path):
    with open(path, "rb") as f:
        yield from mcap_reader.make_reader(f).iter_messages()


def test_mcap_has_a_transform_message_per_log_row(exported, short_run):
    """/tf and /forces carry one message per log row, with Foxglove's schema names."""
    log, _ = load_log(short_run / "log.npz")
    topics = collections.Counter()
    schemas = {}
    for schema, channel, _ in _messages(exported):
        topics[channel.topic] += 1
        schemas[channel.topic] = schema.name
    n = len(log["time_s"])
    assert topics["/tf"] == topics["/forces"] == topics["/scalars"] == n == 200
    assert (
        schemas["/tf"] == "foxglove.FrameTransforms"
        and schemas["/forces"] == "foxglove.SceneUpdate"
    )
    assert topics["/robot"] == topics["/terrain"] == 1 and topics["/friction_pyramids"] >= 1


def test_mcap_scalars_hold_the_logged_forces(exported, short_run):
    """/scalars' LF f_z equals log.npz's at every row, logged at the simulated time."""
    log, _ = load_log(short_run / "log.npz")
    fz, times = [], []
    for _, channel, message in _messages(exported):
        if channel.topic == "/scalars":
            fz.append(json.loads(message.data)["force_n"]["LF"]["z"]["measured"])
            times.append(message.log_time)
    np.testing.assert_allclose(fz, log["f_meas_in_world"][:, 0, 2], rtol=1e-6)
    np.testing.assert_allclose(np.array(times) * 1e-9, log["time_s"], atol=1e-6)


def test_arrow_orientation_turns_x_onto_the_force():
    """quat_x_to rotates +x onto each direction, the opposite one included."""
    import pinocchio as pin

    rng = np.random.default_rng(3)
    d = rng.normal(size=(20, 3))
    d = np.vstack([d / np.linalg.norm(d, axis=1, keepdims=True), [[-1.0, 0, 0], [1.0, 0, 0]]])
    for q, target in zip(quat_x_to(d), d, strict=True):
        R = pin.Quaternion(q[3], *q[:3]).toRotationMatrix()
        np.testing.assert_allclose(R @ [1.0, 0, 0], target, atol=1e-12)


def test_nested_splits_names_on_slashes():
    """Slash-separated series become nested objects (Foxglove message paths)."""
    out = nested({"a/b/c": np.array([1.0, 2.0]), "a/d": np.array([3.0, 4.0])}, 1)
    assert out == {"a": {"b": {"c": 2.0}, "d": 4.0}}

"""Headless video recording (skipped when no offscreen OpenGL is available)."""

import numpy as np
import pytest

from steepwalk.robot.config import RobotConfig
from steepwalk.robot.legs import N_JOINTS
from steepwalk.sim.config import SimConfig
from steepwalk.sim.mujoco_backend import MujocoBackend
from steepwalk.terrain import TerrainGeometry


def _backend(kind="groove", theta_deg=50):
    b = MujocoBackend(
        TerrainGeometry.from_degrees(kind, theta_deg),
        1.0,
        SimConfig(),
        RobotConfig(),
        visual_meshes=False,
    )
    b.reset(np.array([0.0, 0.0, 1.2]), np.eye(3), np.zeros(N_JOINTS))
    return b


def test_recorder_writes_frames_at_the_video_rate(tmp_path):
    """0.2 s of simulation at 30 fps gives 7 frames (t = 0, 1/30, ..., 6/30) in a non-empty MP4."""
    from steepwalk.sim.video import VideoRecorder

    b = _backend()
    try:
        rec = VideoRecorder(b, tmp_path / "v.mp4", fps=30, width=160, height=120)
    except RuntimeError as exc:
        pytest.skip(f"no offscreen OpenGL: {exc}")
    with rec:
        rec.capture(b.time_s)
        for _ in range(200):
            b.step(np.zeros(N_JOINTS))
            rec.capture(b.time_s)
        assert rec.render().shape == (120, 160, 3)
    assert rec.frames_written == 7
    assert (tmp_path / "v.mp4").stat().st_size > 1000


def test_speedup_renders_fewer_frames(tmp_path):
    """At 2x, 0.2 s of simulation at 30 fps gives 4 frames (t = 0, 2/30, 4/30, 6/30)."""
    from steepwalk.sim.video import VideoRecorder

    b = _backend("flat", 0)
    with pytest.raises(ValueError, match="speedup"):
        VideoRecorder(b, tmp_path / "x.mp4", speedup=0.0)
    try:
        rec = VideoRecorder(b, tmp_path / "v.mp4", width=160, height=120, speedup=2.0)
    except RuntimeError as exc:
        pytest.skip(f"no offscreen OpenGL: {exc}")
    with rec:
        rec.capture(b.time_s)
        for _ in range(200):
            b.step(np.zeros(N_JOINTS))
            rec.capture(b.time_s)
    assert rec.frames_written == 4

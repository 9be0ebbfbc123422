"""Headless MP4 videos of a :class:`steepwalk.sim.mujoco_backend.MujocoBackend`.

Rendering uses ``mujoco.Renderer`` with an offscreen OpenGL context: EGL (GPU or Mesa) when
available, else OSMesa (software). The choice is made through ``MUJOCO_GL`` *before* mujoco's
OpenGL bindings load; importing this module sets ``MUJOCO_GL=egl`` if unset, and
:func:`make_renderer` swaps mujoco's context class if mujoco was imported first.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from steepwalk.robot.mjcf import TRACKING_CAMERA

_HEADLESS = ("egl", "osmesa")


def configure_headless_gl() -> str:
    """Ask for EGL through ``MUJOCO_GL`` unless it is set (effective only before mujoco loads).

    Returns:
        The value of ``MUJOCO_GL`` in effect.
    """
    os.environ.setdefault("MUJOCO_GL", "egl")
    return os.environ["MUJOCO_GL"]


configure_headless_gl()


def _use_gl_backend(name: str) -> None:
    """Point mujoco's renderer at the ``egl`` or ``osmesa`` context class.

    mujoco picks its OpenGL context class once, when it is imported, from ``MUJOCO_GL``; if it
    was imported before this module (so with GLFW, which needs a display), the renderer's module
    attribute is swapped here instead.
    """
    from mujoco.rendering.classic import gl_context

    if name == "egl":
        from mujoco.egl import GLContext
    else:
        from mujoco.osmesa import GLContext
    gl_context.GLContext = GLContext


def make_renderer(model, width: int, height: int):
    """A ``mujoco.Renderer`` on an offscreen context: EGL first, then OSMesa.

    Raises:
        RuntimeError: if neither offscreen backend works (the message lists what was tried).
    """
    import mujoco

    requested = os.environ.get("MUJOCO_GL", "").lower()
    order = [requested] + [b for b in _HEADLESS if b != requested]
    order = [b for b in order if b in _HEADLESS]
    errors = []
    for name in order:
        try:
            _use_gl_backend(name)
            return mujoco.Renderer(model, height=height, width=width)
        except Exception as exc:  # noqa: BLE001 - any GL failure means "try the next backend"
            errors.append(f"{name}: {exc!r}")
    raise RuntimeError(
        "no offscreen OpenGL backend worked (" + "; ".join(errors) + "); install libegl1 or "
        "libosmesa6"
    )


class VideoRecorder:
    """Render a backend's scene at a fixed frame rate into an MP4 file.

    Call :meth:`capture` every control step with the simulated time; a frame is rendered only
    when the time has reached the next frame's time, so the video plays ``speedup`` times faster
    than real time (1: real time; a 13-minute static walk is watchable at 8x).

    Args:
        backend: a ``MujocoBackend`` (anything with ``model`` and ``data``).
        path: output ``.mp4`` file (parent folders are created).
        fps: frames per second of the video.
        width, height: frame size, pixels (at most 1920 x 1080, the MJCF's offscreen buffer).
        camera: MJCF camera name; the robot-tracking camera by default.
        speedup: simulated seconds per second of video (> 0).
    """

    def __init__(
        self,
        backend,
        path: str | os.PathLike,
        fps: int = 30,
        width: int = 640,
        height: int = 480,
        camera: str = TRACKING_CAMERA,
        speedup: float = 1.0,
    ) -> None:
        if fps <= 0:
            raise ValueError(f"fps={fps}: must be a positive integer")
        if not speedup > 0:
            raise ValueError(f"speedup={speedup}: must be > 0 (simulated s per video s)")
        self.speedup = float(speedup)
        self.backend = backend
        self.path = Path(path)
        self.fps = fps
        self.camera = camera
        self.frames_written = 0
        self._next_time_s = 0.0
        self._renderer = make_renderer(backend.model, width, height)
        import imageio.v2 as imageio

        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._writer = imageio.get_writer(
            str(self.path), fps=fps, codec="libx264", quality=7, macro_block_size=8
        )

    def render(self) -> np.ndarray:
        """Render the current scene; an (height, width, 3) uint8 image."""
        self._renderer.update_scene(self.backend.data, camera=self.camera)
        return self._renderer.render()

    def capture(self, time_s: float) -> bool:
        """Write a frame if ``time_s`` has reached the next frame time; True if one was written."""
        if time_s + 1e-9 < self._next_time_s:
            return False
        self._writer.append_data(self.render())
        self.frames_written += 1
        self._next_time_s = self.frames_written * self.speedup / self.fps
        return True

    def close(self) -> None:
        """Finish the MP4 file and free the renderer."""
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def __enter__(self) -> VideoRecorder:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

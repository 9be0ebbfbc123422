"""MuJoCo's interactive viewer on a running simulation, with the contact forces drawn as arrows.

The viewer is MuJoCo's passive one (``mujoco.viewer.launch_passive``): it runs its own render
thread on a GLFW window and shows the state of the backend's ``MjData`` each time
:meth:`PassiveViewer.sync` is called; the simulation keeps its own pace (the runner calls
``sync`` once per logged sample, every 10 ms simulated). It needs a display, and mujoco must
have been imported with ``MUJOCO_GL`` unset or ``glfw`` (``egl``, used for headless videos,
makes PyOpenGL talk EGL to a GLX window); ``steepwalk run --viewer`` sees to both.

The camera follows the trunk. MuJoCo marks each contact point (``mjVIS_CONTACTPOINT``), and
the viewer draws the ground's force on each foot as an arrow from the foot's centre (user geoms
of the viewer's scene, so the arrows point the way the ground pushes, away from the wall, and
are never hidden inside it), :data:`FORCE_ARROW_M_PER_N` long per newton: the 200-300 N of
standing read as 0.2-0.3 m beside the 1 m long robot.
"""

from __future__ import annotations

import os
import threading
import warnings
from collections.abc import Callable

import numpy as np

FORCE_ARROW_M_PER_N = 0.001
"""Drawn length of a contact-force arrow per newton of force, m/N."""

_ARROW_LENGTH_PER_PARAMETER = 0.5
"""MuJoCo draws an ``mjGEOM_ARROW`` about half as long as its length parameter ``size[2]``
(measured against a capsule between the same two points), so the parameter is doubled."""

FORCE_ARROW_WIDTH_M = 0.012
"""Shaft radius of a contact-force arrow, m."""

FORCE_ARROW_RGBA = (0.1, 0.9, 0.2, 1.0)
"""Colour of the contact-force arrows (green: no part of the robot or the terrain is)."""

MIN_ARROW_FORCE_N = 1.0
"""Forces below this are not drawn (a foot in the air), N."""

CLOSE_TIMEOUT_S = 10.0
"""Longest wait for the viewer's thread to end after :meth:`PassiveViewer.close`, s."""


def display_problem() -> str | None:
    """Why no viewer window can open here, or None if GLFW initialises on the display.

    MuJoCo's viewer initialises GLFW in its own thread and, when that fails, waits forever for
    a window that never comes; this asks GLFW first, in the calling thread.
    """
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return "DISPLAY is not set"
    try:
        import glfw
    except ImportError as exc:  # pragma: no cover - glfw comes with mujoco
        return f"the glfw package is missing ({exc})"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ok = glfw.init()
    if not ok:
        why = "; ".join(str(w.message) for w in caught) or "glfw.init() failed"
        return f"GLFW cannot open the display {os.environ.get('DISPLAY', '')!r}: {why}"
    return None


class PassiveViewer:
    """A passive MuJoCo viewer window on a model and its data.

    Args:
        model: the ``mujoco.MjModel`` (not modified).
        data: the ``mujoco.MjData`` the simulation steps; read by :meth:`sync`.
        track_body: name of the body the camera follows (None: MuJoCo's free camera).
        forces: returns ``(points, forces)``, each ``(k, 3)`` in the world frame (m, N): where
            to draw a force arrow and the force; called at every :meth:`sync` (None: no
            arrows).

    Raises:
        RuntimeError: the window cannot be opened (:func:`display_problem` says why).
    """

    def __init__(
        self,
        model,
        data,
        track_body: str | None = None,
        forces: Callable[[], tuple[np.ndarray, np.ndarray]] | None = None,
    ) -> None:
        problem = display_problem()
        if problem is not None:
            raise RuntimeError(f"MuJoCo's viewer needs a display: {problem}")
        import mujoco
        import mujoco.viewer

        self._mujoco = mujoco
        self._forces = forces
        before = set(threading.enumerate())
        self._handle = mujoco.viewer.launch_passive(
            model, data, show_left_ui=False, show_right_ui=False
        )
        # The render thread must be joined after close: a process that exits while it tears
        # down its window crashes (SIGSEGV).
        self._threads = set(threading.enumerate()) - before
        with self._handle.lock():
            self._handle.opt.flags[mujoco.mjtVisFlag.mjVIS_CONTACTPOINT] = True
            if track_body is not None:
                cam = self._handle.cam
                cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
                cam.trackbodyid = model.body(track_body).id
                cam.distance, cam.azimuth, cam.elevation = 2.5, -120.0, -20.0
        self.sync()

    @property
    def running(self) -> bool:
        """The window is open (the user may close it; the run goes on without it)."""
        return self._handle.is_running()

    def sync(self) -> None:
        """Show the current state of the data and the forces (a no-op once the window closed)."""
        if not self._handle.is_running():
            return
        if self._forces is not None:
            with self._handle.lock():
                self._draw_arrows(*self._forces())
        self._handle.sync()

    def _draw_arrows(self, points: np.ndarray, forces: np.ndarray) -> None:
        """Replace the user geoms by one arrow per force, from its point along the force."""
        mj = self._mujoco
        scn = self._handle.user_scn
        scn.ngeom = 0
        for p, f in zip(np.asarray(points, float), np.asarray(forces, float), strict=True):
            if scn.ngeom >= scn.maxgeom or not np.linalg.norm(f) >= MIN_ARROW_FORCE_N:
                continue
            g = scn.geoms[scn.ngeom]
            mj.mjv_initGeom(
                g, mj.mjtGeom.mjGEOM_ARROW, np.zeros(3), np.zeros(3), np.eye(3).ravel(),
                np.array(FORCE_ARROW_RGBA, dtype=np.float32),
            )  # fmt: skip
            tip = p + (FORCE_ARROW_M_PER_N / _ARROW_LENGTH_PER_PARAMETER) * f
            mj.mjv_connector(g, mj.mjtGeom.mjGEOM_ARROW, FORCE_ARROW_WIDTH_M, p, tip)
            scn.ngeom += 1

    def close(self) -> None:
        """Close the window and wait (at most :data:`CLOSE_TIMEOUT_S`) for its thread to end."""
        self._handle.close()
        for t in self._threads:
            t.join(CLOSE_TIMEOUT_S)

    def __enter__(self) -> PassiveViewer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


__all__ = [
    "CLOSE_TIMEOUT_S",
    "FORCE_ARROW_M_PER_N",
    "FORCE_ARROW_RGBA",
    "FORCE_ARROW_WIDTH_M",
    "MIN_ARROW_FORCE_N",
    "PassiveViewer",
    "display_problem",
]

"""One rendered frame of each robot standing in the 50 deg groove (docs/robots.md's figure).

Builds each robot's ``groove50`` stack (scaled gait, its own URDF and visual meshes), resets
it to its nominal stance and renders the robot-tracking camera headless, at t = 0: the
starting posture of the walk, not a frame of a walk. The camera is HyQ's (2.6 m behind and
above the trunk), so the small robots look small: that is their size.

Usage::

    python tools/robot_frames.py docs/figures/robots_groove50.png
"""

from __future__ import annotations

import sys

import numpy as np


def main(out: str) -> None:
    """Render the robots into one grid image at ``out`` (three a row, in ROBOT_NAMES order)."""
    import mujoco

    from steepwalk.experiments.config import load_scenario
    from steepwalk.experiments.runner import build_stack
    from steepwalk.robot.description import ROBOT_NAMES, robot_description
    from steepwalk.robot.mjcf import TRACKING_CAMERA
    from steepwalk.sim.video import make_renderer

    tiles = []
    for name in ROBOT_NAMES:
        stack = build_stack(load_scenario("groove50", [f"robot.name={name}"]))
        backend = stack.backend
        mujoco.mj_forward(backend.model, backend.data)
        renderer = make_renderer(backend.model, 400, 250)
        renderer.update_scene(backend.data, camera=TRACKING_CAMERA)
        img = renderer.render().copy()
        renderer.close()
        tiles.append(img)
        print(name, robot_description(name).title, img.shape)
    rows = [np.concatenate(tiles[i : i + 3], axis=1) for i in range(0, len(tiles), 3)]
    from PIL import Image

    # a 256-colour palette keeps the figure small in the repository
    Image.fromarray(np.concatenate(rows, axis=0)).quantize(256).save(out, optimize=True)
    print("wrote", out)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "robots_groove50.png")

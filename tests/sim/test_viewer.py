"""MuJoCo's passive viewer on a virtual display: it opens, draws, syncs and closes cleanly."""

import subprocess
import sys
import textwrap

import pytest

from steepwalk.sim import viewer


def test_no_display_is_explained(monkeypatch):
    """Without DISPLAY (or with one that does not open) the reason is given, nothing hangs."""
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert viewer.display_problem() == "DISPLAY is not set"
    with pytest.raises(RuntimeError, match="needs a display: DISPLAY is not set"):
        viewer.PassiveViewer(None, None)
    code = "from steepwalk.sim.viewer import display_problem; print(display_problem())"
    env = {"DISPLAY": ":9876", "PATH": ""}  # no such X server
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=60
    )
    assert "GLFW cannot open the display ':9876'" in out.stdout


SCRIPT = textwrap.dedent(
    """
    import sys
    import numpy as np
    import mujoco
    from PIL import ImageGrab
    from steepwalk.sim.viewer import PassiveViewer

    xml = '''<mujoco><worldbody><light pos="0 0 3"/><geom type="plane" size="2 2 .1"/>
      <body name="box" pos="0 0 0.3"><freejoint/><geom type="box" size=".1 .1 .1"
      rgba="1 0 0 1"/></body></worldbody></mujoco>'''
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    up = lambda: (d.xpos[1:2].copy(), np.array([[0.0, 0.0, 400.0]]))  # 0.4 m above the box
    with PassiveViewer(m, d, track_body="box", forces=up) as v:
        for _ in range(1000):  # 2 s: the box falls and rests on its contacts
            mujoco.mj_step(m, d)
            v.sync()
        assert v.running
        import time; time.sleep(1.0)  # a frame of the last state
        shot = np.asarray(ImageGrab.grab(xdisplay=sys.argv[1]).convert("RGB"))
    assert not v.running
    red = (shot[..., 0] > 150) & (shot[..., 1] < 80) & (shot[..., 2] < 80)
    r, g, b = (shot[..., k].astype(int) for k in range(3))
    green = (g > 80) & (g > 2 * r) & (g > 2 * b)
    print(shot.std(), red.sum(), green.sum())
    """
)


@pytest.mark.slow
def test_the_viewer_opens_draws_and_closes_on_a_virtual_display(xvfb_display):
    """A falling box under Xvfb: the window shows it (red) and its force arrow (green)."""
    pytest.importorskip("PIL.ImageGrab")
    env = {"DISPLAY": xvfb_display, "MUJOCO_GL": "glfw", "PATH": ""}
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT, xvfb_display],
        env=env,
        capture_output=True,
        text=True,
        timeout=180,
    )
    assert out.returncode == 0, out.stderr  # no SIGSEGV at exit: the render thread was joined
    std, red, green = (float(v) for v in out.stdout.split())
    assert std > 5.0 and red > 100 and green > 100

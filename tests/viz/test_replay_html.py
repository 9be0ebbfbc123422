"""The replay page: self-contained, its data round-trips, and headless Chromium draws the robot."""

import base64
import json
import re
import subprocess

import imageio.v3 as iio
import numpy as np
import pytest

from steepwalk.viz import headless
from steepwalk.viz.replay_html import pack_arrays, render_page, scene_arrays, write_replay
from steepwalk.viz.scene import load_scene

needs_chromium = pytest.mark.skipif(
    headless.find_chromium() is None, reason="Debian's chromium is not installed (make test does)"
)


def _meta(html: str) -> dict:
    text = re.search(r'<script type="application/json" id="sw-meta">(.*?)</script>', html, re.S)
    return json.loads(text.group(1))


def _data(html: str) -> bytes:
    text = re.search(r'id="sw-data">(.*?)</script>', html, re.S).group(1)
    return base64.b64decode(text)


@pytest.fixture(scope="module")
def page(short_run):
    return write_replay(short_run)


def test_pack_arrays_aligns_and_round_trips():
    """Every array starts at a multiple of 4 bytes and reads back equal; float64 is refused."""
    arrays = {
        "a": np.arange(3, dtype=np.uint8),
        "b": np.linspace(0, 1, 6, dtype=np.float32).reshape(2, 3),
        "c": np.array([7, 8], dtype=np.uint32),
    }
    buffer, layout = pack_arrays(arrays)
    for name, a in arrays.items():
        d = layout[name]
        assert d["offset"] % 4 == 0 and d["shape"] == list(a.shape)
        back = np.frombuffer(buffer, dtype=a.dtype, count=d["size"], offset=d["offset"])
        np.testing.assert_array_equal(back.reshape(a.shape), a)
    with pytest.raises(ValueError, match="dtype float64; valid: float32, uint32, uint8"):
        pack_arrays({"x": np.zeros(2)})


def test_page_is_self_contained(page):
    """No script, link or image is fetched: three.js is inline as data: URLs with its licence."""
    html = page.path.read_text()
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=", html)
    assert "http://" not in html.replace("http://www.w3.org", "") and "https://" not in html
    importmap = json.loads(re.search(r'<script type="importmap">(.*?)</script>', html).group(1))
    three = importmap["imports"]["three"]
    assert three.startswith("data:text/javascript;base64,")
    assert b"SPDX-License-Identifier: MIT" in base64.b64decode(three.split(",", 1)[1])
    assert page.n_frames == 200 and page.stride == 1 and page.size_bytes < 3e6


def test_page_data_are_the_scene(page, short_run):
    """The page's typed arrays read back as the scene's frames (float32)."""
    html = page.path.read_text()
    meta, data = _meta(html), _data(html)
    assert meta["n_frames"] == 200 and meta["legs"] == ["LF", "LH", "RF", "RH"]
    d = meta["arrays"]["f_meas"]
    f = np.frombuffer(data, dtype="<f4", count=d["size"], offset=d["offset"]).reshape(d["shape"])
    scene = load_scene(short_run)
    np.testing.assert_array_equal(f, scene.f_meas_in_world.astype(np.float32))
    assert meta["mu_controller"] == 0.5 and meta["mu_true"] == 1.0 and meta["facets"] == 8


def test_a_long_log_is_decimated_and_the_page_says_so(short_run, tmp_path):
    """With at most 60 frames, 200 rows keep 1 in 4, and the page states it."""
    page = write_replay(short_run, out=tmp_path / "r.html", max_frames=60)
    assert (page.n_frames, page.stride) == (50, 4)
    meta = _meta(page.path.read_text())
    assert "decimated in time: 1 log row in 4 (a frame every 40 ms" in meta["decimation_note"]


def test_render_page_escapes_closing_tags(short_run):
    """A scenario name with '</script>' cannot end the JSON header."""
    scene = load_scene(short_run, max_frames=10)
    html = render_page(type(scene)(**{**scene.__dict__, "scenario": "x</script><b>"}))
    assert _meta(html)["scenario"] == "x</script><b>"
    assert set(scene_arrays(scene)) >= {"vis_p", "vis_q", "f_meas", "stance", "gait", "com"}


def _shot(page, tmp_path, query):
    png = headless.screenshot(page.path, tmp_path / f"{query or 'all'}.png", (640, 480), query)
    return iio.imread(png)[..., :3].astype(int)


@needs_chromium
def test_headless_chromium_draws_the_robot_and_the_forces(page, tmp_path):
    """Hiding the robot, or the forces and pyramids, changes over 1 % of the pixels."""
    try:
        full = _shot(page, tmp_path, "hud=0")
        no_robot = _shot(page, tmp_path, "hud=0&robot=0")
        no_forces = _shot(page, tmp_path, "hud=0&forces=0&pyramids=0")
    except subprocess.TimeoutExpired:  # pragma: no cover - a stuck browser must not hang CI
        pytest.fail("headless Chromium did not finish within its time limit")
    changed = lambda a, b: np.mean(np.abs(a - b).sum(axis=-1) > 30)  # noqa: E731
    assert changed(full, no_robot) > 0.01
    assert changed(full, no_forces) > 0.01
    assert full.std() > 10  # not a blank canvas


@needs_chromium
def test_headless_chromium_reports_the_page_ready(page):
    """The page draws its first frame and reports its frame count and load time."""
    load = headless.load_page(page.path)
    assert load.frames == 200 and load.ready_ms is not None and load.ready_ms < 60_000

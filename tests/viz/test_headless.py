"""The headless-Chromium helper: URLs, and a clean error without a browser."""

import pytest

from steepwalk.viz import headless


def test_page_url_is_a_file_url_with_its_query(tmp_path):
    """A page's URL is file:// with the query appended."""
    page = tmp_path / "replay.html"
    assert headless.page_url(page) == page.resolve().as_uri()
    assert headless.page_url(page, "robot=0&t=2").endswith("replay.html?robot=0&t=2")


def test_without_chromium_a_screenshot_names_what_is_missing(tmp_path, monkeypatch):
    """With no browser on PATH, find_chromium is None and screenshot raises FileNotFoundError."""
    monkeypatch.setenv("PATH", str(tmp_path))
    assert headless.find_chromium() is None
    with pytest.raises(FileNotFoundError, match="no Chromium found"):
        headless.screenshot(tmp_path / "p.html", tmp_path / "p.png")

"""Headless Chromium for replay pages: screenshots and load times, for tests and the docs.

Debian's ``chromium`` renders WebGL without a GPU through SwiftShader, which it only uses when
asked (``--use-angle=swiftshader --enable-unsafe-swiftshader``; ``--use-gl=swiftshader`` gives
no WebGL context in Chromium 156). Every call runs a fresh browser with its own temporary
profile, no network services and a time limit, so it cannot hang.

The page reports itself ready by filling ``#sw-status`` (``data-ready-ms``: ``performance.now()``
after the first frame is drawn; the player draws it synchronously, before the ``load`` event,
so both a screenshot and ``--dump-dom`` see it).
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

CHROMIUM_NAMES = ("chromium", "chromium-browser")
"""Executables tried, in order (Debian's package installs ``chromium``)."""

TIMEOUT_S = 120.0
"""Time limit of one browser run, s."""

_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-extensions",
    "--hide-scrollbars",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
)


def find_chromium() -> str | None:
    """Path of a Chromium executable on ``PATH``, or None."""
    for name in CHROMIUM_NAMES:
        path = shutil.which(name)
        if path:
            return path
    return None


@dataclass(frozen=True)
class PageLoad:
    """What one headless load of a page reported.

    Attributes:
        ready_ms: the page's ``performance.now()`` when its first frame was drawn, ms (None if
            it never got there).
        frames: number of frames the page holds (None if not ready).
        wall_s: the browser's whole run, start to exit, s.
    """

    ready_ms: float | None
    frames: int | None
    wall_s: float


def _run(extra: list[str], url: str, timeout_s: float) -> tuple[str, float]:
    exe = find_chromium()
    if exe is None:
        raise FileNotFoundError(f"no Chromium found (tried {', '.join(CHROMIUM_NAMES)})")
    with tempfile.TemporaryDirectory(prefix="steepwalk-chromium-") as profile:
        args = [exe, *_FLAGS, f"--user-data-dir={profile}", *extra, url]
        t0 = time.perf_counter()
        done = subprocess.run(
            args, capture_output=True, text=True, timeout=timeout_s, stdin=subprocess.DEVNULL
        )
        return done.stdout, time.perf_counter() - t0


def page_url(page: str | Path, query: str = "") -> str:
    """``file://`` URL of a page, with a query string (``robot=0&t=2``) if given."""
    url = Path(page).resolve().as_uri()
    return f"{url}?{query}" if query else url


def screenshot(
    page: str | Path,
    png: str | Path,
    window: tuple[int, int] = (1280, 800),
    query: str = "",
    timeout_s: float = TIMEOUT_S,
) -> Path:
    """Screenshot of a page after it has loaded.

    Args:
        page: the HTML file.
        png: the PNG to write.
        window: width and height, pixels.
        query: URL options of the page (``robot=0`` hides the robot).
        timeout_s: time limit, s.

    Raises:
        FileNotFoundError: without Chromium.
        subprocess.TimeoutExpired: past ``timeout_s``.
        RuntimeError: when no screenshot was written.
    """
    png = Path(png).resolve()
    png.unlink(missing_ok=True)
    _run(
        [f"--screenshot={png}", f"--window-size={window[0]},{window[1]}"],
        page_url(page, query),
        timeout_s,
    )
    if not png.is_file():
        raise RuntimeError(f"Chromium wrote no screenshot of {page}")
    return png


def load_page(page: str | Path, query: str = "", timeout_s: float = TIMEOUT_S) -> PageLoad:
    """Load a page headless and read what it reported (``--dump-dom`` of ``#sw-status``)."""
    dom, wall = _run(["--dump-dom", "--window-size=1280,800"], page_url(page, query), timeout_s)
    status = re.search(r'id="sw-status"[^>]*>', dom)
    text = status.group(0) if status else ""
    ready = re.search(r'data-ready-ms="([0-9.]+)"', text)
    frames = re.search(r'data-frames="([0-9]+)"', text)
    return PageLoad(
        ready_ms=float(ready.group(1)) if ready else None,
        frames=int(frames.group(1)) if frames else None,
        wall_s=wall,
    )

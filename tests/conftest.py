"""Fixtures shared across the test folders: a virtual X display for the viewer's tests."""

import os
import select
import shutil
import subprocess

import pytest


@pytest.fixture(scope="session")
def xvfb_display():
    """A fresh Xvfb display (``":<n>"``), 1280x800x24; skips when Xvfb is not installed.

    Xvfb picks a free display number itself (``-displayfd``), so tests running in parallel or
    a display already in use cannot collide; it is killed at the end of the session.
    ``-noreset``: an X server otherwise resets when its last client disconnects, and a
    screenshot taken during that reset fails to connect ("X connection failed").
    """
    exe = shutil.which("Xvfb")
    if exe is None:
        pytest.skip("Xvfb is not installed (Debian package xvfb: `make system-deps` as root)")
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen(
        [exe, "-displayfd", str(write_fd), "-screen", "0", "1280x800x24"]
        + ["-nolisten", "tcp", "-noreset"],
        pass_fds=(write_fd,),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    os.close(write_fd)
    try:
        ready, _, _ = select.select([read_fd], [], [], 30.0)
        number = os.read(read_fd, 64).decode().strip() if ready else ""
        if not number:
            pytest.fail("Xvfb did not report a display number within 30 s")
        yield f":{number}"
    finally:
        os.close(read_fd)
        proc.kill()
        proc.wait(timeout=30)

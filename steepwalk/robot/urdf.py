"""Where the HyQ description shipped by ``example-robot-data`` lives on disk.

The single source of truth for the robot is ``hyq_no_sensors.urdf`` of the PyPI package
``example-robot-data`` (``hyq_description``, Apache-2.0). Both the Pinocchio model and the
generated MuJoCo model are built from it.
"""

from __future__ import annotations

import functools
from importlib import metadata
from pathlib import Path

_RELATIVE = Path("cmeel.prefix/share/example-robot-data/robots/hyq_description")


@functools.cache
def hyq_description_dir() -> Path:
    """Return the ``hyq_description`` folder of the installed ``example-robot-data``.

    Raises:
        FileNotFoundError: if the package is missing or does not ship HyQ.
    """
    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError as exc:  # pragma: no cover - install problem
        raise FileNotFoundError(
            "the PyPI package 'example-robot-data' is not installed; `pip install steepwalk` "
            "brings it (it ships the HyQ URDF)"
        ) from exc
    path = Path(str(dist.locate_file(_RELATIVE)))
    if not (path / "robots" / "hyq_no_sensors.urdf").is_file():  # pragma: no cover
        raise FileNotFoundError(f"example-robot-data is installed but {path} has no HyQ URDF")
    return path


def hyq_urdf_path() -> Path:
    """Path of the HyQ URDF (``hyq_no_sensors.urdf``)."""
    return hyq_description_dir() / "robots" / "hyq_no_sensors.urdf"


def resolve_package_uri(uri: str) -> Path:
    """Map a ``package://example-robot-data/...`` mesh URI of the URDF to a file path."""
    prefix = "package://example-robot-data/robots/hyq_description/"
    if not uri.startswith(prefix):
        raise ValueError(f"unexpected mesh URI {uri!r}; expected it to start with {prefix!r}")
    return hyq_description_dir() / uri[len(prefix) :]

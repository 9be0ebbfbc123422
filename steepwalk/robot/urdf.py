"""Where the robot descriptions shipped by ``example-robot-data`` live on disk.

The single source of truth for every robot is its URDF in the PyPI package
``example-robot-data`` (Apache-2.0 for the package; each ``*_description`` folder keeps its
vendor's licence file). Both the Pinocchio model and the generated MuJoCo model are built from
it. HyQ's is ``hyq_description/robots/hyq_no_sensors.urdf``.
"""

from __future__ import annotations

import functools
from importlib import metadata
from pathlib import Path

_ROBOTS = Path("cmeel.prefix/share/example-robot-data/robots")
_PACKAGE_PREFIX = "package://example-robot-data/robots/"


@functools.cache
def robots_dir() -> Path:
    """Return the ``robots`` folder of the installed ``example-robot-data``.

    Raises:
        FileNotFoundError: if the package is missing.
    """
    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError as exc:  # pragma: no cover - install problem
        raise FileNotFoundError(
            "the PyPI package 'example-robot-data' is not installed; `pip install steepwalk` "
            "brings it (it ships the robots' URDFs)"
        ) from exc
    path = Path(str(dist.locate_file(_ROBOTS)))
    if not path.is_dir():  # pragma: no cover
        raise FileNotFoundError(f"example-robot-data is installed but has no folder {path}")
    return path


def urdf_path(package: str, relative: str) -> Path:
    """Path of a URDF of ``example-robot-data``: ``robots/<package>/<relative>``.

    Raises:
        FileNotFoundError: if the file is not there.
    """
    path = robots_dir() / package / relative
    if not path.is_file():  # pragma: no cover - guards an example-robot-data change
        raise FileNotFoundError(f"example-robot-data is installed but has no {path}")
    return path


def hyq_description_dir() -> Path:
    """Return the ``hyq_description`` folder of the installed ``example-robot-data``."""
    return robots_dir() / "hyq_description"


def hyq_urdf_path() -> Path:
    """Path of the HyQ URDF (``hyq_no_sensors.urdf``)."""
    return urdf_path("hyq_description", "robots/hyq_no_sensors.urdf")


def resolve_package_uri(uri: str) -> Path:
    """Map a ``package://example-robot-data/robots/...`` mesh URI of a URDF to a file path."""
    if not uri.startswith(_PACKAGE_PREFIX):
        raise ValueError(
            f"unexpected mesh URI {uri!r}; expected it to start with {_PACKAGE_PREFIX!r}"
        )
    return robots_dir() / uri[len(_PACKAGE_PREFIX) :]

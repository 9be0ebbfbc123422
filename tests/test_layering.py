"""Every import in the package points down the layers (read with ``ast``, function bodies too).

The order, lowest first: the shared basics (``steepwalk/*.py`` but the CLI: terrain geometry,
small maths, errors, validation helpers, physical constants) -> ``robot`` -> ``sim`` ->
``estimation`` -> ``planning`` -> ``control`` -> ``identification`` -> ``experiments`` ->
``viz`` -> the CLI (with ``steepwalk/api.py``, the public Python API). A module may import
its own layer and any layer below it, never one above.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "steepwalk"

LAYERS: tuple[str, ...] = (
    "basics",
    "robot",
    "sim",
    "estimation",
    "planning",
    "control",
    "identification",
    "experiments",
    "viz",
    "cli",
)
"""The layers, lowest first."""

BASICS: frozenset[str] = frozenset(
    {"__init__", "terrain", "shaped_terrain", "smallmath", "errors", "validation", "physics"}
)
"""Top-level modules of the shared-basics layer (``steepwalk/<name>.py``)."""

CLI_LEVEL: frozenset[str] = frozenset({"api"})
"""Top-level modules at the CLI's level, which may import any layer (the public Python API)."""


def layer_of(module: str) -> str:
    """The layer of a dotted ``steepwalk...`` module name.

    Raises:
        ValueError: a top-level module the layering does not place (add it to a layer).
    """
    parts = module.split(".")
    assert parts[0] == "steepwalk", module
    if len(parts) == 1 or parts[1] in BASICS:
        return "basics"
    if parts[1] in CLI_LEVEL:
        return "cli"
    if parts[1] in LAYERS:
        return parts[1]
    raise ValueError(f"steepwalk.{parts[1]} is in no layer: place it in tests/test_layering.py")


def _module_name(path: Path) -> tuple[str, bool]:
    """Dotted name of a file of the package, and whether it is a package's ``__init__``."""
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    is_pkg = parts[-1] == "__init__"
    if is_pkg:
        parts = parts[:-1]
    return ".".join(parts), is_pkg


def imported_modules(source: str, module: str, is_package: bool) -> list[tuple[int, str]]:
    """``(line, dotted target)`` of every ``steepwalk`` import in ``source``, nested ones too.

    Relative imports are resolved against ``module``; ``from steepwalk.x import y`` counts as
    an import of ``steepwalk.x.y`` when ``y`` may be a submodule (what matters is the layer).
    """
    package = module if is_package else module.rpartition(".")[0]
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            found += [(node.lineno, f"{target}.{a.name}") for a in node.names]
    return [(line, t) for line, t in found if t == "steepwalk" or t.startswith("steepwalk.")]


def upward_imports(source: str, module: str, is_package: bool = False) -> list[str]:
    """Each import statement in ``source`` (of ``module``) that reaches a higher layer."""
    here = LAYERS.index(layer_of(module))
    bad: dict[int, list[str]] = {}
    for line, target in imported_modules(source, module, is_package):
        # `from steepwalk.robot import legs` names steepwalk.robot.legs; a name that is not a
        # module (a function) only makes the target one level too deep, in the same layer.
        if LAYERS.index(layer_of(target)) > here:
            bad.setdefault(line, []).append(target)
    return [
        f"{module.replace('.', '/')}{'/__init__' if is_package else ''}.py:{line} imports "
        f"{', '.join(targets)} (layer {layer_of(targets[0])}) from layer {LAYERS[here]}"
        for line, targets in sorted(bad.items())
    ]


def _package_files() -> list[Path]:
    return sorted(PACKAGE.rglob("*.py"))


def test_no_import_points_up():
    """No module of the package imports from a layer above its own (file, line and target)."""
    bad = []
    for path in _package_files():
        module, is_pkg = _module_name(path)
        bad += upward_imports(path.read_text(), module, is_pkg)
    assert not bad, "upward imports:\n" + "\n".join(bad)


def test_every_module_has_a_layer():
    """Every module of the package sits in a layer (a new top-level module must be placed)."""
    for path in _package_files():
        layer_of(_module_name(path)[0])


@pytest.mark.parametrize(
    ("source", "module", "expected"),
    [
        ("from steepwalk.experiments.config import X", "steepwalk.robot.mjcf", 1),
        ("def f():\n    import steepwalk.control.wbc\n", "steepwalk.sim.backend", 1),
        ("from ..control import wbc", "steepwalk.planning.static_walk", 1),
        ("from steepwalk import cli", "steepwalk.errors", 1),
        ("from steepwalk.robot.legs import LEGS", "steepwalk.control.wbc", 0),
        ("from . import gait", "steepwalk.planning.static_walk", 0),
        ("import numpy", "steepwalk.terrain", 0),
        ("from steepwalk.api import solve_grf", "steepwalk.control.wbc", 1),
        ("from steepwalk.experiments.runner import run_scenario", "steepwalk.api", 0),
    ],
)
def test_the_check_finds_upward_imports(source, module, expected):
    """The checker flags top-level, nested, relative and package-level upward imports only."""
    assert len(upward_imports(source, module)) == expected

"""Every ```python block of docs/api.md runs as it stands (so the page cannot drift)."""

import re
from pathlib import Path

import pytest

DOC = Path(__file__).resolve().parents[1] / "docs" / "api.md"

BLOCK = re.compile(r"^```python\n(.*?)^```", re.DOTALL | re.MULTILINE)


def python_blocks(text: str) -> list[str]:
    """The bodies of the ```python fenced blocks of a Markdown text, in order."""
    return BLOCK.findall(text)


def test_the_extractor_finds_python_blocks_only():
    """Only ```python fences count; other fences (text, bash) are not code to run."""
    text = "a\n```python\nx = 1\n```\n```text\nnot code\n```\n```python\ny = 2\n```\n"
    assert python_blocks(text) == ["x = 1\n", "y = 2\n"]


BLOCKS = python_blocks(DOC.read_text())


def test_the_page_has_its_examples():
    """docs/api.md has a runnable block for each entry point it documents."""
    code = "\n".join(BLOCKS)
    for name in ("run_scenario", "solve_grf", "WholeBodyController", "make_backend", "run_sweep"):
        assert name in code, name


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_block_runs(index, tmp_path, monkeypatch, capsys):
    """Block ``index`` of docs/api.md runs without error in a fresh namespace."""
    monkeypatch.chdir(tmp_path)
    code = compile(BLOCKS[index], f"docs/api.md block {index}", "exec")
    exec(code, {"__name__": "__main__"})  # noqa: S102 - the page's own code, on purpose
    assert capsys.readouterr().out  # every block shows what it computed

"""Helpers of the command-line tests: bad input exits 2 with a message, before anything runs."""

import pytest

from steepwalk.cli import main


@pytest.fixture
def cli_error(capsys):
    """``cli_error(argv)``: run ``steepwalk argv``, assert exit code 2, return the message."""

    def run(argv: list[str]) -> str:
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.startswith("steepwalk: error: ")
        return err.removeprefix("steepwalk: error: ").strip()

    return run


@pytest.fixture
def argparse_error(capsys):
    """``argparse_error(argv)``: a value argparse itself refuses (exit 2), its message."""

    def run(argv: list[str]) -> str:
        with pytest.raises(SystemExit) as exc:
            main(argv)
        assert exc.value.code == 2
        return capsys.readouterr().err

    return run


@pytest.fixture
def must_not_run(monkeypatch):
    """``must_not_run(module, name)``: replace a library entry point by one that fails."""

    def patch(module, name: str) -> None:
        def fail(*args, **kwargs):
            raise AssertionError(f"{name} ran although an argument was bad")

        monkeypatch.setattr(module, name, fail)

    return patch

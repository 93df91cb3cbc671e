"""Shared fixtures: the CLI binary built from the same tree, run with --json."""

from __future__ import annotations

import json
import os
import signal
import subprocess
from pathlib import Path
from typing import Any, List

import pytest

REPO = Path(__file__).resolve().parents[2]


def _cli_path() -> Path:
    """The `wipinch` binary: $WIPINCH_CLI, else the dev build in $CARGO_TARGET_DIR or target/
    (CI's test stage built it), else built here."""
    if os.environ.get("WIPINCH_CLI"):
        return Path(os.environ["WIPINCH_CLI"])
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    path = target / "debug" / "wipinch"
    if not path.exists():
        subprocess.run(
            ["cargo", "build", "--locked", "--bin", "wipinch"], cwd=REPO, check=True
        )
    return path


class Cli:
    """Runs the CLI and parses what it prints."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def run(self, *args: str, check: bool = True) -> subprocess.CompletedProcess:
        done = subprocess.run(
            [str(self.path), *args], capture_output=True, text=True, cwd=REPO
        )
        if check and done.returncode != 0:
            raise AssertionError(f"wipinch {' '.join(args)}: exit {done.returncode}: {done.stderr}")
        return done

    def json(self, *args: str) -> Any:
        return json.loads(self.run(*args, "--json").stdout)

    def error(self, *args: str) -> str:
        """The one-line message of a refused command (exit 2), without `error: `."""
        done = self.run(*args, check=False)
        assert done.returncode == 2, (done.returncode, done.stdout, done.stderr)
        line = done.stderr.strip().splitlines()[-1]
        return line.removeprefix("error: ")


@pytest.fixture(scope="session")
def cli() -> Cli:
    return Cli(_cli_path())


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


def tail(message: str) -> str:
    """What a message says after the name of the flag or parameter it is about (`--mu2 <MU2>':`
    on the command line, `mu2:` in Python)."""
    for sep in ("': ", ": "):
        if sep in message:
            return message.split(sep, 1)[1]
    return message


def without(d: dict, keys: List[str]) -> dict:
    return {k: v for k, v in d.items() if k not in keys}


@pytest.fixture
def sigint_raises():
    """SIGINT raises KeyboardInterrupt in the main thread, as in an interactive session, even
    where the process was started with SIGINT ignored (a background job of a script)."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)

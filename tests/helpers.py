"""Small helpers for tests: write networks to temporary files, run the pipeline on text."""

from __future__ import annotations

import textwrap
from pathlib import Path

from ib2c.designer.check import CheckResult, check_network
from ib2c.designer.resolve import BuildResult, build

FIXTURES = Path(__file__).parent / "fixtures"


def write(directory: Path, name: str, text: str) -> Path:
    """Write dedented `text` to `directory/name` (creating folders) and return the path."""
    path = directory / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text).lstrip("\n"))
    return path


def build_text(directory: Path, text: str, name: str = "net.yaml") -> BuildResult:
    """Resolve a network given as text."""
    return build(write(directory, name, text))


def check_text(directory: Path, text: str, name: str = "net.yaml") -> CheckResult:
    """Check a network given as text."""
    return check_network(write(directory, name, text))


def codes(result) -> list[tuple[str, int]]:
    """(code, line) of every diagnostic."""
    return [(d.code, d.line) for d in result.diagnostics]


HEADER = "ib2c: 1\nnetwork: t\n"

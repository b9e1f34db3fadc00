"""The spec's acceptance fixtures: each gives exactly what its header comment says."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from ib2c.designer.check import check_network
from tests.helpers import FIXTURES

FILES = sorted(FIXTURES.rglob("*.yaml"))


def expectation(path: Path) -> tuple[str, set[int]] | None:
    """('clean', {}) or (FAMILY, {lines}) from the `# expect:` header."""
    for line in path.read_text().splitlines()[:3]:
        match = re.match(r"#\s*expect:\s*(\S+)(?:\s+at\s+([\d|]+))?", line)
        if match:
            family, lines = match.group(1), match.group(2)
            return family, {int(n) for n in lines.split("|")} if lines else set()
    return None


def test_every_fixture_has_an_expectation():
    assert FILES and all(expectation(p) for p in FILES)


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(FIXTURES)))
def test_fixture(path):
    family, lines = expectation(path)
    result = check_network(path)
    if family == "clean":
        assert not result.errors, [d.location + " " + d.message for d in result.errors]
    else:
        matching = [d for d in result.errors if d.code.startswith(family) and d.line in lines]
        assert matching, [f"{d.code} {d.location} {d.message}" for d in result.diagnostics]

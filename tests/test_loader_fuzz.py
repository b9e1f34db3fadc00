"""Fuzzing the loader and resolver: whatever the bytes, a diagnostic and never a traceback."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ib2c.designer.check import check_network
from ib2c.designer.diagnostics import Diagnostic
from tests.helpers import FIXTURES

SEEDS = [p.read_text() for p in sorted(FIXTURES.glob("*.yaml"))]
TOKENS = [":", "-", "[", "]", "{", "}", ",", "&a", "*a", "!!python/object", "'", '"', "#",
          "\t", "  ", "\n", "group: groups/safety.yaml", "stimulation: group", "delay: 1",
          "from:", "1e999", "nan", "-0", "(", ")", "**", "/", "__import__", "select(",
          "iota", "rating", "activity", "fuse: [v]", "fusion: weighted_sum", "ib2c: 1",
          "\x00", "\ufeff", "ü", "~", "null", "<<: *a"]

_DIR = Path(tempfile.mkdtemp(prefix="ib2c-fuzz-"))
(_DIR / "groups").mkdir()
(_DIR / "groups" / "safety.yaml").write_text((FIXTURES / "groups" / "safety.yaml").read_text())


def run(data: bytes) -> list[Diagnostic]:
    path = _DIR / "net.yaml"
    path.write_bytes(data)
    result = check_network(path)
    lines = max(1, data.count(b"\n") + 1)
    for d in result.diagnostics:
        assert d.code[0] in "EPW" and d.message
        if d.file == str(path):
            assert 1 <= d.line <= lines + 1 and d.column >= 1, d
    return result.diagnostics


@st.composite
def mutated(draw):
    text = draw(st.sampled_from(SEEDS))
    for _ in range(draw(st.integers(1, 4))):
        position = draw(st.integers(0, len(text)))
        choice = draw(st.integers(0, 3))
        if choice == 0:
            end = min(len(text), position + draw(st.integers(1, 30)))
            text = text[:position] + text[end:]
        elif choice == 1:
            text = text[:position] + draw(st.sampled_from(TOKENS)) + text[position:]
        elif choice == 2:
            lines = text.splitlines(keepends=True)
            if lines:
                k = draw(st.integers(0, len(lines) - 1))
                lines.insert(k, lines[draw(st.integers(0, len(lines) - 1))])
                text = "".join(lines)
        else:
            text = text[:position] + draw(st.text(max_size=8)) + text[position:]
    return text.encode("utf-8", "surrogatepass")


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_mutated_fixtures_never_raise(data):
    run(data)


@settings(max_examples=150, deadline=None)
@given(st.binary(max_size=512))
def test_random_bytes_never_raise(data):
    diagnostics = run(data)
    assert diagnostics


identifier = st.from_regex(r"[a-z_][a-z0-9_]{0,6}", fullmatch=True)
scalar = st.one_of(st.integers(-3, 3), st.floats(allow_nan=True), st.booleans(), st.none(),
                   identifier, st.sampled_from(["iota", "1", "a.b", "x.derived.y", "group"]))
documents = st.recursive(scalar, lambda inner: st.lists(inner, max_size=4)
                         | st.dictionaries(identifier | st.sampled_from(
                             ["stimulation", "inhibition", "outputs", "rating", "activity",
                              "fusion", "channels", "fuse", "inputs", "params", "state",
                              "group", "skill", "derived", "from", "delay"]),
                             inner, max_size=5), max_leaves=25)


@settings(max_examples=200, deadline=None)
@given(behaviours=st.dictionaries(identifier, documents, max_size=4),
       inputs=st.dictionaries(identifier, documents, max_size=3))
def test_structured_documents_never_raise(behaviours, inputs):
    import json

    text = json.dumps({"ib2c": 1, "network": "fuzz", "inputs": inputs,
                       "behaviours": behaviours}, allow_nan=True)
    run(text.encode())

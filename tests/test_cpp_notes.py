"""The C++ header's notes on inputs, outputs and params: unit, range, doc and source line."""

from __future__ import annotations

import re
from pathlib import Path

from ib2c.codegen.cpp_notes import comment_text
from ib2c.codegen.naming import cpp_file_base
from ib2c.codegen.writer import render
from tests.test_codegen_support import ROOT, load_ir

FLAGSHIP = ROOT / "examples" / "05_flagship_explorer" / "network.yaml"


def _struct(header: str, name: str) -> str:
    match = re.search(rf"^struct {name} \{{\n(.*?)^\}};", header, re.MULTILINE | re.DOTALL)
    assert match is not None, name
    return match.group(1)


def _note_of(body: str, key: str) -> str:
    """The note lines above the member whose trailing comment names `key`, joined."""
    lines = body.splitlines()
    at = next(k for k, line in enumerate(lines) if line.endswith(f"  // {key}"))
    above = []
    for line in reversed(lines[:at]):
        if not line.startswith("  /// "):
            break
        above.insert(0, line[len("  /// "):])
    return " ".join(above)


def test_every_input_output_and_param_carries_its_unit_range_doc_and_line():
    ir = load_ir(FLAGSHIP)
    header = render(ir, "cpp")[f"{cpp_file_base(ir.name)}.hpp"]
    name = Path(FLAGSHIP).name
    inputs, outputs, params = (_struct(header, s) for s in ("Inputs", "Outputs", "Params"))
    for i in ir.inputs:
        note = _note_of(inputs, i.name)
        assert f"({name}:{i.pos.line})" in note
        if i.unit:
            assert note.startswith(f"[{i.unit}]")
        if i.bounds:
            assert f"in [{i.bounds[0]:g}, {i.bounds[1]:g}]" in note
        assert comment_text(i.doc) in note
    for o in ir.outputs:
        assert f"({name}:{o.pos.line})" in _note_of(outputs, o.name)
    for p in ir.params:
        note = _note_of(params, p.key)
        assert f"({name}:{p.pos.line})" in note
        assert ("tunable in [" in note) == (p.range is not None)
    for body in (inputs, outputs, params):
        assert max(len(line) for line in body.splitlines()) <= 100


def test_free_text_cannot_leave_the_comment():
    for text in ("end */ here", "line \\", "a\nb", "??/", "\x00\x7f\u00fc"):
        safe = comment_text(text)
        assert "*/" not in safe and "\\" not in safe and "\n" not in safe and "??" not in safe
        assert all(0x20 <= ord(c) < 0x7F for c in safe)

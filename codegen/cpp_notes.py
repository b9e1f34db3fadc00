"""What the header says about each input, output and param: unit, range, doc and source line.

The doc and the file name are free text, so they pass through `comment_text`, which keeps
printable ASCII that cannot end a comment or continue it onto the next line; the notes are
wrapped so that no line of the header exceeds 100 columns.
"""

from __future__ import annotations

import dataclasses
import textwrap
from pathlib import Path

from ib2c.designer.ir import NetworkIR

WIDTH = 100 - len("  /// ")
"""Columns of a note line after the struct member's indentation and `/// `."""


def comment_text(text: str) -> str:
    r"""`text` made safe for a `//` or `/* */` comment of generated code.

    Every character outside printable ASCII becomes `?`, a backslash `/` (at a line's end it
    would continue the comment onto the next), `*/` and `??` are split.

    >>> comment_text("a */ b \\ c\nd")
    'a * / b / c d'
    """
    safe = "".join(c if 0x20 <= ord(c) < 0x7F else ("" if c == "\r" else " " if c in "\n\t"
                                                     else "?") for c in text)
    safe = safe.replace("\\", "/").replace("*/", "* /")
    while "??" in safe:
        safe = safe.replace("??", "? ?")
    return " ".join(safe.split())


def _number(value: float) -> str:
    return repr(float(value)).removesuffix(".0")


def _note(unit: str | None, bounds: str, doc: str, file: str, line: int) -> tuple[str, ...]:
    words = [f"[{unit}]"] if unit else []
    words += [bounds] if bounds else []
    text = ", ".join(words) + (": " if words and doc else "") + doc
    text += f" ({Path(file).name}:{line})" if text else f"{Path(file).name}:{line}"
    return tuple(textwrap.wrap(comment_text(text), WIDTH, break_on_hyphens=False))


def _range(bounds: tuple[float, float] | None, within: str) -> str:
    if bounds is None:
        return ""
    return f"{within} [{_number(bounds[0])}, {_number(bounds[1])}]"


def annotate(model, ir: NetworkIR):
    """The C++ view-model with notes on its inputs, outputs and params."""
    inputs = {i.name: _note(i.unit, _range(i.bounds, "in"), i.doc, i.pos.file, i.pos.line)
              for i in ir.inputs}
    outputs = {o.name: _note(o.unit, "", "", o.pos.file, o.pos.line) for o in ir.outputs}
    params = {p.key: _note(p.unit, _range(p.range, "tunable in") or "proven at this value",
                           "", p.pos.file, p.pos.line) for p in ir.params}

    def noted(fields, notes):
        return tuple(dataclasses.replace(f, note=notes.get(f.key, ())) for f in fields)

    return dataclasses.replace(model, inputs=noted(model.inputs, inputs),
                               outputs=noted(model.outputs, outputs),
                               params=noted(model.params, params))

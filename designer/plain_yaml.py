r"""Plain YAML: expressions with commas inside flow collections, found and rewritten quoted.

In `{omega: clamp(2 * e, -1.5, 1.5)}` every other YAML tool reads the commas as separators
(a key `-1.5`, a key `1.5)`); the loader joins the pieces back and warns (`E109`), and
`plain_text` writes each such expression as a double-quoted string, which every tool reads as
the designer does. Nothing else of the file changes: comments, order and layout stay.

>>> from ib2c.designer.yaml_source import parse_text
>>> doc = parse_text("outputs: {v: clamp(x, -1, 1), w: 0}  # note\n", "n.yaml")
>>> print(plain_text(doc), end="")
outputs: {v: "clamp(x, -1, 1)", w: 0}  # note
>>> [(d.code, d.severity.value, d.line, d.column) for d in dialect_diagnostics(doc)]
[('E109', 'warning', 1, 14)]
"""

from __future__ import annotations

import json

from ib2c.designer.diagnostics import Diagnostic, Severity
from ib2c.designer.yaml_source import YamlDocument

HINT = ("YAML splits it at its commas: quote it (`\"clamp(x, -1, 1)\"`) or write the mapping "
        "in block style; `ib2c fmt FILE` rewrites the file")


def dialect_diagnostics(document: YamlDocument) -> list[Diagnostic]:
    """An `E109` warning at every expression joined back from pieces YAML split."""
    found = []
    for start, end in document.rejoined:
        line = document.text.count("\n", 0, start) + 1
        column = start - (document.text.rfind("\n", 0, start) + 1) + 1
        written = document.text[start:end]
        found.append(Diagnostic(
            "E109", Severity.WARNING, document.file, line, column,
            f"`{written[:80]}` has commas inside a flow collection; it is not plain YAML",
            HINT, length=max(1, min(end - start, len(written.split("\n")[0])))))
    return found


def plain_text(document: YamlDocument) -> str:
    """The file's text with every joined-back expression written as a double-quoted string."""
    text = document.text
    pieces = []
    done = 0
    for start, end in sorted(document.rejoined):
        # JSON's string escapes are YAML's double-quoted ones.
        pieces += [text[done:start], json.dumps(text[start:end], ensure_ascii=False)]
        done = end
    return "".join(pieces) + text[done:]

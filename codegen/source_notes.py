"""Where each node of a generated controller comes from: YAML file:line and its expressions.

Every block of generated code opens with a comment naming the node; these notes follow it:
the file and line the node is written at and, for an expression behaviour, each of its
expressions as written (outputs, rating, activity, derived activities, next state). The
expressions are free text from the YAML file, so they pass through `comment_text` (nothing
can end the comment or continue it onto the next line) and are wrapped to the width given.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

from ib2c.codegen.cpp_notes import comment_text
from ib2c.designer.ir import ExpressionBehaviour, ExprField


def _expressions(node: ExpressionBehaviour) -> list[tuple[str, ExprField]]:
    return ([(name, field) for name, field in node.outputs]
            + [("rating", node.rating), ("activity", node.activity)]
            + [(name, field) for name, field in node.derived]
            + [(f"{state.name} next", state.next) for state in node.state])


def source_notes(node, width: int) -> tuple[str, ...]:
    """Comment lines (without the comment marker) on where `node` is written, each <= width.

    >>> from ib2c.designer.diagnostics import SourcePosition
    >>> from types import SimpleNamespace
    >>> source_notes(SimpleNamespace(pos=SourcePosition("/x/net.yaml", 12, 3)), 40)
    ('net.yaml:12',)
    """
    lines = [comment_text(f"{Path(node.pos.file).name}:{node.pos.line}")]
    if isinstance(node, ExpressionBehaviour):
        for name, field in _expressions(node):
            lines += textwrap.wrap(comment_text(f"{name} = {field.text}"), width,
                                   subsequent_indent="    ", break_on_hyphens=False)
    return tuple(lines)

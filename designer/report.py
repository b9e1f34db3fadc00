"""Diagnostics printed for people (like a compiler) and for machines (JSON, spec §4).

>>> from ib2c.designer.diagnostics import Diagnostic, Severity
>>> d = Diagnostic("E102", Severity.ERROR, "n.yaml", 2, 3, "unknown key `rate`",
...                "did you mean `rating`?", 4)
>>> print(human([d], {"n.yaml": ["ib2c: 1", "  rate: 0"]}))
n.yaml:2:3: error[E102]: unknown key `rate`
    2 |   rate: 0
      |   ^^^^
      = hint: did you mean `rating`?
<BLANKLINE>
1 error
"""

from __future__ import annotations

import json
import unicodedata
from collections.abc import Mapping, Sequence

from ib2c.designer.diagnostics import Diagnostic, Severity


def visible(text: str, limit: int | None = None) -> str:
    r"""`text` safe to print on a terminal, at most `limit` characters.

    Control and format characters (escape sequences, carriage returns, bidirectional
    overrides) are written as escapes.

    >>> print(visible("x\x1b[2J\u202e"), visible("abcdef", limit=3))
    x\x1b[2J\u202e abc…
    """
    cut = text if limit is None or len(text) <= limit else text[:limit]
    if cut.isprintable():  # the common case, at C speed
        shown = cut
    else:
        shown = "".join(_escape(c) if c != "\t" and unicodedata.category(c) in _HIDDEN else c
                        for c in cut)
    return shown + ("…" if cut is not text else "")


SHOWN = 2000  # characters of a message, hint or note at most
WINDOW = 160  # characters of a source line around the column

_HIDDEN = frozenset({"Cc", "Cf", "Cs", "Co", "Cn", "Zl", "Zp"})


def _escape(c: str) -> str:
    code = ord(c)
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}" if code < 0x10000 \
        else f"\\U{code:08x}"


def human(diagnostics: Sequence[Diagnostic], sources: Mapping[str, Sequence[str]],
          color: bool = False) -> str:
    """Compiler-style text: location, severity and code, message, source line, caret, hint."""
    paint = _painter(color)
    blocks = []
    for d in diagnostics:
        head = f"{paint('bold', visible(d.location, SHOWN))}: " \
               f"{paint(d.severity.value, d.severity.value)}[{d.code}]: " \
               f"{visible(d.message, SHOWN)}"
        lines = [head]
        source = sources.get(d.file)
        if source is not None and 1 <= d.line <= len(source):
            line = source[d.line - 1].rstrip("\n")
            # A long line is shown as a window around the column, so a caret still points.
            start = max(0, min(d.column - 1 - WINDOW // 3, len(line) - WINDOW))
            prefix = "…" if start > 0 else ""
            text = prefix + visible(line[start:start + WINDOW]) \
                + ("…" if start + WINDOW < len(line) else "")
            column = d.column - start + len(prefix)
            gutter = f"{d.line:>5}"
            width = max(1, min(d.length, max(1, len(text) - column + 1)))
            lines.append(f"{gutter} | {text}")
            lines.append(f"{' ' * len(gutter)} | {' ' * (column - 1)}"
                         f"{paint(d.severity.value, '^' * width)}")
        if d.counterexample is not None:
            lines.append(f"      = counterexample: {visible(d.counterexample.describe(), SHOWN)}")
        if d.hint:
            lines.append(f"      = hint: {visible(d.hint, SHOWN)}")
        for file, line, column, text in d.related:
            lines.append(f"      = note: {visible(file, SHOWN)}:{line}:{column}: "
                         f"{visible(text, SHOWN)}")
        blocks.append("\n".join(lines))
    blocks.append(summary(diagnostics))
    return "\n\n".join(blocks)


def summary(diagnostics: Sequence[Diagnostic]) -> str:
    """`2 errors, 1 warning`, or `clean`."""
    counts = {s: sum(1 for d in diagnostics if d.severity is s) for s in Severity}
    parts = [f"{n} {s.value}{'s' if n != 1 else ''}" for s, n in counts.items() if n]
    return ", ".join(parts) if parts else "clean"


def as_json(diagnostics: Sequence[Diagnostic]) -> str:
    """`{"diagnostics": [...]}` with the keys of spec §4."""
    return json.dumps({"diagnostics": [d.to_json() for d in diagnostics]}, indent=2)


_COLORS = {"error": "31;1", "warning": "33;1", "note": "36;1", "bold": "1"}


def _painter(color: bool):
    def paint(style: str, text: str) -> str:
        return f"\x1b[{_COLORS[style]}m{text}\x1b[0m" if color else text

    return paint

r"""Hints for YAML syntax errors the parser words in its own terms.

The parser reports where it gave up, often a line after the one at fault; for indentation, the
usual fault, the hint names the line whose indentation no other line of the file shares.

>>> text = "a:\n  b: 1\n   c: 2\n  d: 3\n"
>>> indentation_hint(text, 3)
'line 3 is indented 3 spaces, which no other line is: keys of one mapping line up (2 spaces?)'
>>> indentation_hint("a:\n\tb: 1\n", 2)
'YAML indents with spaces, not tabs: replace the tab on line 2'
>>> alias_hint("a: &range [0, 8]\nb: *rnage\n", 2, 4)
'did you mean `*range`? (anchored `&range` on line 1)'
"""

from __future__ import annotations

import difflib
import re

LOOK_BACK = 4  # lines above the reported one that may hold the fault


def indentation_hint(text: str, line: int) -> str | None:
    """A hint when a syntax error near `line` (1-based) looks like an indentation fault."""
    lines = text.splitlines()
    tabbed = [k + 1 for k in range(max(0, line - LOOK_BACK - 1), min(line, len(lines)))
              if "\t" in lines[k][:len(lines[k]) - len(lines[k].lstrip())]]
    if tabbed:
        return f"YAML indents with spaces, not tabs: replace the tab on line {tabbed[-1]}"
    written = [(k + 1, len(ln) - len(ln.lstrip(" "))) for k, ln in enumerate(lines)
               if ln.strip() and not ln.lstrip().startswith("#")]
    counts: dict[int, int] = {}
    for _, indent in written:
        counts[indent] = counts.get(indent, 0) + 1
    for number, indent in reversed(written):
        if not line - LOOK_BACK <= number <= line:
            continue
        # Its siblings are most likely the lines after it, which the parser could not place.
        after = [other for k, other in written if k > number]
        if counts[indent] == 1 and after:
            return (f"line {number} is indented {indent} spaces, which no other line is: "
                    f"keys of one mapping line up ({after[0]} spaces?)")
    return None


_ANCHOR = re.compile(r"&([^\s,\[\]{}]+)")


def alias_hint(text: str, line: int, column: int) -> str | None:
    """For an undefined alias at `line`, `column` (1-based): the anchor it likely misspells."""
    lines = text.splitlines()
    if not 0 < line <= len(lines):
        return None
    written = re.match(r"\*([^\s,\[\]{}]+)", lines[line - 1][column - 1:])
    anchors: dict[str, int] = {}
    for number, text_line in enumerate(lines[:line], start=1):
        for anchor in _ANCHOR.findall(text_line):
            anchors.setdefault(anchor, number)
    if not anchors:
        return "an alias `*NAME` repeats a node anchored `&NAME` above it; no anchor is above"
    close = difflib.get_close_matches(written.group(1), sorted(anchors), n=1, cutoff=0.5) \
        if written else []
    if close:
        return f"did you mean `*{close[0]}`? (anchored `&{close[0]}` on line {anchors[close[0]]})"
    listed = ", ".join(f"`&{name}`" for name in sorted(anchors))
    return f"an alias repeats a node anchored above it: {listed}"

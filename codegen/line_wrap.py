"""Generated code within 100 columns: long lines broken where both languages allow it.

A statement longer than LIMIT is broken after a comma, an opening bracket or before a binary
operator inside parentheses, brackets or braces (the depth carries over from the lines
before), so that both C++ and Python read the pieces as one statement; the pieces are indented
four columns more. Statements side by side (`a; b`) go on lines of their own (in Python a
one-line `if c: a; b` becomes a block), a Python tuple assignment is put in parentheses to be
broken, and a C++ string literal too long for the line is split into adjacent literals (the
compiler joins them) outside any escape sequence. Comment lines are rewrapped after their
marker; preprocessor lines and Python's triple-quoted strings are left as they are (their text
is wrapped where it is made).
"""

from __future__ import annotations

import re
import textwrap

LIMIT = 100
"""Columns of a line of generated code."""

_OPERATORS = (" + ", " - ", " * ", " / ", " && ", " || ", " and ", " or ", " if ", " else ",
              " ? ", " : ", " < ", " > ", " <= ", " >= ", " == ", " != ")
_WORD = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.")
_WORDS = re.compile(r"[A-Za-z0-9_.]+")
_LITERAL = {'"': re.compile(r'[^"\\]+'), "'": re.compile(r"[^'\\]+")}
"""The characters of a literal up to its closing quote or next escape."""
_SCANNED = {"cpp": ('"', "'", "//"), "python": ('"', "'", "#")}
"""What makes a bracket on a line not count (inside a literal or a comment)."""
_WINDOW = LIMIT + 2 + max(map(len, _OPERATORS))
"""Columns `_scan` reads for the break places of one piece: every place lies within LIMIT,
and the longest token it tests there (an operator) reaches this far."""


def wrap_code(text: str, language: str) -> str:
    """`text` with every line of code longer than LIMIT broken; `language` is cpp or python.

    >>> print(wrap_code("x = f(" + "a, " * 40 + "b)", "python"))  # doctest: +ELLIPSIS
    x = f(a, a, a, ..., a,
        a, a, ..., b)
    """
    lines, quoted, depth = [], "", 0
    marker = "//" if language == "cpp" else "#"
    for line in text.split("\n"):
        opening = _triple_quote(line) if language == "python" and not quoted else ""
        stripped = line.lstrip()
        if quoted or opening or stripped.startswith("#") and language == "cpp":
            lines.append(line)
            delimiter = quoted or opening
            if line.count(delimiter) % 2 == 1:  # opens or closes the triple-quoted string
                quoted = "" if quoted else delimiter
            continue
        if stripped.startswith(marker):
            lines += _comment(line, marker)
            continue
        if len(line) > LIMIT:
            lines += _broken(line, language, depth)
        else:
            lines.append(line)
        depth = _depth_after(line, language, depth)
    return "\n".join(lines)


def _depth_after(line: str, language: str, depth: int) -> int:
    """The bracket depth after `line`, from `depth` before it.

    Without quotes and comment markers every bracket counts, which `str.count` tells without
    `_scan`'s walk through the characters (most generated lines).
    """
    if any(mark in line for mark in _SCANNED[language]):
        return _scan(line, language, depth).depth
    return depth + sum(map(line.count, "([{")) - sum(map(line.count, ")]}"))


def _triple_quote(line: str) -> str:
    """The triple quote that comes first on the line, or ""."""
    found = [(line.find(q), q) for q in ('"""', "'''") if q in line]
    return min(found)[1] if found else ""


def _comment(line: str, marker: str) -> list[str]:
    if len(line) <= LIMIT:
        return [line]
    indent = line[:len(line) - len(line.lstrip())]
    text = line.lstrip()[len(marker):].strip()
    prefix = f"{indent}{marker} "
    return [prefix + piece for piece in textwrap.wrap(text, LIMIT - len(prefix),
                                                        break_on_hyphens=False)]


class _Scan:
    """Break places of a line: (column, depth there), string-literal splits, final depth."""

    def __init__(self) -> None:
        self.places: list[tuple[int, int]] = []
        self.splits: list[tuple[int, int]] = []
        self.statements: list[int] = []  # after `; ` at depth 0
        self.assignment = -1  # the ` = ` at depth 0
        self.colon = -1  # the first `: ` at depth 0
        self.commas = 0  # at depth 0
        self.depth = 0


def _scan(line: str, language: str, depth: int, indent: int = 0) -> _Scan:
    found = _Scan()
    quote, k, escaped = "", 0, 0
    splitting = language == "cpp"
    while k < len(line):
        c = line[k]
        if quote:
            if c == "\\":
                escaped = k + 4  # the longest escape, \ooo, stays in one piece
                k += 2
                continue
            if c == quote:
                quote = ""
                k += 1
                continue
            # The literal's plain characters at once; in a C++ string each is a split place.
            end = _LITERAL[quote].match(line, k).end()  # type: ignore[union-attr]
            if quote == '"' and splitting:
                found.splits += [(place, depth) for place in
                                 range(max(k, escaped, indent + 9), min(end, LIMIT - 1))]
            k = end
            continue
        if c in _WORD:  # a name or a number: nothing breaks inside it
            k = _WORDS.match(line, k).end()  # type: ignore[union-attr]
            continue
        if c in "\"'":
            quote = c
        elif line.startswith("//", k) and language == "cpp" or c == "#" and language == "python":
            break
        elif c in "([{":
            depth += 1
            if k + 1 <= LIMIT and line[k + 1:k + 2] not in (")", "]", "}"):
                found.places.append((k + 1, depth))
        elif c in ")]}":
            depth -= 1
        elif depth == 0 and line.startswith("; ", k):
            found.statements.append(k + 2)
        elif depth > 0 and line.startswith("; ", k) and k + 2 <= LIMIT and language == "cpp":
            found.places.append((k + 2, depth))
        elif depth == 0 and line.startswith(": ", k) and found.colon < 0:
            found.colon = k
        elif depth == 0 and c == ",":
            found.commas += 1
        elif depth == 0 and line.startswith(" = ", k) and found.assignment < 0:
            found.assignment = k
        elif depth > 0 and line.startswith(", ", k) and k + 2 <= LIMIT:
            found.places.append((k + 2, depth))
        elif depth > 0 and c == " " and k + 1 <= LIMIT and line.startswith(_OPERATORS, k):
            found.places.append((k + 1, depth))
        k += 1
    found.depth = depth
    return found


def _broken(line: str, language: str, depth: int) -> list[str]:
    margin = line[:len(line) - len(line.lstrip())]
    scan = _scan(line, language, depth, len(margin))
    compound = (language == "python" and line.lstrip().startswith(("if ", "elif ", "else:"))
                and scan.colon > 0)
    if depth == 0 and (scan.statements or compound):
        return _statements(line, language, margin, scan.statements, scan.colon)
    if (language == "python" and depth == 0 and scan.commas and scan.assignment > 0
            and not line.lstrip().startswith(("if ", "for ", "while ", "return "))):
        at = scan.assignment
        line = f"{margin}({line[len(margin):at]}) = ({line[at + 3:]})"
    indent = margin + "    "
    # What is left to break is `prefix + line[start:]`, never built: a line of a million
    # characters (a table of thousands of entries) was copied, and scanned from its start,
    # once per piece. A piece ends within LIMIT columns, so only that many are scanned.
    pieces, prefix, start = [], "", 0
    while len(prefix) + len(line) - start > LIMIT:
        head = prefix + line[start:start + _WINDOW - len(prefix)]
        scan = _scan(head, language, depth, len(indent))
        good = [(place, at) for place, at in scan.places if place > len(indent) + 8]
        if good:
            place, depth = good[-1]
            pieces.append(head[:place].rstrip())
            start += place - len(prefix)
            while start < len(line) and line[start].isspace():
                start += 1
            prefix = indent
        elif scan.splits:  # the head closes the literal, the tail opens the next one
            place, depth = scan.splits[-1]
            pieces.append(head[:place] + '"')
            start += place - len(prefix)
            prefix = indent + '"'
        else:
            break
    return [*pieces, prefix + line[start:]]


def _statements(line: str, language: str, margin: str, ends: list[int], colon: int
                ) -> list[str]:
    """The statements of a line, one a line, each broken further when still too long.

    A Python `if c: a; b` (its colon at `colon`) becomes the block of `if c:`.
    """
    lines, inner, start = [], margin, len(margin)
    if language == "python" and line.lstrip().startswith(("if ", "elif ", "else:")):
        head = line[:colon + 1]
        lines, inner, start = _broken(head, language, 0) if len(head) > LIMIT else [head], \
            margin + "    ", colon + 2
    cuts = [start, *(end for end in ends if end > start), len(line)]
    parts = [line[a:b].strip() for a, b in zip(cuts, cuts[1:], strict=False)]
    parts = [part.removesuffix(";") if language == "python" else part for part in parts]
    parts = [part for part in parts if part]
    for part in parts:
        text = inner + part
        lines += _broken(text, language, 0) if len(text) > LIMIT else [text]
    return lines

"""Generated code's line breaking: the same breaks as the plain algorithm, in linear time.

`line_wrap._broken` scans only a window of each piece and never copies the rest of a line,
`_scan` skips names, numbers and literals at once, and a line without quotes or comments has
its bracket depth counted; the reference here is the plain algorithm (every character in
turn, all of what is left, cut, repeat), which took minutes on the 2000-behaviour networks'
tables of thousands of entries.
"""

from __future__ import annotations

import random

import pytest

from ib2c.codegen import line_wrap
from ib2c.codegen.line_wrap import LIMIT, wrap_code

TOKENS = ("a", "bb", "abc_12", "x.y", "0.25e-3", "b1_exp.activity", "f(", ")", "[", "]", "{",
          "}", ", ", ",", " + ", " - ", " * ", " <= ", " == ", " && ", " ? ", " : ", "; ",
          " = ", ": ", '"', "'", "\\\\", "\\n", "//", "#", " ", "    ", " if ", " else ",
          " and ", " or ")


def _reference_scan(line: str, language: str, depth: int, indent: int = 0):
    """`_scan` as it was: every character in turn."""
    found = line_wrap._Scan()
    quote, k, escaped = "", 0, 0
    while k < len(line):
        c = line[k]
        if quote:
            if c == "\\":
                escaped = k + 4
                k += 2
                continue
            if c == quote:
                quote = ""
            elif (quote == '"' and language == "cpp" and k >= escaped
                  and indent + 8 < k < LIMIT - 1):
                found.splits.append((k, depth))
            k += 1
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
        elif depth > 0 and c == " " and k + 1 <= LIMIT and line.startswith(line_wrap._OPERATORS,
                                                                             k):
            found.places.append((k + 1, depth))
        k += 1
    found.depth = depth
    return found


def _reference_broken(line: str, language: str, depth: int) -> list[str]:
    """`_broken` as it was: each piece found by scanning the whole rest of the line."""
    margin = line[:len(line) - len(line.lstrip())]
    scan = _reference_scan(line, language, depth, len(margin))
    compound = (language == "python" and line.lstrip().startswith(("if ", "elif ", "else:"))
                and scan.colon > 0)
    if depth == 0 and (scan.statements or compound):
        return line_wrap._statements(line, language, margin, scan.statements, scan.colon)
    if (language == "python" and depth == 0 and scan.commas and scan.assignment > 0
            and not line.lstrip().startswith(("if ", "for ", "while ", "return "))):
        at = scan.assignment
        line = f"{margin}({line[len(margin):at]}) = ({line[at + 3:]})"
    indent = margin + "    "
    pieces, rest = [], line
    while len(rest) > LIMIT:
        scan = _reference_scan(rest, language, depth, len(indent))
        good = [(place, at) for place, at in scan.places if place > len(indent) + 8]
        if good:
            place, depth = good[-1]
            pieces.append(rest[:place].rstrip())
            rest = indent + rest[place:].lstrip()
        elif scan.splits:
            place, depth = scan.splits[-1]
            pieces.append(rest[:place] + '"')
            rest = indent + '"' + rest[place:]
        else:
            break
    return [*pieces, rest]


def _random_text(rng: random.Random) -> str:
    line = "".join(rng.choice(TOKENS) for _ in range(rng.randint(1, 400)))
    if rng.random() < 0.3:
        line = "    " * rng.randint(0, 4) + line
    return "\n".join([line, "x = (" + line, line]) if rng.random() < 0.2 else line


@pytest.mark.parametrize("language", ["cpp", "python"])
def test_the_breaks_are_those_of_scanning_every_rest_whole(language, monkeypatch) -> None:
    rng = random.Random(7)
    texts = [_random_text(rng) for _ in range(3000)]
    found = [wrap_code(text, language) for text in texts]
    # The reference scans every character, of every rest, and of every line for its depth.
    monkeypatch.setattr(line_wrap, "_broken", _reference_broken)
    monkeypatch.setattr(line_wrap, "_depth_after",
                        lambda line, language, depth: _reference_scan(line, language,
                                                                      depth).depth)
    assert found == [wrap_code(text, language) for text in texts]


@pytest.mark.parametrize("language", ["cpp", "python"])
def test_a_long_line_is_scanned_a_window_at_a_time(language, monkeypatch) -> None:
    entries = ", ".join(f'"b{k}_exp.activity"' for k in range(3000))
    line = f"    COLUMNS = ({entries});" if language == "cpp" else f"    COLUMNS = ({entries})"
    scanned: list[int] = []
    real = line_wrap._scan

    def counting(text, *args):
        scanned.append(len(text))
        return real(text, *args)

    monkeypatch.setattr(line_wrap, "_scan", counting)
    pieces = line_wrap._broken(line, language, 0)
    assert len(pieces) > 600 and all(len(piece) <= LIMIT for piece in pieces)
    assert "".join(p.strip() for p in pieces).replace(" ", "") == line.replace(" ", "")
    # One scan of the whole line (its statements and assignment), then a window per piece.
    assert scanned[0] == len(line)
    assert max(scanned[1:]) <= line_wrap._WINDOW

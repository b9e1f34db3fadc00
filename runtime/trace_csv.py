r"""Traces as CSV (spec §5.1): input traces in, output traces out.

An input trace has a header naming network inputs and one row per cycle; a missing input column
is an error, extra columns are ignored. Numbers are written with round-trip precision (`repr`).

Input traces are read by one grammar, the same in `ib2c trace`, the generated Python and the
generated C++ trace program (docs/generated-code.md, "Input traces"): lines end at `\n` (one
`\r` before it is dropped), cells are split at every `,` (no quoting) and trimmed of spaces and
tabs, a row of empty cells is skipped, and a number is `NUMBER` below — decimal digits with an
optional point and exponent, or `nan`, `inf`, `infinity` in any case, each with an optional
sign. Hexadecimal floats, `nan(...)`, digit separators and non-ASCII digits are not numbers.

>>> import io
>>> rows = read_inputs(io.StringIO("a,b,extra\n1,2.5,x\n0,nan,y\n"), ("b", "a"), "in.csv")
>>> rows[0], rows[1][0] != rows[1][0]
([2.5, 1.0], True)
>>> [parse_number(t) for t in ("-1.5e3", ".5", "5.", "+INF")]
[-1500.0, 0.5, 5.0, inf]
>>> [bool(NUMBER.match(t)) for t in ("0x1p3", "nan(123)", "1_0", "\u0661", "1e", "")]
[False, False, False, False, False, False]
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator, Sequence
from typing import TextIO

NUMBER = re.compile(r"[+-]?(?:(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?"
                    r"|[nN][aA][nN]|[iI][nN][fF](?:[iI][nN][iI][tT][yY])?)\Z")
MAX_LINE = 16 << 20  # characters of one row: 262 144 inputs of up to 64 characters each
SHOWN = 40  # characters of an offending cell or name quoted in a message


class TraceError(Exception):
    """A malformed trace file; the message names file, line and column."""


def parse_number(cell: str) -> float:
    """The value of a cell that is a `NUMBER`.

    Raises:
        ValueError: the cell is not a number of the trace grammar.
    """
    if not NUMBER.match(cell):
        raise ValueError(f"not a number: {shown(cell)}")
    return float(cell)


def split_cells(line: str) -> list[str]:
    """The trimmed cells of one line (without its line end)."""
    return [cell.strip(" \t") for cell in line.split(",")]


def shown(text: str) -> str:
    """`text` quoted for a message: at most `SHOWN` characters, control characters escaped."""
    cut = text[:SHOWN]
    visible = "".join(c if c.isprintable() else f"\\x{ord(c):02x}" if ord(c) < 0x100
                      else f"\\u{ord(c):04x}" for c in cut)
    return f"`{visible}`" + ("…" if len(text) > SHOWN else "")


def lines_of(stream: TextIO, file: str = "<stream>") -> Iterable[str]:
    """The lines of a stream opened with `newline=""`, without their line ends.

    Raises:
        TraceError: a line longer than `MAX_LINE` characters (an endless stream of one line).
    """
    number = 0
    while True:
        line = stream.readline(MAX_LINE + 1)
        if not line:
            return
        number += 1
        if len(line) > MAX_LINE:
            raise TraceError(f"{file}:{number}:1: line longer than {MAX_LINE} characters")
        if line.endswith("\n"):
            line = line[:-1]
            if line.endswith("\r"):
                line = line[:-1]
        yield line


def read_inputs(stream: TextIO, names: Sequence[str], file: str) -> list[list[float]]:
    """Rows of input values in the order of `names`.

    Args:
        stream: the trace, opened with `newline=""` so that line ends reach the grammar.
        names: the input columns wanted.
        file: the name messages give.

    Raises:
        TraceError: a missing column or a cell that is not a number, with line and column.
    """
    lines = iter(lines_of(stream, file))
    first = next(lines, None)
    if first is None:
        raise TraceError(f"{file}:1:1: empty input trace; the first row names the inputs")
    header = split_cells(first)
    columns = []
    for name in names:
        if name not in header:
            have = ", ".join(shown(h) for h in header[:8]) or "none"
            more = f" and {len(header) - 8} more" if len(header) > 8 else ""
            raise TraceError(f"{file}:1:1: missing input column `{name}` (have: {have}{more})")
        columns.append(header.index(name))
    rows = []
    for line, text in enumerate(lines, start=2):
        record = split_cells(text)
        if all(not cell for cell in record):
            continue
        row = []
        for name, index in zip(names, columns, strict=True):
            if index >= len(record):
                raise TraceError(f"{file}:{line}:1: row has {len(record)} values, no `{name}`"
                                 + _cut_short(lines))
            cell = record[index]
            if not NUMBER.match(cell):
                raise TraceError(f"{file}:{line}:{index + 1}: {shown(cell)} is not a number "
                                 f"(input `{name}`)")
            row.append(float(cell))
        rows.append(row)
    return rows


def _cut_short(lines: Iterator[str]) -> str:
    """What to add to a row's error when it is the file's last line: a run stopped mid-write."""
    if next(lines, None) is None:
        return "; it is the last line: is the file cut short? (drop the line, or write it anew)"
    return ""


def format_number(value: float) -> str:
    """A float with round-trip precision; integers of the cycle column as integers."""
    return repr(float(value))


def write_trace(stream: TextIO, columns: Sequence[str], rows: Iterable[Sequence[float]]) -> None:
    """Write a header (`cycle` first) and one line per cycle."""
    stream.write(",".join(columns) + "\n")
    for cycle, row in enumerate(rows):
        stream.write(str(cycle) + "," + ",".join(repr(v) for v in row) + "\n")

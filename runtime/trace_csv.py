r"""Traces as CSV (spec §5.1): input traces in, output traces out.

An input trace has a header naming network inputs and one row per cycle; a missing input column
is an error, extra columns are ignored. Numbers are written with round-trip precision (`repr`).

>>> import io
>>> rows = read_inputs(io.StringIO("a,b,extra\n1,2.5,x\n0,nan,y\n"), ("b", "a"), "in.csv")
>>> rows[0], rows[1][0] != rows[1][0]
([2.5, 1.0], True)
"""

from __future__ import annotations

import csv
from collections.abc import Iterable, Sequence
from typing import TextIO


class TraceError(Exception):
    """A malformed trace file; the message names file, line and column."""


def read_inputs(stream: TextIO, names: Sequence[str], file: str) -> list[list[float]]:
    """Rows of input values in the order of `names`."""
    reader = csv.reader(stream)
    try:
        header = next(reader)
    except StopIteration:
        raise TraceError(f"{file}:1:1: empty input trace; the first row names the inputs") \
            from None
    header = [h.strip() for h in header]
    columns = []
    for name in names:
        if name not in header:
            raise TraceError(f"{file}:1:1: missing input column `{name}` (have: "
                             f"{', '.join(header) or 'none'})")
        columns.append(header.index(name))
    rows = []
    for line, record in enumerate(reader, start=2):
        if not record or all(not cell.strip() for cell in record):
            continue
        row = []
        for name, index in zip(names, columns, strict=True):
            if index >= len(record):
                raise TraceError(f"{file}:{line}:1: row has {len(record)} values, no `{name}`")
            cell = record[index].strip()
            try:
                row.append(float(cell))
            except ValueError:
                raise TraceError(f"{file}:{line}:{index + 1}: `{cell}` is not a number "
                                 f"(input `{name}`)") from None
        rows.append(row)
    return rows


def format_number(value: float) -> str:
    """A float with round-trip precision; integers of the cycle column as integers."""
    return repr(float(value))


def write_trace(stream: TextIO, columns: Sequence[str], rows: Iterable[Sequence[float]]) -> None:
    """Write a header (`cycle` first) and one line per cycle."""
    stream.write(",".join(columns) + "\n")
    for cycle, row in enumerate(rows):
        stream.write(str(cycle) + "," + ",".join(repr(v) for v in row) + "\n")

r"""Compare two output traces column by column (interpreter vs generated code, or a recording).

Values agree when both are NaN, or when |x − y| ≤ tolerance · max(1, |x|, |y|); a tolerance of
0 asks for bit-identical numbers.

>>> import io
>>> a = io.StringIO("cycle,v\n0,1.0\n1,2.0\n")
>>> b = io.StringIO("cycle,v\n0,1.0\n1,2.0000001\n")
>>> compare(a, b, tolerance=1e-12).describe()
'1 of 2 values differ; first: column `v` at cycle 1: 2.0 vs 2.0000001'
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from typing import TextIO


@dataclass
class Comparison:
    """What differs between two traces."""

    compared: int = 0
    differing: int = 0
    first: tuple[str, int, str, str] | None = None
    missing: list[str] = field(default_factory=list)
    rows: tuple[int, int] = (0, 0)

    @property
    def equal(self) -> bool:
        """True when every shared value agrees and both have the same columns and rows."""
        return not self.differing and not self.missing and self.rows[0] == self.rows[1]

    def describe(self) -> str:
        """One line for people."""
        if self.equal:
            return f"traces agree ({self.compared} values)"
        parts = []
        if self.differing:
            column, cycle, x, y = self.first  # type: ignore[misc]
            parts.append(f"{self.differing} of {self.compared} values differ; first: column "
                         f"`{column}` at cycle {cycle}: {x} vs {y}")
        if self.missing:
            parts.append("columns in only one trace: " + ", ".join(self.missing))
        if self.rows[0] != self.rows[1]:
            parts.append(f"{self.rows[0]} vs {self.rows[1]} cycles")
        return "; ".join(parts)


def _agree(x: float, y: float, tolerance: float) -> bool:
    if math.isnan(x) or math.isnan(y):
        return math.isnan(x) and math.isnan(y)
    if x == y:
        return True
    return abs(x - y) <= tolerance * max(1.0, abs(x), abs(y))


def compare(a: TextIO, b: TextIO, tolerance: float = 0.0) -> Comparison:
    """Compare the traces read from `a` and `b`."""
    left, right = csv.reader(a), csv.reader(b)
    head_a, head_b = next(left, []), next(right, [])
    shared = [c for c in head_a if c in head_b and c != "cycle"]
    result = Comparison(missing=sorted(set(head_a) ^ set(head_b)))
    index_a = [head_a.index(c) for c in shared]
    index_b = [head_b.index(c) for c in shared]
    rows_a = rows_b = 0
    for row_a, row_b in zip(left, right, strict=False):
        rows_a += 1
        rows_b += 1
        for column, i, j in zip(shared, index_a, index_b, strict=True):
            result.compared += 1
            if not _agree(float(row_a[i]), float(row_b[j]), tolerance):
                result.differing += 1
                if result.first is None:
                    result.first = (column, rows_a - 1, row_a[i], row_b[j])
    rows_a += sum(1 for _ in left)
    rows_b += sum(1 for _ in right)
    result.rows = (rows_a, rows_b)
    return result

"""Nearest reference point within a reach, by a hash of square cells, in plain Python.

The pairing of ICP needs, for every moved scan point, the nearest keyframe point only when it
lies within `max_pair_distance`: farther ones are dropped anyway. With cells a little wider
than that reach, every point within it lies in the 3 × 3 cells around the query's cell, so
each cell of the hash holds the indices of the points of its 3 × 3 block, in increasing order,
and a query reads one cell: the nearest of those points (squared distance dx·dx + dy·dy, of
equally near ones the lowest index, as the C++ k-d tree breaks ties) is the nearest of all
whenever it is within the reach. The hash is built with the keyframe, not per query.

>>> points = PointHash()
>>> points.build([0.0, 1.0, 1.05], [0.0, 0.0, 0.0], 3, 0.1)
>>> points.nearest(0.98, 0.01), points.nearest(0.5, 0.5)
(1, -1)
"""

from __future__ import annotations

import math
from collections.abc import Sequence

_WIDER = 1.0 + 1e-9
"""Cells this much wider than the reach, so that rounding never puts a point within the
reach outside the 3 × 3 block [1]."""


class PointHash:
    """The reference points and their cells (see the module doc)."""

    def __init__(self) -> None:
        self.reach = math.nan
        self.x: list[float] = []
        self.y: list[float] = []
        self._inverse = 1.0
        self._cells: dict[tuple[int, int], tuple[int, ...]] = {}

    def build(self, xs: Sequence[float], ys: Sequence[float], count: int, reach: float) -> None:
        """Index the first `count` points (x [m], y [m]) for queries within `reach` [m]."""
        self.reach = reach
        self.x, self.y = list(xs[:count]), list(ys[:count])
        self._inverse = 1.0 / (reach * _WIDER)
        floor, inverse = math.floor, self._inverse
        blocks: dict[tuple[int, int], list[int]] = {}
        for index in range(count):
            cx, cy = floor(self.x[index] * inverse), floor(self.y[index] * inverse)
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    blocks.setdefault((cx + dx, cy + dy), []).append(index)
        self._cells = {cell: tuple(members) for cell, members in blocks.items()}

    def nearest(self, x: float, y: float) -> int:
        """Index of the nearest point if it lies in the query's block, else −1.

        A point within the reach always does; a farther nearest point may come back or not,
        and is the caller's to drop by its distance.
        """
        if not (abs(x) <= 1e15 and abs(y) <= 1e15):  # NaN or far out: no cell, no pair
            return -1
        inverse = self._inverse
        members = self._cells.get((math.floor(x * inverse), math.floor(y * inverse)))
        if members is None:
            return -1
        xs, ys = self.x, self.y
        best, best_squared = -1, math.inf
        for index in members:
            ex, ey = xs[index] - x, ys[index] - y
            squared = ex * ex + ey * ey
            if squared < best_squared:
                best, best_squared = index, squared
        return best

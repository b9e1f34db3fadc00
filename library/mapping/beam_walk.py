"""The cells a scan's beams cross, counted per scan in plain Python (no numpy).

`ScanCounts.add_ray` walks one ray exactly as `grid.trace_rays` does for all rays at once and
as the C++ `mapping::trace_ray` does ray by ray: the crossings of the vertical and of the
horizontal grid lines, each run at t = (line − start)/delta, are merged by the sort key
2·ray + t (x first on ties, as the stable sort keeps them), a piece shorter than 10⁻¹² of the
ray is dropped unless it is the last, and each piece's cell is that of its midpoint. So the
cells, and the counts, are those of both bit for bit.

A scan's counts are kept per cell with the cells touched in first-touch order, so that ending
the scan (`flush`) visits only those cells, as the C++ module does.

>>> counts = ScanCounts(4 * 3)
>>> counts.add_ray(0, 0.5, 0.5, 3.0, 2.0, 4, 3, True)
>>> [(cell % 4, cell // 4) for cell in counts.touched[:counts.touched_count]]
[(0, 0), (1, 0), (1, 1), (2, 1), (2, 2), (3, 2)]
>>> counts.hits[3 + 2 * 4], counts.misses[0]
(1, 1)
"""

from __future__ import annotations

import math

DEGENERATE = 1e-12
"""Pieces of a ray shorter than this fraction of it (a pass through a lattice corner) [1];
`grid._DEGENERATE`."""


class ScanCounts:
    """Hits and misses of one scan per cell of a row-major grid, and the cells touched.

    Args:
        cells: number of cells (columns·rows).

    Attributes:
        hits: beams ending in each cell with an echo, in this scan.
        misses: beams crossing each cell without ending there with an echo.
        touched: the cells counted in this scan, first-touch order; `touched_count` are valid.
        marked: 1 for every cell in `touched`.
    """

    def __init__(self, cells: int) -> None:
        self.hits = [0] * cells
        self.misses = [0] * cells
        self.touched = [0] * cells
        self.marked = bytearray(cells)
        self.touched_count = 0

    def clear(self) -> None:
        """Zero the counts of the touched cells and forget them (the next scan starts)."""
        hits, misses, touched, marked = self.hits, self.misses, self.touched, self.marked
        for n in range(self.touched_count):
            cell = touched[n]
            hits[cell] = misses[cell] = marked[cell] = 0
        self.touched_count = 0

    def add_ray(self, ray: int, u0x: float, u0y: float, dx: float, dy: float, columns: int,
                rows: int, echo: bool) -> None:
        """Count the cells of the ray from (u0x, u0y) to (u0x + dx, u0y + dy), grid units.

        Args:
            ray: the ray's number among the scan's measured beams (its sort key's base).
            u0x: start x in cell edges from the grid's origin [1].
            u0y: start y [1].
            dx: the ray's extent along x [cell edges].
            dy: its extent along y [cell edges].
            columns: cells along x.
            rows: cells along y.
            echo: whether the ray ends on an obstacle (its last cell a hit) or is open.
        """
        misses, touched, marked = self.misses, self.touched, self.marked
        count = self.touched_count
        floor = math.floor
        first_x, first_y = floor(u0x), floor(u0y)
        count_x = abs(floor(u0x + dx) - first_x)
        count_y = abs(floor(u0y + dy) - first_y)
        # the line of crossing m is line + step·m, away from the start
        line_x, step_x = (first_x + 1, 1) if dx > 0.0 else (first_x, -1)
        line_y, step_y = (first_y + 1, 1) if dy > 0.0 else (first_y, -1)
        base = 2.0 * ray
        mx = my = 0
        next_x = (line_x - u0x) / dx if count_x else 0.0
        next_y = (line_y - u0y) / dy if count_y else 0.0
        key_x, key_y = base + next_x, base + next_y
        t = 0.0
        # every piece but the last ends at a crossing: a miss, if it is not degenerate
        while True:
            if mx < count_x and (my >= count_y or key_x <= key_y):
                following = next_x
                mx += 1
                if mx < count_x:
                    next_x = (line_x + step_x * mx - u0x) / dx
                    key_x = base + next_x
            elif my < count_y:
                following = next_y
                my += 1
                if my < count_y:
                    next_y = (line_y + step_y * my - u0y) / dy
                    key_y = base + next_y
            else:
                break
            if following - t > DEGENERATE:
                middle = 0.5 * (t + following)
                i = floor(u0x + middle * dx)
                k = floor(u0y + middle * dy)
                if 0 <= i < columns and 0 <= k < rows:
                    cell = k * columns + i
                    if not marked[cell]:
                        marked[cell] = 1
                        touched[count] = cell
                        count += 1
                    misses[cell] += 1
            t = following
        # the last piece, up to t = 1, is kept however short it is
        middle = 0.5 * (t + 1.0)
        i = floor(u0x + middle * dx)
        k = floor(u0y + middle * dy)
        if 0 <= i < columns and 0 <= k < rows:
            cell = k * columns + i
            if not marked[cell]:
                marked[cell] = 1
                touched[count] = cell
                count += 1
            if echo:
                self.hits[cell] += 1
            else:
                misses[cell] += 1
        self.touched_count = count

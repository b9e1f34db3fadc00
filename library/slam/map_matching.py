"""Scan-to-map matching: a scan registered by ICP on the mean points of a grid's cells (§6.2.2).

Matching each scan against the last keyframe scan chains the errors of every keyframe, so the
pose drifts like odometry, only slower. Matching against a map of everything seen so far does
not drift while the robot stays in mapped space: the map is the reference every match returns
to. The map here is a grid whose every cell keeps the mean of the scan points that fell into it
(`PointMap`): a wall becomes a chain of points on the wall itself, at sub-cell precision. An
occupancy grid's probabilities would place a wall at the centres of its cells instead, up to
half a cell (2.5 cm at 5 cm cells) off the wall, more than a good odometry's error.

`match_scan` registers body-frame scan points on that map by point-to-point ICP started from
a predicted pose: every point, placed by the pose, is paired with the nearest mean point of the
3 × 3 cells around it (cells with at least `min_hits` points; rows outer, columns inner, of
equally near ones the first), pairs farther than max_pair_distance are dropped, and the
closed-form 2-D alignment of the points placed by the prediction on their partners,
θ = atan2(Σ(x̃ỹ' − ỹx̃'), Σ(x̃x̃' + ỹỹ')), T = m̄ − R(θ) d̄ (explicitly centred sums, summed in
index order), gives the motion (θ, T) that moves the predicted pose; `iterations` times, then
the pairs of the final pose give the count and the RMS distance.

The look-ups run on preallocated numpy arrays, element by element the operations of the C++
header `ib2c/skills/map_matching.hpp` (the 3 × 3 candidates in the same order, a nearer one
replacing the best only when strictly nearer); the sums are plain loops in index order, so both
agree to the last bits.

>>> grid = PointMap(4, 4, -1.0, -1.0, 0.5)     # 16 cells of 0.5 m round the origin
>>> body_x = np.array([0.9] * 4 + [-0.75, -0.25, 0.25])   # walls along x = 0.9, y = 0.9
>>> body_y = np.array([-0.75, -0.25, 0.25, 0.75] + [0.9] * 3)
>>> grid.insert(body_x, body_y)
>>> matcher = ScanMatch(7)
>>> matcher.match(grid, body_x, body_y, 7, (0.02, -0.01, 0.01), 5, 1, 0.3)   # pairs
7
>>> [round(v, 9) + 0.0 for v in matcher.pose], round(matcher.rms, 9)
([0.0, 0.0, 0.0], 0.0)
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

_NAN = math.nan
_OFFSETS = tuple((dr, dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1))
"""The 3 × 3 neighbourhood of a cell, rows outer, columns inner: the order candidates are
tried in."""


class PointMap:
    """A grid whose cells keep the count and the mean of the points inserted into them.

    Cell (row k, column i) covers x ∈ [origin_x + i·resolution, origin_x + (i+1)·resolution),
    y likewise with k; it is element k·columns + i.

    Args:
        columns: cells along x.
        rows: cells along y.
        origin_x: x of the lower-left corner of cell 0 [m].
        origin_y: y of the lower-left corner of cell 0 [m].
        resolution: cell edge [m].

    >>> grid = PointMap(2, 1, 0.0, 0.0, 1.0)
    >>> grid.insert(np.array([1.2, 1.4, 5.0]), np.array([0.5, 0.3, 0.0]))
    >>> grid.hits.tolist(), grid.mean_x.round(12).tolist()
    ([0, 2], [0.0, 1.3])
    """

    def __init__(self, columns: int, rows: int, origin_x: float, origin_y: float,
                 resolution: float) -> None:
        self.columns = columns
        self.rows = rows
        self.origin_x = origin_x
        self.origin_y = origin_y
        self.resolution = resolution
        cells = columns * rows
        self.hits = np.zeros(cells, dtype=np.int64)
        self.sum_x = np.zeros(cells)
        self.sum_y = np.zeros(cells)
        self.mean_x = np.zeros(cells)
        self.mean_y = np.zeros(cells)

    def reset(self) -> None:
        """Empty every cell."""
        for array in (self.hits, self.sum_x, self.sum_y, self.mean_x, self.mean_y):
            array.fill(0)

    def insert(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> None:
        """Add the points (x, y) [m] to their cells in index order; points off the grid drop."""
        with np.errstate(invalid="ignore", over="ignore"):
            column = np.floor((x - self.origin_x) / self.resolution)
            row = np.floor((y - self.origin_y) / self.resolution)
            inside = (column >= 0.0) & (column < self.columns) & (row >= 0.0) \
                & (row < self.rows)
        cells = row[inside].astype(np.int64) * self.columns + column[inside].astype(np.int64)
        np.add.at(self.hits, cells, 1)
        np.add.at(self.sum_x, cells, x[inside])   # unbuffered: in index order, as in C++
        np.add.at(self.sum_y, cells, y[inside])
        self.mean_x[cells] = self.sum_x[cells] / self.hits[cells]
        self.mean_y[cells] = self.sum_y[cells] / self.hits[cells]


class ScanMatch:
    """Point-to-point ICP of body-frame scan points on a `PointMap`, buffers preallocated.

    Args:
        capacity: most scan points.

    Attributes:
        pose: the matched pose (x [m], y [m], θ [rad]) of the last `match`.
        rms: root of the mean squared distance of its final pairs [m]; NaN without pairs.
        partner: per point the cell of its partner, −1 for none (the first `count`).
        squared: per point the squared distance to its partner [m²], NaN for none.
    """

    def __init__(self, capacity: int) -> None:
        self.placed_x = np.zeros(capacity)
        self.placed_y = np.zeros(capacity)
        self.partner = np.full(capacity, -1, dtype=np.int64)
        self.squared = np.zeros(capacity)
        self._moved_x = np.zeros(capacity)
        self._moved_y = np.zeros(capacity)
        self._column = np.zeros(capacity)
        self._row = np.zeros(capacity)
        self._near = np.zeros(capacity, dtype=bool)
        self._candidate = np.zeros(capacity, dtype=np.int64)
        self._cell = np.zeros(capacity, dtype=np.int64)
        self._dx = np.zeros(capacity)
        self._dy = np.zeros(capacity)
        self._distance = np.zeros(capacity)
        self._inside = np.zeros(capacity, dtype=bool)
        self._better = np.zeros(capacity, dtype=bool)
        self.pose = (_NAN, _NAN, _NAN)
        self.rms = _NAN

    def nearest(self, grid: PointMap, x: NDArray[np.float64], y: NDArray[np.float64],
                min_hits: int, limit: float) -> None:
        """Set `partner` and `squared` of the points (x, y) [m]: the nearest mean point.

        Among the 3 × 3 cells around a point's cell with at least `min_hits` points, within
        the squared distance `limit` [m²]; the first of equally near ones.
        """
        count = len(x)
        column, row = self._column[:count], self._row[:count]
        inside = self._inside[:count]
        # points far out overflow to inf and NaN as in C++: no neighbourhood, no partner
        with np.errstate(invalid="ignore", over="ignore"):
            np.subtract(x, grid.origin_x, out=column)
            np.divide(column, grid.resolution, out=column)
            np.floor(column, out=column)
            np.subtract(y, grid.origin_y, out=row)
            np.divide(row, grid.resolution, out=row)
            np.floor(row, out=row)
            # NaN compares false: a point that is not finite has no neighbourhood
            np.greater_equal(column, -1.0, out=inside)
            inside &= column <= grid.columns
            inside &= row >= -1.0
            inside &= row <= grid.rows
        np.copyto(column, -3.0, where=~inside)   # every neighbour off the grid
        np.copyto(row, -3.0, where=~inside)
        partner, squared = self.partner[:count], self.squared[:count]
        partner.fill(-1)
        squared.fill(_NAN)
        near, candidate, cell = self._near[:count], self._candidate[:count], self._cell[:count]
        dx, dy, distance = self._dx[:count], self._dy[:count], self._distance[:count]
        better = self._better[:count]
        for dr, dc in _OFFSETS:
            candidate[:] = row
            candidate += dr
            np.greater_equal(candidate, 0, out=near)
            near &= candidate < grid.rows
            cell[:] = column
            cell += dc
            near &= cell >= 0
            near &= cell < grid.columns
            candidate *= grid.columns
            candidate += cell
            np.copyto(candidate, 0, where=~near)
            near &= grid.hits[candidate] >= min_hits
            with np.errstate(invalid="ignore", over="ignore"):
                np.subtract(grid.mean_x[candidate], x, out=dx)
                np.subtract(grid.mean_y[candidate], y, out=dy)
                np.multiply(dx, dx, out=dx)
                np.multiply(dy, dy, out=dy)
                np.add(dx, dy, out=distance)
                near &= distance <= limit
                np.less(distance, squared, out=better)
            better |= partner < 0
            near &= better
            np.copyto(partner, candidate, where=near)
            np.copyto(squared, distance, where=near)

    def _pair(self, grid: PointMap, count: int, angle: float, shift_x: float,
              shift_y: float, min_hits: int, limit: float) -> tuple[int, float]:
        """Pair the placed points moved by (angle, shift); (pairs, sum of squared distances)."""
        c, s = math.cos(angle), math.sin(angle)
        px, py = self.placed_x[:count], self.placed_y[:count]
        x, y = self._moved_x[:count], self._moved_y[:count]
        work = self._dx[:count]
        with np.errstate(invalid="ignore", over="ignore"):
            np.multiply(px, c, out=x)
            np.multiply(py, s, out=work)
            np.subtract(x, work, out=x)
            np.add(x, shift_x, out=x)
            np.multiply(px, s, out=y)
            np.multiply(py, c, out=work)
            np.add(y, work, out=y)
            np.add(y, shift_y, out=y)
        self.nearest(grid, x, y, min_hits, limit)
        pairs, total = 0, 0.0
        for value in self.squared[:count].tolist():
            if value == value:
                pairs += 1
                total += value
        return pairs, total

    def _align(self, grid: PointMap, count: int, pairs: int) -> tuple[float, float, float]:
        """The closed-form motion (θ [rad], Tx [m], Ty [m]) of the placed points on partners."""
        partner = self.partner[:count]
        paired = (partner >= 0).tolist()
        placed_x, placed_y = self.placed_x[:count].tolist(), self.placed_y[:count].tolist()
        np.take(grid.mean_x, partner, out=self._dx[:count], mode="clip")
        np.take(grid.mean_y, partner, out=self._dy[:count], mode="clip")
        mean_x, mean_y = self._dx[:count].tolist(), self._dy[:count].tolist()
        dx = dy = mx = my = 0.0
        for index in range(count):
            if paired[index]:
                dx += placed_x[index]
                dy += placed_y[index]
                mx += mean_x[index]
                my += mean_y[index]
        dx, dy, mx, my = dx / pairs, dy / pairs, mx / pairs, my / pairs
        cross = dot = 0.0
        for index in range(count):
            if paired[index]:
                ax, ay = placed_x[index] - dx, placed_y[index] - dy
                bx, by = mean_x[index] - mx, mean_y[index] - my
                cross += ax * by - ay * bx
                dot += ax * bx + ay * by
        angle = math.atan2(cross, dot)
        c, s = math.cos(angle), math.sin(angle)
        return angle, mx - (c * dx - s * dy), my - (s * dx + c * dy)

    def match(self, grid: PointMap, body_x: NDArray[np.float64], body_y: NDArray[np.float64],
              count: int, predicted: tuple[float, float, float], iterations: int,
              min_hits: int, max_pair_distance: float) -> int:
        """Register the first `count` body points on `grid` from `predicted`; the pair count.

        Args:
            grid: the map.
            body_x: x of the scan points in the body frame [m].
            body_y: y of the scan points in the body frame [m].
            count: number of points.
            predicted: the pose ICP starts from (x [m], y [m], θ [rad]).
            iterations: alignments made (each from the pairs of the last).
            min_hits: fewest points a cell needs to be a partner.
            max_pair_distance: pairs farther apart are dropped [m].

        Returns:
            the pairs of the final pose; `pose` and `rms` are set (`pose` is the prediction
            when the first pairing finds fewer than three pairs).
        """
        x, y, theta = predicted
        c, s = math.cos(theta), math.sin(theta)
        bx, by = body_x[:count], body_y[:count]
        with np.errstate(invalid="ignore", over="ignore"):
            self.placed_x[:count] = c * bx - s * by + x
            self.placed_y[:count] = s * bx + c * by + y
        limit = max_pair_distance * max_pair_distance
        angle = shift_x = shift_y = 0.0
        pairs, total = self._pair(grid, count, angle, shift_x, shift_y, min_hits, limit)
        for _ in range(iterations):
            if pairs < 3:
                break
            angle, shift_x, shift_y = self._align(grid, count, pairs)
            pairs, total = self._pair(grid, count, angle, shift_x, shift_y, min_hits, limit)
        c, s = math.cos(angle), math.sin(angle)
        self.pose = (c * x - s * y + shift_x, s * x + c * y + shift_y, theta + angle)
        self.rms = math.sqrt(total / pairs) if pairs else _NAN
        return pairs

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

Plain Python on preallocated lists (no numpy: a generated Python controller imports nothing
heavier), operation by operation those of the C++ header `ib2c/skills/map_matching.hpp` (the
3 × 3 candidates in the same order, a nearer one replacing the best only when strictly nearer,
the sums in index order), so both agree to the last bits.

>>> grid = PointMap(4, 4, -1.0, -1.0, 0.5)     # 16 cells of 0.5 m round the origin
>>> body_x = [0.9] * 4 + [-0.75, -0.25, 0.25]   # walls along x = 0.9, y = 0.9
>>> body_y = [-0.75, -0.25, 0.25, 0.75] + [0.9] * 3
>>> grid.insert(body_x, body_y, 7)
>>> matcher = ScanMatch(7)
>>> matcher.match(grid, body_x, body_y, 7, (0.02, -0.01, 0.01), 5, 1, 0.3)   # pairs
7
>>> [round(v, 9) + 0.0 for v in matcher.pose], round(matcher.rms, 9)
([0.0, 0.0, 0.0], 0.0)
"""

from __future__ import annotations

import math
from collections.abc import Sequence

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
    >>> grid.insert([1.2, 1.4, 5.0], [0.5, 0.3, 0.0], 3)
    >>> grid.hits, [round(v, 12) for v in grid.mean_x]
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
        self.hits = [0] * cells
        self.sum_x = [0.0] * cells
        self.sum_y = [0.0] * cells
        self.mean_x = [0.0] * cells
        self.mean_y = [0.0] * cells

    def reset(self) -> None:
        """Empty every cell."""
        cells = self.columns * self.rows
        self.hits[:] = [0] * cells
        for values in (self.sum_x, self.sum_y, self.mean_x, self.mean_y):
            values[:] = [0.0] * cells

    def insert(self, x: Sequence[float], y: Sequence[float], count: int) -> None:
        """Add the first `count` points (x, y) [m] to their cells in index order.

        Points off the grid, or not finite, drop.
        """
        origin_x, origin_y, resolution = self.origin_x, self.origin_y, self.resolution
        columns, rows = self.columns, self.rows
        hits, sum_x, sum_y = self.hits, self.sum_x, self.sum_y
        for index in range(count):
            px, py = x[index], y[index]
            column = _floor((px - origin_x) / resolution)
            row = _floor((py - origin_y) / resolution)
            # NaN compares false: a point that is not finite joins no cell
            if not (0.0 <= column < columns and 0.0 <= row < rows):
                continue
            cell = int(row) * columns + int(column)
            hits[cell] += 1
            sum_x[cell] += px
            sum_y[cell] += py
            self.mean_x[cell] = sum_x[cell] / hits[cell]
            self.mean_y[cell] = sum_y[cell] / hits[cell]


def _floor(value: float) -> float:
    """The floor of `value` as a double, NaN and ±inf kept (math.floor raises on them)."""
    return float(math.floor(value)) if math.isfinite(value) else value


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
        self.placed_x = [0.0] * capacity
        self.placed_y = [0.0] * capacity
        self.partner = [-1] * capacity
        self.squared = [_NAN] * capacity
        self._moved_x = [0.0] * capacity
        self._moved_y = [0.0] * capacity
        self.pose = (_NAN, _NAN, _NAN)
        self.rms = _NAN

    def nearest(self, grid: PointMap, x: Sequence[float], y: Sequence[float], count: int,
                min_hits: int, limit: float) -> None:
        """Set `partner` and `squared` of the first `count` points (x, y) [m]: the nearest mean.

        Among the 3 × 3 cells around a point's cell with at least `min_hits` points, within
        the squared distance `limit` [m²]; the first of equally near ones.
        """
        origin_x, origin_y, resolution = grid.origin_x, grid.origin_y, grid.resolution
        columns, rows = grid.columns, grid.rows
        hits, mean_x, mean_y = grid.hits, grid.mean_x, grid.mean_y
        partner, squared = self.partner, self.squared
        for index in range(count):
            px, py = x[index], y[index]
            best, best_squared = -1, _NAN
            column = _floor((px - origin_x) / resolution)
            row = _floor((py - origin_y) / resolution)
            # NaN compares false: a point that is not finite has no neighbourhood
            if -1.0 <= column <= columns and -1.0 <= row <= rows:
                centre_row, centre_column = int(row), int(column)
                for dr, dc in _OFFSETS:
                    r, c = centre_row + dr, centre_column + dc
                    if not (0 <= r < rows and 0 <= c < columns):
                        continue
                    cell = r * columns + c
                    if hits[cell] < min_hits:
                        continue
                    dx = mean_x[cell] - px
                    dy = mean_y[cell] - py
                    distance = dx * dx + dy * dy
                    if distance <= limit and (best < 0 or distance < best_squared):
                        best, best_squared = cell, distance
            partner[index] = best
            squared[index] = best_squared

    def _pair(self, grid: PointMap, count: int, angle: float, shift_x: float,
              shift_y: float, min_hits: int, limit: float) -> tuple[int, float]:
        """Pair the placed points moved by (angle, shift); (pairs, sum of squared distances)."""
        c, s = math.cos(angle), math.sin(angle)
        px, py = self.placed_x, self.placed_y
        x, y = self._moved_x, self._moved_y
        for index in range(count):
            ax, ay = px[index], py[index]
            x[index] = ax * c - ay * s + shift_x
            y[index] = ax * s + ay * c + shift_y
        self.nearest(grid, x, y, count, min_hits, limit)
        pairs, total = 0, 0.0
        squared = self.squared
        for index in range(count):
            value = squared[index]
            if value == value:
                pairs += 1
                total += value
        return pairs, total

    def _align(self, grid: PointMap, count: int, pairs: int) -> tuple[float, float, float]:
        """The closed-form motion (θ [rad], Tx [m], Ty [m]) of the placed points on partners."""
        partner = self.partner
        placed_x, placed_y = self.placed_x, self.placed_y
        mean_x, mean_y = grid.mean_x, grid.mean_y
        dx = dy = mx = my = 0.0
        for index in range(count):
            cell = partner[index]
            if cell >= 0:
                dx += placed_x[index]
                dy += placed_y[index]
                mx += mean_x[cell]
                my += mean_y[cell]
        dx, dy, mx, my = dx / pairs, dy / pairs, mx / pairs, my / pairs
        cross = dot = 0.0
        for index in range(count):
            cell = partner[index]
            if cell >= 0:
                ax, ay = placed_x[index] - dx, placed_y[index] - dy
                bx, by = mean_x[cell] - mx, mean_y[cell] - my
                cross += ax * by - ay * bx
                dot += ax * bx + ay * by
        angle = math.atan2(cross, dot)
        c, s = math.cos(angle), math.sin(angle)
        return angle, mx - (c * dx - s * dy), my - (s * dx + c * dy)

    def match(self, grid: PointMap, body_x: Sequence[float], body_y: Sequence[float],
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
        placed_x, placed_y = self.placed_x, self.placed_y
        for index in range(count):
            bx, by = body_x[index], body_y[index]
            placed_x[index] = c * bx - s * by + x
            placed_y[index] = s * bx + c * by + y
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

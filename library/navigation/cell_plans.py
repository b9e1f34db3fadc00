"""The planning steps of `navigation.grid_planner` on flat row-major grids, in plain Python.

What `grid_plans` does with numpy arrays, on the flat grid a map skill outputs (element
k·columns + i, row k along y), so that a controller planning with A* loads no numpy:

- blocked: probability above the threshold, or with `unknown_blocked` neither below nor above
  0.5; then grown by the disc of the robot radius as the C++ `grow_obstacles` does (every
  offset with hypot(di, dk)·resolution ≤ radius, rows of offsets filled as spans), the same
  cells as `grown_obstacles.dilate_grid`'s binary dilation;
- the robot's footprint free again: the cells whose centres lie within the robot radius of
  the robot's cell's centre, unless they are obstacles themselves, as
  `navigation.frontier_explorer` counts the body's cells (`free_footprint`);
- the nearest free cell of a blocked goal, the cell of a point, the waypoints along a cell
  path (`grid_plans` re-exports the last two).

>>> obstacles, grown = bytearray(5), bytearray(5)
>>> block_cells([0.1, 0.9, 0.5, 0.1, 0.1], 0.65, True, obstacles)
>>> list(obstacles)
[0, 1, 1, 0, 0]
>>> grow_cells(obstacles, 5, 1, 1.0, 1.0, grown); list(grown)
[1, 1, 1, 1, 0]
>>> free_footprint(grown, obstacles, 5, 1, (0, 3), 1.0, 1.0); list(grown)
[1, 1, 1, 0, 0]
"""

from __future__ import annotations

import math
from collections.abc import MutableSequence, Sequence

from ib2c.library.navigation.grid_search import DIAGONAL

UNKNOWN = 0.5
"""Probability of occupied of a cell never observed."""

Cell = tuple[int, int]


def block_cells(probability: Sequence[float], threshold: float, unknown_blocked: bool,
                out: bytearray) -> None:
    """Mark the obstacles of a probability grid into `out` (1 blocked, 0 free).

    Args:
        probability: probability of occupied per cell [1].
        threshold: a cell above it is an obstacle [1].
        unknown_blocked: whether a cell never observed (0.5 or NaN) is an obstacle too.
        out: one flag per cell.
    """
    # the comparisons run over the whole grid in C: value > threshold as threshold < value
    out[:] = bytes(map(threshold.__lt__, probability))
    if unknown_blocked:
        # neither below nor above 0.5 (exactly unknown, or NaN); a byte per cell as integers
        cells = len(out)
        below = int.from_bytes(bytes(map(UNKNOWN.__gt__, probability)), "little")
        above = int.from_bytes(bytes(map(UNKNOWN.__lt__, probability)), "little")
        unknown = (below | above) ^ int.from_bytes(b"\x01" * cells, "little")
        out[:] = (int.from_bytes(out, "little") | unknown).to_bytes(cells, "little")


def free_footprint(blocked: MutableSequence[int], obstacles: Sequence[int], columns: int,
                   rows: int, robot: Cell, radius: float, resolution: float) -> None:
    """Unblock the cells the robot stands on that are not obstacles themselves.

    The grown obstacles reach up to `radius` from a wall; a robot that stands nearer than that
    (beside furniture, in a corner) would otherwise find every way out blocked, where the
    frontier explorer, which counts the same cells free, sends it a point of interest.

    Args:
        blocked: row-major grown obstacles, changed in place.
        obstacles: row-major obstacles before growing (non-zero: an obstacle).
        columns: cells per row.
        rows: rows.
        robot: (row, column) of the robot's cell.
        radius: the footprint's radius [m]: cells whose centres lie within it of the robot's
            cell's centre, (Δrow² + Δcolumn²) · resolution² ≤ radius².
        resolution: cell edge [m].
    """
    if not radius >= 0.0:
        return
    reach = min(math.floor(radius / resolution) + 1, max(columns, rows))
    limit, area = radius * radius, resolution * resolution
    row, column = robot
    for r in range(max(row - reach, 0), min(row + reach, rows - 1) + 1):
        for c in range(max(column - reach, 0), min(column + reach, columns - 1) + 1):
            squared = (r - row) * (r - row) + (c - column) * (c - column)
            if float(squared) * area <= limit:
                cell = r * columns + c
                if not obstacles[cell]:
                    blocked[cell] = 0


def grow_cells(obstacles: bytearray, columns: int, rows: int, radius: float,
               resolution: float, out: bytearray) -> None:
    """Grow the obstacles by a disc into `out`: blocked where a cell centre lies within it.

    Args:
        obstacles: row-major flags (non-zero blocked).
        columns: cells per row.
        rows: rows.
        radius: growth [m]; not positive copies the obstacles.
        resolution: cell edge [m].
        out: row-major flags of the grown obstacles.
    """
    if not radius > 0.0:
        out[:] = obstacles
        return
    # offsets of the grid's longer side or more never land on it: the disc is cut there
    whole = math.floor(radius / resolution)
    reach = min(whole, max(columns, rows) - 1)
    spans = []  # the largest |di| in the disc on each row of offsets |dk|, -1 for none
    for dk in range(reach + 1):
        widest = -1
        while widest < reach and math.hypot(widest + 1, dk) * resolution <= radius:
            widest += 1
        spans.append(widest)
    # a row of flags as one integer, a byte per cell: OR-ing it shifted by whole bytes
    # widens every obstacle along the row, and OR-ing the widened rows grows across them
    mask = (1 << (8 * columns)) - 1
    widened = [[0] * rows for _ in range(max(spans) + 1)] if max(spans) >= 0 else []
    for k in range(rows):
        line = int.from_bytes(obstacles[k * columns:(k + 1) * columns], "little")
        if not line:
            continue
        wide = line
        for width, by_row in enumerate(widened):
            if width:
                wide |= (line << (8 * width)) & mask | line >> (8 * width)
            by_row[k] = wide
    for k in range(rows):
        grown = 0
        for dk in range(-reach, reach + 1):
            width, r = spans[abs(dk)], k + dk
            if width >= 0 and 0 <= r < rows:
                grown |= widened[width][r]
        out[k * columns:(k + 1) * columns] = grown.to_bytes(columns, "little")


def nearest_free_cell(blocked: Sequence, columns: int, rows: int, cell: Cell,
                      reach: float) -> Cell | None:
    """The free cell nearest `cell` within `reach` cell edges, centre to centre, or None.

    Of equally near cells the one of the lowest row, then the lowest column.

    Args:
        blocked: row-major flags (non-zero blocked).
        columns: cells per row.
        rows: rows.
        cell: (row, column) of the blocked cell.
        reach: the largest distance [cell edges].

    >>> nearest_free_cell([1, 0, 1, 0, 1, 1, 1, 1, 1], 3, 3, (1, 1), 1.0)
    (0, 1)
    """
    span = math.floor(reach)
    low_row, high_row = max(cell[0] - span, 0), min(cell[0] + span, rows - 1)
    low_column, high_column = max(cell[1] - span, 0), min(cell[1] + span, columns - 1)
    best: tuple[int, Cell] | None = None
    for row in range(low_row, high_row + 1):
        for column in range(low_column, high_column + 1):
            if blocked[row * columns + column]:
                continue
            squared = (row - cell[0]) ** 2 + (column - cell[1]) ** 2
            if squared <= reach * reach and (best is None or squared < best[0]):
                best = (squared, (row, column))
    return None if best is None else best[1]


def path_waypoints(cells: list[Cell], placement: tuple[float, float, float], spacing: float,
                   goal: tuple[float, float], xs: MutableSequence[float],
                   ys: MutableSequence[float]) -> tuple[int, float]:
    """Waypoints along a cell path into `xs`, `ys`, and the path's length in cell edges.

    Args:
        cells: (row, column) cells from the start to the goal.
        placement: origin_x [m], origin_y [m] and cell edge [m] of the grid.
        spacing: path length between waypoints [m].
        goal: the goal (x [m], y [m]), the last waypoint.
        xs: capacity-long buffer for the waypoints' x [m].
        ys: capacity-long buffer for their y [m].

    Returns:
        the number of waypoints written (at most the capacity; the goal is left out when the
        capacity ends before it) and the path length [cell edges]: 1 per orthogonal step, √2
        per diagonal step, summed from the start.

    >>> xs, ys = [0.0, 0.0], [0.0, 0.0]
    >>> path_waypoints([(0, 0)], (0.0, 0.0, 0.5), 1.0, (0.2, 0.1), xs, ys)
    (1, 0.0)
    """
    origin_x, origin_y, resolution = placement
    spacing_cells = spacing / resolution
    capacity = len(xs)
    count = 0
    steps = 0.0
    last = 0.0
    final = len(cells) - 1
    for j in range(1, final + 1):
        (row, column), (before_row, before_column) = cells[j], cells[j - 1]
        diagonal = row != before_row and column != before_column
        steps = steps + (DIAGONAL if diagonal else 1.0)
        if count < capacity and j < final and steps - last >= spacing_cells:
            xs[count] = origin_x + (column + 0.5) * resolution
            ys[count] = origin_y + (row + 0.5) * resolution
            count += 1
            last = steps
    if count < capacity:
        xs[count], ys[count] = goal
        count += 1
    return count, steps


def grid_cell(x: float, y: float, placement: tuple[float, float, float],
              shape: tuple[int, int]) -> Cell | None:
    """The (row, column) cell holding a point, None outside the grid or for a non-finite point.

    Args:
        x: x in the map frame [m].
        y: y [m].
        placement: origin_x [m], origin_y [m] and cell edge [m] of the grid.
        shape: (rows, columns) of the grid.

    >>> grid_cell(1.2, 0.3, (0.0, 0.0, 0.5), (2, 4)), grid_cell(-0.1, 0.3, (0.0, 0.0, 0.5), (2, 4))
    ((0, 2), None)
    """
    origin_x, origin_y, resolution = placement
    column = math.floor((x - origin_x) / resolution) if abs(x) <= 1e6 else -1
    row = math.floor((y - origin_y) / resolution) if abs(y) <= 1e6 else -1
    if 0 <= row < shape[0] and 0 <= column < shape[1]:
        return row, column
    return None

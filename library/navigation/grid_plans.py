"""Plans on a probabilistic occupancy grid: blocked cells, a cell path, waypoints along it.

What `navigation.grid_planner` does once per plan, as functions. The grid is (rows, columns),
row k along y and column i along x as the map-building skills lay it out; a (row, column) cell
is what `astar.grid_astar` and `wavefront.wavefront_path` take, so the planners' neighbour
order (E, S, W, N, SE, SW, NW, NE with the row index growing) runs along +x, +y, −x, −y here.

- blocked: probability of occupied above the threshold; a cell never observed (exactly 0.5, or
  NaN) blocked only when asked; then grown by the robot radius (configuration space, §7.2.1,
  `grown_obstacles.dilate_grid`); the robot's footprint (cells whose centres lie within the
  radius of its cell's centre) is free again unless obstacles themselves, and the robot's own
  cell is always free — it stands there.
- cell path: A* (`METHOD_ASTAR`, shortest octile length) or the wavefront of Algorithm 7.7 with
  the 8-neighbourhood (`METHOD_WAVEFRONT`, fewest steps), the same corner rule in both.
- waypoints: walking the path from the start, the centre of the first cell at least `spacing`
  of path length past the last waypoint, and the goal itself at the end; at most the capacity.

>>> blocked = np.zeros((3, 5), dtype=bool); blocked[0:2, 2] = True
>>> cells = plan_cells(blocked, (0, 0), (0, 4), METHOD_ASTAR)
>>> cells
[(0, 0), (1, 1), (2, 2), (1, 3), (0, 4)]
>>> xs, ys = np.zeros(4), np.zeros(4)
>>> count, steps = path_waypoints(cells, (0.0, 0.0, 1.0), 2.5, (4.5, 0.5), xs, ys)
>>> count, round(steps, 6), xs[:count].tolist(), ys[:count].tolist()
(2, 5.656854, [2.5, 4.5], [2.5, 0.5])
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ib2c.library.navigation.astar import grid_astar
from ib2c.library.navigation.cell_plans import UNKNOWN, Cell, nearest_free_cell
from ib2c.library.navigation.cell_plans import grid_cell as grid_cell  # re-exported
from ib2c.library.navigation.cell_plans import path_waypoints as path_waypoints
from ib2c.library.navigation.grown_obstacles import dilate_grid
from ib2c.library.navigation.wavefront import wavefront_path

METHOD_ASTAR = 0
"""`method` param of A*: the shortest path by octile length."""

METHOD_WAVEFRONT = 1
"""`method` param of the wavefront: the path of fewest 8-connected steps."""


def blocked_cells(probability: NDArray[np.float64], threshold: float, unknown_blocked: bool,
                  radius: float, resolution: float, robot: Cell,
                  out: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """The cells a plan must avoid, grown by the robot radius.

    Args:
        probability: (rows, columns) probability of occupied [1].
        threshold: a cell above it is an obstacle [1].
        unknown_blocked: whether a cell never observed (0.5 or NaN) is an obstacle too.
        radius: growth of the obstacles [m]; 0 plans for a point.
        resolution: cell edge [m].
        robot: (row, column) of the robot, kept free with the free cells of its footprint.
        out: (rows, columns) buffer for the obstacles before growing.

    Returns:
        (rows, columns) blocked cells (`out` itself when nothing is grown).

    >>> grid = np.array([[0.9, 0.5, 0.1]])
    >>> blocked_cells(grid, 0.65, True, 0.0, 1.0, (0, 2), np.zeros((1, 3), bool)).tolist()
    [[True, True, False]]
    >>> blocked_cells(grid, 0.65, False, 1.0, 1.0, (0, 2), np.zeros((1, 3), bool)).tolist()
    [[True, False, False]]
    """
    with np.errstate(invalid="ignore"):
        np.greater(probability, threshold, out=out)
        if unknown_blocked:
            # neither below nor above 0.5: exactly unknown, or NaN
            out |= ~((probability < UNKNOWN) | (probability > UNKNOWN))
    # beyond the grid's diagonal a larger disc blocks no other cell: the cap bounds the work
    rows, columns = out.shape
    capped = min(radius, math.hypot(rows, columns) * resolution)
    grown = dilate_grid(out, capped, resolution) if capped > 0.0 else out
    if radius >= 0.0:
        row_offsets, column_offsets = np.indices(out.shape)
        squared = ((row_offsets - robot[0]) ** 2 + (column_offsets - robot[1]) ** 2)
        grown[(squared.astype(float) * (resolution * resolution) <= radius * radius) & ~out] = False
    grown[robot] = False
    return grown


def plan_cells(blocked: NDArray[np.bool_], start: Cell, goal: Cell,
               method: int) -> list[Cell] | None:
    """The cells from start to goal, both included, or None without a path.

    Args:
        blocked: (rows, columns) obstacles.
        start: (row, column) of the start.
        goal: (row, column) of the goal.
        method: `METHOD_ASTAR` or `METHOD_WAVEFRONT`.

    Returns:
        the cell path; None when the goal is blocked or cannot be reached.

    >>> plan_cells(np.zeros((1, 3), bool), (0, 0), (0, 2), METHOD_WAVEFRONT)
    [(0, 0), (0, 1), (0, 2)]
    """
    if method == METHOD_WAVEFRONT:
        return wavefront_path(blocked, start, goal, neighbourhood=8)
    found = grid_astar(blocked, start, goal)
    return None if found is None else found.cells


def nearest_free(blocked: NDArray[np.bool_], cell: Cell, reach: float) -> Cell | None:
    """The free cell nearest `cell` within `reach` cell edges, centre to centre, or None.

    Of equally near cells the one of the lowest row, then the lowest column (the C++ module
    scans the same way, on exact integer distances).

    >>> blocked = np.ones((3, 3), dtype=bool); blocked[0, 1] = blocked[1, 0] = False
    >>> nearest_free(blocked, (1, 1), 1.0), nearest_free(blocked, (2, 2), 1.0)
    ((0, 1), None)
    """
    rows, columns = blocked.shape
    return nearest_free_cell(blocked.ravel().tolist(), columns, rows, cell, reach)

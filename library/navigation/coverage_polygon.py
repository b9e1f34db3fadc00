"""Area covering with overlapping brush lanes along the map's main direction (Algorithm 7.9).

The book plans on a polygon map (Fig. 7.30); here the polygons are given rasterised as an
occupancy grid, cell (row, column) centred at x = (column + ½)·resolution,
y = (row + ½)·resolution. Steps and the choices made where the book is silent:

1. Main direction: every boundary between free and blocked cells votes, weighted by the
   gradient magnitude of the smoothed occupancy, for the direction of the wall through it
   (modulo π); the strongest peak is taken with `localization.angle_histogram.wall_direction`,
   the same estimate the scan-based wall direction uses. The map's border counts as a wall.
2. Lanes: a lattice of square cells of edge `brush_diameter − overlap` is laid over the map with
   its columns along the main direction; a lattice cell is blocked when a blocked map cell
   centre falls inside it or its own centre lies on a blocked map cell or outside the map, so
   the brush centre only travels over free floor. Neighbouring lanes are one lattice edge
   apart and overlap by `overlap`.
3. The stack (Fig. 7.30): while a lane is planned, each run of uncovered free lattice cells
   beside it, on the left and on the right, pushes its start and its end with the direction to
   drive them later. A run ending where the lane ends is a parallel path end in free space
   ((5), (3)); a run ending at an obstacle beside the lane gives the start point beside the
   obstacle ((6), (4)); a run beginning behind an obstacle is the end point where free space
   reopens ((7)); a run beginning at the lane's first cell, at a wall, gives the start points
   of (2). The free cell behind a lane's first cell is pushed too, so a start in the middle of
   the room covers both directions. The loop is `coverage.sweep`, shared with Algorithm 7.8.
4. Popping (8): points already covered are dropped; the vehicle drives to the next one over
   covered lattice cells by `astar.grid_astar` (8-connected, so a transfer leg may step
   diagonally and clip the corner of one uncovered cell) and drives the lane on top of the
   stack. Every leg other than one orthogonal
   step is recorded as a transfer.

Hofner's four elementary abilities (Fig. 7.31) are not modelled; the plan is a list of lattice
cells whose centres are the brush positions.

>>> plan = polygon_coverage(np.zeros((2, 4), bool), (0, 0), 1.0, 1.0, 0.0, direction=0.0)
>>> plan.path.cells
[(0, 0), (0, 1), (0, 2), (0, 3), (1, 3), (1, 2), (1, 1), (1, 0)]
>>> plan.points[:2].tolist()
[[0.5, 0.5], [1.5, 0.5]]
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ib2c.library.localization.angle_histogram import wall_direction
from ib2c.library.navigation.astar import grid_astar
from ib2c.library.navigation.coverage import Cell, CoveragePath, sweep


@dataclass(frozen=True)
class PolygonCoverage:
    """Brush lanes covering a polygonal map.

    Attributes:
        direction: main direction, the lanes' heading from the x-axis (columns) towards the
            y-axis (rows), in (−π/2, π/2] [rad].
        spacing: distance between neighbouring lanes and between brush positions [m].
        origin: (x, y) of the lattice's corner at lattice row 0, column 0 [m].
        blocked: lattice rows × columns, true where the brush centre may not go.
        path: the driven lattice cells, the transfer legs and the covered lattice cells.
        points: (n, 2) brush centres (x, y) of `path.cells` in the map frame [m].
    """

    direction: float
    spacing: float
    origin: tuple[float, float]
    blocked: NDArray[np.bool_]
    path: CoveragePath
    points: NDArray[np.float64]


def main_direction(occupied: ArrayLike, bin_width: float = math.radians(1.0),
                   smoothing: float = 3.0) -> float:
    """Strongest wall direction of an occupancy grid, modulo π.

    Args:
        occupied: rows × columns, non-zero where a cell is blocked.
        bin_width: histogram bin width δα [rad].
        smoothing: standard deviation of the Gaussian smoothing before the gradient [cells].

    Returns:
        the direction from the x-axis (columns) towards the y-axis (rows) in (−π/2, π/2]
        [rad]; 0 when the map has no wall at all.

    >>> rows, columns = np.mgrid[0:40, 0:40] - 19.5
    >>> along, across = np.radians(30.0), np.radians(120.0)  # 30 × 14 cells, turned by 30°
    >>> room = ((np.abs(columns * np.cos(along) + rows * np.sin(along)) > 15)
    ...         | (np.abs(columns * np.cos(across) + rows * np.sin(across)) > 7))
    >>> round(math.degrees(main_direction(room)))
    30
    """
    from scipy import ndimage

    # a frame wider than the smoothing kernel makes the border a wall, not a mirror
    frame = math.ceil(4.0 * smoothing) + 1
    blocked = np.pad(np.asarray(occupied).astype(float), frame, constant_values=1.0)
    smooth = ndimage.gaussian_filter(blocked, smoothing, mode="nearest")
    along_rows = ndimage.sobel(smooth, axis=0)
    along_columns = ndimage.sobel(smooth, axis=1)
    weights = np.hypot(along_rows, along_columns).ravel()
    if not weights.any():
        return 0.0
    bins = max(1, round(math.pi / bin_width))
    width = math.pi / bins
    # a wall runs across its gradient; half a bin of shift centres bin 0 on exactly 0
    wall = np.arctan2(along_rows, along_columns).ravel() + 0.5 * math.pi + 0.5 * width
    index = np.floor(np.mod(wall, math.pi) / width).astype(int) % bins
    histogram = np.bincount(index, weights=weights, minlength=bins).astype(float)
    direction = wall_direction(histogram, width) - 0.5 * width
    return float(direction - math.pi if direction > 0.5 * math.pi else direction)


def lane_lattice(occupied: ArrayLike, resolution: float, spacing: float,
                 direction: float) -> tuple[tuple[float, float], NDArray[np.bool_]]:
    """Square lattice over the map with its columns along `direction`, blocked where unsafe.

    Args:
        occupied: rows × columns, non-zero where a cell is blocked.
        resolution: map cell edge [m].
        spacing: lattice cell edge [m].
        direction: heading of the lattice columns from the x-axis [rad].

    Returns:
        (x, y) of the lattice corner [m] and the lattice rows × columns, true where a blocked
        map cell centre lies inside the lattice cell or the lattice cell's centre is not on a
        free map cell.

    >>> corner, lattice = lane_lattice(np.array([[0, 1], [0, 0]]), 1.0, 1.0, 0.0)
    >>> corner, lattice.astype(int).tolist()
    ((0.0, 0.0), [[0, 1], [0, 0]])
    """
    blocked = np.asarray(occupied).astype(bool)
    rows, columns = blocked.shape
    along = np.array([math.cos(direction), math.sin(direction)])
    across = np.array([-along[1], along[0]])
    corners = np.array([[0.0, 0.0], [columns, 0.0], [0.0, rows], [columns, rows]]) * resolution
    low_along, high_along = (corners @ along).min(), (corners @ along).max()
    low_across, high_across = (corners @ across).min(), (corners @ across).max()
    corner = low_along * along + low_across * across
    shape = (max(1, math.ceil((high_across - low_across) / spacing - 1e-9)),
             max(1, math.ceil((high_along - low_along) / spacing - 1e-9)))
    lattice = np.zeros(shape, dtype=bool)
    map_rows, map_columns = np.nonzero(blocked)
    centres = np.column_stack([map_columns + 0.5, map_rows + 0.5]) * resolution - corner
    lattice_rows = np.clip(np.floor(centres @ across / spacing).astype(int), 0, shape[0] - 1)
    lattice_columns = np.clip(np.floor(centres @ along / spacing).astype(int), 0, shape[1] - 1)
    lattice[lattice_rows, lattice_columns] = True
    grid_rows, grid_columns = np.mgrid[0:shape[0], 0:shape[1]] + 0.5
    x = corner[0] + spacing * (grid_columns * along[0] + grid_rows * across[0])
    y = corner[1] + spacing * (grid_columns * along[1] + grid_rows * across[1])
    below_column = np.floor(x / resolution).astype(int)
    below_row = np.floor(y / resolution).astype(int)
    inside = (below_row >= 0) & (below_row < rows) & (below_column >= 0) & (below_column < columns)
    lattice |= ~inside
    lattice[inside] |= blocked[below_row[inside], below_column[inside]]
    return (float(corner[0]), float(corner[1])), lattice


def polygon_coverage(occupied: ArrayLike, start: Cell, resolution: float, brush_diameter: float,
                     overlap: float, direction: float | None = None) -> PolygonCoverage:
    """Cover a rasterised polygon map with overlapping lanes along its main direction.

    Args:
        occupied: rows × columns, non-zero where a map cell is blocked.
        start: (row, column) of the map cell the vehicle starts in.
        resolution: map cell edge [m].
        brush_diameter: width painted by the brush [m].
        overlap: width painted twice by neighbouring lanes [m], 0 ≤ overlap < brush_diameter.
        direction: lane heading from the x-axis [rad]; None finds the main direction.

    Returns:
        the lattice, its plan and the brush centres; the first lane starts in the free lattice
        cell nearest to the start cell's centre and heads along `direction` or against it,
        whichever leaves the longer free run ahead; nothing is driven when the lattice has no
        free cell.

    Raises:
        ValueError: if the overlap is negative or not smaller than the brush diameter.

    >>> walls = np.zeros((3, 3), bool); walls[1, 1] = True
    >>> plan = polygon_coverage(walls, (0, 0), 1.0, 1.0, 0.0, direction=0.0)
    >>> plan.path.cells, plan.path.transfers
    ([(0, 0), (0, 1), (0, 2), (1, 2), (2, 2), (2, 1), (2, 0), (1, 0)], [])
    """
    if not 0.0 <= overlap < brush_diameter:
        raise ValueError(f"need 0 ≤ overlap < brush diameter, got {overlap} and {brush_diameter}")
    heading = main_direction(occupied) if direction is None else direction
    spacing = brush_diameter - overlap
    origin, blocked = lane_lattice(occupied, resolution, spacing, heading)
    along = np.array([math.cos(heading), math.sin(heading)])
    across = np.array([-along[1], along[0]])
    free = np.argwhere(~blocked)
    if len(free) == 0:
        path = CoveragePath([], [], np.zeros_like(blocked))
        return PolygonCoverage(heading, spacing, origin, blocked, path, np.zeros((0, 2)))
    target = (np.array([start[1], start[0]]) + 0.5) * resolution - origin
    lattice_start = (target @ across / spacing - 0.5, target @ along / spacing - 0.5)
    first = free[np.argmin(np.hypot(free[:, 0] - lattice_start[0], free[:, 1] - lattice_start[1]))]
    row, column = int(first[0]), int(first[1])
    lane = blocked[row]
    ahead = np.argmax(np.append(lane[column:], True))
    behind = np.argmax(np.append(lane[column::-1], True))
    # the first lane starts at the wall behind it, so it runs towards the farther wall
    path = sweep(blocked, (row, column), (0, 1) if ahead >= behind else (0, -1), _astar_transfer)
    cells = np.array(path.cells, dtype=float).reshape(-1, 2) + 0.5
    points = np.asarray(origin) + spacing * (np.outer(cells[:, 1], along)
                                             + np.outer(cells[:, 0], across))
    return PolygonCoverage(heading, spacing, origin, blocked, path, points)


def _astar_transfer(blocked: np.ndarray, covered: np.ndarray, cells: list[Cell],
                    transfers: list[tuple[int, int]], target: Cell) -> None:
    """Drive to `target` on the shortest 8-connected way over covered cells (step (8))."""
    passable = covered.copy()
    passable[target] = True
    leg = grid_astar(~passable, cells[-1], target)
    if leg is None:
        raise RuntimeError("an uncovered point beside the covered area is always reachable")
    step = abs(target[0] - cells[-1][0]) + abs(target[1] - cells[-1][1])
    if len(leg.cells) > 2 or step != 1:
        transfers.append((len(cells) - 1, len(cells) + len(leg.cells) - 2))
    cells += leg.cells[1:]

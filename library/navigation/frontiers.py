"""Frontier points of interest on a probabilistic occupancy grid (§7.2.5, §7.2.2).

What `navigation.frontier_explorer` does once per choice, as functions. Algorithm 7.11 places
its points of interest (POIs) at the through-ways between the explored and the unexplored part
of the map and drives to them through explored cells; on an occupancy grid built in the loop
those through-ways are the **frontiers** [MINE: the book works on a map it reveals by line of
sight; the grid here is the laser's own], and the next POI is found by flooding (§7.2.2) from
the robot through the explored free cells:

- a cell is *free* below `free_threshold`, an *obstacle* above `occupied_threshold` and
  *unknown* otherwise: never observed (exactly ½, or NaN) or observed too little to tell — the
  ragged rim of what the laser has swept, where beams fan out, holds cells a little under ½;
- the robot stands on free ground: the cells of its footprint (centres within `robot_radius`
  of its cell's centre) count as free and not unknown, whatever the map says, unless they are
  obstacles;
- a free cell is *passable* when no obstacle cell's centre lies within `robot_radius` of its
  centre, and *clear* when none lies within `clearance` (the obstacles grown by the body's
  radius, and by a margin more, §7.2.1; `grown_obstacles.dilate_grid`);
- the flood starts at the robot's cell and steps to the 8 neighbours in the wavefront's order
  E, S, W, N, SE, SW, NW, NE (rows growing): into a passable cell from any cell, into a free
  cell that is not passable only from a cell that is not passable either — so a robot standing
  near a wall gets out into the open, and once out the flood keeps its distance from walls, as
  the planner's grown obstacles do;
- a *frontier* cell is a clear cell the flood reaches with at least `min_unknown` unknown cells
  among its 8 neighbours (a single cell between two laser beams far away is not a through-way);
- the POI is the first frontier cell the flood reaches, the nearest in flood steps, that lies
  farther than `visited_radius` from every POI visited before (the book's visited marks: a POI
  driven to whose surroundings still hold unknown cells is not chosen again).

>>> grid = np.full((3, 6), 0.2); grid[:, 4:] = 0.5; grid[0, 0] = 0.9
>>> free, clear = classify(grid, 0.45, 0.65, 0.0, 1.0)     # passable and clear alike here
>>> order = flood_order(free, clear, (1, 1))
>>> unknown = unknown_cells(grid, 0.45, 0.65)
>>> first_frontier(unknown, clear, order, 3, [], 1.0, 1.0, (0.0, 0.0))
(1, 3)
>>> first_frontier(unknown, clear, order, 2, [(3.5, 1.5)], 0.5, 1.0, (0.0, 0.0))  # (1, 3) seen
(2, 3)
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ib2c.library.navigation.grown_obstacles import dilate_grid

Cell = tuple[int, int]

STEPS = ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, -1), (-1, 1))
"""Neighbour steps (row, column) of the flood: E, S, W, N, then SE, SW, NW, NE."""


def unknown_cells(probability: NDArray[np.float64], free_threshold: float,
                  occupied_threshold: float) -> NDArray[np.bool_]:
    """Cells neither free nor obstacles (NaN included): the unknown ones of the module doc.

    >>> unknown_cells(np.array([0.5, np.nan, 0.4, 0.47, 0.7]), 0.45, 0.65).tolist()
    [True, True, False, True, False]
    """
    with np.errstate(invalid="ignore"):
        return ~((probability < free_threshold) | (probability > occupied_threshold))


def classify(probability: NDArray[np.float64], free_threshold: float,
             occupied_threshold: float, clearance: float,
             resolution: float) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """The free cells and, of those, the ones `clearance` away from every obstacle.

    With the robot's radius for `clearance` the second are the passable cells of the module
    doc, with the clearance of a point of interest the clear ones.

    Args:
        probability: (rows, columns) probability of occupied [1].
        free_threshold: a cell below it is free [1].
        occupied_threshold: a cell above it is an obstacle [1].
        clearance: no obstacle cell's centre lies within it of a cell of the second [m].
        resolution: cell edge [m].

    Returns:
        (free, away), each (rows, columns).

    >>> free, clear = classify(np.array([[0.2, 0.9, 0.2, 0.2]]), 0.45, 0.65, 1.0, 1.0)
    >>> free.tolist(), clear.tolist()
    ([[True, False, True, True]], [[False, False, False, True]])
    """
    with np.errstate(invalid="ignore"):
        free = probability < free_threshold
        obstacles = probability > occupied_threshold
    grown = dilate_grid(obstacles, clearance, resolution) if clearance > 0.0 else obstacles
    return free, free & ~grown


def footprint(shape: tuple[int, int], robot: Cell, radius: float,
              resolution: float) -> NDArray[np.bool_]:
    """The cells whose centres lie within `radius` [m] of the robot's cell's centre.

    >>> footprint((3, 4), (1, 1), 1.0, 1.0).astype(int).tolist()
    [[0, 1, 0, 0], [1, 1, 1, 0], [0, 1, 0, 0]]
    """
    rows, columns = np.indices(shape)
    squared = ((rows - robot[0]) ** 2 + (columns - robot[1]) ** 2).astype(float)
    return squared * (resolution * resolution) <= radius * radius


def flood_order(free: NDArray[np.bool_], passable: NDArray[np.bool_],
                robot: Cell) -> NDArray[np.int64]:
    """The cells the flood reaches from the robot's cell, in the order it reaches them.

    Breadth first, a whole wave per numpy step: the candidates of a wave are its cells' 8
    neighbours, cell by cell in the wave's order and per cell in the neighbour order, and each
    cell reached is kept where it occurs first — the order of a first-in first-out queue.

    Args:
        free: (rows, columns) free cells.
        passable: (rows, columns) passable cells (`classify` with the robot's radius).
        robot: (row, column) of the robot, always reached first.

    Returns:
        (n, 2) (row, column) cells, the robot's first.

    >>> free = np.array([[True, False, True], [True, True, True]])
    >>> flood_order(free, free, (0, 0)).tolist()
    [[0, 0], [1, 0], [1, 1], [1, 2], [0, 2]]
    """
    rows, columns = free.shape
    # a frame of blocked cells spares the bounds tests
    framed_free = np.pad(free, 1).ravel()
    framed_open = np.pad(passable, 1).ravel()
    width = columns + 2
    offsets = np.array([dr * width + dc for dr, dc in STEPS], dtype=np.int64)
    reached = np.zeros(framed_free.size, dtype=bool)
    start = (robot[0] + 1) * width + robot[1] + 1
    reached[start] = True
    wave = np.array([start], dtype=np.int64)
    waves = [wave]
    while len(wave):
        candidates = (wave[:, None] + offsets[None, :]).ravel()
        from_open = np.repeat(framed_open[wave], len(offsets))
        allowed = framed_free[candidates] & ~reached[candidates] & (
            framed_open[candidates] | ~from_open)
        candidates = candidates[allowed]
        _, first = np.unique(candidates, return_index=True)
        wave = candidates[np.sort(first)]
        reached[wave] = True
        waves.append(wave)
    order = np.concatenate(waves)
    return np.column_stack((order // width - 1, order % width - 1))


def first_frontier(unknown: NDArray[np.bool_], clear: NDArray[np.bool_],
                   order: NDArray[np.int64], min_unknown: float,
                   visited: list[tuple[float, float]], visited_radius: float,
                   resolution: float, origin: tuple[float, float]) -> Cell | None:
    """The first frontier cell of the flood away from every visited POI, or None.

    Args:
        unknown: (rows, columns) unknown cells (`unknown_cells`).
        clear: (rows, columns) clear cells (`classify`).
        order: the flood's (row, column) cells (`flood_order`).
        min_unknown: unknown cells among the 8 neighbours that make a frontier cell.
        visited: (x [m], y [m]) of the POIs visited.
        visited_radius: a cell whose centre lies within it of a visited POI is not chosen [m].
        resolution: cell edge [m].
        origin: (x [m], y [m]) of the grid's lower-left corner.

    Returns:
        (row, column) of the POI.
    """
    padded = np.pad(unknown, 1)
    rows, columns = unknown.shape
    around = np.zeros((rows, columns), dtype=np.int64)
    for dr, dc in STEPS:
        around += padded[1 + dr:1 + dr + rows, 1 + dc:1 + dc + columns]
    row, column = order[:, 0], order[:, 1]
    chosen = clear[row, column] & (around[row, column] >= min_unknown)
    x = origin[0] + (column + 0.5) * resolution
    y = origin[1] + (row + 0.5) * resolution
    limit = visited_radius * visited_radius
    for vx, vy in visited:
        chosen &= ~((x - vx) * (x - vx) + (y - vy) * (y - vy) <= limit)
    found = np.flatnonzero(chosen)
    return (int(row[found[0]]), int(column[found[0]])) if len(found) else None

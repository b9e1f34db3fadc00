"""Paths a controller plans while it runs, and the shortest path the world allows.

A sensing module whose skill plans a path (its class has `plan_points()`, an (n, 2) array of
waypoints in the world frame [m], empty when it has no plan) is a planner: the simulation takes
a snapshot of its plan every `map_period` seconds and after the last cycle, the MCAP trace
carries them on `/ib2c/plan/MODULE`, the trajectory plot draws the first and the last plan, and
the report sets the distance travelled against the first plan's length and against the
**shortest path** the world allows the robot's body.

The shortest path is planned on the world itself, not on anything the robot knows: the
obstacles are rasterised on cells of `SHORTEST_RESOLUTION` (`ib2c.runtime.maps.world_raster`),
grown by the body's radius (a cell is blocked when its centre lies nearer to an obstacle cell
than the radius), and A* (8-connected, octile) runs from the start through every goal in turn.
It is a length on the cell lattice between the cells of the start and the goals: within a cell
of the true length per leg where a straight or diagonal line is shortest, and up to 8 % above it
on legs at other angles (octile steps).

>>> plan_length(np.array([[0.0, 0.0], [3.0, 4.0], [3.0, 5.0]]))
6.0
>>> float(plan_length(np.zeros((0, 2))))
0.0
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

SHORTEST_RESOLUTION = 0.05
"""Cell edge of the grid the shortest path is planned on [m]."""


def plan_length(points: NDArray[np.float64]) -> float:
    """The length of a polyline of waypoints (n, 2) [m]; 0 for fewer than two points."""
    if len(points) < 2:
        return 0.0
    return float(np.hypot(*np.diff(points, axis=0).T).sum())


def shortest_path_length(world, radius: float, start: Sequence[float],
                         goals: Sequence[Sequence[float]],
                         resolution: float = SHORTEST_RESOLUTION) -> float:
    """Length of the shortest path through every goal in turn that keeps the body clear [m].

    Args:
        world: the world's obstacles (`WorldGeometry`).
        radius: how far the body reaches from its origin [m].
        start: (x, y) where the robot starts [m].
        goals: the goals in the order they are to be reached [m].
        resolution: cell edge of the planning grid [m].

    Returns:
        The length, NaN when some goal cannot be reached (or a leg starts or ends in a blocked
        cell).
    """
    from scipy.ndimage import distance_transform_edt

    from ib2c.library.mapping.grid import GridImage
    from ib2c.library.navigation.astar import grid_astar
    from ib2c.runtime.maps import world_raster

    points = np.array([start[:2], *[g[:2] for g in goals]], dtype=float)
    x_min, y_min, x_max, y_max = world.bounds()
    x_min, y_min = min(x_min, points[:, 0].min()), min(y_min, points[:, 1].min())
    x_max, y_max = max(x_max, points[:, 0].max()), max(y_max, points[:, 1].max())
    margin = radius + 2 * resolution
    origin_x, origin_y = x_min - margin, y_min - margin
    columns = int(math.ceil((x_max + margin - origin_x) / resolution))
    rows = int(math.ceil((y_max + margin - origin_y) / resolution))
    image = GridImage(np.zeros((rows, columns)), resolution, origin_x, origin_y)
    obstacles = world_raster(image, world)
    clearance = distance_transform_edt(~obstacles) * resolution
    blocked = clearance < radius
    cells = [(int((y - origin_y) // resolution), int((x - origin_x) // resolution))
             for x, y in points]
    total = 0.0
    for start_cell, goal_cell in zip(cells, cells[1:], strict=False):
        ends = [_free_near(blocked, cell) for cell in (start_cell, goal_cell)]
        if ends[0] is None or ends[1] is None:
            return math.nan
        path = grid_astar(blocked, ends[0], ends[1])
        if path is None:
            return math.nan
        total += path.cost * resolution
    return total


NEAR_CELLS = 2
"""How many cells from a start or goal the nearest free cell may lie: the body clears a start
the simulator accepted, but the raster's growing is half a cell more cautious than that."""


def _free_near(blocked: NDArray[np.bool_], cell: tuple[int, int]) -> tuple[int, int] | None:
    """`cell` if it is free, else the nearest free cell within `NEAR_CELLS`, else None."""
    rows, columns = blocked.shape
    row, column = cell
    best: tuple[float, tuple[int, int]] | None = None
    for dr in range(-NEAR_CELLS, NEAR_CELLS + 1):
        for dc in range(-NEAR_CELLS, NEAR_CELLS + 1):
            r, c = row + dr, column + dc
            if 0 <= r < rows and 0 <= c < columns and not blocked[r, c]:
                candidate = (math.hypot(dr, dc), (r, c))
                if best is None or candidate < best:
                    best = candidate
    return None if best is None else best[1]

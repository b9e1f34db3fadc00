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
than the radius), and Dijkstra's algorithm on the 8-connected free cells (no corner cutting)
runs from the start through every goal in turn, each reached within the world's tolerance.
It is a length on the cell lattice between the cells of the start and the goals: within two
cells of the true length per leg where a straight or diagonal line is shortest, and up to 8 %
above it on legs at other angles (octile steps).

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
                         goals: Sequence[Sequence[float]], tolerance: float = 0.0,
                         resolution: float = SHORTEST_RESOLUTION) -> float:
    """Length of the shortest path through every goal in turn that keeps the body clear [m].

    A goal counts as reached, as in the simulator, anywhere within `tolerance` of it: each leg
    ends at the free cell within `tolerance` of its goal that is nearest along the path, and
    the next leg starts there (so the legs are each shortest, their chain nearly so).

    Args:
        world: the world's obstacles (`WorldGeometry`).
        radius: how far the body reaches from its origin [m].
        start: (x, y) where the robot starts [m].
        goals: the goals in the order they are to be reached [m].
        tolerance: distance from a goal at which it counts as reached [m].
        resolution: cell edge of the planning grid [m].

    Returns:
        The length, NaN when some goal cannot be reached.
    """
    from scipy.ndimage import distance_transform_edt
    from scipy.sparse.csgraph import dijkstra

    from ib2c.library.mapping.grid import GridImage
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
    clearance = distance_transform_edt(~world_raster(image, world)) * resolution
    blocked = clearance < radius
    graph = _lattice(blocked, resolution)
    centre_x = origin_x + (np.arange(columns) + 0.5) * resolution
    centre_y = origin_y + (np.arange(rows) + 0.5) * resolution
    here = _free_near(blocked, (int((points[0, 1] - origin_y) // resolution),
                                int((points[0, 0] - origin_x) // resolution)))
    if here is None:
        return math.nan
    total = 0.0
    for goal_x, goal_y in points[1:]:
        near = ((centre_x[None, :] - goal_x) ** 2 + (centre_y[:, None] - goal_y) ** 2
                <= max(tolerance, resolution) ** 2) & ~blocked
        if not near.any():
            return math.nan
        distance = dijkstra(graph, indices=here[0] * columns + here[1]).reshape(rows, columns)
        distance = np.where(near, distance, np.inf)
        end = np.unravel_index(int(np.argmin(distance)), distance.shape)
        if not math.isfinite(distance[end]):
            return math.nan
        total += float(distance[end])
        here = (int(end[0]), int(end[1]))
    return total


def _lattice(blocked: NDArray[np.bool_], resolution: float):
    """The 8-connected graph of the free cells (a sparse matrix of step lengths [m])."""
    from scipy.sparse import coo_matrix

    rows, columns = blocked.shape
    index = np.arange(rows * columns).reshape(rows, columns)
    free = ~blocked
    sources, targets, weights = [], [], []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        r0, r1 = max(0, -dr), rows - max(0, dr)
        c0, c1 = max(0, -dc), columns - max(0, dc)
        a = (slice(r0, r1), slice(c0, c1))
        b = (slice(r0 + dr, r1 + dr), slice(c0 + dc, c1 + dc))
        both = free[a] & free[b]
        if dr and dc:  # no corner cutting: a diagonal step needs both orthogonal cells free
            both &= free[r0:r1, c0 + dc:c1 + dc] & free[r0 + dr:r1 + dr, c0:c1]
        step = resolution * (math.sqrt(2.0) if dr and dc else 1.0)
        sources.append(index[a][both])
        targets.append(index[b][both])
        weights.append(np.full(int(both.sum()), step))
    source, target = np.concatenate(sources), np.concatenate(targets)
    weight = np.concatenate(weights)
    size = rows * columns
    return coo_matrix((np.concatenate([weight, weight]),
                       (np.concatenate([source, target]), np.concatenate([target, source]))),
                      shape=(size, size)).tocsr()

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

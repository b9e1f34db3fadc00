"""Exploration with points of interest on a grid map (§7.2.5, Algorithm 7.11, Figs. 7.33–7.34).

The vehicle of radius r carries a sensor of reach R; d is the typical distance to nearby
objects (r ≪ d < R). From every point it checks the map, places points of interest (POIs),
pushes them, pops the next free one, marks it visited and drives there through explored cells.
The map is explored when the stack is empty. All lengths are in cell edges.

How the book's steps are read on a grid (the book gives them in words only):

- checking the map: every cell within R whose centre is in line of sight (no obstacle cell on
  the segment between the centres, sampled every half cell) becomes known, free or obstacle;
- through-ways are the frontiers, 8-connected groups of known free cells next to an unknown
  cell, within R of the vehicle; a frontier at least 3r wide (largest distance between its
  cells plus one cell) gets a POI aimed at its middle (the cell nearest its centre of
  gravity), at most 4/5 R from the vehicle;
- with no known obstacle within R the vehicle is in open room: the POIs go at 2/3 R, 90°
  apart, starting 90° from the last POI placed, in directions that still have unknown cells
  within R;
- a POI is the known free cell nearest to its aim point that the vehicle can reach through
  known free cells and that keeps 3/2 r from every known obstacle;
- a new POI less than 3r from the vehicle (it would not move) or within d of a free POI (the
  same through-way seen again) is not placed; within d of a visited POI (the start counts as
  one) it closes a loop: it is pushed marked closed, and popping it just moves on
  to the next (the book's "not free, go on at (**)");
- a free POI whose surroundings up to R were fully explored meanwhile is closed when popped;
- driving is `astar.grid_astar` over the known free cells.

>>> world = np.ones((7, 14), dtype=bool); world[2:5, 1:13] = False
>>> result = explore(world, (3, 1), vehicle_radius=0.5, sensor_range=5.0, loop_distance=2.0)
>>> bool((result.known[2:5, 1:13] == FREE).all()), result.visited
(True, [(2, 5), (2, 9), (2, 11)])
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
from numpy.typing import ArrayLike

from ib2c.library.navigation.astar import grid_astar
from ib2c.library.navigation.wavefront import flood

UNKNOWN, FREE, OBSTACLE = -1, 0, 1
"""Cell values of the explored map."""


class PoiState(StrEnum):
    """Mark of a point of interest."""

    FREE = "free"
    VISITED = "visited"
    CLOSED = "closed"


@dataclass
class PointOfInterest:
    """A place to drive to.

    Attributes:
        cell: (row, column).
        state: free until visited; closed when it closes a loop or has nothing left to see.
    """

    cell: tuple[int, int]
    state: PoiState = PoiState.FREE


@dataclass(frozen=True)
class ExplorationResult:
    """Outcome of an exploration.

    Attributes:
        known: the explored map, −1 unknown, 0 free, 1 obstacle.
        route: every cell driven through, from the start.
        visited: the POIs in the order they were visited (the start not included).
        loops: how many loops were closed.
        points: the start (marked visited) and every POI placed, with its final mark.
    """

    known: np.ndarray
    route: list[tuple[int, int]]
    visited: list[tuple[int, int]]
    loops: int
    points: list[PointOfInterest]


def sense(world: ArrayLike, known: np.ndarray, cell: tuple[int, int],
          sensor_range: float) -> None:
    """Reveal the cells within reach and in line of sight, in place.

    Args:
        world: rows × columns, true where a cell is blocked (the ground truth).
        known: the explored map to update (−1 unknown, 0 free, 1 obstacle).
        cell: (row, column) of the sensor.
        sensor_range: R [cell edges].

    >>> known = np.full((1, 5), UNKNOWN); sense(np.array([[0, 0, 1, 0, 0]]), known, (0, 0), 9)
    >>> known.tolist()
    [[0, 0, 1, -1, -1]]
    """
    blocked = np.asarray(world).astype(bool)
    rows, cols = np.indices(blocked.shape)
    offsets = np.stack([rows - cell[0], cols - cell[1]], axis=-1).reshape(-1, 2)
    inside = np.hypot(offsets[:, 0], offsets[:, 1]) <= sensor_range
    targets = offsets[inside]
    samples = max(2, math.ceil(2 * sensor_range))
    fractions = np.arange(1, samples) / samples
    points = np.rint(cell + fractions[None, :, None] * targets[:, None, :]).astype(np.int64)
    at_target = (points == (targets + cell)[:, None, :]).all(axis=-1)
    hidden = (blocked[points[..., 0], points[..., 1]] & ~at_target).any(axis=1)
    seen = targets[~hidden] + cell
    known[seen[:, 0], seen[:, 1]] = np.where(blocked[seen[:, 0], seen[:, 1]], OBSTACLE, FREE)


def _aim_cell(known: np.ndarray, cell: tuple[int, int], aim: np.ndarray,
              keep_away: float) -> tuple[int, int] | None:
    """The reachable known free cell with clearance nearest to the aim point."""
    from scipy import ndimage

    reachable = flood(known != FREE, cell) > 0
    clearance = ndimage.distance_transform_edt(known != OBSTACLE)
    candidates = np.argwhere(reachable & (clearance >= keep_away))
    if not len(candidates):
        return None
    nearest = candidates[np.argmin(np.hypot(*(candidates - aim).T))]
    return int(nearest[0]), int(nearest[1])


def place_points(known: np.ndarray, cell: tuple[int, int], vehicle_radius: float,
                 sensor_range: float, last_bearing: float | None = None) -> list[tuple[int, int]]:
    """POI cells from one point of view (step 2 of Algorithm 7.11).

    Args:
        known: the explored map (−1 unknown, 0 free, 1 obstacle).
        cell: (row, column) of the vehicle.
        vehicle_radius: r [cell edges].
        sensor_range: R [cell edges].
        last_bearing: bearing of the last POI placed, atan2(Δrow, Δcolumn) [rad], for the
            open-room rule.

    Returns:
        the new POI cells (possibly repeated or close to older ones; `explore` filters).

    >>> known = np.zeros((3, 9), dtype=int); known[:, 7:] = UNKNOWN; known[[0, 2], :7] = 1
    >>> place_points(known, (1, 0), vehicle_radius=0.3, sensor_range=6.0)
    [(1, 5)]
    """
    rows, cols = np.indices(known.shape)
    near = np.hypot(rows - cell[0], cols - cell[1]) <= sensor_range
    from scipy import ndimage

    unknown = known == UNKNOWN
    bordering = ndimage.binary_dilation(unknown, structure=ndimage.generate_binary_structure(2, 1))
    frontier = (known == FREE) & bordering & near
    keep_away = 1.5 * vehicle_radius
    origin = np.array(cell, dtype=float)
    cells: list[tuple[int, int]] = []
    if (known[near] == OBSTACLE).any():
        labels, count = ndimage.label(frontier, structure=np.ones((3, 3)))
        for label in range(1, count + 1):
            members = np.argwhere(labels == label).astype(float)
            spread = members[:, None, :] - members[None, :, :]
            if np.hypot(spread[..., 0], spread[..., 1]).max() + 1.0 < 3 * vehicle_radius:
                continue
            middle = members[np.argmin(np.hypot(*(members - members.mean(axis=0)).T))]
            away = middle - origin
            distance = float(np.hypot(*away))
            aim = origin + away * min(1.0, 0.8 * sensor_range / distance) if distance else middle
            found = _aim_cell(known, cell, aim, keep_away)
            if found is not None:
                cells.append(found)
        return cells
    start = 0.0 if last_bearing is None else last_bearing + math.pi / 2
    for quarter in range(4):
        bearing = start + quarter * math.pi / 2
        aim = origin + 2 / 3 * sensor_range * np.array([math.sin(bearing), math.cos(bearing)])
        if not (unknown & (np.hypot(rows - aim[0], cols - aim[1]) <= sensor_range)).any():
            continue
        found = _aim_cell(known, cell, aim, keep_away)
        if found is not None:
            cells.append(found)
    return cells


def explore(world: ArrayLike, start: tuple[int, int], vehicle_radius: float,
            sensor_range: float, loop_distance: float) -> ExplorationResult:
    """Explore a world with points of interest (Algorithm 7.11).

    Args:
        world: rows × columns, true where a cell is blocked (the ground truth the sensor sees).
        start: (row, column) of the vehicle, free.
        vehicle_radius: r [cell edges].
        sensor_range: R [cell edges].
        loop_distance: d [cell edges], r ≪ d < 2/3 R (POIs lie 2/3 R to 4/5 R from the
            vehicle; a larger d would close every new POI against the last visited one).

    Returns:
        the explored map, the route, the visited POIs, the loops closed and every POI.

    Raises:
        ValueError: if d is not between 0 and 2/3 R, or the start is blocked.
    """
    if not 0 < loop_distance < 2 / 3 * sensor_range:
        raise ValueError(f"loop distance {loop_distance} must lie in (0, 2/3 R = "
                         f"{2 / 3 * sensor_range})")
    blocked = np.asarray(world).astype(bool)
    if blocked[start]:
        raise ValueError(f"the start {start} is blocked")
    known = np.full(blocked.shape, UNKNOWN, dtype=np.int64)
    here = start
    route, visited = [start], []
    # the start counts as a visited point: coming back near it closes a loop
    points = [PointOfInterest(start, PoiState.VISITED)]
    stack: list[PointOfInterest] = []
    loops = 0
    last_bearing: float | None = None
    while True:
        sense(blocked, known, here, sensor_range)
        for cell in place_points(known, here, vehicle_radius, sensor_range, last_bearing):
            if (math.dist(cell, here) < 3 * vehicle_radius
                    or _nearest(points, PoiState.FREE, cell) < loop_distance):
                continue
            new = PointOfInterest(cell)
            if _nearest(points, PoiState.VISITED, cell) < loop_distance:
                new.state = PoiState.CLOSED
                loops += 1
            points.append(new)
            stack.append(new)
            last_bearing = math.atan2(cell[0] - here[0], cell[1] - here[1])
        while stack:
            point = stack.pop()
            if point.state is PoiState.FREE and not _anything_to_see(known, point.cell,
                                                                     sensor_range):
                point.state = PoiState.CLOSED
            if point.state is not PoiState.FREE:
                continue
            path = grid_astar(known != FREE, here, point.cell)
            point.state = PoiState.VISITED
            if path is None:
                continue
            route += path.cells[1:]
            visited.append(point.cell)
            here = point.cell
            break
        else:
            return ExplorationResult(known, route, visited, loops, points)


def _nearest(points: list[PointOfInterest], state: PoiState, cell: tuple[int, int]) -> float:
    return min((math.dist(p.cell, cell) for p in points if p.state is state), default=math.inf)


def _anything_to_see(known: np.ndarray, cell: tuple[int, int], sensor_range: float) -> bool:
    rows, cols = np.indices(known.shape)
    near = np.hypot(rows - cell[0], cols - cell[1]) <= sensor_range
    return bool((known[near] == UNKNOWN).any())

"""How much of a world's free space the robot's laser has seen, from the simulator's truth.

An explorer's report measures what it saw with what only the simulator knows: the true pose of
every scan and the world's obstacles. The world is rasterised on cells of `RESOLUTION`
(`maps.world_raster`: a cell is occupied when an obstacle covers part of it); its **free space**
is the free cells 4-connected to the start's cell, so the outside of a building and the inside
of furniture do not count. A cell is **seen** when a laser beam passes through it: every beam
of every recorded scan, from the laser's true position along its direction up to its range
(up to the laser's max_range without an echo; a beam without a measurement sees nothing),
sampled every quarter cell. The network's own map plays no part: the figure says what the
sensor covered, however well or badly the map was built from it.

>>> from ib2c.runtime.world_geometry import WorldGeometry, box_polygon
>>> walls = [((1.0, -0.05), (2.2, 0.1)), ((1.0, 1.05), (2.2, 0.1)),
...          ((-0.05, 0.5), (0.1, 1.2)), ((2.05, 0.5), (0.1, 1.2))]
>>> room = WorldGeometry([box_polygon(c, s, 0.0) for c, s in walls], [])  # 2 m × 1 m inside
>>> free = free_space(room, (0.5, 0.5), resolution=0.25)     # cells wholly inside the walls
>>> int(free.cells.sum()), free.cells.shape
(21, (9, 13))
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ib2c.library.mapping.grid import GridImage
from ib2c.runtime.maps import world_raster
from ib2c.runtime.world_geometry import WorldGeometry

RESOLUTION = 0.05
"""Cell edge of the raster the free space is measured on [m]."""

MARGIN = 0.5
"""Free border around the world's obstacles [m], so a start outside them has room."""


@dataclass(frozen=True)
class FreeSpace:
    """The free cells of a world reachable from a start.

    Attributes:
        cells: (rows, columns) booleans, row k along y from origin_y.
        origin_x: x of the lower-left corner of cell (0, 0) [m].
        origin_y: y of that corner [m].
        resolution: cell edge [m].
    """

    cells: NDArray[np.bool_]
    origin_x: float
    origin_y: float
    resolution: float


def free_space(world: WorldGeometry, start: tuple[float, float],
               resolution: float = RESOLUTION) -> FreeSpace:
    """The world's free cells 4-connected to the start's cell (see the module doc).

    Args:
        world: the world's obstacles.
        start: (x [m], y [m]) of the start.
        resolution: cell edge [m].
    """
    from scipy import ndimage

    low_x, low_y, high_x, high_y = world.bounds()
    low_x, low_y = min(low_x, start[0]) - MARGIN, min(low_y, start[1]) - MARGIN
    high_x, high_y = max(high_x, start[0]) + MARGIN, max(high_y, start[1]) + MARGIN
    columns = int(math.ceil((high_x - low_x) / resolution))
    rows = int(math.ceil((high_y - low_y) / resolution))
    image = GridImage(np.zeros((rows, columns)), resolution, low_x, low_y)
    free = ~world_raster(image, world)
    labels, _ = ndimage.label(free)
    row = int((start[1] - low_y) / resolution)
    column = int((start[0] - low_x) / resolution)
    label = labels[row, column]
    cells = labels == label if label else np.zeros_like(free)
    return FreeSpace(cells, low_x, low_y, resolution)


def seen_cells(space: FreeSpace, scans, poses: NDArray[np.float64], mount: tuple[float, float,
               float], first_angle: float, increment: float,
               max_range: float) -> NDArray[np.bool_]:
    """The cells of `space`'s raster that a beam of the scans passes through.

    Args:
        space: the raster (its `cells` give the shape).
        scans: the ranges of every scan [m], one array of beams each (NaN or negative: no
            measurement; +inf or at least max_range: no echo).
        poses: (n, 3) true pose (x [m], y [m], heading [rad]) of the robot at every scan.
        mount: the laser's pose on the body (x [m], y [m], yaw [rad]).
        first_angle: direction of the first beam in the laser's frame [rad].
        increment: angle between neighbouring beams [rad].
        max_range: the laser's reach [m].

    Returns:
        (rows, columns) booleans.
    """
    rows, columns = space.cells.shape
    seen = np.zeros(rows * columns, dtype=bool)
    step = space.resolution / 4
    distances = np.arange(0.0, max_range, step)
    for ranges, (x, y, heading) in zip(scans, poses, strict=True):
        ranges = np.asarray(ranges, dtype=float)
        with np.errstate(invalid="ignore"):
            reach = np.where(ranges >= max_range, max_range, ranges)
            valid = reach >= 0.0
        cosine, sine = math.cos(heading), math.sin(heading)
        laser_x = x + cosine * mount[0] - sine * mount[1]
        laser_y = y + sine * mount[0] + cosine * mount[1]
        angles = heading + mount[2] + first_angle + increment * np.arange(len(ranges))
        inside = valid[:, None] & (distances[None, :] < reach[:, None])
        px = laser_x + np.cos(angles)[:, None] * distances[None, :]
        py = laser_y + np.sin(angles)[:, None] * distances[None, :]
        column = np.floor((px[inside] - space.origin_x) / space.resolution).astype(np.int64)
        row = np.floor((py[inside] - space.origin_y) / space.resolution).astype(np.int64)
        keep = (column >= 0) & (column < columns) & (row >= 0) & (row < rows)
        seen[row[keep] * columns + column[keep]] = True
    return seen.reshape(rows, columns)


def seen_percent(result, robot, world: WorldGeometry,
                 start: tuple[float, float]) -> float | None:
    """The percentage of the world's free space the run's lasers have seen, or None.

    Args:
        result: a `SimulationResult` with its scans and true poses.
        robot: the robot description (its laser specs).
        world: the world's obstacles.
        start: (x [m], y [m]) of the run's start.

    Returns:
        None when the robot has no laser or the start's cell is not free.
    """
    from ib2c.designer.robot_description import LaserSpec

    lasers = {name: spec for name, spec in robot.sensors.items() if isinstance(spec, LaserSpec)}
    if not lasers:
        return None
    space = free_space(world, start)
    total = int(space.cells.sum())
    if not total:
        return None
    times = np.array([row[0] for row in result.pose])
    truth = result.trajectory
    seen = np.zeros_like(space.cells)
    for name, spec in lasers.items():
        scans = [scan for _, sensor, scan in result.scans if sensor == name]
        at = np.searchsorted(times, [t for t, sensor, _ in result.scans if sensor == name])
        at = np.minimum(at, len(truth) - 1)
        increment = spec.field_of_view / max(spec.beams - 1, 1)
        seen |= seen_cells(space, scans, truth[at], tuple(spec.pose), -spec.field_of_view / 2,
                           increment, spec.max_range)
    return 100.0 * int((seen & space.cells).sum()) / total


@dataclass(frozen=True)
class ExplorationFigures:
    """An exploring run's figures against the simulator's truth; NaN where one does not apply.

    Attributes:
        seen_percent: the world's free space the lasers have seen [%].
        map_right_percent: observed cells of the controller's (first) map that agree with the
            world, at the run's end (`maps.map_agreement`) [%].
        final_position_error: the pose estimate's position error at the last cycle [m].
        final_heading_error: its heading error there [rad].
    """

    seen_percent: float
    map_right_percent: float
    final_position_error: float
    final_heading_error: float

    def describe(self, estimate: str) -> str:
        """One line for the run's report; `estimate` names the pose estimate's module.

        >>> ExplorationFigures(93.25, 97.5, 0.042, 0.01).describe("pose")
        'exploration: 93.2 % of the free space seen by the laser, map 97.5 % right, final \
localization error (`pose`) 0.042 m, 0.57°'
        """
        return (f"exploration: {self.seen_percent:.1f} % of the free space seen by the laser, "
                f"map {self.map_right_percent:.1f} % right, final localization error "
                f"(`{estimate}`) {self.final_position_error:.3f} m, "
                f"{math.degrees(self.final_heading_error):.2f}°")


def exploration_figures(result, robot, world, start: tuple[float, float]) -> ExplorationFigures:
    """The figures of a run (a `SimulationResult`) in a world (a `WorldSpec`) from `start`."""
    from ib2c.runtime.maps import map_agreement

    geometry = world.geometry()
    seen = seen_percent(result, robot, geometry, start)
    right = math.nan
    if result.maps:
        last = next(iter(result.maps.values()))[-1][1]
        right = map_agreement(last, geometry).right_percent
    position, heading = result.localization_errors()
    return ExplorationFigures(math.nan if seen is None else seen, right,
                              float(position[-1]) if len(position) else math.nan,
                              float(heading[-1]) if len(heading) else math.nan)

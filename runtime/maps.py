"""Maps a controller builds while it runs: snapshots, agreement with the world, Foxglove grids.

A sensing module whose skill has a `map_image()` method (`ib2c.library.mapping.grid.GridImage`)
is a map: the simulation takes a snapshot of it every `map_period` seconds of simulated time
and at the end of the run, the MCAP trace carries every snapshot as a `foxglove.Grid` message
on `/ib2c/map/MODULE`, and the report compares the final map with the world.

**Agreement with the world.** The world's obstacles are rasterised onto the map's cells: a cell
is occupied when any of `SAMPLES`² points spread evenly over it lies inside an obstacle. A map
cell is observed when its probability is known and not exactly ½; it says occupied above ½ and
free below. Cells right are the observed cells whose word agrees with the raster, in percent of
the observed cells; occupied and free cells are counted apart too, since free cells outnumber the
others and would hide a map that never marks a wall.

>>> import numpy as np
>>> from ib2c.library.mapping.grid import GridImage
>>> from ib2c.runtime.world_geometry import WorldGeometry, box_polygon
>>> world = WorldGeometry([box_polygon((1.5, 0.5), (1.0, 1.0), 0.0)], [])
>>> image = GridImage(np.array([[0.1, 0.9], [np.nan, 0.5]]), 1.0, 0.0, 0.0)
>>> agreement = map_agreement(image, world)
>>> agreement.observed, agreement.right, agreement.occupied_right, agreement.free_right
(2, 2, 1, 1)
"""

from __future__ import annotations

import base64
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ib2c.library.mapping.grid import GridImage
from ib2c.runtime.foxglove_messages import IDENTITY, timestamp
from ib2c.runtime.world_geometry import WorldGeometry

SAMPLES = 4
"""Sample points per cell edge when the world is rasterised [1]."""

FLOAT32 = 7
"""`foxglove.NumericType.FLOAT32`."""


@dataclass(frozen=True)
class MapAgreement:
    """How far a map agrees with the world it was built in.

    Attributes:
        cells: cells of the map.
        observed: cells the map says something of (occupied or free).
        right: observed cells whose word agrees with the world.
        occupied: observed cells the map calls occupied.
        occupied_right: of those, the cells an obstacle covers.
        free: observed cells the map calls free.
        free_right: of those, the cells no obstacle covers.
    """

    cells: int
    observed: int
    right: int
    occupied: int
    occupied_right: int
    free: int
    free_right: int

    @staticmethod
    def _percent(part: int, whole: int) -> float:
        return 100.0 * part / whole if whole else math.nan

    @property
    def right_percent(self) -> float:
        """Cells right, in percent of the observed cells (NaN when none is observed)."""
        return self._percent(self.right, self.observed)

    @property
    def observed_percent(self) -> float:
        """Observed cells in percent of the map's cells."""
        return self._percent(self.observed, self.cells)

    def describe(self) -> str:
        """One line for the run's report."""
        return (f"{self.right_percent:.1f} % of {self.observed} observed cells right "
                f"(occupied {self._percent(self.occupied_right, self.occupied):.1f} % of "
                f"{self.occupied}, free {self._percent(self.free_right, self.free):.1f} % of "
                f"{self.free}); {self.observed_percent:.1f} % of the map observed")


def world_raster(image: GridImage, world: WorldGeometry,
                 samples: int = SAMPLES) -> NDArray[np.bool_]:
    """The world's obstacles on the map's cells: True where an obstacle covers part of a cell.

    Args:
        image: the map whose cells to use.
        world: the world's obstacles (convex polygons and circles).
        samples: sample points per cell edge.

    Returns:
        (rows, columns) booleans.
    """
    rows, columns = image.values.shape
    offsets = (np.arange(samples) + 0.5) / samples
    xs = image.origin_x + (np.arange(columns)[:, None] + offsets).ravel() * image.resolution
    ys = image.origin_y + (np.arange(rows)[:, None] + offsets).ravel() * image.resolution
    px, py = np.meshgrid(xs, ys)
    covered = np.zeros(px.shape, dtype=bool)
    for polygon in world.polygons:
        _mark_convex(covered, px, py, polygon)
    for cx, cy, radius in world.circles:
        covered |= (px - cx) ** 2 + (py - cy) ** 2 <= radius * radius
    blocks = covered.reshape(rows, samples, columns, samples)
    return np.asarray(blocks.any(axis=(1, 3)), dtype=bool)


def _mark_convex(covered: NDArray[np.bool_], px: NDArray[np.float64], py: NDArray[np.float64],
                 polygon: NDArray[np.float64]) -> None:
    """Set `covered` at the sample points inside a convex polygon (either orientation)."""
    low, high = polygon.min(axis=0), polygon.max(axis=0)
    columns = np.flatnonzero((px[0] >= low[0]) & (px[0] <= high[0]))
    rows = np.flatnonzero((py[:, 0] >= low[1]) & (py[:, 0] <= high[1]))
    if not len(columns) or not len(rows):
        return
    block = np.ix_(rows, columns)
    x, y = px[block], py[block]
    sides = []
    for (ax, ay), (bx, by) in zip(polygon, np.roll(polygon, -1, axis=0), strict=True):
        sides.append((bx - ax) * (y - ay) - (by - ay) * (x - ax))
    side = np.stack(sides)
    covered[block] |= (side >= 0.0).all(axis=0) | (side <= 0.0).all(axis=0)


def map_agreement(image: GridImage, world: WorldGeometry) -> MapAgreement:
    """Compare a map with the world (see the module docstring)."""
    truth = world_raster(image, world)
    values = image.values
    occupied = values > 0.5
    free = values < 0.5
    return MapAgreement(
        cells=int(values.size), observed=int(occupied.sum() + free.sum()),
        right=int((occupied & truth).sum() + (free & ~truth).sum()),
        occupied=int(occupied.sum()), occupied_right=int((occupied & truth).sum()),
        free=int(free.sum()), free_right=int((free & ~truth).sum()))


def grid_message(image: GridImage, time: float, frame: str = "world", epoch: int = 0) -> dict:
    """A `foxglove.Grid` message of a map: one FLOAT32 field `occupancy`, NaN unknown.

    Args:
        image: the map.
        time: the run's time of the snapshot [s].
        frame: the frame the map's origin is given in.
        epoch: log time of the run's time 0 [ns].

    >>> from ib2c.library.mapping.grid import GridImage
    >>> message = grid_message(GridImage(np.array([[0.25, np.nan]]), 0.1, 1.0, 2.0), 1.5)
    >>> message["column_count"], message["row_stride"], message["pose"]["position"]["x"]
    (2, 8, 1.0)
    >>> np.frombuffer(base64.b64decode(message["data"]), dtype="<f4").tolist()
    [0.25, nan]
    """
    rows, columns = image.values.shape
    data = np.ascontiguousarray(image.values, dtype="<f4").tobytes()
    return {
        "timestamp": timestamp(epoch + int(round(time * 1e9))),
        "frame_id": frame,
        "pose": {"position": {"x": image.origin_x, "y": image.origin_y, "z": 0.0},
                 "orientation": IDENTITY["orientation"]},
        "column_count": columns,
        "cell_size": {"x": image.resolution, "y": image.resolution},
        "row_stride": 4 * columns,
        "cell_stride": 4,
        "fields": [{"name": "occupancy", "offset": 0, "type": FLOAT32}],
        "data": base64.b64encode(data).decode("ascii"),
    }


def snapshot(image: GridImage) -> GridImage:
    """A copy of a map image that later cycles cannot change."""
    return GridImage(np.array(image.values, dtype=float, copy=True), float(image.resolution),
                     float(image.origin_x), float(image.origin_y))

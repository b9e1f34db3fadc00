"""What the map-building skills share: the grid's params and sizes, the pose inputs, the frame.

A skill's grid is a flat vector of `cells = columns·rows` elements, row-major: row k runs along
y from origin_y, column i along x from origin_x, and element k·columns + i is the cell covering
x ∈ [origin_x + i·resolution, origin_x + (i+1)·resolution), y likewise with k. The robot pose
(x, y, theta) is given in the map frame; a pose that is not finite, or farther than 10⁶ m
(10⁶ rad) out, leaves the map as it is.

>>> [size.name for size in GRID_SIZES], CELLS.formula
(['columns', 'rows', 'cells'], 'columns·rows')
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

from ib2c.library.signature import Param, Port, Size

if TYPE_CHECKING:  # the grid module computes on numpy arrays; a map skill's cycle does not
    import numpy as np
    from numpy.typing import NDArray

    from ib2c.library.mapping.grid import GridImage

COLUMNS = Size("columns", doc="number of cells along x", range=(1, 4096))
ROWS = Size("rows", doc="number of cells along y", range=(1, 4096))
CELLS = Size("cells", doc="number of cells, row-major (element k·columns + i)",
             range=(1, 65536), product=("columns", "rows"))
GRID_SIZES: tuple[Size, ...] = (COLUMNS, ROWS, CELLS)
"""The grid's sizes, in template-argument order after the scan's `beams`."""

GRID_PARAMS: tuple[Param, ...] = (
    Param("origin_x", 0.0, range=(-1e4, 1e4), unit="m",
          doc="x of the lower-left corner of cell 0 in the map frame"),
    Param("origin_y", 0.0, range=(-1e4, 1e4), unit="m",
          doc="y of the lower-left corner of cell 0 in the map frame"),
    Param("resolution", 0.05, range=(1e-3, 100.0), unit="m", doc="cell edge"),
)
"""Placement and cell edge of the grid."""

POSE_INPUTS: tuple[Port, ...] = (
    Port("x", unit="m", doc="robot x in the map frame (not finite, or beyond 1e6: no update)"),
    Port("y", unit="m", doc="robot y in the map frame"),
    Port("theta", unit="rad", doc="robot heading in the map frame, CCW from the x axis"),
)
"""The robot pose in the map frame."""


MAX_POSE = 1e6
"""Largest |x|, |y| [m] and |theta| [rad] of a pose a map is updated from: beyond it cell
indices would leave the integers (and theta its precision), so the pose counts as unknown."""


def pose_is_known(x: float, y: float, theta: float) -> bool:
    """True when every pose component is finite and within `MAX_POSE`.

    >>> pose_is_known(1.0, 2.0, 0.5), pose_is_known(float("nan"), 0.0, 0.0)
    (True, False)
    >>> pose_is_known(1e300, 0.0, 0.0)
    False
    """
    return abs(x) <= MAX_POSE and abs(y) <= MAX_POSE and abs(theta) <= MAX_POSE


class GridPlacement(NamedTuple):
    """Where a grid lies and how large its cells are, from the params.

    >>> GridPlacement(-1.0, 0.5, 0.25).origin
    (-1.0, 0.5)
    """

    origin_x: float
    """x of the lower-left corner of cell 0 [m]."""
    origin_y: float
    """y of that corner [m]."""
    resolution: float
    """cell edge [m]."""

    @property
    def origin(self) -> tuple[float, float]:
        """(origin_x, origin_y) [m]."""
        return self.origin_x, self.origin_y


class GridFrame:
    """The grid's placement from the params, rebuilt only when origin or resolution change.

    Args:
        columns: cells along x.
        rows: cells along y.

    >>> frame = GridFrame(4, 3)
    >>> frame.update({"origin_x": -1.0, "origin_y": 0.0, "resolution": 0.5})
    GridPlacement(origin_x=-1.0, origin_y=0.0, resolution=0.5)
    """

    def __init__(self, columns: int, rows: int) -> None:
        self.columns = columns
        self.rows = rows
        self.geometry = GridPlacement(0.0, 0.0, 1.0)

    def update(self, params: dict[str, float]) -> GridPlacement:
        """The placement for the current params (origin_x, origin_y [m], resolution [m])."""
        geometry = self.geometry
        if (params["origin_x"] != geometry.origin_x or params["origin_y"] != geometry.origin_y
                or params["resolution"] != geometry.resolution):
            self.geometry = GridPlacement(params["origin_x"], params["origin_y"],
                                          params["resolution"])
        return self.geometry

    def image(self, values: NDArray[np.float64]) -> GridImage:
        """A `GridImage` of (rows, columns) values in the current placement (for display)."""
        from ib2c.library.mapping.grid import GridImage

        geometry = self.geometry
        return GridImage(values, geometry.resolution, geometry.origin_x, geometry.origin_y)

"""Geometry of a regular grid of square tiles and the exact cells a straight ray crosses.

A grid of `shape = (nx, ny)` tiles of width d has array cell [i, k] (x-index i, y-index k)
covering [x₀ + i·d, x₀ + (i+1)·d) × [y₀ + k·d, y₀ + (k+1)·d), with (x₀, y₀) the lower-left
corner of cell [0, 0]. The book's tiling (5.44–5.45) centres tile i on i·d and closes it on the
right; `tile_index` gives that index. The two agree except for points exactly on a border.

Rays are traversed exactly (every cell whose interior the segment passes through, in order),
vectorised over all rays at once: the crossings of the vertical and horizontal grid lines are
listed per ray, sorted by ray and parameter, and the cell of every piece between consecutive
crossings is the cell of its midpoint.

>>> geometry = GridGeometry((4, 3), 1.0, (0.0, 0.0))
>>> ray, i, k, last = trace_rays(geometry, np.array([0.5, 0.5]), np.array([[3.5, 2.5]]))
>>> list(zip(i.tolist(), k.tolist()))
[(0, 0), (1, 0), (1, 1), (2, 1), (2, 2), (3, 2)]
>>> last.tolist()
[False, False, False, False, False, True]
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

_DEGENERATE = 1e-12
"""Pieces of a ray shorter than this fraction of it (a pass through a lattice corner) [1]."""


def tile_index(coordinate: ArrayLike, width: float) -> NDArray[np.int64]:
    """Book tile index i = ⌈X/d − ½⌉ of tiles centred on i·d (5.44–5.45).

    Tile i holds X when i·d − d/2 < X ≤ i·d + d/2.

    Args:
        coordinate: world coordinate X (x or y) [m].
        width: tile width d [m].

    Returns:
        the tile index (same shape as `coordinate`).

    >>> tile_index([0.0, 0.025, 0.0251, -0.03], 0.05).tolist()
    [0, 0, 1, -1]
    """
    return np.ceil(np.asarray(coordinate, dtype=float) / width - 0.5).astype(np.int64)


@dataclass(frozen=True)
class GridGeometry:
    """Size, tile width and placement of a tile grid.

    Attributes:
        shape: (nx, ny), the number of tiles along x and y.
        resolution: d, the tile width [m].
        origin: (x₀, y₀), the lower-left corner of cell [0, 0] [m].
    """

    shape: tuple[int, int]
    resolution: float
    origin: tuple[float, float] = (0.0, 0.0)
    """With origin (i₀ − ½, k₀ − ½)·d, cell [i, k] is the book's tile (i₀ + i, k₀ + k)."""

    def __post_init__(self) -> None:
        if len(self.shape) != 2 or min(self.shape) < 1:
            raise ValueError(f"grid shape must be two positive counts, got {self.shape}")
        if not (self.resolution > 0.0 and math.isfinite(self.resolution)):
            raise ValueError(f"tile width must be positive and finite, got {self.resolution}")

    def cell_of(self, x: ArrayLike, y: ArrayLike) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """Cell indices (i, k) = (⌊(x − x₀)/d⌋, ⌊(y − y₀)/d⌋), inside the grid or not.

        Args:
            x: world x [m].
            y: world y [m].

        Returns:
            (i, k) integer arrays.

        >>> GridGeometry((5, 5), 0.5, (0.0, -1.25)).cell_of([1.1258, 0.1], [-0.65, 1.0])
        (array([2, 0]), array([1, 4]))
        """
        d = self.resolution
        i = np.floor((np.asarray(x, dtype=float) - self.origin[0]) / d).astype(np.int64)
        k = np.floor((np.asarray(y, dtype=float) - self.origin[1]) / d).astype(np.int64)
        return i, k

    def inside(self, i: NDArray[np.int64], k: NDArray[np.int64]) -> NDArray[np.bool_]:
        """Mask of the cell indices that lie in the grid.

        Args:
            i: x-indices.
            k: y-indices.

        Returns:
            boolean mask.

        >>> GridGeometry((2, 2), 1.0).inside(np.array([0, 2, -1]), np.array([1, 0, 0])).tolist()
        [True, False, False]
        """
        return (i >= 0) & (i < self.shape[0]) & (k >= 0) & (k < self.shape[1])

    def centres(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """World coordinates of all cell centres as two (nx, ny) arrays [m].

        >>> x, y = GridGeometry((2, 1), 0.5, (1.0, 0.0)).centres()
        >>> x.tolist(), y.tolist()
        ([[1.25], [1.75]], [[0.25], [0.25]])
        """
        d = self.resolution
        x = self.origin[0] + (np.arange(self.shape[0]) + 0.5) * d
        y = self.origin[1] + (np.arange(self.shape[1]) + 0.5) * d
        return np.meshgrid(x, y, indexing="ij")


@dataclass(frozen=True)
class GridImage:
    """A map as an image for display: row k along y, column i along x.

    Cell (k, i) covers x ∈ [origin_x + i·resolution, origin_x + (i+1)·resolution) and y likewise
    with k, so `values[0, 0]` is the lower-left cell.

    Attributes:
        values: (rows, columns) probability of occupied in [0, 1], NaN where never observed.
        resolution: cell edge [m].
        origin_x: x of the lower-left corner of cell (0, 0) [m].
        origin_y: y of that corner [m].

    >>> image = GridImage(np.full((2, 3), np.nan), 0.5, -1.0, 0.0)
    >>> image.values.shape, image.resolution
    ((2, 3), 0.5)
    """

    values: NDArray[np.float64]
    resolution: float
    origin_x: float
    origin_y: float


def _crossings(start: NDArray[np.float64], delta: NDArray[np.float64]
               ) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Ray number and parameter t ∈ (0, 1) of every grid-line crossing along one axis."""
    first = np.floor(start)
    last = np.floor(start + delta)
    count = np.abs(last - first).astype(np.int64)
    ray = np.repeat(np.arange(len(start)), count)
    step = np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)
    forward = delta[ray] > 0.0
    line = np.where(forward, first[ray] + 1.0 + step, first[ray] - step)
    return ray, (line - start[ray]) / delta[ray]


def trace_rays(geometry: GridGeometry, start: NDArray[np.float64], ends: NDArray[np.float64]
               ) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64],
                          NDArray[np.bool_]]:
    """All cells crossed by the segments from one start point to many end points, in order.

    Cells outside the grid are left out; a segment of zero length crosses only its own cell.

    Args:
        geometry: the grid.
        start: (2,) common start point, the sensor [m].
        ends: (n, 2) end points [m].

    Returns:
        (ray number, x-index i, y-index k, whether the cell holds the end point), flat arrays
        ordered by ray and then by distance from the start.

    >>> g = GridGeometry((3, 1), 1.0)
    >>> ray, i, k, last = trace_rays(g, np.array([0.5, 0.5]), np.array([[2.5, 0.5], [0.2, 0.5]]))
    >>> ray.tolist(), i.tolist(), last.tolist()
    ([0, 0, 0, 1], [0, 1, 2, 0], [False, False, True, True])
    """
    d = geometry.resolution
    origin = np.asarray(geometry.origin, dtype=float)
    u0 = (np.asarray(start, dtype=float) - origin) / d
    ends = np.asarray(ends, dtype=float).reshape(-1, 2)
    delta = (ends - origin) / d - u0
    n = len(ends)
    ray_x, t_x = _crossings(np.full(n, u0[0]), delta[:, 0])
    ray_y, t_y = _crossings(np.full(n, u0[1]), delta[:, 1])
    # each ray's pieces run between 0, its sorted crossings, and 1
    ray = np.concatenate([np.arange(n), ray_x, ray_y])
    t = np.concatenate([np.zeros(n), t_x, t_y])
    # three runs each sorted by (ray, t): a stable sort merges them in linear time; the key
    # 2·ray + t keeps a crossing at t = 1 (an end point on a grid line) before the next ray
    order = np.argsort(2.0 * ray + t, kind="stable")
    ray, t = ray[order], t[order]
    next_t = np.append(t[1:], 1.0)
    ends_here = np.append(ray[1:] != ray[:-1], True)
    next_t[ends_here] = 1.0
    keep = (next_t - t > _DEGENERATE) | ends_here
    ray, t, next_t, ends_here = ray[keep], t[keep], next_t[keep], ends_here[keep]
    middle = 0.5 * (t + next_t)
    i = np.floor(u0[0] + middle * delta[ray, 0]).astype(np.int64)
    k = np.floor(u0[1] + middle * delta[ray, 1]).astype(np.int64)
    inside = geometry.inside(i, k)
    return ray[inside], i[inside], k[inside], ends_here[inside]

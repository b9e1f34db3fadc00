"""Occupancy grid with hit/miss counters and log-odds, updated from a range scan (§5.2).

Each beam is one reading. The tile holding its end point is a hit, every other tile the beam
crosses on the way is a miss (seen free). A beam without an echo (NaN, ±inf, or a range at
or beyond the maximum range) has no end tile: it clears the tiles up to the maximum range.
The counters give the book's occupancy C(i, k) = hits/(hits + miss) (5.46); a tile never
seen has no value (NaN), there is no division by zero. Alongside, the usual log-odds sum
L = Σ l_occ (hits) + Σ l_free (misses), clamped, gives P = 1 − 1/(1 + eᴸ).

The update is vectorised: the cells of all beams come from one exact ray traversal
(`grid.trace_rays`) and are counted with `numpy.bincount`, no loop over cells or beams. A
tile's log-odds change once per scan, by all its hits and misses together, and are clamped
after that.

World point of a beam (the book adds only the vehicle position, i.e. it assumes beam angles in
world orientation; here the heading is applied): X = x + r cos(φ + ψ), Y = y + r sin(φ + ψ).

>>> grid = OccupancyGrid(GridGeometry((6, 3), 1.0, (0.0, -1.5)))
>>> grid.update((0.5, 0.0, 0.0), np.array([0.0]), np.array([4.2]), max_range=5.0)
>>> grid.hits[:, 1].tolist(), grid.misses[:, 1].tolist()
([0, 0, 0, 0, 1, 0], [1, 1, 1, 1, 0, 0])
>>> grid.occupancy()[:, 1].tolist()
[0.0, 0.0, 0.0, 0.0, 1.0, nan]
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from ib2c.library.mapping.grid import GridGeometry, trace_rays

UNKNOWN, FREE, OCCUPIED = -1, 0, 1
"""Tile states of `OccupancyGrid.states`."""


def beam_end_points(pose: Sequence[float], angles: NDArray[np.float64],
                    ranges: NDArray[np.float64]) -> NDArray[np.float64]:
    """World end points of beams, X = x + r cos(φ + ψ), Y = y + r sin(φ + ψ).

    Args:
        pose: sensor pose (x [m], y [m], ψ [rad]).
        angles: beam angles φ in the sensor frame [rad].
        ranges: ranges r [m].

    Returns:
        (n, 2) points [m].

    >>> beam_end_points((1.0, 2.0, math.pi / 2), np.array([0.0]), np.array([3.0])).round(12)
    array([[1., 5.]])
    """
    x, y, heading = (float(v) for v in pose)
    world = np.asarray(angles, dtype=float) + heading
    ranges = np.asarray(ranges, dtype=float)
    return np.stack([x + ranges * np.cos(world), y + ranges * np.sin(world)], axis=1)


def scan_cells(geometry: GridGeometry, pose: Sequence[float], angles: NDArray[np.float64],
               ranges: NDArray[np.float64], max_range: float
               ) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Flat cell indices (i·ny + k) of the hits and of the misses of one scan, one per beam.

    Args:
        geometry: the grid.
        pose: sensor pose (x [m], y [m], ψ [rad]).
        angles: (n,) beam angles in the sensor frame [rad].
        ranges: (n,) ranges [m]; NaN, ±inf or ≥ max_range mean no echo.
        max_range: the sensor's maximum range [m].

    Returns:
        (hit cells, missed cells); a cell appears once for every beam that hits or crosses it.

    Raises:
        ValueError: on a negative range, a non-positive maximum range, or mismatched sizes.

    >>> g = GridGeometry((3, 1), 1.0)
    >>> scan_cells(g, (0.5, 0.5, 0.0), np.array([0.0, 0.0]), np.array([1.0, np.nan]), 2.0)
    (array([1]), array([0, 0, 1, 2]))
    """
    angles = np.asarray(angles, dtype=float)
    ranges = np.asarray(ranges, dtype=float)
    if angles.shape != ranges.shape or angles.ndim != 1:
        raise ValueError(f"need one angle per range, got {angles.shape} and {ranges.shape}")
    if not max_range > 0.0:
        raise ValueError(f"maximum range must be positive, got {max_range}")
    if np.any(ranges < 0.0):
        raise ValueError("ranges must not be negative")
    echo = np.isfinite(ranges) & (ranges < max_range)
    reach = np.where(echo, ranges, max_range)
    return ray_cells(geometry, np.asarray(pose[:2], dtype=float),
                     beam_end_points(pose, angles, reach), echo)


def ray_cells(geometry: GridGeometry, start: NDArray[np.float64], ends: NDArray[np.float64],
              echo: NDArray[np.bool_]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Flat cell indices (i·ny + k) of the hits and misses of beams from one start point.

    Args:
        geometry: the grid.
        start: (2,) the sensor's position [m].
        ends: (n, 2) the beams' end points [m].
        echo: (n,) whether a beam ends on an obstacle (its end tile is a hit) or is open (every
            tile up to its end is a miss).

    Returns:
        (hit cells, missed cells), as `scan_cells`.

    >>> g = GridGeometry((3, 1), 1.0)
    >>> ray_cells(g, np.array([0.5, 0.5]), np.array([[2.5, 0.5]]), np.array([True]))
    (array([2]), array([0, 1]))
    """
    ray, i, k, last = trace_rays(geometry, start, ends)
    flat = i * geometry.shape[1] + k
    hit = last & echo[ray]
    return flat[hit], flat[~hit]


class OccupancyGrid:
    """Hit/miss counters and log-odds of a tile grid.

    Attributes:
        geometry: the grid.
        hits: (nx, ny) number of beams ending in each tile.
        misses: (nx, ny) number of beams crossing each tile without ending in it.
        log_odds: (nx, ny) clamped log-odds of occupancy [1].
    """

    def __init__(self, geometry: GridGeometry, hit_log_odds: float = 0.85,
                 miss_log_odds: float = -0.4, clamp: tuple[float, float] = (-4.0, 4.0)) -> None:
        """Create an empty (unknown) grid.

        Args:
            geometry: the grid.
            hit_log_odds: l_occ added per hit (> 0) [1].
            miss_log_odds: l_free added per miss (< 0) [1].
            clamp: (lowest, highest) log-odds, so the map stays able to change [1].
        """
        if not (hit_log_odds > 0.0 > miss_log_odds):
            raise ValueError("need hit log-odds > 0 > miss log-odds")
        if not clamp[0] < 0.0 < clamp[1]:
            raise ValueError(f"log-odds clamp must straddle 0, got {clamp}")
        self.geometry = geometry
        self.hit_log_odds = hit_log_odds
        self.miss_log_odds = miss_log_odds
        self.clamp = clamp
        self.hits = np.zeros(geometry.shape, dtype=np.int64)
        self.misses = np.zeros(geometry.shape, dtype=np.int64)
        self.log_odds = np.zeros(geometry.shape)

    def reset(self) -> None:
        """Forget everything: all tiles unknown again."""
        self.hits.fill(0)
        self.misses.fill(0)
        self.log_odds.fill(0.0)

    def update(self, pose: Sequence[float], angles: NDArray[np.float64],
               ranges: NDArray[np.float64], max_range: float) -> None:
        """Add one scan taken from a sensor pose.

        Args:
            pose: sensor pose (x [m], y [m], ψ [rad]) in the grid's frame.
            angles: (n,) beam angles in the sensor frame [rad].
            ranges: (n,) ranges [m]; NaN, ±inf or ≥ max_range mean no echo.
            max_range: the sensor's maximum range [m].

        >>> grid = OccupancyGrid(GridGeometry((3, 1), 1.0))
        >>> grid.update((0.5, 0.5, 0.0), np.array([0.0]), np.array([2.0]), 3.0)
        >>> grid.log_odds.ravel().tolist()
        [-0.4, -0.4, 0.85]
        """
        self.add_cells(*scan_cells(self.geometry, pose, angles, ranges, max_range))

    def add_cells(self, hit: NDArray[np.int64], miss: NDArray[np.int64]) -> None:
        """Count one scan's hits and misses (flat indices i·ny + k, repeats allowed).

        The log-odds of a tile move once per scan by its hits·l_occ + misses·l_free and are then
        clamped, so the order of the beams does not matter.

        Args:
            hit: tiles where a beam ended.
            miss: tiles a beam crossed.

        >>> grid = OccupancyGrid(GridGeometry((2, 1), 1.0), clamp=(-4.0, 1.0))
        >>> grid.add_cells(np.array([0, 0]), np.array([0, 1]))
        >>> grid.log_odds.ravel().tolist()
        [1.0, -0.4]
        """
        cells = self.hits.size
        hit_count = np.bincount(hit, minlength=cells)
        miss_count = np.bincount(miss, minlength=cells)
        self.hits.reshape(-1)[:] += hit_count
        self.misses.reshape(-1)[:] += miss_count
        flat = self.log_odds.reshape(-1)
        # L + h·l_occ + m·l_free in this order, as the C++ counterpart sums it
        flat += hit_count * self.hit_log_odds
        flat += miss_count * self.miss_log_odds
        np.clip(flat, self.clamp[0], self.clamp[1], out=flat)

    def occupancy(self) -> NDArray[np.float64]:
        """C(i, k) = hits/(hits + miss) (5.46); NaN where the tile was never seen.

        >>> OccupancyGrid(GridGeometry((1, 1), 1.0)).occupancy().tolist()
        [[nan]]
        """
        seen = self.hits + self.misses
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(seen > 0, self.hits / np.maximum(seen, 1), math.nan)

    def probability(self) -> NDArray[np.float64]:
        """Occupancy probability from the log-odds, P = 1 − 1/(1 + eᴸ); 0.5 when unknown.

        >>> OccupancyGrid(GridGeometry((1, 1), 1.0)).probability().tolist()
        [[0.5]]
        """
        return 1.0 - 1.0 / (1.0 + np.exp(self.log_odds))

    def states(self, threshold: float = 0.5) -> NDArray[np.int64]:
        """Tile states from the counters: OCCUPIED, FREE or UNKNOWN (never seen).

        Args:
            threshold: C above which a seen tile is occupied [1].

        Returns:
            (nx, ny) array of UNKNOWN (−1), FREE (0) and OCCUPIED (1).

        >>> grid = OccupancyGrid(GridGeometry((3, 1), 1.0))
        >>> grid.update((0.5, 0.5, 0.0), np.array([0.0]), np.array([1.4]), 3.0)
        >>> grid.states().ravel().tolist()
        [0, 1, -1]
        """
        seen = (self.hits + self.misses) > 0
        occupied = self.hits > threshold * (self.hits + self.misses)
        return np.where(seen, np.where(occupied, OCCUPIED, FREE), UNKNOWN).astype(np.int64)


def beam_cover_range(tile_width: float, beam_width: float) -> float:
    """Range up to which one beam end covers at most one tile, r = s/β (§5.2.1).

    The book's numbers: s = 5 cm tiles and a 0.5° beam give r = 5·360/(2π·0.5) ≈ 572.96 cm.

    Args:
        tile_width: s, the tile width [m].
        beam_width: β, the beam cone's opening angle [rad].

    Returns:
        the range [m].

    >>> round(beam_cover_range(0.05, math.radians(0.5)), 4)
    5.7296
    """
    return tile_width / beam_width


def tile_width_for_clearance(clearance: float) -> float:
    """Tile width d = n/√2 that guarantees a safety clearance n (the tile diagonal) (§5.2.1).

    Args:
        clearance: n, the required clearance between vehicle and obstacle [m].

    Returns:
        the tile width [m].

    >>> round(tile_width_for_clearance(0.07), 4)
    0.0495
    """
    return clearance / math.sqrt(2.0)

"""Sector maps: the closest obstacle per sector, clearances and the ARTOS grid update (§5.3).

A polar sector map cuts the surroundings of its origin (any pose: it is a "virtual sensor")
into angular sectors and keeps, per sector, the range and bearing of the closest obstacle. The
book quotes Δφ = 5° over −120°…+120° in the text (48 sectors) but 24 sectors of 5° spanning
120° in the figure caption; span and count are therefore both parameters of `SectorLayout`.

Obstacle tiles of a sector (5.47–5.52) are printed as an absolute index compared with a
relative offset; the intended tile is ⌊(x + r cos(φ + ψ + o))/δ⌋, ⌊(y + r sin(φ + ψ + o))/δ⌋
for the centre ray o = 0 and the edge rays o = ±Δφ/2.

The ARTOS two-step counter update: (1) the tile holding each sector's obstacle is incremented;
(2) every tile of a window around the sensor whose centre lies in a sector and nearer than
that sector's obstacle (the maximum range if it has none) is decremented. The obstacle's own
tile is decremented too when its centre is nearer than the obstacle. Tiles outside every
sector are untouched.

>>> layout = SectorLayout.centred(math.radians(90.0), 3)
>>> [round(math.degrees(b), 6) for b in layout.borders()]
[-45.0, -15.0, 15.0, 45.0]
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ib2c.library.mapping.grid import GridGeometry


@dataclass(frozen=True)
class SectorLayout:
    """Uniform polar sectors [start + j·Δφ, start + (j+1)·Δφ), j = 0 … count − 1.

    Attributes:
        start: lower border of sector 0, CCW from the map's x-axis [rad].
        width: Δφ, the opening of one sector [rad].
        count: the number of sectors.
    """

    start: float
    width: float
    count: int

    def __post_init__(self) -> None:
        if self.count < 1 or not self.width > 0.0 or self.count * self.width > 2 * math.pi + 1e-9:
            raise ValueError("sectors need a positive count and width, spanning at most 2π")

    @classmethod
    def centred(cls, span: float, count: int) -> SectorLayout:
        """Sectors covering −span/2 … +span/2 symmetrically about the x-axis.

        Args:
            span: total opening [rad].
            count: number of sectors.

        Returns:
            the layout.

        >>> SectorLayout.centred(math.radians(240.0), 48).width == math.radians(5.0)
        True
        """
        return cls(-0.5 * span, span / count, count)

    def borders(self) -> NDArray[np.float64]:
        """The count + 1 sector borders [rad].

        >>> SectorLayout(0.0, 1.0, 2).borders().tolist()
        [0.0, 1.0, 2.0]
        """
        return self.start + self.width * np.arange(self.count + 1, dtype=float)

    def centres(self) -> NDArray[np.float64]:
        """The sectors' centre bearings [rad].

        >>> SectorLayout(0.0, 1.0, 2).centres().tolist()
        [0.5, 1.5]
        """
        return self.start + self.width * (np.arange(self.count, dtype=float) + 0.5)

    def sector_of(self, bearings: ArrayLike) -> NDArray[np.int64]:
        """Sector index of each bearing, −1 outside every sector.

        Args:
            bearings: bearings in the map frame, any multiple of 2π [rad].

        Returns:
            indices (same shape).

        >>> SectorLayout.centred(math.radians(90.0), 3).sector_of(np.radians([-30, 0, 20, 90]))
        array([ 0,  1,  2, -1])
        """
        relative = np.mod(np.asarray(bearings, dtype=float) - self.start, 2.0 * math.pi)
        index = np.floor(relative / self.width).astype(np.int64)
        return np.where(index < self.count, index, -1)


BOOK_LAYOUT = SectorLayout.centred(math.radians(240.0), 48)
"""Δφ = 5° over −120°…+120° (the text of §5.3)."""

FIGURE_LAYOUT = SectorLayout.centred(math.radians(120.0), 24)
"""24 sectors of 5° spanning 120° (the caption of the sector-map figure)."""


@dataclass
class PolarSectorMap:
    """Closest obstacle per sector.

    Attributes:
        layout: the sectors.
        ranges: (count,) distance of the closest obstacle; +inf where the sector is empty [m].
        bearings: (count,) bearing of that obstacle; the sector centre where empty [rad].
    """

    layout: SectorLayout
    ranges: NDArray[np.float64]
    bearings: NDArray[np.float64]

    @classmethod
    def from_scan(cls, layout: SectorLayout, angles: ArrayLike, ranges: ArrayLike,
                  max_range: float = math.inf) -> PolarSectorMap:
        """Keep the nearest echo of each sector (vectorised over beams).

        Args:
            layout: the sectors.
            angles: beam bearings in the map frame [rad].
            ranges: ranges [m]; NaN, ±inf or ≥ max_range are no obstacle.
            max_range: the sensor's maximum range [m].

        Returns:
            the sector map.

        >>> m = PolarSectorMap.from_scan(SectorLayout(0.0, 1.0, 2), [0.2, 0.7, 1.5], [3, 2, 9.0], 8)
        >>> m.ranges.tolist(), m.bearings.tolist()
        ([2.0, inf], [0.7, 1.5])
        """
        beam_angles = np.asarray(angles, dtype=float)
        beam_ranges = np.asarray(ranges, dtype=float)
        if beam_angles.shape != beam_ranges.shape:
            raise ValueError(f"need one angle per range, got {beam_angles.shape} and "
                             f"{beam_ranges.shape}")
        sector = layout.sector_of(beam_angles)
        valid = ((sector >= 0) & np.isfinite(beam_ranges) & (beam_ranges < max_range)
                 & (beam_ranges >= 0.0))
        sector, beam_angles, beam_ranges = sector[valid], beam_angles[valid], beam_ranges[valid]
        nearest = np.full(layout.count, math.inf)
        bearings = layout.centres()
        if len(beam_ranges):
            order = np.lexsort((beam_ranges, sector))  # by sector, nearest first
            first = order[np.flatnonzero(np.diff(sector[order], prepend=-1))]
            nearest[sector[first]] = beam_ranges[first]
            bearings[sector[first]] = beam_angles[first]
        return cls(layout, nearest, bearings)

    def clearances(self, length: float, width: float) -> NDArray[np.float64]:
        """Free distance dᵢ = rᵢ − kᵢ beyond the vehicle border, per sector [m].

        Args:
            length: L, vehicle length along x, centred on the map origin [m].
            width: B, vehicle width [m].

        Returns:
            (count,) clearances; +inf where a sector is empty [m].

        >>> m = PolarSectorMap(SectorLayout(-0.1, 0.2, 1), np.array([2.0]), np.array([0.0]))
        >>> m.clearances(1.0, 0.6).tolist()
        [1.5]
        """
        return self.ranges - vehicle_border(self.bearings, length, width)


def vehicle_border(angles: ArrayLike, length: float, width: float) -> NDArray[np.float64]:
    """Distance k(φ) = min(L/(2|cos φ|), B/(2|sin φ|)) from the centre to a rectangle's border.

    Args:
        angles: directions φ from the kinematic centre [rad].
        length: L, extent along the vehicle's x-axis [m].
        width: B, extent across [m].

    Returns:
        k(φ) [m].

    >>> vehicle_border(np.radians([0, 30, 45, 90]), 1.0, 0.6).round(4).tolist()
    [0.5, 0.5774, 0.4243, 0.3]
    """
    angles = np.asarray(angles, dtype=float)
    with np.errstate(divide="ignore"):
        along = 0.5 * length / np.abs(np.cos(angles))
        across = 0.5 * width / np.abs(np.sin(angles))
    return np.minimum(along, across)


def sector_tiles(pose: Sequence[float], bearings: ArrayLike, ranges: ArrayLike,
                 sector_width: float, tile_width: float) -> NDArray[np.int64]:
    """Tiles marked by each sector's obstacle: centre ray and the two edge rays (5.47–5.52).

    Tile = (⌊(x + r cos(φ + ψ + o))/δ⌋, ⌊(y + r sin(φ + ψ + o))/δ⌋), o ∈ {0, +Δφ/2, −Δφ/2}.

    Args:
        pose: pose of the map origin (x [m], y [m], ψ [rad]).
        bearings: (n,) sector bearings φ [rad].
        ranges: (n,) obstacle ranges r [m].
        sector_width: Δφ [rad].
        tile_width: δ [m].

    Returns:
        (n, 3, 2) tile indices, in the order centre, +Δφ/2, −Δφ/2.

    >>> sector_tiles((1.23, 0.47, math.radians(30)), [math.radians(10)], [2.0],
    ...              math.radians(5), 0.1).tolist()
    [[[27, 17], [27, 18], [28, 16]]]
    """
    x, y, heading = (float(v) for v in pose)
    bearings = np.asarray(bearings, dtype=float).reshape(-1, 1)
    ranges = np.asarray(ranges, dtype=float).reshape(-1, 1)
    offsets = np.array([0.0, 0.5 * sector_width, -0.5 * sector_width])
    world = bearings + heading + offsets
    tiles = np.stack([np.floor((x + ranges * np.cos(world)) / tile_width),
                      np.floor((y + ranges * np.sin(world)) / tile_width)], axis=-1)
    return tiles.astype(np.int64)


def artos_update(counters: NDArray[np.int64], geometry: GridGeometry, pose: Sequence[float],
                 sector_map: PolarSectorMap, max_range: float,
                 window: tuple[float, float] | None = None) -> None:
    """The ARTOS two-step counter update of a world grid from one sector map, in place.

    Args:
        counters: (nx, ny) integer counters of the grid, changed in place.
        geometry: the grid.
        pose: pose of the sector map's origin, the sensor (x [m], y [m], ψ [rad]).
        sector_map: the sectors' closest obstacles, bearings in the sensor frame.
        max_range: limit of a sector without an obstacle [m].
        window: half extents (along x, along y) of the rectangle around the sensor whose tiles
            step 2 examines [m]; the whole grid when None.

    >>> counters = np.zeros((3, 1), dtype=np.int64)
    >>> m = PolarSectorMap(SectorLayout(-0.1, 0.2, 1), np.array([1.2]), np.array([0.0]))
    >>> artos_update(counters, GridGeometry((3, 1), 0.5), (0.0, 0.25, 0.0), m, 2.0)
    >>> counters.ravel().tolist()
    [-1, -1, 1]
    """
    if counters.shape != geometry.shape:
        raise ValueError(f"counters of shape {counters.shape} do not fit grid {geometry.shape}")
    x, y, heading = (float(v) for v in pose)
    # step 1: the obstacle of every occupied sector
    occupied = np.isfinite(sector_map.ranges)
    world = sector_map.bearings[occupied] + heading
    obstacle_x = x + sector_map.ranges[occupied] * np.cos(world)
    obstacle_y = y + sector_map.ranges[occupied] * np.sin(world)
    i, k = geometry.cell_of(obstacle_x, obstacle_y)
    inside = geometry.inside(i, k)
    np.add.at(counters, (i[inside], k[inside]), 1)
    # step 2: every tile centre of the window nearer than its sector's limit
    centre_x, centre_y = geometry.centres()
    dx, dy = centre_x - x, centre_y - y
    examined = np.ones(geometry.shape, dtype=bool)
    if window is not None:
        examined = (np.abs(dx) <= window[0]) & (np.abs(dy) <= window[1])
    sector = sector_map.layout.sector_of(np.arctan2(dy, dx) - heading)
    limit = np.where(np.isfinite(sector_map.ranges), sector_map.ranges, max_range)
    nearer = (sector >= 0) & (np.hypot(dx, dy) < limit[np.maximum(sector, 0)])
    counters -= (examined & nearer).astype(counters.dtype)

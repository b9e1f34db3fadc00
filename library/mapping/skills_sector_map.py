"""Sensing module: a polar sector map of a laser scan and its ARTOS update of a grid (§5.3).

The sector map is a virtual sensor on the body origin: sector s covers the bearings
[start + s·Δφ, start + (s+1)·Δφ) of the body frame, start = −span/2, Δφ = span/sectors (the
book's Δφ = 5° over −120°…+120° by default; span and count are both params, see the erratum of
`ib2c.library.mapping.sector_map`). Each beam's end point p (laser convention of
`ib2c.library.sensing.skills_scan`) is taken in polar form (|p|, atan2 p) from the body origin;
a sector keeps its nearest echo (a range below max_range). Per sector the module outputs the
clearance d = |p| − k(φ) of that echo, k the body outline (circle ∪ box) along its bearing φ,
never below 0; +inf when the sector's beams saw no echo; NaN (clearance and bearing) when no
beam with a measurement points into it.

With a finite pose (x, y, θ) in the map frame, the ARTOS two-step update then changes the
hit/miss counters of the grid: (1) the cell holding each sector's echo, at
(x + r cos(φ + θ), y + r sin(φ + θ)), counts a hit; (2) every cell whose centre lies within the
window (|Δx| ≤ window_x, |Δy| ≤ window_y about the robot, map axes), in a measured sector, and
nearer to the robot than that sector's echo (max_range when it had none) counts a miss. Cells
of sectors without a measurement are untouched. The `counters` output is hits − misses per cell.

>>> module = SectorMapSkill({"beams": 3, "sectors": 3, "span": math.radians(90.0),
...                          "first_angle": -math.radians(30.0),
...                          "angle_increment": math.radians(30.0), "columns": 2, "rows": 1})
>>> out = [np.zeros(3), np.zeros(3), 0.0, 0.0, np.zeros(2)]
>>> module.step([np.array([2.0, math.inf, math.nan]), math.nan, 0.0, 0.0], 0.1, out)
>>> out[0].tolist(), out[2], round(math.degrees(out[3]), 6)
([2.0, inf, nan], 2.0, -30.0)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

import numpy as np

from ib2c.library.mapping.grid import GridImage
from ib2c.library.mapping.grid_signature import (
    GRID_PARAMS,
    GRID_SIZES,
    POSE_INPUTS,
    GridFrame,
    pose_is_known,
)
from ib2c.library.mapping.skills_occupancy import MAPPING_HEADER, MAX_RANGE, SCAN_INPUT
from ib2c.library.registry import register
from ib2c.library.sensing.skills_scan import (
    BEAMS,
    BODY_PARAMS,
    SCAN_PARAMS,
    TWO_PI,
    BeamDirections,
    body_extent,
    body_polar,
    floor_mod,
)
from ib2c.library.signature import Param, Port, Signature, Size, SkillKind
from ib2c.library.skill import Module

SECTORS = Size("sectors", doc="number of polar sectors", range=(1, 720))


def sector_index(bearing: float, start: float, width: float, count: int) -> int:
    """Sector of a bearing, ⌊((φ − start) mod 2π)/Δφ⌋; −1 outside every sector.

    Args:
        bearing: φ in the body frame [rad].
        start: lower border of sector 0 [rad].
        width: Δφ [rad].
        count: number of sectors.

    Returns:
        the index, or −1.

    >>> sector_index(0.0, -0.75, 0.5, 3), sector_index(1.0, -0.75, 0.5, 3)
    (1, -1)
    """
    index = math.floor(floor_mod(bearing - start, TWO_PI) / width)
    return index if index < count else -1


@register
class SectorMapSkill(Module):
    """Polar sector map of a scan and the ARTOS counter update of a grid (see the module doc).

    >>> module = SectorMapSkill({"beams": 1, "sectors": 1, "span": 0.2, "first_angle": 0.0,
    ...                          "columns": 3, "rows": 1, "resolution": 0.5, "origin_y": -0.25,
    ...                          "window_x": 5.0, "window_y": 5.0})
    >>> out = [np.zeros(1), np.zeros(1), 0.0, 0.0, np.zeros(3)]
    >>> module.step([np.array([1.2]), 0.0, 0.0, 0.0], 0.1, out)
    >>> out[4].tolist(), module.map_image().values.tolist()
    ([-1.0, -1.0, 1.0], [[0.0, 0.0, 1.0]])
    """

    signature = Signature(
        name="mapping.sector_map",
        kind=SkillKind.SENSING,
        doc="Polar sector map of a laser scan about the body origin (book §5.3): the nearest "
            "echo per sector of span/sectors, its clearance beyond the body outline and its "
            "bearing, and the nearest of all; with a finite pose in the map frame the ARTOS "
            "two-step update of the grid's hit/miss counters (each sector's echo cell a hit, "
            "each cell centre of the window nearer than its sector's echo a miss, 5.47–5.52 "
            "as corrected). Counters are hits − misses per cell, row-major (element "
            "k·columns + i).",
        inputs=(SCAN_INPUT,) + POSE_INPUTS,
        outputs=(
            Port("clearances", unit="m", range=(0.0, math.inf), shape=("sectors",),
                 doc="clearance of each sector's nearest echo, sector 0 (rightmost) first; "
                     "+inf: no echo, NaN: no measurement"),
            Port("bearings", unit="rad", shape=("sectors",),
                 doc="bearing of that echo in the body frame; the sector's centre without "
                     "an echo, NaN without a measurement"),
            Port("nearest", unit="m", range=(0.0, math.inf),
                 doc="smallest clearance over the sectors (NaN: no measurement at all)"),
            Port("nearest_bearing", unit="rad",
                 doc="bearing of the nearest sector's echo in the body frame"),
            Port("counters", unit="1", shape=("cells",),
                 doc="hits − misses of every cell of the grid (0 never touched)"),
        ),
        params=SCAN_PARAMS + BODY_PARAMS + GRID_PARAMS + (
            Param("span", math.radians(240.0), range=(1e-3, TWO_PI), unit="rad",
                  doc="total opening of the sectors, centred on the body's x axis"),
            MAX_RANGE,
            Param("window_x", 3.0, range=(0.0, 1e4), unit="m",
                  doc="half extent along the map's x of the rectangle whose cells step 2 "
                      "examines, about the robot"),
            Param("window_y", 3.0, range=(0.0, 1e4), unit="m",
                  doc="half extent along the map's y of that rectangle"),
        ),
        sizes=(BEAMS, SECTORS) + GRID_SIZES,
        python="ib2c.library.mapping.skills_sector_map:SectorMapSkill",
        cpp_header=MAPPING_HEADER,
        cpp_class="ib2c::skills::SectorMapModule",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        merged = {**self.signature.param_defaults(), **params}
        beams, sectors, columns, rows = (int(merged[name]) for name in
                                         ("beams", "sectors", "columns", "rows"))
        self._beams = BeamDirections(beams)
        self._frame = GridFrame(columns, rows)
        self._count = sectors
        self._nearest = np.zeros(sectors)
        self._bearing = np.zeros(sectors)
        self._measured = np.zeros(sectors, dtype=bool)
        self._squared_limit = np.zeros(sectors + 1)  # the last entry: outside every sector
        self._hits = np.zeros((rows, columns), dtype=np.int64)
        self._misses = np.zeros((rows, columns), dtype=np.int64)
        self._net = np.zeros((rows, columns), dtype=np.int64)
        self._centre_x = np.zeros((1, columns))
        self._centre_y = np.zeros((rows, 1))
        self._centre_key: tuple | None = None
        self._dx = np.zeros((rows, columns))
        self._dy = np.zeros((rows, columns))
        self._angle = np.zeros((rows, columns))
        self._distance = np.zeros((rows, columns))
        self._inside = np.zeros((rows, columns), dtype=bool)
        self._sector = np.zeros((rows, columns), dtype=np.int64)
        self._flag = np.zeros((rows, columns), dtype=bool)
        super().__init__(merged)

    def reset(self) -> None:
        """Forget the grid: every counter 0."""
        self._hits.fill(0)
        self._misses.fill(0)
        self._net.fill(0)

    def step(self, inputs: Sequence, dt: float, outputs: MutableSequence) -> None:
        """Update from (ranges [m], x [m], y [m], theta [rad]); write the outputs in order."""
        start, width = self._sectors(inputs[0])
        clearances, bearings = outputs[0], outputs[1]
        p = self.params
        body = (p["body_radius"], p["body_half_length"], p["body_half_width"])
        nearest, nearest_bearing = math.nan, math.nan
        for s in range(self._count):
            if not self._measured[s]:
                clearance = bearing = math.nan
            elif self._nearest[s] == math.inf:
                clearance, bearing = math.inf, start + width * (s + 0.5)
            else:
                bearing = float(self._bearing[s])
                gap = float(self._nearest[s]) - body_extent(math.cos(bearing),
                                                             math.sin(bearing), *body)
                clearance = gap if gap > 0.0 else 0.0
            clearances[s], bearings[s] = clearance, bearing
            if not nearest <= clearance and clearance == clearance:
                nearest, nearest_bearing = clearance, bearing
        outputs[2], outputs[3] = nearest, nearest_bearing
        x, y, theta = (float(v) for v in inputs[1:4])
        if pose_is_known(x, y, theta):
            self._mark_echoes(x, y, theta)
            self._clear_window(x, y, theta, start, width)
            np.subtract(self._hits, self._misses, out=self._net)
        outputs[4][:] = self._net.reshape(-1)

    def _sectors(self, ranges) -> tuple[float, float]:
        """Fill the nearest echo, its bearing and the measured flag of every sector."""
        p = self.params
        beams = self._beams
        beams.update(p["mount_yaw"] + p["first_angle"], p["angle_increment"])
        start = -0.5 * p["span"]
        width = p["span"] / self._count
        max_range = p["max_range"]
        mount_x, mount_y = p["mount_x"], p["mount_y"]
        self._nearest.fill(math.inf)
        self._measured.fill(False)
        for j in range(beams.count):
            distance = float(ranges[j])
            if not distance >= 0.0:
                continue
            radius, bearing = body_polar(distance, beams.cos[j], beams.sin[j], mount_x, mount_y)
            s = sector_index(bearing, start, width, self._count)
            if s < 0:
                continue
            self._measured[s] = True
            if distance < max_range and radius < self._nearest[s]:
                self._nearest[s] = radius
                self._bearing[s] = bearing
        return start, width

    def _mark_echoes(self, x: float, y: float, theta: float) -> None:
        """Step 1: a hit in the cell of every sector's echo."""
        geometry = self._frame.update(self.params)
        d = geometry.resolution
        origin_x, origin_y = geometry.origin
        for s in range(self._count):
            radius = float(self._nearest[s])
            if radius == math.inf:
                continue
            world = float(self._bearing[s]) + theta
            i = math.floor((x + radius * math.cos(world) - origin_x) / d)
            k = math.floor((y + radius * math.sin(world) - origin_y) / d)
            if 0 <= i < self._frame.columns and 0 <= k < self._frame.rows:
                self._hits[k, i] += 1

    def _clear_window(self, x: float, y: float, theta: float, start: float,
                      width: float) -> None:
        """Step 2: a miss in every window cell nearer than its measured sector's limit."""
        p = self.params
        geometry = self._frame.update(p)
        if geometry != self._centre_key:
            d = geometry.resolution
            self._centre_x[0, :] = geometry.origin[0] + (np.arange(self._frame.columns) + 0.5) * d
            self._centre_y[:, 0] = geometry.origin[1] + (np.arange(self._frame.rows) + 0.5) * d
            self._centre_key = geometry
        limit = self._squared_limit
        for s in range(self._count):
            reach = float(self._nearest[s])
            reach = reach if reach != math.inf else p["max_range"]
            limit[s] = reach * reach if self._measured[s] else math.nan
        limit[-1] = math.nan
        dx, dy, angle, distance = self._dx, self._dy, self._angle, self._distance
        inside, flag = self._inside, self._flag
        np.subtract(self._centre_x, x, out=dx)
        np.subtract(self._centre_y, y, out=dy)
        np.less_equal(np.abs(dx, out=distance), p["window_x"], out=inside)
        np.less_equal(np.abs(dy, out=distance), p["window_y"], out=flag)
        np.logical_and(inside, flag, out=inside)
        # sector of the centre: ⌊(((atan2 − θ) − start) mod 2π)/Δφ⌋, as sector_index
        np.arctan2(dy, dx, out=angle)
        np.subtract(angle, theta, out=angle)
        np.subtract(angle, start, out=angle)
        np.mod(angle, TWO_PI, out=angle)
        np.divide(angle, width, out=angle)
        np.floor(angle, out=angle)
        np.minimum(angle, self._count, out=angle)
        np.copyto(self._sector, angle, casting="unsafe")
        np.take(limit, self._sector, out=angle)  # each centre's squared limit
        np.multiply(dx, dx, out=distance)
        np.multiply(dy, dy, out=dx)
        np.add(distance, dx, out=distance)
        with np.errstate(invalid="ignore"):
            np.less(distance, angle, out=flag)
        np.logical_and(inside, flag, out=inside)
        self._misses += inside

    def map_image(self) -> GridImage:
        """The grid for display: hits/(hits + misses) (5.46), NaN where never touched."""
        seen = self._hits + self._misses
        with np.errstate(invalid="ignore", divide="ignore"):
            values = np.where(seen > 0, self._hits / np.maximum(seen, 1), math.nan)
        return self._frame.image(values)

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
>>> out = [[0.0] * 3, [0.0] * 3, 0.0, 0.0, [0.0] * 2]
>>> module.step([[2.0, math.inf, math.nan], math.nan, 0.0, 0.0], 0.1, out)
>>> out[0], out[2], round(math.degrees(out[3]), 6)
([2.0, inf, nan], 2.0, -30.0)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence
from typing import TYPE_CHECKING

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

if TYPE_CHECKING:  # for the display method, which imports numpy when called
    from ib2c.library.mapping.grid import GridImage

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
    >>> out = [[0.0], [0.0], 0.0, 0.0, [0.0] * 3]
    >>> module.step([[1.2], 0.0, 0.0, 0.0], 0.1, out)
    >>> out[4], module.map_image().values.tolist()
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

    numpy_ports = False

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        merged = {**self.signature.param_defaults(), **params}
        beams, sectors, columns, rows = (int(merged[name]) for name in
                                         ("beams", "sectors", "columns", "rows"))
        self._beams = BeamDirections(beams)
        self._frame = GridFrame(columns, rows)
        self._count = sectors
        self._nearest = [0.0] * sectors
        self._bearing = [0.0] * sectors
        self._measured = [False] * sectors
        self._squared_limit = [0.0] * sectors
        self._hits = [0] * (columns * rows)
        self._misses = [0] * (columns * rows)
        self._net = [0.0] * (columns * rows)  # hits − misses, kept as the counters change
        super().__init__(merged)

    def reset(self) -> None:
        """Forget the grid: every counter 0."""
        cells = len(self._net)
        self._hits[:] = [0] * cells
        self._misses[:] = [0] * cells
        self._net[:] = [0.0] * cells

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
                bearing = self._bearing[s]
                gap = self._nearest[s] - body_extent(math.cos(bearing), math.sin(bearing),
                                                     *body)
                clearance = gap if gap > 0.0 else 0.0
            clearances[s], bearings[s] = clearance, bearing
            if not nearest <= clearance and clearance == clearance:
                nearest, nearest_bearing = clearance, bearing
        outputs[2], outputs[3] = nearest, nearest_bearing
        x, y, theta = (float(v) for v in inputs[1:4])
        if pose_is_known(x, y, theta):
            self._mark_echoes(x, y, theta)
            self._clear_window(x, y, theta, start, width)
        outputs[4][:] = self._net

    def _sectors(self, ranges: Sequence[float]) -> tuple[float, float]:
        """Fill the nearest echo, its bearing and the measured flag of every sector."""
        p = self.params
        beams = self._beams
        beams.update(p["mount_yaw"] + p["first_angle"], p["angle_increment"])
        start = -0.5 * p["span"]
        width = p["span"] / self._count
        max_range = p["max_range"]
        mount_x, mount_y = p["mount_x"], p["mount_y"]
        nearest, bearings, measured = self._nearest, self._bearing, self._measured
        for s in range(self._count):
            nearest[s] = math.inf
            measured[s] = False
        for j in range(beams.count):
            distance = float(ranges[j])
            if not distance >= 0.0:
                continue
            radius, bearing = body_polar(distance, beams.cos[j], beams.sin[j], mount_x, mount_y)
            s = sector_index(bearing, start, width, self._count)
            if s < 0:
                continue
            measured[s] = True
            if distance < max_range and radius < nearest[s]:
                nearest[s] = radius
                bearings[s] = bearing
        return start, width

    def _mark_echoes(self, x: float, y: float, theta: float) -> None:
        """Step 1: a hit in the cell of every sector's echo."""
        geometry = self._frame.update(self.params)
        d, origin_x, origin_y = geometry.resolution, geometry.origin_x, geometry.origin_y
        columns, rows = self._frame.columns, self._frame.rows
        for s in range(self._count):
            radius = self._nearest[s]
            if radius == math.inf:
                continue
            world = self._bearing[s] + theta
            i = math.floor((x + radius * math.cos(world) - origin_x) / d)
            k = math.floor((y + radius * math.sin(world) - origin_y) / d)
            if 0 <= i < columns and 0 <= k < rows:
                self._hits[k * columns + i] += 1
                self._net[k * columns + i] += 1.0

    def _clear_window(self, x: float, y: float, theta: float, start: float,
                      width: float) -> None:
        """Step 2: a miss in every window cell nearer than its measured sector's limit."""
        p = self.params
        geometry = self._frame.update(p)
        d, origin_x, origin_y = geometry.resolution, geometry.origin_x, geometry.origin_y
        columns, rows, count = self._frame.columns, self._frame.rows, self._count
        limit = self._squared_limit
        for s in range(count):
            reach = self._nearest[s]
            reach = reach if reach != math.inf else p["max_range"]
            limit[s] = reach * reach if self._measured[s] else math.nan
        window_x, window_y = p["window_x"], p["window_y"]
        misses, net = self._misses, self._net
        atan2, floor = math.atan2, math.floor
        # the C++ clear_window's loops and comparisons; sector_index written out in line
        for k in range(rows):
            dy = (origin_y + (k + 0.5) * d) - y
            if not abs(dy) <= window_y:
                continue
            row = k * columns
            for i in range(columns):
                dx = (origin_x + (i + 0.5) * d) - x
                if not abs(dx) <= window_x:
                    continue
                s = floor(((atan2(dy, dx) - theta) - start) % TWO_PI / width)
                if s < count and dx * dx + dy * dy < limit[s]:
                    misses[row + i] += 1
                    net[row + i] -= 1.0

    def map_image(self) -> GridImage:
        """The grid for display: hits/(hits + misses) (5.46), NaN where never touched."""
        import numpy as np

        shape = (self._frame.rows, self._frame.columns)
        hits = np.array(self._hits, dtype=float).reshape(shape)
        seen = hits + np.array(self._misses, dtype=float).reshape(shape)
        with np.errstate(invalid="ignore", divide="ignore"):
            values = np.where(seen > 0, hits / np.maximum(seen, 1), math.nan)
        return self._frame.image(values)

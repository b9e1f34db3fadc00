"""Sensing module building an occupancy grid from a laser scan and the robot pose (book §5.2).

Every update traces each measured beam exactly through the grid (`beam_walk`, the cells of
`grid.trace_rays` in plain Python, so a controller running it loads no numpy): the cell
holding the end point of a beam with an echo is a hit, every other cell it crosses a miss. A
beam of +inf (no echo) or of a range at or beyond max_range clears the cells up to max_range;
a NaN or negative range carries no measurement and is skipped. A cell's log-odds move once per
scan by hits·l_occ + misses·l_free and are clamped; the output is the probability of occupied,
P = 1 − 1/(1 + eᴸ), 0.5 for a cell never observed.

The scan follows the laser convention of `ib2c.library.sensing.skills_scan`. In the map frame
the scanner sits at (x, y) + R(θ)·(mount_x, mount_y) and beam j points along θ + φⱼ; its
direction is computed as (cos θ cos φⱼ − sin θ sin φⱼ, sin θ cos φⱼ + cos θ sin φⱼ) from cached
cos φⱼ, sin φⱼ, so that the C++ counterpart does the same floating-point operations and both
mark the same cells. Meant to run with `every: N`: an update costs a traversal of the scan.

>>> module = OccupancyGridSkill({"beams": 2, "columns": 4, "rows": 1, "resolution": 1.0,
...                              "first_angle": 0.0, "angle_increment": 0.1})
>>> out = [[0.0] * 4, 0.0]
>>> module.step([[2.2, math.nan], 0.5, 0.5, 0.0], 0.1, out)
>>> [round(v, 4) for v in out[0]], out[1]
([0.4013, 0.4013, 0.7006, 0.5], 0.75)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence
from typing import TYPE_CHECKING

from ib2c.library.mapping.beam_walk import ScanCounts
from ib2c.library.mapping.grid_signature import (
    GRID_PARAMS,
    GRID_SIZES,
    POSE_INPUTS,
    GridFrame,
    pose_is_known,
)
from ib2c.library.registry import register
from ib2c.library.sensing.skills_scan import BEAMS, RANGES_DOC, SCAN_PARAMS, BeamDirections
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import Module

if TYPE_CHECKING:  # for the display methods, which import numpy when called
    import numpy as np
    from numpy.typing import NDArray

    from ib2c.library.mapping.grid import GridImage

MAPPING_HEADER = "ib2c/skills/mapping_modules.hpp"
"""The C++ counterparts of the mapping skills."""

MAX_RANGE = Param("max_range", 8.0, range=(1e-3, 1000.0), unit="m",
                  doc="the scanner's maximum range; a range at or beyond it has no echo")
"""The range up to which a beam without an echo is free."""

SCAN_INPUT = Port("ranges", unit="m", range=(0.0, math.inf), shape=("beams",), doc=RANGES_DOC)
"""The laser scan input of the mapping skills."""


@register
class OccupancyGridSkill(Module):
    """Occupancy grid of log-odds updated from every scan (see the module doc).

    >>> module = OccupancyGridSkill({"beams": 2, "columns": 3, "rows": 2, "resolution": 1.0,
    ...                              "first_angle": 0.0, "angle_increment": math.pi / 2})
    >>> out = [[0.0] * 6, 0.0]
    >>> module.step([[1.7, 1.2], 0.5, 0.5, 0.0], 0.1, out)
    >>> [int(v > 0.5) for v in out[0]], round(out[1], 4)
    ([0, 0, 1, 1, 0, 0], 0.6667)
    >>> module.map_image().values.shape
    (2, 3)
    """

    signature = Signature(
        name="mapping.occupancy_grid",
        kind=SkillKind.SENSING,
        doc="Occupancy grid from a laser scan and the robot pose in the map frame (book §5.2, "
            "5.44–5.46): each measured beam is traced exactly through the cells; the end cell "
            "of a beam with an echo is a hit, the cells before it misses, a beam without an "
            "echo (+inf or ≥ max_range) clears the cells up to max_range; a cell's log-odds "
            "move once per scan by hits·hit_log_odds + misses·miss_log_odds, clamped. Outputs "
            "the probability of occupied per cell (0.5 unknown), row-major (element "
            "k·columns + i, row k along y); a non-finite pose leaves the map unchanged.",
        inputs=(SCAN_INPUT,) + POSE_INPUTS,
        outputs=(
            Port("occupancy", unit="1", range=(0.0, 1.0), shape=("cells",),
                 doc="probability that each cell is occupied, 0.5 where never observed"),
            Port("known", unit="1", range=(0.0, 1.0),
                 doc="fraction of the cells observed (hit or crossed) at least once"),
        ),
        params=SCAN_PARAMS + GRID_PARAMS + (
            MAX_RANGE,
            Param("hit_log_odds", 0.85, range=(1e-6, 100.0), unit="1",
                  doc="log-odds l_occ added for every beam ending in a cell"),
            Param("miss_log_odds", -0.4, range=(-100.0, -1e-6), unit="1",
                  doc="log-odds l_free added for every beam crossing a cell"),
            Param("lowest_log_odds", -4.0, range=(-1000.0, -1e-6), unit="1",
                  doc="lower clamp of a cell's log-odds, so the map stays able to change"),
            Param("highest_log_odds", 4.0, range=(1e-6, 1000.0), unit="1",
                  doc="upper clamp of a cell's log-odds"),
        ),
        sizes=(BEAMS,) + GRID_SIZES,
        python="ib2c.library.mapping.skills_occupancy:OccupancyGridSkill",
        cpp_header=MAPPING_HEADER,
        cpp_class="ib2c::skills::OccupancyGridModule",
    )

    numpy_ports = False

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        merged = {**self.signature.param_defaults(), **params}
        beams, columns, rows = (int(merged[name]) for name in ("beams", "columns", "rows"))
        self._frame = GridFrame(columns, rows)
        self._beams = BeamDirections(beams)
        self._scan = ScanCounts(columns * rows)
        self._log_odds = [0.0] * (columns * rows)
        self._probability = [0.5] * (columns * rows)
        self._observed = [False] * (columns * rows)
        self._observed_count = 0
        super().__init__(merged)

    def reset(self) -> None:
        """Forget the map: every cell unknown (probability 0.5)."""
        cells = len(self._log_odds)
        self._log_odds[:] = [0.0] * cells
        self._probability[:] = [0.5] * cells
        self._observed[:] = [False] * cells
        self._observed_count = 0

    def step(self, inputs: Sequence, dt: float, outputs: MutableSequence) -> None:
        """Update from (ranges [m], x [m], y [m], theta [rad]); write (occupancy, known)."""
        x, y, theta = (float(v) for v in inputs[1:4])
        if pose_is_known(x, y, theta):
            self._update(inputs[0], x, y, theta)
        outputs[0][:] = self._probability
        outputs[1] = self._observed_count / len(self._probability)

    def _update(self, ranges: Sequence[float], x: float, y: float, theta: float) -> None:
        # the operations of the C++ OccupancyGridModule::update, one by one
        p = self.params
        geometry = self._frame.update(p)
        columns, rows = self._frame.columns, self._frame.rows
        d, origin_x, origin_y = geometry.resolution, geometry.origin_x, geometry.origin_y
        beams = self._beams
        beams.update(p["mount_yaw"] + p["first_angle"], p["angle_increment"])
        c, s = math.cos(theta), math.sin(theta)
        mount_x, mount_y = p["mount_x"], p["mount_y"]
        start_x = x + (c * mount_x - s * mount_y)
        start_y = y + (s * mount_x + c * mount_y)
        u0x = (start_x - origin_x) / d
        u0y = (start_y - origin_y) / d
        max_range = p["max_range"]
        scan = self._scan
        add_ray = scan.add_ray
        cosines, sines = beams.cos, beams.sin
        ray = 0
        for j in range(beams.count):
            distance = float(ranges[j])
            if not distance >= 0.0:
                continue
            echo = distance < max_range
            reach = distance if echo else max_range
            cos_phi, sin_phi = cosines[j], sines[j]
            end_x = (cos_phi * c - sin_phi * s) * reach + start_x
            end_y = (cos_phi * s + sin_phi * c) * reach + start_y
            add_ray(ray, u0x, u0y, (end_x - origin_x) / d - u0x, (end_y - origin_y) / d - u0y,
                    columns, rows, echo)
            ray += 1
        hit_log_odds, miss_log_odds = p["hit_log_odds"], p["miss_log_odds"]
        lowest, highest = p["lowest_log_odds"], p["highest_log_odds"]
        log_odds, probability, observed = self._log_odds, self._probability, self._observed
        hits, misses, touched, marked = scan.hits, scan.misses, scan.touched, scan.marked
        exp = math.exp
        for n in range(scan.touched_count):
            cell = touched[n]
            # L + h·l_occ + m·l_free in this order, then clamped
            before = log_odds[cell]
            value = before + hits[cell] * hit_log_odds
            value = value + misses[cell] * miss_log_odds
            hits[cell] = misses[cell] = marked[cell] = 0
            if value < lowest:
                value = lowest
            if value > highest:
                value = highest
            if value != before or not observed[cell]:
                # a cell held at a clamp keeps its probability: no exponential for it
                log_odds[cell] = value
                probability[cell] = 1.0 - 1.0 / (1.0 + exp(value))
            if not observed[cell]:
                observed[cell] = True
                self._observed_count += 1
        scan.touched_count = 0

    def log_odds(self) -> NDArray[np.float64]:
        """The clamped log-odds of every cell, (rows, columns) [1] (a copy)."""
        import numpy as np

        return np.array(self._log_odds).reshape(self._frame.rows, self._frame.columns)

    def map_image(self) -> GridImage:
        """The map for display: probability of occupied, NaN where never observed."""
        import numpy as np

        values = np.where(self._observed, self._probability, math.nan)
        return self._frame.image(values.reshape(self._frame.rows, self._frame.columns))

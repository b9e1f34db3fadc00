"""Sensing module building an occupancy grid from a laser scan and the robot pose (book §5.2).

Every update traces each measured beam exactly through the grid (`grid.trace_rays`): the cell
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
>>> out = [np.zeros(4), 0.0]
>>> module.step([np.array([2.2, math.nan]), 0.5, 0.5, 0.0], 0.1, out)
>>> out[0].round(4).tolist(), out[1]
([0.4013, 0.4013, 0.7006, 0.5], 0.75)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

import numpy as np
from numpy.typing import NDArray

from ib2c.library.mapping.grid import GridImage
from ib2c.library.mapping.grid_signature import (
    GRID_PARAMS,
    GRID_SIZES,
    POSE_INPUTS,
    GridFrame,
    pose_is_known,
)
from ib2c.library.mapping.occupancy import OccupancyGrid, ray_cells
from ib2c.library.registry import register
from ib2c.library.sensing.skills_scan import BEAMS, RANGES_DOC, SCAN_PARAMS, BeamDirections
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import Module

MAPPING_HEADER = "ib2c/skills/mapping_modules.hpp"
"""The C++ counterparts of the mapping skills."""

MAX_RANGE = Param("max_range", 8.0, range=(1e-3, 1000.0), unit="m",
                  doc="the scanner's maximum range; a range at or beyond it has no echo")
"""The range up to which a beam without an echo is free."""

SCAN_INPUT = Port("ranges", unit="m", range=(0.0, math.inf), shape=("beams",), doc=RANGES_DOC)
"""The laser scan input of the mapping skills."""


class WorldBeams:
    """End points of a laser scan's beams in the map frame, from the robot pose.

    Args:
        count: number of beams.

    >>> beams = WorldBeams(2)
    >>> params = {"first_angle": 0.0, "angle_increment": math.pi / 2, "mount_x": 0.5,
    ...           "mount_y": 0.0, "mount_yaw": 0.0}
    >>> beams.update(params, 1.0, 2.0, math.pi / 2, 8.0)
    (1.0, 2.5)
    >>> beams.x.round(12).tolist(), beams.y.round(12).tolist()
    ([1.0, -7.0], [10.5, 2.5])
    """

    def __init__(self, count: int) -> None:
        self.directions = BeamDirections(count)
        self._cos = np.zeros(count)  # the directions' cos and sin as arrays, for the products
        self._sin = np.zeros(count)
        self.cos = np.zeros(count)
        self.sin = np.zeros(count)
        self.x = np.zeros(count)
        self.y = np.zeros(count)
        self._product = np.zeros(count)

    def update(self, params: Mapping[str, float], x: float, y: float, theta: float,
               reach: NDArray[np.float64] | float) -> tuple[float, float]:
        """Fill `x`, `y` with the end points at `reach` along every beam.

        Args:
            params: the scan geometry (`SCAN_PARAMS`).
            x: robot x in the map frame [m].
            y: robot y [m].
            theta: robot heading [rad].
            reach: distance along each beam [m].

        Returns:
            the scanner's position in the map frame (x [m], y [m]).
        """
        beams = self.directions
        if beams.update(params["mount_yaw"] + params["first_angle"], params["angle_increment"]):
            self._cos[:] = beams.cos
            self._sin[:] = beams.sin
        c, s = math.cos(theta), math.sin(theta)
        mount_x, mount_y = params["mount_x"], params["mount_y"]
        start_x = x + (c * mount_x - s * mount_y)
        start_y = y + (s * mount_x + c * mount_y)
        product = self._product
        np.multiply(self._cos, c, out=self.cos)
        np.multiply(self._sin, s, out=product)
        np.subtract(self.cos, product, out=self.cos)
        np.multiply(self._cos, s, out=self.sin)
        np.multiply(self._sin, c, out=product)
        np.add(self.sin, product, out=self.sin)
        np.multiply(self.cos, reach, out=self.x)
        np.add(self.x, start_x, out=self.x)
        np.multiply(self.sin, reach, out=self.y)
        np.add(self.y, start_y, out=self.y)
        return start_x, start_y


def log_odds_probability(log_odds: NDArray[np.float64], out: NDArray[np.float64]) -> None:
    """P = 1 − 1/(1 + eᴸ) element by element, into `out` (the C++ order of operations).

    >>> out = np.zeros(2)
    >>> log_odds_probability(np.array([0.0, math.log(3.0)]), out); out.round(12).tolist()
    [0.5, 0.75]
    """
    np.exp(log_odds, out=out)
    np.add(out, 1.0, out=out)
    np.divide(1.0, out, out=out)
    np.subtract(1.0, out, out=out)


@register
class OccupancyGridSkill(Module):
    """Occupancy grid of log-odds updated from every scan (see the module doc).

    >>> module = OccupancyGridSkill({"beams": 2, "columns": 3, "rows": 2, "resolution": 1.0,
    ...                              "first_angle": 0.0, "angle_increment": math.pi / 2})
    >>> out = [np.zeros(6), 0.0]
    >>> module.step([np.array([1.7, 1.2]), 0.5, 0.5, 0.0], 0.1, out)
    >>> (out[0] > 0.5).astype(int).tolist(), round(out[1], 4)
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

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        merged = {**self.signature.param_defaults(), **params}
        beams, columns, rows = (int(merged[name]) for name in ("beams", "columns", "rows"))
        self._frame = GridFrame(columns, rows)
        self._grid = OccupancyGrid(self._frame.update(merged), merged["hit_log_odds"],
                                   merged["miss_log_odds"],
                                   (merged["lowest_log_odds"], merged["highest_log_odds"]))
        self._beams = WorldBeams(beams)
        self._measured = np.zeros(beams, dtype=bool)
        self._echo = np.zeros(beams, dtype=bool)
        self._reach = np.zeros(beams)
        self._start = np.zeros(2)
        self._seen = np.zeros((columns, rows), dtype=np.int64)
        self._probability = np.zeros((columns, rows))
        self._known = 0.0
        super().__init__(merged)

    def reset(self) -> None:
        """Forget the map: every cell unknown (probability 0.5)."""
        self._grid.reset()
        self._seen.fill(0)
        self._probability.fill(0.5)
        self._known = 0.0

    def step(self, inputs: Sequence, dt: float, outputs: MutableSequence) -> None:
        """Update from (ranges [m], x [m], y [m], theta [rad]); write (occupancy, known)."""
        x, y, theta = (float(v) for v in inputs[1:4])
        if pose_is_known(x, y, theta):
            self._update(inputs[0], x, y, theta)
        columns = self._frame.columns
        np.copyto(outputs[0].reshape(self._frame.rows, columns), self._probability.T)
        outputs[1] = self._known

    def _update(self, ranges: NDArray[np.float64], x: float, y: float, theta: float) -> None:
        p = self.params
        grid = self._grid
        grid.geometry = self._frame.update(p)
        grid.hit_log_odds, grid.miss_log_odds = p["hit_log_odds"], p["miss_log_odds"]
        grid.clamp = (p["lowest_log_odds"], p["highest_log_odds"])
        max_range = p["max_range"]
        measured, echo, reach = self._measured, self._echo, self._reach
        with np.errstate(invalid="ignore"):
            np.greater_equal(ranges, 0.0, out=measured)
            np.less(ranges, max_range, out=echo)
        np.logical_and(echo, measured, out=echo)
        np.copyto(reach, max_range)
        np.copyto(reach, ranges, where=echo)
        self._start[:] = self._beams.update(p, x, y, theta, reach)
        ends = np.stack((self._beams.x[measured], self._beams.y[measured]), axis=1)
        grid.add_cells(*ray_cells(grid.geometry, self._start, ends, echo[measured]))
        log_odds_probability(grid.log_odds, self._probability)
        np.add(grid.hits, grid.misses, out=self._seen)
        self._known = int(np.count_nonzero(self._seen)) / self._seen.size

    def log_odds(self) -> NDArray[np.float64]:
        """The clamped log-odds of every cell, (rows, columns) [1] (a view, not a copy)."""
        return self._grid.log_odds.T

    def map_image(self) -> GridImage:
        """The map for display: probability of occupied, NaN where never observed."""
        values = np.where(self._seen > 0, self._probability, math.nan).T
        return self._frame.image(np.ascontiguousarray(values))

"""Wall following on a sector map (book §7.2.8, Fig. 7.56).

Once a wall is detected the vehicle stays next to it. The book only sketches this; the
usual realisation, chosen here, is a PD law on the regression line (§5.1.1) through the
obstacle points of the sectors on the wall's side: ω = k_d·s·(d − d*) + k_h·γ, where d is the
perpendicular distance to the line, d* the wanted distance, γ the line's direction relative
to the driving direction (the heading error, the derivative of d) and s = +1 for a wall on
the left, −1 on the right. An obstacle ahead nearer than `front_distance` turns the vehicle
away from the wall at `max_rate` (an inside corner); without wall points the vehicle curves
towards the wall side at `search_rate` (an outside corner, or no wall yet).

>>> from ib2c.library.mapping.sector_map import SectorLayout
>>> layout = SectorLayout.centred(math.radians(360.0) - 1e-9, 36)
>>> follower = WallFollower(1, 0.5, 0.3, 1.0, 2.0, 1.0, 0.6, 0.2)
>>> angles = np.radians(np.arange(-175.0, 180.0, 10.0))
>>> sectors = PolarSectorMap.from_scan(layout, angles, 0.5 / np.abs(np.sin(angles)), 3.0)
>>> out = [0.0, 0.0]
>>> round(follower.step(sectors, out), 6), [round(v, 6) for v in out]
(0.0, [0.3, 0.0])
"""

from __future__ import annotations

import math
from collections.abc import MutableSequence

import numpy as np

from ib2c.library.mapping.lines import regression_line
from ib2c.library.mapping.sector_map import PolarSectorMap


class WallFollower:
    """Keeps the distance d* to a wall on one side (a future skill).

    Args:
        side: +1 for a wall on the left, −1 on the right.
        distance: d*, the wanted distance from the kinematic centre [m].
        speed: forward speed [m/s].
        distance_gain: k_d [1/(m·s)].
        heading_gain: k_h [1/s].
        max_rate: |ω| limit, also the rate at an inside corner [rad/s].
        front_distance: obstacles ahead nearer than this start the inside-corner turn [m].
        search_rate: rate towards the wall side while no wall is seen [rad/s].
        window: bearings within ±window of the side direction (±90°) give wall points [rad].
    """

    def __init__(self, side: int, distance: float, speed: float, distance_gain: float,
                 heading_gain: float, max_rate: float, front_distance: float,
                 search_rate: float, window: float = math.radians(60.0)) -> None:
        if side not in (-1, 1):
            raise ValueError("side is +1 (wall on the left) or -1 (on the right)")
        self.side = float(side)
        self.distance = float(distance)
        self.speed = float(speed)
        self.distance_gain = float(distance_gain)
        self.heading_gain = float(heading_gain)
        self.max_rate = float(max_rate)
        self.front_distance = float(front_distance)
        self.search_rate = float(search_rate)
        self.window = float(window)
        self.wall_distance = math.nan

    def reset(self) -> None:
        """Forget the last wall."""
        self.wall_distance = math.nan

    def step(self, sectors: PolarSectorMap, out: MutableSequence[float]) -> float:
        """One cycle.

        Args:
            sectors: the sector map, bearings relative to the driving direction.
            out: preallocated [v [m/s], ω [rad/s]] to fill.

        Returns:
            the target rating min(1, |d − d*|/d*); 1 without a wall.
        """
        ranges, bearings = sectors.ranges, sectors.bearings
        occupied = np.isfinite(ranges)
        ahead = occupied & (np.abs(bearings) < 0.5 * self.window)
        if ahead.any() and float(ranges[ahead].min()) < self.front_distance:
            out[0] = 0.5 * self.speed
            out[1] = -self.side * self.max_rate
            return 1.0
        offsets = np.abs(np.mod(bearings - self.side * 0.5 * math.pi + math.pi, 2.0 * math.pi)
                         - math.pi)
        chosen = occupied & (offsets <= self.window)
        if np.count_nonzero(chosen) < 3:
            self.wall_distance = math.nan
            out[0] = self.speed
            out[1] = self.side * self.search_rate
            return 1.0
        points = np.column_stack([ranges[chosen] * np.cos(bearings[chosen]),
                                  ranges[chosen] * np.sin(bearings[chosen])])
        line = regression_line(points)
        self.wall_distance = abs(float(line.distances(np.zeros((1, 2)))[0]))
        error = self.wall_distance - self.distance
        rate = self.distance_gain * self.side * error + self.heading_gain * line.direction
        out[0] = self.speed
        out[1] = min(max(rate, -self.max_rate), self.max_rate)
        return min(1.0, abs(error) / self.distance)


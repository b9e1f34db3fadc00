"""The control cycle on the wall clock, as a robot's serial backends keep it."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ib2c.runtime.sensor_suite import Truth


class WallClockCycles:
    """Book-keeping at the end of a cycle paced by the wall clock.

    A backend using it has `control_period` [s], `cycle` (cycles sent), `started` (wall time
    of cycle 0 [s]), `fresh` (a reading arrived this cycle), `now` and `stats` with
    `late_cycles` and `stale_cycles`; `readings` (the robot's `Readings`), `time`, `pose()`,
    `bumped` (the bumper was pressed last cycle) and `collisions` (presses counted).
    """

    control_period: float
    cycle: int
    started: float
    fresh: bool
    now: float
    stats: Any
    readings: Any
    time: float
    bumped: bool
    collisions: int

    def pose(self) -> tuple[float, float, float]:
        """The pose the backend believes (dead reckoning on a robot) [m, m, rad]."""
        raise NotImplementedError

    def _robot_readings(self) -> dict[str, float]:
        """The readings of this cycle from the values the robot sent, bumper presses counted.

        A robot measures its ranges itself, so nothing is ray-cast; a press counts as a
        collision once, when the bumper goes down.
        """
        values = self.readings.compute(Truth(self.time, self.pose(), (0.0, 0.0, 0.0), [],
                                             _no_rays))
        bumped = values["bump"] > 0.0
        if bumped and not self.bumped:
            self.collisions += 1
        self.bumped = bumped
        return values

    def _end_cycle(self, now: float, deadline: float) -> None:
        """Count a late or stale cycle and take `now` as the cycle's time."""
        if now - deadline > self.control_period:
            self.stats.late_cycles += 1
            # Far behind: start counting cycles afresh rather than racing to catch up.
            self.started = now - self.cycle * self.control_period
        if not self.fresh:
            self.stats.stale_cycles += 1
        self.now = now


def _no_rays(origins: np.ndarray, directions: np.ndarray, max_range: float
             ) -> tuple[np.ndarray, np.ndarray]:
    """Nothing is cast on a robot: every ray open (+inf), at no incidence."""
    count = len(origins)
    return np.full(count, math.inf), np.zeros(count)

"""The control cycle on the wall clock, as a robot's serial backends keep it."""

from __future__ import annotations

from typing import Any


class WallClockCycles:
    """Book-keeping at the end of a cycle paced by the wall clock.

    A backend using it has `control_period` [s], `cycle` (cycles sent), `started` (wall time
    of cycle 0 [s]), `fresh` (a reading arrived this cycle), `now` and `stats` with
    `late_cycles` and `stale_cycles`.
    """

    control_period: float
    cycle: int
    started: float
    fresh: bool
    now: float
    stats: Any

    def _end_cycle(self, now: float, deadline: float) -> None:
        """Count a late or stale cycle and take `now` as the cycle's time."""
        if now - deadline > self.control_period:
            self.stats.late_cycles += 1
            # Far behind: start counting cycles afresh rather than racing to catch up.
            self.started = now - self.cycle * self.control_period
        if not self.fresh:
            self.stats.stale_cycles += 1
        self.now = now

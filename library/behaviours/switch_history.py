"""A fixed-size ring of the times at which a signal switched between two levels.

The memory of `behaviour.oscillation_detection` (book §8.3.5, "oscillation detection by
supervising behaviour activities over time"): a signal is *high* above level + band, *low*
below level − band and keeps its side in between (hysteresis, so noise around the level is no
switch). Every change of side is a switch; the ring keeps the times of the last `capacity`
switches, overwriting the oldest, so that counting the switches of the last `window` seconds
needs no allocation and at most `capacity` comparisons.

>>> ring = SwitchHistory(3)
>>> for time in (0.0, 1.0, 2.0, 3.0):
...     ring.record(time)
>>> ring.count_since(1.5), ring.count_since(0.0), len(ring)
(2, 3, 3)
"""

from __future__ import annotations

import math

HIGH = 1.0
"""The side of a signal above level + band."""
LOW = -1.0
"""The side of a signal below level − band."""
UNKNOWN = 0.0
"""The side before the signal has left the band for the first time."""


def side_of(value: float, level: float, band: float, previous: float) -> float:
    """The side of `value`: HIGH, LOW, or `previous` inside the band (and for NaN).

    Args:
        value: the signal [its unit].
        level: the level it switches about [its unit].
        band: half-width of the hysteresis band around the level [its unit].
        previous: the side before this value.

    Returns:
        HIGH, LOW or `previous`.

    >>> side_of(0.3, 0.0, 0.1, LOW), side_of(0.05, 0.0, 0.1, LOW), side_of(-0.2, 0.0, 0.1, HIGH)
    (1.0, -1.0, -1.0)
    """
    if value > level + band:
        return HIGH
    if value < level - band:
        return LOW
    return previous


class SwitchHistory:
    """The times of the last `capacity` switches, in a ring that never grows.

    Args:
        capacity: how many switch times are kept (at least 1).
    """

    def __init__(self, capacity: int) -> None:
        self.times = [math.nan] * capacity
        self.clear()

    def clear(self) -> None:
        """Forget every switch."""
        self.head = 0  # where the next switch is written
        self.stored = 0

    def __len__(self) -> int:
        return self.stored

    def record(self, time: float) -> None:
        """Keep a switch at `time` [s], overwriting the oldest when the ring is full."""
        capacity = len(self.times)
        self.times[self.head] = time
        self.head = (self.head + 1) % capacity
        self.stored = min(self.stored + 1, capacity)

    def count_since(self, start: float) -> int:
        """How many of the kept switches happened at or after `start` [s]."""
        count = 0
        for index in range(self.stored):
            if self.times[index] >= start:
                count += 1
        return count

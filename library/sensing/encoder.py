"""Wheel encoders: ticks ↔ wheel angle, travelled distance and wheel speed (book §3.2.1).

An incremental encoder counts n ticks per wheel turn, so the wheel angle is 2π·n/n₀ and the
distance rolled is s = 2π·r·n/n₀ (n₀ ticks per revolution, r wheel radius). Direction comes
from two grids offset by (k + ¼) grid constants (quadrature; the book misprints "(n+1)/4").
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the random source of a simulation; a controller needs none
    import numpy as np

TWO_PI = 2.0 * math.pi

# Gray sequence of the (A, B) channel pair for increasing angle; one step is one count.
_QUADRATURE_SEQUENCE = ((0, 0), (0, 1), (1, 1), (1, 0))


def ticks_to_angle(ticks: float, ticks_per_revolution: float) -> float:
    """Wheel angle from a tick count.

    Args:
        ticks: counted ticks n [1].
        ticks_per_revolution: n₀ [1].

    Returns:
        The wheel angle 2π·n/n₀ [rad].

    >>> round(ticks_to_angle(1024, 4096), 12)
    1.570796326795
    """
    return TWO_PI * ticks / ticks_per_revolution


def angle_to_ticks(wheel_angle: float, ticks_per_revolution: float) -> int:
    """Tick count an ideal encoder shows at a cumulative wheel angle (counts whole grid steps).

    Args:
        wheel_angle: cumulative wheel angle since the counter was zeroed [rad].
        ticks_per_revolution: n₀ [1].

    Returns:
        floor(n₀·angle/2π) [1]; negative angles count down.

    >>> angle_to_ticks(math.pi, 4096), angle_to_ticks(-1e-6, 4096)
    (2048, -1)
    """
    return math.floor(wheel_angle * ticks_per_revolution / TWO_PI + 1e-9)


def ticks_to_distance(ticks: float, ticks_per_revolution: float, wheel_radius: float) -> float:
    """Distance rolled by a wheel, s = 2π·r·n/n₀.

    Args:
        ticks: counted ticks n [1].
        ticks_per_revolution: n₀ [1].
        wheel_radius: r [m].

    Returns:
        The distance along the ground [m].

    >>> round(ticks_to_distance(4096, 4096, 0.1), 12)
    0.628318530718
    """
    return TWO_PI * wheel_radius * ticks / ticks_per_revolution


def ticks_to_wheel_speed(delta_ticks: float, dt: float, ticks_per_revolution: float) -> float:
    """Mean wheel angular speed over one sampling interval from the tick difference.

    Args:
        delta_ticks: ticks counted during the interval [1].
        dt: interval length [s].
        ticks_per_revolution: n₀ [1].

    Returns:
        2π·Δn/(n₀·Δt) [rad/s].

    >>> round(ticks_to_wheel_speed(512, 0.5, 4096), 12)
    1.570796326795
    """
    return TWO_PI * delta_ticks / (ticks_per_revolution * dt)


def angular_resolution(ticks_per_revolution: float) -> float:
    """Smallest resolvable wheel angle of an encoder.

    Args:
        ticks_per_revolution: n₀ [1].

    Returns:
        2π/n₀ [rad] (4096 lines give 0.087890625°, which the book rounds to "0.1°").

    >>> math.degrees(angular_resolution(4096))
    0.087890625
    """
    return TWO_PI / ticks_per_revolution


def quadrature_state(count: int) -> tuple[int, int]:
    """Levels of the A and B channels after `count` quadrature steps (x4 decoding).

    Args:
        count: signed step count [1].

    Returns:
        (A, B), each 0 or 1, following the Gray sequence 00→01→11→10.

    >>> [quadrature_state(k) for k in range(5)]
    [(0, 0), (0, 1), (1, 1), (1, 0), (0, 0)]
    """
    return _QUADRATURE_SEQUENCE[count % 4]


def quadrature_step(previous: tuple[int, int], current: tuple[int, int]) -> int:
    """Count change between two successive (A, B) samples.

    Args:
        previous: channel levels at the previous sample.
        current: channel levels now.

    Returns:
        +1 forward, −1 backward, 0 when nothing changed.

    Raises:
        ValueError: both channels changed at once (a missed step, the direction is lost).

    >>> quadrature_step((0, 0), (0, 1)), quadrature_step((0, 0), (1, 0))
    (1, -1)
    """
    i = _QUADRATURE_SEQUENCE.index(previous)
    j = _QUADRATURE_SEQUENCE.index(current)
    step = (j - i) % 4
    if step == 2:
        raise ValueError("quadrature error: both channels changed between samples")
    return {0: 0, 1: 1, 3: -1}[step]


class EncoderModel:
    """An incremental wheel encoder as a simulator sees it: cumulative angle in, ticks out.

    Attributes:
        ticks_per_revolution: n₀, counts per wheel turn after decoding [1].
        offset: wheel angle at which the counter was zeroed [rad].
        missed_tick_probability: chance per counted tick of losing it (electrical faults) [1].

    >>> enc = EncoderModel(ticks_per_revolution=4096)
    >>> enc.measure(2.0 * math.pi), enc.measure(-0.5 * math.pi)
    (4096, -1024)
    >>> EncoderModel(508.8).measure(10.0 * math.pi)
    2544
    """

    def __init__(self, ticks_per_revolution: float, offset: float = 0.0,
                 missed_tick_probability: float = 0.0) -> None:
        if ticks_per_revolution <= 0:
            raise ValueError("ticks_per_revolution must be positive")
        if not 0.0 <= missed_tick_probability <= 1.0:
            raise ValueError("missed_tick_probability must lie in [0, 1]")
        # Not rounded: a count taken behind a gear need not be whole per wheel turn.
        self.ticks_per_revolution = float(ticks_per_revolution)
        self.offset = float(offset)
        self.missed_tick_probability = float(missed_tick_probability)
        self.reset()

    def reset(self) -> None:
        """Forget the ticks lost so far."""
        self._lost_ticks = 0
        self._last_ideal = 0

    def measure(self, wheel_angle: float, rng: np.random.Generator | None = None) -> int:
        """Tick count at the given cumulative wheel angle.

        Args:
            wheel_angle: cumulative wheel angle [rad].
            rng: random source; needed only when `missed_tick_probability` > 0.

        Returns:
            The counter value [1].

        >>> enc = EncoderModel(100, missed_tick_probability=1.0)
        >>> import numpy as np
        >>> enc.measure(1.0, np.random.default_rng(0))
        0
        """
        ideal = angle_to_ticks(wheel_angle - self.offset, self.ticks_per_revolution)
        if self.missed_tick_probability > 0.0:
            if rng is None:
                raise ValueError("a random generator is needed to lose ticks")
            new = ideal - self._last_ideal
            lost = int(rng.binomial(abs(new), self.missed_tick_probability))
            self._lost_ticks += lost if new > 0 else -lost
        self._last_ideal = ideal
        return ideal - self._lost_ticks

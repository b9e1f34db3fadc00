"""The smooth turn profile ω(t) = ω₀(1 − cos(2πt/T)) (book §7.2.7, eqs. 7.18–7.21).

A change of heading Δφ = ∫ω dt = ω₀T is driven with an angular rate that starts and ends at
zero. The angular acceleration is dω/dt = ω₀(2π/T)·sin(2πt/T) (7.18, printed with 2π/t, a
typo), its maximum ω₀·2π/T (7.19) limits the turn: ω₀² = Δφ·(dω/dt)_max/(2π) (7.20) and
T² = 2πΔφ/(dω/dt)_max (7.21). A negative Δφ uses |Δφ| for T and gives ω₀ its sign.

As in the book, `SmoothTurner` reads the normalised profile from a table of 1024 samples over
[0, T] and interpolates; the table does not depend on Δφ, so it is built once.

>>> turn = SmoothTurn.limited(math.pi / 2, math.radians(90.0))  # T = √(2π), ω₀ = √(π/8)
>>> round(turn.duration, 6), round(math.degrees(turn.amplitude), 6)
(2.506628, 35.904805)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

TABLE_SAMPLES = 1024
"""Length of the precomputed profile table (book, Fig. 7.42)."""


@dataclass(frozen=True)
class SmoothTurn:
    """One turn by `angle` with the profile ω(t) = ω₀(1 − cos(2πt/T)), 0 ≤ t ≤ T.

    Attributes:
        angle: Δφ, the signed heading change [rad].
        duration: T [s], > 0.
    """

    angle: float
    duration: float

    def __post_init__(self) -> None:
        if not self.duration > 0.0:
            raise ValueError("a turn needs a positive duration")

    @classmethod
    def limited(cls, angle: float, max_acceleration: float) -> SmoothTurn:
        """The fastest turn whose angular acceleration stays within the limit (7.21).

        Args:
            angle: Δφ, the signed heading change, ≠ 0 [rad].
            max_acceleration: (dω/dt)_max > 0 [rad/s²].

        Returns:
            the turn with T = √(2π|Δφ|/(dω/dt)_max).

        >>> round(SmoothTurn.limited(-1.0, 2 * math.pi).duration, 12)
        1.0
        """
        if angle == 0.0 or not max_acceleration > 0.0:
            raise ValueError("a limited turn needs a non-zero angle and a positive limit")
        return cls(angle, math.sqrt(2.0 * math.pi * abs(angle) / max_acceleration))

    @classmethod
    def with_amplitude(cls, angle: float, amplitude: float) -> SmoothTurn:
        """The turn with a given ω₀ (its mean rate), T = |Δφ/ω₀|.

        Args:
            angle: Δφ, the signed heading change, ≠ 0 [rad].
            amplitude: |ω₀| > 0, the mean angular rate [rad/s].

        Returns:
            the turn.

        >>> SmoothTurn.with_amplitude(math.pi / 2, math.pi / 4).duration
        2.0
        """
        if angle == 0.0 or amplitude == 0.0:
            raise ValueError("a turn needs a non-zero angle and amplitude")
        return cls(angle, abs(angle / amplitude))

    @property
    def amplitude(self) -> float:
        """ω₀ = Δφ/T, signed like Δφ; the peak rate is 2ω₀ at t = T/2 [rad/s]."""
        return self.angle / self.duration

    @property
    def max_acceleration(self) -> float:
        """(dω/dt)_max = |ω₀|·2π/T (7.19) [rad/s²]."""
        return abs(self.amplitude) * 2.0 * math.pi / self.duration

    def rate(self, time: float) -> float:
        """ω(t), zero outside [0, T] [rad/s].

        Args:
            time: t since the start of the turn [s].

        Returns:
            the angular rate [rad/s].

        >>> SmoothTurn(1.0, 2.0).rate(1.0)
        1.0
        """
        if not 0.0 <= time <= self.duration:
            return 0.0
        return self.amplitude * (1.0 - math.cos(2.0 * math.pi * time / self.duration))

    def acceleration(self, time: float) -> float:
        """dω/dt = ω₀(2π/T)·sin(2πt/T) (7.18, corrected), zero outside [0, T] [rad/s²].

        Args:
            time: t since the start of the turn [s].

        Returns:
            the angular acceleration [rad/s²].

        >>> round(SmoothTurn(1.0, 2.0).acceleration(0.5), 12) == round(math.pi / 2, 12)
        True
        """
        if not 0.0 <= time <= self.duration:
            return 0.0
        phase = 2.0 * math.pi / self.duration
        return self.amplitude * phase * math.sin(phase * time)

    def heading(self, time: float) -> float:
        """φ(t) = ω₀(t − T/(2π)·sin(2πt/T)), the heading turned so far [rad].

        Args:
            time: t since the start of the turn [s]; clamped to [0, T].

        Returns:
            the heading change [rad].

        >>> SmoothTurn(1.0, 2.0).heading(5.0)
        1.0
        """
        t = min(max(time, 0.0), self.duration)
        phase = 2.0 * math.pi / self.duration
        return self.amplitude * (t - math.sin(phase * t) / phase)


class SmoothTurner:
    """Commands ω of successive smooth turns from the precomputed table, allocation-free.

    Args:
        max_acceleration: (dω/dt)_max, the limit that sets each turn's duration [rad/s²].
        samples: table length (the book uses 1024).

    >>> turner = SmoothTurner(math.radians(90.0))
    >>> turner.start(math.pi / 2)
    >>> dt = turner.duration / 100
    >>> turned = sum(turner.step(dt) * dt for _ in range(100))
    >>> round(math.degrees(turned), 3), turner.active
    (90.0, False)
    """

    def __init__(self, max_acceleration: float, samples: int = TABLE_SAMPLES) -> None:
        if not max_acceleration > 0.0 or samples < 2:
            raise ValueError("need a positive acceleration limit and at least two samples")
        self.max_acceleration = float(max_acceleration)
        phase = np.linspace(0.0, 2.0 * math.pi, samples)
        self._table = 1.0 - np.cos(phase)  # ω/ω₀ over u = t/T ∈ [0, 1]
        self.reset()

    def reset(self) -> None:
        """Stop any turn."""
        self.amplitude = 0.0
        self.duration = 0.0
        self.elapsed = 0.0

    @property
    def active(self) -> bool:
        """Whether a turn is under way."""
        return self.elapsed < self.duration

    def start(self, angle: float) -> None:
        """Begin a turn by Δφ; a zero angle ends the current turn.

        Args:
            angle: Δφ, signed [rad].
        """
        self.elapsed = 0.0
        if angle == 0.0:
            self.amplitude = self.duration = 0.0
            return
        self.duration = math.sqrt(2.0 * math.pi * abs(angle) / self.max_acceleration)
        self.amplitude = angle / self.duration

    def step(self, dt: float) -> float:
        """The rate for the next cycle: the table read at the current time, then advance.

        Args:
            dt: cycle period [s].

        Returns:
            ω, zero when no turn is under way [rad/s].
        """
        if not self.active:
            return 0.0
        position = self.elapsed / self.duration * (len(self._table) - 1)
        index = min(int(position), len(self._table) - 2)
        fraction = position - index
        value = self._table[index] + fraction * (self._table[index + 1] - self._table[index])
        self.elapsed += dt
        return self.amplitude * float(value)

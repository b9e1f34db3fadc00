"""Differential-drive odometry from encoder ticks (book §4.1, eqs. 4.1–4.4, corrected).

Symbols as in §4.1: wheel 1 is the right wheel, wheel 2 the left one, n₀ ticks per revolution,
r the wheel radius and **d the full distance between the wheels** (not half of it as in ch. 2).
Each wheel rolls s_i = 2π·r·n_i/n₀; the robot advances s = (s₁ + s₂)/2 and turns
Δθ = (s₁ − s₂)/d. Eq. 4.2 must read s₂ = (R − d/2)·φ (the book repeats R + d/2, erratum 9).
The pose follows the arc exactly: the chord 2R·sin(Δθ/2) along the mean heading θ + Δθ/2.
"""

from __future__ import annotations

import math

from ib2c.library import mathfn

TWO_PI = 2.0 * math.pi


def tick_increment(right_ticks: float, left_ticks: float, ticks_per_revolution: float,
                   wheel_radius: float, track_width: float) -> tuple[float, float]:
    """Path length and heading change from the ticks counted during one interval.

    Args:
        right_ticks: n₁, ticks of the right wheel [1].
        left_ticks: n₂, ticks of the left wheel [1].
        ticks_per_revolution: n₀ [1].
        wheel_radius: r [m].
        track_width: d, full distance between the wheels [m].

    Returns:
        (s, Δθ): midpoint path length [m] and heading change, CCW positive [rad].

    >>> s, turn = tick_increment(5000, 4000, 4096, 0.1, 0.5)
    >>> round(s, 9), round(math.degrees(turn), 9)
    (0.690291355, 17.578125)
    """
    right = TWO_PI * wheel_radius * right_ticks / ticks_per_revolution
    left = TWO_PI * wheel_radius * left_ticks / ticks_per_revolution
    return 0.5 * (right + left), (right - left) / track_width


def turning_radius(right_distance: float, left_distance: float, track_width: float) -> float:
    """Radius R of the midpoint path from the wheel distances (eqs. 4.1 and corrected 4.2).

    From s₁ = (R + d/2)·φ and s₂ = (R − d/2)·φ: R = d·(s₁ + s₂)/(2·(s₁ − s₂)).

    Args:
        right_distance: s₁ [m].
        left_distance: s₂ [m].
        track_width: d, full wheel distance [m].

    Returns:
        R [m], positive for a left curve; ±inf when driving straight.

    >>> turning_radius(1.5, 0.5, 0.5)
    0.5
    """
    difference = right_distance - left_distance
    if difference == 0.0:
        return math.copysign(math.inf, right_distance + left_distance)
    return track_width * (right_distance + left_distance) / (2.0 * difference)


def heading_error_from_radius_error(right_ticks: float, ticks_per_revolution: float,
                                    radius_error: float, track_width: float) -> float:
    """Heading error caused by a right wheel larger by δr, δφ = 2π·(n₁/n₀)·δr/d.

    Args:
        right_ticks: n₁ [1].
        ticks_per_revolution: n₀ [1].
        radius_error: δr [m].
        track_width: d [m].

    Returns:
        δφ [rad]. The book's 7.2° for 6 m assumes 10 turns; 6 m on r = 0.1 m are 9.549
        turns, giving 6.875° (erratum 10).

    >>> turns = 6.0 / (2 * math.pi * 0.1)
    >>> round(math.degrees(heading_error_from_radius_error(turns, 1, 0.001, 0.5)), 6)
    6.875494
    """
    return TWO_PI * right_ticks / ticks_per_revolution * radius_error / track_width


def arc_step(x: float, y: float, theta: float, distance: float,
             turn: float) -> tuple[float, float, float]:
    """Move a pose along a circular arc of length `distance` turning by `turn`.

    Args:
        x: start position x [m].
        y: start position y [m].
        theta: start heading [rad].
        distance: arc length s [m].
        turn: heading change Δθ [rad].

    Returns:
        The end pose (x, y, θ) [m, m, rad]; θ is not wrapped.

    >>> [round(v, 12) for v in arc_step(0.0, 0.0, 0.0, math.pi / 2, math.pi / 2)]
    [1.0, 1.0, 1.570796326795]
    """
    half = 0.5 * turn
    # sin(h)/h loses precision near 0; its series is exact to double there.
    ratio = 1.0 - half * half / 6.0 if abs(half) < 1e-4 else mathfn.sin(half) / half
    chord = distance * ratio
    heading = theta + half
    return x + chord * mathfn.cos(heading), y + chord * mathfn.sin(heading), theta + turn


class TickOdometry:
    """Pose of a differential drive integrated from cumulative encoder counts.

    The first reading after construction or `reset()` only sets the reference counts, so
    counters need not start at zero.

    Attributes:
        ticks_per_revolution: n₀ [1].
        wheel_radius: r [m].
        track_width: d, full distance between the wheels [m].
        x: position x [m].
        y: position y [m].
        theta: heading, CCW positive, not wrapped [rad].

    >>> odo = TickOdometry(4096, 0.1, 0.5)
    >>> odo.update(0, 0)
    (0.0, 0.0, 0.0)
    >>> [round(v, 9) for v in odo.update(4096, 4096)]
    [0.628318531, 0.0, 0.0]
    """

    def __init__(self, ticks_per_revolution: float, wheel_radius: float,
                 track_width: float) -> None:
        if ticks_per_revolution <= 0 or wheel_radius <= 0.0 or track_width <= 0.0:
            raise ValueError("ticks_per_revolution, wheel_radius and track_width must be > 0")
        self.ticks_per_revolution = float(ticks_per_revolution)
        self.wheel_radius = float(wheel_radius)
        self.track_width = float(track_width)
        self.reset()

    def reset(self, x: float = 0.0, y: float = 0.0, theta: float = 0.0) -> None:
        """Set the pose and forget the reference counts.

        Args:
            x: position x [m].
            y: position y [m].
            theta: heading [rad].
        """
        self.x, self.y, self.theta = float(x), float(y), float(theta)
        self._left: float | None = None
        self._right: float | None = None

    def update(self, left_ticks: float, right_ticks: float) -> tuple[float, float, float]:
        """Integrate the counts since the previous call.

        Args:
            left_ticks: cumulative count of the left wheel [1].
            right_ticks: cumulative count of the right wheel [1].

        Returns:
            The pose (x, y, θ) [m, m, rad].

        >>> odo = TickOdometry(100, 0.5, 1.0)
        >>> _ = odo.update(0, 0)
        >>> [round(v, 9) for v in odo.update(-25, 25)]
        [0.0, 0.0, 1.570796327]
        """
        if self._left is not None and self._right is not None:
            distance, turn = tick_increment(right_ticks - self._right, left_ticks - self._left,
                                            self.ticks_per_revolution, self.wheel_radius,
                                            self.track_width)
            self.x, self.y, self.theta = arc_step(self.x, self.y, self.theta, distance, turn)
        self._left, self._right = float(left_ticks), float(right_ticks)
        return self.x, self.y, self.theta

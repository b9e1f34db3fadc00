"""Scalar shaping functions shared by the behaviour skills and their C++ counterparts.

They follow the expression language's definitions (spec §3.1) operation for operation, so a
skill computes the same double in Python and in `ib2c/skills/behaviours.hpp`.

>>> clamp(1.5, -1.0, 1.0), ramp(0.65, 1.0, 0.3)
(1.0, 0.5)
"""

from __future__ import annotations

import math

_TWO_PI = 2.0 * math.pi


def clamp(value: float, low: float, high: float) -> float:
    """Limit `value` to the closed interval [low, high].

    Args:
        value: number to limit.
        low: lower bound.
        high: upper bound (≥ low).

    Returns:
        `low` if value < low, `high` if value > high, else `value`.

    >>> clamp(-3.0, 0.0, 1.0)
    0.0
    """
    if value < low:
        return low
    if value > high:
        return high
    return value


def ramp(value: float, start: float, end: float) -> float:
    """Linear ramp: 0 at `start`, 1 at `end`, clamped; `start` may exceed `end`.

    For start = end it is 0 below `start` and 1 from `start` on (spec §3.1).

    Args:
        value: the ramp's argument.
        start: argument where the ramp is 0.
        end: argument where the ramp is 1.

    Returns:
        clamp((value − start)/(end − start), 0, 1).

    >>> ramp(0.2, 1.0, 0.3), ramp(2.0, 1.0, 0.3), ramp(1.0, 1.0, 1.0)
    (1.0, 0.0, 1.0)
    """
    if start == end:
        return 0.0 if value < start else 1.0
    return clamp((value - start) / (end - start), 0.0, 1.0)


def wrap_angle(angle: float) -> float:
    """Wrap an angle into (−π, π] [rad].

    `math.remainder` is exact in IEEE-754, so the result is the same double in C++
    (`std::remainder`).

    Args:
        angle: any angle [rad].

    Returns:
        the equivalent angle in (−π, π] [rad].

    >>> wrap_angle(3.0 * math.pi) == math.pi, round(wrap_angle(-7.0), 12)
    (True, -0.71681469282)
    """
    wrapped = math.remainder(angle, _TWO_PI)
    return math.pi if wrapped == -math.pi else wrapped


def wrap_half_angle(angle: float) -> float:
    """Wrap an undirected line angle into [−π/2, π/2] [rad] (a line is the same after π).

    Args:
        angle: direction of a line [rad].

    Returns:
        the equivalent direction in [−π/2, π/2] [rad].

    >>> round(wrap_half_angle(3.0), 12)
    -0.14159265359
    """
    return math.remainder(angle, math.pi)

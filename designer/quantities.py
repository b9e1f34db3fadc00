"""Finite, bounded number types for robot and world description files.

Every number of a description file reaches a physics engine, a ray caster or the drive
kinematics. An infinite or NaN value makes the engine abort on a failed C assertion, a value
such as 1e300 overflows into NaN a few steps later and a length of 1e-300 squares to zero
(a zero moment of inertia). So every number is finite and lies in a range that holds any
real robot or building but keeps products and squares well inside double precision.

>>> from pydantic import TypeAdapter
>>> [TypeAdapter(Length).validate_python(v) for v in (0.3, 1)]
[0.3, 1.0]
>>> from pydantic import ValidationError
>>> try:
...     TypeAdapter(Length).validate_python(float("inf"))
... except ValidationError as error:
...     print(error.errors()[0]["type"])
finite_number
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

MAX_LENGTH = 1e4  # longest size of a robot part or world obstacle [m]
MIN_LENGTH = 1e-4  # shortest size, 0.1 mm [m]
MAX_COORDINATE = 1e5  # farthest a world position may lie from the origin [m]
MAX_ANGLE = 1e3  # [rad]; angles wrap, larger ones only lose precision
MAX_MAGNITUDE = 1e6  # any other value: speeds, forces, noise, scales
MIN_MASS, MAX_MASS = 1e-3, 1e5  # [kg]
MAX_COUNT = 10**9  # counts such as encoder ticks per revolution


def _bounded(low: float, high: float, *, above: bool = False):
    """A finite float in [low, high], or in (low, high] when `above`."""
    if above:
        return Annotated[float, Field(allow_inf_nan=False, gt=low, le=high)]
    return Annotated[float, Field(allow_inf_nan=False, ge=low, le=high)]


Finite = _bounded(-MAX_MAGNITUDE, MAX_MAGNITUDE)  # any finite value
NonNegative = _bounded(0.0, MAX_MAGNITUDE)  # a noise level, a bias drift
Positive = _bounded(0.0, MAX_MAGNITUDE, above=True)  # a limit, a field strength
Length = _bounded(MIN_LENGTH, MAX_LENGTH)  # a size [m]
Offset = _bounded(-MAX_LENGTH, MAX_LENGTH)  # a position in the body frame [m]
Coordinate = _bounded(-MAX_COORDINATE, MAX_COORDINATE)  # a position in the world [m]
Angle = _bounded(-MAX_ANGLE, MAX_ANGLE)  # [rad]
Mass = _bounded(MIN_MASS, MAX_MASS)  # [kg]
Count = Annotated[int, Field(gt=0, le=MAX_COUNT)]

__all__ = ["Angle", "Coordinate", "Count", "Finite", "Length", "Mass", "NonNegative", "Offset",
           "Positive"]

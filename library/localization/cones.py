"""The obstacle cone of the safety fence (book §4.4.1, catalogue L8), without numpy.

A scan point (r, φ) taken from the body origin lies in the cone of reach r₀ of a vehicle of
width b when |φ| ≤ atan2(b, 2r₀). `safety_fence` grades whole scans with numpy; the scan
skills a controller runs in its cycle use this function alone.

>>> round(math.degrees(cone_half_angle(1.0, 0.5)), 6)
45.0
"""

from __future__ import annotations

import math


def cone_half_angle(width: float, reach: float) -> float:
    """Half the opening angle α/2 = arctan(b / (2 r₀)) of the obstacle cone [rad].

    Args:
        width: vehicle width b [m].
        reach: cone length r₀ [m], > 0.

    Returns:
        the half opening angle [rad].

    >>> cone_half_angle(2.0, 1.0) == math.pi / 4
    True
    """
    return math.atan2(width, 2.0 * reach)

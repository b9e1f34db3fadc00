"""Artificial active landmarks: the twin-laser beacon (§4.5.5, eqs. 4.61–4.62, L15).

Two parallel lasers a apart rotate with period T; a single laser counter-rotates. From the
time T_Zw between the twin pulses the robot gets its distance, and from the time T_Zw−E
between twin and single pulses its bearing in the beacon frame.

The exact geometry gives d = a / (2 sin(π·T_Zw/T)); the printed 4.61 places π elsewhere and
agrees only to first order.

>>> period = 0.2
>>> twin = period / np.pi * np.arcsin(0.1 / (2 * 5.0))   # the interval seen at 5 m
>>> round(twin_laser_distance(0.1, period, twin), 12)
5.0
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray


def twin_laser_distance(separation: float, period: float, twin_interval: float) -> float:
    """Distance to the beacon, d = a / (2 sin(π·T_Zw/T)) (4.61, exact form).

    Args:
        separation: a, distance between the twin lasers [m].
        period: T = 1/f, rotation period [s].
        twin_interval: T_Zw, time between the two twin pulses [s].

    Returns:
        d [m].

    >>> round(twin_laser_distance(0.1, 0.2, 0.2 / 4), 12)    # quarter turn: d = a/(2·sin 45°)
    0.070710678119
    """
    return separation / (2.0 * math.sin(math.pi * twin_interval / period))


def twin_laser_bearing(period: float, twin_interval: float,
                       twin_to_single_interval: float) -> float:
    """Bearing of the robot in the beacon frame, ω = π·(T_Zw−E + T_Zw/2)/T (4.62) [rad].

    The factor is π rather than 2π because the single laser counter-rotates.

    Args:
        period: T, rotation period [s].
        twin_interval: T_Zw [s].
        twin_to_single_interval: T_Zw−E, from the twin pulses to the single pulse [s].

    Returns:
        ω measured from the direction where twin and single beams coincide [rad].

    >>> round(math.degrees(twin_laser_bearing(0.2, 0.0, 0.05)), 9)
    45.0
    """
    return math.pi * (twin_to_single_interval + 0.5 * twin_interval) / period


def position_from_beacon(beacon: ArrayLike, beacon_heading: float, distance: float,
                         bearing: float) -> NDArray[np.float64]:
    """World position of the robot from the beacon's distance and bearing.

    Args:
        beacon: beacon position (x, y) [m].
        beacon_heading: world direction of the beacon's zero bearing [rad].
        distance: d from `twin_laser_distance` [m].
        bearing: ω from `twin_laser_bearing` [rad].

    Returns:
        (x, y) [m].

    >>> position_from_beacon([1.0, 2.0], np.pi / 2, 3.0, 0.0).round(12)
    array([1., 5.])
    """
    origin = np.asarray(beacon, dtype=float)
    direction = beacon_heading + bearing
    return origin + distance * np.array([math.cos(direction), math.sin(direction)])


def bearing_to_beacon(beacon_heading: float, bearing: float, heading: float) -> float:
    """Bearing of the beacon as the robot sees it, relative to the robot's heading.

    The robot lies in world direction ψ = beacon_heading + ω from the beacon, so the beacon
    lies in direction ψ + π from the robot; relative to the heading θ that is
    wrap(ψ + π − θ), CCW positive.

    Args:
        beacon_heading: world direction of the beacon's zero bearing [rad].
        bearing: ω from `twin_laser_bearing` [rad].
        heading: θ, the robot's world heading [rad].

    Returns:
        bearing in [−π, π] [rad].

    >>> round(bearing_to_beacon(0.0, math.pi / 2, 0.0), 12)     # robot north of the beacon
    -1.570796326795
    """
    return math.remainder(beacon_heading + bearing + math.pi - heading, 2.0 * math.pi)

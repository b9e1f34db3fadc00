"""Polar-histogram steering with the smooth turn profile (book §7.2.7, Fig. 7.41).

A polar histogram of obstacle density is built from a sector map; a sector of zero density
is free and its direction is a candidate control angle φ*. The turn to φ* is driven with the
profile of `turn_profile` (7.18–7.21).

The book leaves the density and the choice of the minimum open; chosen here:

- density of sector i: max(0, 1 − dᵢ/horizon) for its clearance dᵢ (range beyond the vehicle
  border), so obstacles beyond the look-ahead horizon do not count;
- a *valley* is a run of consecutive free sectors; it must hold at least `min_width` sectors
  for the vehicle to pass, and only sectors at least (min_width − 1)//2 from its ends are
  candidates, so the vehicle aims at the valley's inside, not its edge. Runs do not wrap
  around ±180°, even for a full circle;
- among the candidates, the one whose centre is nearest the goal bearing wins, ties to the
  lower index; when the goal bearing lies inside the winning sector, it is φ* itself;
- no candidate: the vehicle stops (v = ω = 0) and the target rating is 1.

>>> density = np.array([0.0, 0.0, 0.0, 0.8, 0.0, 0.0, 0.0])
>>> layout = SectorLayout.centred(math.radians(70.0), 7)
>>> round(math.degrees(steering_direction(layout, density, math.radians(20.0), 3)), 6)
20.0
"""

from __future__ import annotations

import math
from collections.abc import MutableSequence

import numpy as np
from numpy.typing import NDArray

from ib2c.library.mapping.sector_map import SectorLayout
from ib2c.library.mathfn import wrap_angle
from ib2c.library.navigation.turn_profile import SmoothTurner


def obstacle_density(clearances: NDArray[np.float64], horizon: float,
                     out: NDArray[np.float64]) -> NDArray[np.float64]:
    """Density max(0, 1 − dᵢ/horizon) per sector, 0 for an empty sector (d = inf).

    Args:
        clearances: (n,) free distances dᵢ per sector [m].
        horizon: look-ahead distance beyond which obstacles do not count [m].
        out: preallocated (n,) result.

    Returns:
        `out`, filled with densities in [0, 1].

    >>> obstacle_density(np.array([0.5, 2.0, np.inf]), 1.0, np.empty(3)).tolist()
    [0.5, 0.0, 0.0]
    """
    np.divide(clearances, horizon, out=out)
    np.subtract(1.0, out, out=out)
    np.clip(out, 0.0, 1.0, out=out)
    return out


def steering_index(layout: SectorLayout, density: NDArray[np.float64], goal_bearing: float,
                   min_width: int = 1) -> int:
    """Index of the free sector nearest the goal inside a wide enough valley, −1 if none.

    Args:
        layout: the sectors of the histogram.
        density: (count,) obstacle densities; exactly zero is free.
        goal_bearing: direction of the goal in the sector frame [rad].
        min_width: sectors a valley needs for the vehicle to pass.

    Returns:
        the sector index, or −1.

    >>> layout = SectorLayout.centred(math.radians(50.0), 5)
    >>> steering_index(layout, np.array([0.0, 0.3, 0.0, 0.0, 0.0]), 0.0, 3)
    3
    """
    margin = (min_width - 1) // 2
    best, best_distance = -1, math.inf
    first = 0
    count = layout.count
    while first < count:
        if density[first] != 0.0:
            first += 1
            continue
        last = first
        while last + 1 < count and density[last + 1] == 0.0:
            last += 1
        if last - first + 1 >= min_width:
            for index in range(first + margin, last - margin + 1):
                centre = layout.start + (index + 0.5) * layout.width
                distance = abs(wrap_angle(centre - goal_bearing))
                if distance < best_distance:
                    best, best_distance = index, distance
        first = last + 1
    return best


def steering_direction(layout: SectorLayout, density: NDArray[np.float64], goal_bearing: float,
                       min_width: int = 1) -> float:
    """The control angle φ*: the goal bearing if its sector wins, else the winner's centre.

    Args:
        layout: the sectors of the histogram.
        density: (count,) obstacle densities; exactly zero is free.
        goal_bearing: direction of the goal in the sector frame [rad].
        min_width: sectors a valley needs for the vehicle to pass.

    Returns:
        φ* [rad], NaN when no valley is wide enough.

    >>> layout = SectorLayout.centred(math.radians(50.0), 5)
    >>> round(math.degrees(steering_direction(layout, np.zeros(5), 0.05)), 6)
    2.864789
    """
    index = steering_index(layout, density, goal_bearing, min_width)
    if index < 0:
        return math.nan
    lower = layout.start + index * layout.width
    offset = wrap_angle(goal_bearing - lower)
    if 0.0 <= offset < layout.width:
        return lower + offset
    return lower + 0.5 * layout.width


class PolarHistogramSteering:
    """Steer towards the free valley nearest the goal with smooth turns (a future skill).

    Each cycle rebuilds the histogram. While no turn is under way and φ* deviates from the
    driving direction by more than `tolerance`, a smooth turn by Δφ = φ* starts; the turn runs
    to its end (open loop, as in the book) before φ* is looked at again.

    Args:
        layout: sectors of the incoming sector map, bearings relative to the driving direction.
        horizon: look-ahead distance of the density [m].
        speed: forward speed while a valley is free [m/s].
        max_acceleration: (dω/dt)_max of the turns [rad/s²].
        min_width: sectors a valley needs.
        tolerance: deviation below which no turn is started [rad].

    >>> steering = PolarHistogramSteering(SectorLayout.centred(math.pi, 9), 2.0, 0.5, 2.0)
    >>> out = [0.0, 0.0]
    >>> clear = np.full(9, np.inf)
    >>> rating = steering.step(clear, 0.0, 0.1, out)
    >>> out, rating
    ([0.5, 0.0], 0.0)
    """

    def __init__(self, layout: SectorLayout, horizon: float, speed: float,
                 max_acceleration: float, min_width: int = 1, tolerance: float = 0.02) -> None:
        self.layout = layout
        self.horizon = float(horizon)
        self.speed = float(speed)
        self.min_width = int(min_width)
        self.tolerance = float(tolerance)
        self.turner = SmoothTurner(max_acceleration)
        self.density = np.zeros(layout.count)
        self.direction = math.nan
        self.reset()

    def reset(self) -> None:
        """Forget any turn under way."""
        self.turner.reset()
        self.density.fill(0.0)
        self.direction = math.nan

    def step(self, clearances: NDArray[np.float64], goal_bearing: float, dt: float,
             out: MutableSequence[float]) -> float:
        """One cycle: histogram, control angle, turn command.

        Args:
            clearances: (count,) free distance per sector [m].
            goal_bearing: goal direction relative to the driving direction [rad].
            dt: cycle period [s].
            out: preallocated [v [m/s], ω [rad/s]] to fill.

        Returns:
            the target rating |φ* − goal|/π in [0, 1]; 1 when no valley is free.
        """
        obstacle_density(clearances, self.horizon, self.density)
        self.direction = steering_direction(self.layout, self.density, goal_bearing,
                                            self.min_width)
        if math.isnan(self.direction):
            self.turner.reset()
            out[0] = out[1] = 0.0
            return 1.0
        if not self.turner.active and abs(self.direction) > self.tolerance:
            self.turner.start(self.direction)
        out[0] = self.speed
        out[1] = self.turner.step(dt)
        return min(1.0, abs(wrap_angle(self.direction - goal_bearing)) / math.pi)

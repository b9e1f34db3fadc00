"""Potential-field steering from a sector map (book §7.2.7, Fig. 7.40).

Each sector i with an obstacle at distance dᵢ and bearing φᵢ (relative to the driving
direction) adds a retarding force of magnitude Fᵢ = cos φᵢ/dᵢ; a goal force F_Z pulls towards
the goal and the vehicle drives along F_g = F_Z + ΣFᵢ. The book leaves the directions open;
chosen here: Fᵢ points from the obstacle to the vehicle, −(cos φᵢ, sin φᵢ), only sectors
ahead (cos φᵢ > 0) contribute, and |F_Z| is a gain k_Z.

F_g can vanish (an obstacle on the goal line with Fᵢ = F_Z): `PotentialFieldSteering` then
stops and reports the target rating 1, so that a behaviour network can switch to the
wandering standpoint algorithm or to wall following.

>>> total = potential_force(np.array([2.0]), np.array([0.0]), 0.0, 1.0)
>>> [round(float(f), 12) for f in total]
[0.5, 0.0]
"""

from __future__ import annotations

import math
from collections.abc import MutableSequence

import numpy as np
from numpy.typing import NDArray


def potential_force(ranges: NDArray[np.float64], bearings: NDArray[np.float64],
                    goal_bearing: float, goal_gain: float) -> tuple[float, float]:
    """F_g = F_Z + Σ −(cos φᵢ/dᵢ)(cos φᵢ, sin φᵢ) over the sectors ahead, robot frame.

    Args:
        ranges: (n,) dᵢ > 0 per sector, inf where empty [m].
        bearings: (n,) φᵢ relative to the driving direction [rad].
        goal_bearing: direction of the goal [rad].
        goal_gain: k_Z = |F_Z| [1/m].

    Returns:
        (F_x, F_y) along and across the driving direction [1/m].

    >>> [round(f, 12) for f in potential_force(np.array([1.0, 1.0]), np.radians([60.0, 180.0]),
    ...                                        0.0, 1.0)]
    [0.75, -0.433012701892]
    """
    force_x = goal_gain * math.cos(goal_bearing)
    force_y = goal_gain * math.sin(goal_bearing)
    if ranges.shape != bearings.shape:
        raise ValueError("need one bearing per range")
    for index in range(len(ranges)):
        distance, bearing = float(ranges[index]), float(bearings[index])
        ahead = math.cos(bearing)
        if ahead <= 0.0 or not math.isfinite(distance):
            continue
        magnitude = ahead / distance
        force_x -= magnitude * ahead
        force_y -= magnitude * math.sin(bearing)
    return force_x, force_y


class PotentialFieldSteering:
    """Turns towards F_g with a proportional rate (a future skill).

    v = speed·max(0, cos θ) and ω = gain·θ for the direction θ of F_g relative to the driving
    direction; |F_g| < `stall_force` stops the vehicle (a local minimum).

    Args:
        goal_gain: k_Z [1/m].
        speed: forward speed when F_g points ahead [m/s].
        turn_gain: ω per radian of deviation [1/s].
        stall_force: |F_g| below which the field has no direction [1/m].

    >>> steering = PotentialFieldSteering(1.0, 0.5, 2.0)
    >>> out = [0.0, 0.0]
    >>> steering.step(np.array([np.inf]), np.array([0.0]), 0.0, out), out
    (0.0, [0.5, 0.0])
    """

    def __init__(self, goal_gain: float, speed: float, turn_gain: float,
                 stall_force: float = 1e-3) -> None:
        self.goal_gain = float(goal_gain)
        self.speed = float(speed)
        self.turn_gain = float(turn_gain)
        self.stall_force = float(stall_force)

    def reset(self) -> None:
        """Stateless: nothing to forget."""

    def step(self, ranges: NDArray[np.float64], bearings: NDArray[np.float64],
             goal_bearing: float, out: MutableSequence[float]) -> float:
        """One cycle.

        Args:
            ranges: (n,) obstacle distance per sector, inf where empty [m].
            bearings: (n,) obstacle bearing per sector [rad].
            goal_bearing: goal direction relative to the driving direction [rad].
            out: preallocated [v [m/s], ω [rad/s]] to fill.

        Returns:
            the target rating max(0, 1 − |F_g|/k_Z): 0 in a free field, 1 at a local minimum.
        """
        force_x, force_y = potential_force(ranges, bearings, goal_bearing, self.goal_gain)
        magnitude = math.hypot(force_x, force_y)
        if magnitude < self.stall_force:
            out[0] = out[1] = 0.0
            return 1.0
        direction = math.atan2(force_y, force_x)
        out[0] = self.speed * max(0.0, math.cos(direction))
        out[1] = self.turn_gain * direction
        return max(0.0, 1.0 - magnitude / self.goal_gain)

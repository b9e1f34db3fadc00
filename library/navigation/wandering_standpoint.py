"""The wandering standpoint algorithm with the 360° fix (book §7.2.6, Algorithm 7.12).

The vehicle runs towards the goal. An obstacle in the goal direction, detected within the
sensor range r_s, is approached until it is at the following distance; then the angles α_l
and α_r from the goal direction to the obstacle's left and right edges are measured, the
vehicle turns towards the smaller one and keeps the distance to the obstacle constant until
the goal direction is free again. The book prints the distance band as r_s < r < r_0, which
is empty for r_0 ≪ r_s; it is r_0 < r < r_s, and the following distance must lie in it.

Against pathological shapes (Fig. 7.38) the total turning is integrated: after 360° the goal
distance is compared with the one at the last check. If it has decreased the vehicle is
spiralling inwards and carries on; otherwise the next `preference_time` seconds prefer the
*larger* angle, and the side followed is flipped at once.

Chosen where the book is silent: the goal direction counts as blocked when a beam within
half the vehicle width of the goal line hits nearer than min(r_s, goal distance); the edges
of an obstacle are the ends of the run of consecutive hits (range jumps below `gap`) around
the beam nearest the goal bearing; the boundary is followed by steering along the tangent at
the nearest echo, corrected by the distance error.

>>> in_distance_band(0.8, 0.3, 2.0), in_distance_band(0.8, 2.0, 0.3)
(True, False)
"""

from __future__ import annotations

import math
from collections.abc import MutableSequence, Sequence
from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ib2c.library.mathfn import wrap_angle


class WandererState(IntEnum):
    """Phase of the wandering standpoint algorithm."""

    TO_GOAL = 0
    FOLLOW = 1
    ARRIVED = 2


def in_distance_band(distance: float, deviation_distance: float, sensor_range: float) -> bool:
    """Whether r_0 < r < r_s (Algorithm 7.12, corrected from r_s < r < r_0).

    Args:
        distance: r [m].
        deviation_distance: r_0 [m].
        sensor_range: r_s [m].

    Returns:
        the membership.

    >>> in_distance_band(3.0, 0.3, 2.0)
    False
    """
    return deviation_distance < distance < sensor_range


def obstacle_edges(angles: NDArray[np.float64], ranges: NDArray[np.float64], bearing: float,
                   sensor_range: float, gap: float) -> tuple[float, float]:
    """Angles from `bearing` to the left and right edge of the obstacle seen there.

    Args:
        angles: (n,) beam bearings, increasing, robot frame [rad].
        ranges: (n,) ranges, ≥ sensor_range or non-finite for no echo [m].
        bearing: the direction looked along (the goal) [rad].
        sensor_range: r_s [m].
        gap: the range jump that separates two obstacles [m].

    Returns:
        (α_l ≥ 0, α_r ≥ 0) [rad]; (nan, nan) when the beam nearest the bearing sees nothing.

    >>> angles = np.radians(np.arange(-40.0, 41.0, 10.0))
    >>> ranges = np.array([9, 9, 1.0, 1.1, 1.0, 1.0, 9, 9, 9])
    >>> [round(math.degrees(a), 6) for a in obstacle_edges(angles, ranges, 0.0, 5.0, 0.5)]
    [10.0, 20.0]
    """
    centre = int(np.argmin(np.abs(np.asarray([wrap_angle(a - bearing) for a in angles]))))

    def hit(index: int) -> bool:
        return bool(np.isfinite(ranges[index]) and ranges[index] < sensor_range)

    if not hit(centre):
        return math.nan, math.nan
    left = centre
    while left + 1 < len(angles) and hit(left + 1) and abs(ranges[left + 1] - ranges[left]) < gap:
        left += 1
    right = centre
    while right > 0 and hit(right - 1) and abs(ranges[right - 1] - ranges[right]) < gap:
        right -= 1
    return wrap_angle(angles[left] - bearing), wrap_angle(bearing - angles[right])


class WanderingStandpoint:
    """Algorithm 7.12 as a stateful controller (a future skill).

    Args:
        angles: beam bearings of the scans, increasing, robot frame [rad].
        sensor_range: r_s [m].
        deviation_distance: r_0, nearer obstacles cannot be driven around [m].
        follow_distance: the distance kept while following, r_0 < it < r_s [m].
        width: vehicle width, the corridor checked towards the goal [m].
        speed: forward speed [m/s].
        turn_gain: ω per radian of heading error [1/s].
        goal_tolerance: distance at which the goal counts as reached [m].
        gap: range jump between two obstacles [m].
        preference_time: how long the larger angle is preferred after a failed check [s].

    >>> wanderer = WanderingStandpoint(np.radians([-10.0, 0.0, 10.0]), 3.0, 0.2, 0.6, 0.4, 0.5,
    ...                                2.0)
    >>> out = [0.0, 0.0]
    >>> round(wanderer.step((0, 0, 0), (5, 0), np.full(3, np.inf), 0.1, out), 6), out
    (0.811124, [0.5, 0.0])
    """

    def __init__(self, angles: ArrayLike, sensor_range: float, deviation_distance: float,
                 follow_distance: float, width: float, speed: float, turn_gain: float,
                 goal_tolerance: float = 0.1, gap: float = 0.3,
                 preference_time: float = 20.0) -> None:
        if not in_distance_band(follow_distance, deviation_distance, sensor_range):
            raise ValueError("the following distance must lie in r_0 < r < r_s")
        self.angles = np.asarray(angles, dtype=float).copy()
        self.sensor_range = float(sensor_range)
        self.deviation_distance = float(deviation_distance)
        self.follow_distance = float(follow_distance)
        self.width = float(width)
        self.speed = float(speed)
        self.turn_gain = float(turn_gain)
        self.goal_tolerance = float(goal_tolerance)
        self.gap = float(gap)
        self.preference_time = float(preference_time)
        self._lateral = np.empty(self.angles.shape)
        self._along = np.empty(self.angles.shape)
        self.reset()

    def reset(self) -> None:
        """Start towards the goal with no turning counted."""
        self.state = WandererState.TO_GOAL
        self.side = 1.0  # +1: obstacle kept on the right
        self.turning = 0.0
        self.total_turning = 0.0
        self.checkpoint_distance = math.nan
        self.larger_for = 0.0
        self.last_heading = math.nan
        self.checks_failed = 0

    def corridor_distance(self, ranges: NDArray[np.float64], goal_bearing: float,
                          goal_distance: float) -> float:
        """Nearest echo in the vehicle's corridor towards the goal.

        Args:
            ranges: (n,) ranges of the scan [m].
            goal_bearing: goal direction, robot frame [rad].
            goal_distance: distance to the goal [m].

        Returns:
            the distance along the goal line, inf when the corridor is free up to
            min(r_s, goal distance) [m].
        """
        np.subtract(self.angles, goal_bearing, out=self._lateral)
        np.cos(self._lateral, out=self._along)
        np.sin(self._lateral, out=self._lateral)
        with np.errstate(invalid="ignore"):  # inf·0 for a free beam on the goal line
            np.multiply(self._along, ranges, out=self._along)
            np.multiply(self._lateral, ranges, out=self._lateral)
        reach = min(self.sensor_range, goal_distance)
        nearest = math.inf
        for along, lateral in zip(self._along, self._lateral, strict=True):
            if 0.0 < along < reach and abs(lateral) < 0.5 * self.width:
                nearest = min(nearest, float(along))
        return nearest

    def _count_turning(self, heading: float, goal_distance: float) -> None:
        if math.isnan(self.last_heading):
            self.last_heading = heading
            self.checkpoint_distance = goal_distance
        change = wrap_angle(heading - self.last_heading)
        self.last_heading = heading
        self.turning += change
        self.total_turning += change
        if abs(self.turning) < 2.0 * math.pi:
            return
        self.turning = 0.0
        if goal_distance < self.checkpoint_distance - self.goal_tolerance:
            self.checkpoint_distance = goal_distance  # spiralling inwards: carry on
            return
        self.checks_failed += 1
        self.larger_for = self.preference_time
        self.side = -self.side
        self.checkpoint_distance = goal_distance

    def step(self, pose: Sequence[float], goal: Sequence[float], ranges: NDArray[np.float64],
             dt: float, out: MutableSequence[float]) -> float:
        """One cycle.

        Args:
            pose: (x [m], y [m], φ [rad]).
            goal: (x, y) of the goal [m].
            ranges: (n,) scan ranges at `angles`, inf for no echo [m].
            dt: cycle period [s].
            out: preallocated [v [m/s], ω [rad/s]] to fill.

        Returns:
            the target rating: 0 at the goal, else 1 − exp(−goal distance/r_s).
        """
        x, y, heading = pose[0], pose[1], pose[2]
        goal_distance = math.hypot(goal[0] - x, goal[1] - y)
        goal_bearing = wrap_angle(math.atan2(goal[1] - y, goal[0] - x) - heading)
        self._count_turning(heading, goal_distance)
        self.larger_for = max(0.0, self.larger_for - dt)
        if goal_distance <= self.goal_tolerance:
            self.state = WandererState.ARRIVED
            out[0] = out[1] = 0.0
            return 0.0
        blocking = self.corridor_distance(ranges, goal_bearing, goal_distance)
        if self.state == WandererState.FOLLOW:
            if math.isinf(blocking):
                self.state = WandererState.TO_GOAL  # the goal direction is free again
        elif blocking <= self.follow_distance:
            self._choose_side(ranges, goal_bearing)
            self.state = WandererState.FOLLOW
        else:
            self.state = WandererState.TO_GOAL
        if self.state == WandererState.FOLLOW:
            direction = self._boundary_direction(ranges)
        else:
            direction = goal_bearing
        out[0] = self.speed * max(0.0, math.cos(direction))
        out[1] = self.turn_gain * direction
        return 1.0 - math.exp(-goal_distance / self.sensor_range)

    def _choose_side(self, ranges: NDArray[np.float64], goal_bearing: float) -> None:
        left, right = obstacle_edges(self.angles, ranges, goal_bearing, self.sensor_range,
                                     self.gap)
        if math.isnan(left):
            return
        turn_left = left <= right
        if self.larger_for > 0.0:
            turn_left = not turn_left
        self.side = 1.0 if turn_left else -1.0  # turning left keeps the obstacle on the right

    def _boundary_direction(self, ranges: NDArray[np.float64]) -> float:
        index = int(np.nanargmin(ranges))
        error = ranges[index] - self.follow_distance
        correction = min(max(2.0 * error / self.follow_distance, -0.25 * math.pi),
                         0.25 * math.pi)
        return wrap_angle(self.angles[index] + self.side * (0.5 * math.pi - correction))

"""Obstacle avoidance with the safety cone: brake, or add Δω to the planned motion (§7.2.6).

At speed v an obstacle nearer than r₀ in the driving direction means a collision unless the
vehicle brakes; farther ones can be driven around. The cone of the vehicle width b has the
opening α = 2·arctan(b/(2r₀)) (§4.4.1). `ConeAvoidance` grades each scan with the
`SafetyFence` of the localization library and stops inside the emergency cone (r₀₁). An
obstacle ahead nearer than r₀₂ adds Δω to the planned rate, whether the vehicle drives
straight or turns, so that it is passed, and slows the vehicle down; afterwards the planned
motion continues unchanged.

Chosen where the book is silent:

- "ahead" is the vehicle's corridor |r sin φ| < b/2, 0 < r cos φ < r₀₂, not the cone of r₀₂:
  that cone narrows towards the vehicle (α/2 = 11.8° for b = 0.5 m, r₀₂ = 1.2 m), so an
  obstacle at 0.5 m and 25° would count as free until the emergency cone caught it;
- Δω = ±gain·(1 − d/r₀₂) for the nearest distance d along the corridor turns away from the
  mean lateral offset of the corridor's echoes (to the left when it is zero); the speed is
  scaled by (d − r₀₁)/(r₀₂ − r₀₁);
- once the corridor is free, Δω fades with the time constant `hold_time` instead of stopping
  at once: otherwise the planned motion turns the vehicle straight back into the obstacle's
  edge, and the vehicle creeps towards it.

>>> round(float(np.degrees(cone_opening(0.6, 1.0))), 3)
33.398
"""

from __future__ import annotations

import math
from collections.abc import MutableSequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ib2c.library.localization.safety_fence import FenceState, SafetyFence, cone_half_angle


def cone_opening(width: float, reach: float) -> float:
    """α = 2·arctan(b/(2r₀)), the opening of the safety cone [rad].

    Args:
        width: vehicle width b [m].
        reach: cone length r₀ > 0 [m].

    Returns:
        α [rad].

    >>> round(float(np.degrees(cone_opening(2.0, 1.0))), 6)
    90.0
    """
    return 2.0 * cone_half_angle(width, reach)


class ConeAvoidance:
    """Corrects a planned (v, ω) against the safety cone (a future skill).

    Args:
        width: vehicle width b [m].
        emergency_distance: r₀₁ [m].
        evade_distance: r₀₂ > r₀₁ [m].
        angles: beam bearings, 0 = driving direction [rad].
        turn_gain: the largest Δω [rad/s].
        hold_time: time constant of the fading Δω once the cone is free [s].

    >>> avoid = ConeAvoidance(0.6, 0.4, 1.2, np.radians([-60.0, 0.0, 10.0]), 1.0)
    >>> out = [0.0, 0.0]
    >>> rating = avoid.step(np.array([2.0, 0.8, 0.9]), 0.5, 0.0, 0.1, out)
    >>> round(rating, 6), [round(v, 6) for v in out]
    (0.5, [0.25, -0.333333])
    """

    def __init__(self, width: float, emergency_distance: float, evade_distance: float,
                 angles: ArrayLike, turn_gain: float, hold_time: float = 1.0) -> None:
        self.fence = SafetyFence(width, emergency_distance, evade_distance, angles)
        self.turn_gain = float(turn_gain)
        self.hold_time = float(hold_time)
        self.half_width = 0.5 * float(width)
        self._cos = np.cos(self.fence.angles)
        self._sin = np.sin(self.fence.angles)
        self._along = np.empty(self.fence.angles.shape)
        self._across = np.empty(self.fence.angles.shape)
        self._near = np.empty(self.fence.angles.shape, dtype=bool)
        self._ahead = np.empty(self.fence.angles.shape, dtype=bool)
        self._masked = np.empty(self.fence.angles.shape)
        self.reset()

    def reset(self) -> None:
        """Forget the last correction."""
        self.correction = 0.0

    def step(self, ranges: NDArray[np.float64], speed: float, rate: float, dt: float,
             out: MutableSequence[float]) -> float:
        """One cycle.

        Args:
            ranges: (n,) ranges at the fence's angles [m].
            speed: planned v [m/s].
            rate: planned ω [rad/s].
            dt: cycle period [s].
            out: preallocated [v [m/s], ω [rad/s]] to fill.

        Returns:
            the target rating: 0 free, 1 at an emergency stop, graded in between.
        """
        if self.fence.classify(ranges) is FenceState.EMERGENCY_STOP:
            out[0] = out[1] = 0.0
            return 1.0
        near = self.fence.emergency_distance
        far = self.fence.evade_distance
        with np.errstate(invalid="ignore"):  # inf·0 of a free beam
            np.multiply(ranges, self._cos, out=self._along)
            np.multiply(ranges, self._sin, out=self._across)
        np.abs(self._across, out=self._masked)
        np.less(self._masked, self.half_width, out=self._near)
        np.greater(self._along, 0.0, out=self._ahead)
        self._near &= self._ahead
        np.less(self._along, far, out=self._ahead)
        self._near &= self._ahead
        if not self._near.any():
            self.correction *= math.exp(-dt / self.hold_time)
            out[0], out[1] = speed, rate + self.correction
            return 0.0
        self._masked.fill(math.inf)
        np.copyto(self._masked, self._along, where=self._near)
        front = float(self._masked.min())
        urgency = min(1.0, max(0.0, (far - front) / (far - near)))
        # the bulk of the echoes in the corridor, not the nearest one, decides the side
        self._masked.fill(0.0)
        np.copyto(self._masked, self._across, where=self._near)
        side = -1.0 if self._masked.sum() > 0.0 else 1.0
        self.correction = side * self.turn_gain * (1.0 - front / far)
        out[0] = speed * (1.0 - urgency)
        out[1] = rate + self.correction
        return urgency

"""Obstacle cone and safety fence from a laser scan (book §4.4.1, catalogue L8).

A point (r, φ) lies in the obstacle cone of reach r₀ when |φ| ≤ α/2 with
α = 2·arctan(b / (2 r₀)) and r < r₀. Two reaches grade the danger: inside the cone of the
emergency distance r₀₁ the vehicle must brake; inside the cone of the planning distance
r₀₂ > r₀₁ it can still evade.

>>> fence = SafetyFence(width=0.6, emergency_distance=0.5, evade_distance=1.5,
...                     angles=np.radians([-30.0, 0.0, 30.0]))
>>> fence.classify(np.array([3.0, 1.0, 3.0])) is FenceState.EVADE
True
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ib2c.library.localization.cones import cone_half_angle


class FenceState(IntEnum):
    """Danger level reported by the safety fence, ordered by severity."""

    FREE = 0
    EVADE = 1
    EMERGENCY_STOP = 2


class SafetyFence:
    """Grades a scan against the emergency and evade cones, allocation-free per scan.

    The scanner's beam angles are fixed, so the cone memberships are computed once; each
    scan only compares ranges into preallocated buffers.

    Args:
        width: vehicle width b [m].
        emergency_distance: r₀₁, brake when an obstacle is nearer inside its cone [m].
        evade_distance: r₀₂ > r₀₁, evade when an obstacle is nearer inside its cone [m].
        angles: beam angles φᵢ in the vehicle frame, 0 = driving direction, CCW positive [rad].

    >>> fence = SafetyFence(0.6, 0.5, 1.5, np.radians([-60.0, 0.0, 60.0]))
    >>> out = np.empty(3)
    >>> fence.sector_distances(np.array([0.4, 2.0, 0.9]), out)
    array([0.9, 2. , 0.4])
    """

    def __init__(self, width: float, emergency_distance: float, evade_distance: float,
                 angles: ArrayLike) -> None:
        if not 0.0 < emergency_distance < evade_distance:
            raise ValueError("need 0 < emergency_distance < evade_distance")
        self.width = float(width)
        self.emergency_distance = float(emergency_distance)
        self.evade_distance = float(evade_distance)
        self.angles = np.asarray(angles, dtype=float).copy()
        magnitude = np.abs(self.angles)
        self._in_emergency_cone = magnitude <= cone_half_angle(width, emergency_distance)
        self._in_evade_cone = magnitude <= cone_half_angle(width, evade_distance)
        self._left = (~self._in_evade_cone) & (self.angles > 0.0)
        self._right = (~self._in_evade_cone) & (self.angles < 0.0)
        self._near = np.empty(self.angles.shape, dtype=bool)
        self._masked = np.empty(self.angles.shape)

    def classify(self, ranges: NDArray[np.float64]) -> FenceState:
        """Grade one scan.

        Args:
            ranges: measured ranges rᵢ, one per beam angle [m].

        Returns:
            EMERGENCY_STOP if any point is nearer than r₀₁ in its cone, else EVADE if any
            is nearer than r₀₂ in its cone, else FREE.

        >>> fence = SafetyFence(0.6, 0.5, 1.5, np.zeros(1))
        >>> [fence.classify(np.array([r])).name for r in (0.3, 1.0, 2.0)]
        ['EMERGENCY_STOP', 'EVADE', 'FREE']
        """
        np.less(ranges, self.emergency_distance, out=self._near)
        np.logical_and(self._near, self._in_emergency_cone, out=self._near)
        if self._near.any():
            return FenceState.EMERGENCY_STOP
        np.less(ranges, self.evade_distance, out=self._near)
        np.logical_and(self._near, self._in_evade_cone, out=self._near)
        return FenceState.EVADE if self._near.any() else FenceState.FREE

    def sector_distances(self, ranges: NDArray[np.float64],
                         out: NDArray[np.float64]) -> NDArray[np.float64]:
        """Nearest range left of, inside and right of the evade cone (inf where empty).

        These are the inputs of the `behaviour.emergency_stop` skill. A NaN beam (no
        measurement) is ignored, as in the C++ counterpart.

        Args:
            ranges: measured ranges rᵢ, one per beam angle [m].
            out: preallocated array of three: left, front, right [m].

        Returns:
            `out`, filled.

        >>> fence = SafetyFence(0.6, 0.5, 1.5, np.radians([0.0, 90.0]))
        >>> fence.sector_distances(np.array([1.0, 0.7]), np.empty(3))
        array([0.7, 1. , inf])
        >>> fence.sector_distances(np.array([np.nan, 0.7]), np.empty(3))
        array([0.7, inf, inf])
        """
        for index, mask in enumerate((self._left, self._in_evade_cone, self._right)):
            self._masked.fill(np.inf)
            np.equal(ranges, ranges, out=self._near)  # False for NaN
            np.logical_and(self._near, mask, out=self._near)
            np.copyto(self._masked, ranges, where=self._near)
            out[index] = self._masked.min() if self._masked.size else np.inf
        return out

"""The general per-wheel constraint model (book §2.2, eqs. 2.16–2.21).

A wheel is described by its mount angle α, distance d from the kinematic centre, wheel-frame
angle β (rolling direction in the body frame is α + β − 90°), radius r and, for Swedish
wheels, the roller angle γ. Each wheel contributes a rolling row
J_i ξ̇ = k_i ψ̇_i (k_i = r, or r cos γ for a Swedish wheel) and, if it is a fixed or steerable
standard wheel, a no-sliding row C_i ξ̇ = 0. Castor and Swedish wheels add no sliding
constraint: the steering rate or the free roller absorbs it.

`WheelLayout` stacks the rows; its inverse gives the wheel rates, its forward map is the
least-squares pseudo-inverse of rolling and sliding rows together.

>>> layout = WheelLayout([Wheel.at(0.0, 0.25, 0.0, 0.1), Wheel.at(0.0, -0.25, 0.0, 0.1)])
>>> layout.inverse(1.0, 0.0, 2.0).round(12).tolist()
[5.0, 15.0]
>>> (layout.forward(np.array([5.0, 15.0])).round(12) + 0.0).tolist()
[1.0, 0.0, 2.0]
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum

import numpy as np


class WheelType(StrEnum):
    """The wheel types of §2.2."""

    FIXED = "fixed"
    STEERABLE = "steerable"
    CASTOR = "castor"
    SWEDISH = "swedish"


@dataclass(frozen=True)
class Wheel:
    """One wheel's parameters.

    Attributes:
        mount_angle: α, angle from body x to the line centre → wheel mount [rad].
        distance: d, centre → wheel mount [m].
        wheel_angle: β, wheel-frame angle relative to that line [rad].
        radius: r, wheel radius [m].
        type: fixed, steerable, castor or Swedish.
        roller_angle: γ, roller axis angle of a Swedish wheel [rad].
        castor_offset: d_c, mount → contact point offset of a castor [m].
    """

    mount_angle: float
    distance: float
    wheel_angle: float
    radius: float
    type: WheelType = WheelType.FIXED
    roller_angle: float = 0.0
    castor_offset: float = 0.0

    @staticmethod
    def at(x: float, y: float, rolling_direction: float, radius: float,
           type: WheelType = WheelType.FIXED, roller_angle: float = 0.0,
           castor_offset: float = 0.0) -> Wheel:
        """A wheel mounted at (x, y) [m] rolling along `rolling_direction` [rad] of the body.

        >>> wheel = Wheel.at(0.0, 0.25, 0.0, 0.1)
        >>> round(math.degrees(wheel.mount_angle), 9), round(wheel.wheel_angle, 12)
        (90.0, 0.0)
        """
        mount_angle = math.atan2(y, x)
        return Wheel(mount_angle, math.hypot(x, y),
                     rolling_direction - mount_angle + 0.5 * math.pi, radius, type,
                     roller_angle, castor_offset)

    def rolling_row(self) -> np.ndarray:
        """J_i with J_i ξ̇ = rate_factor · ψ̇ (eq. 2.19 / 2.21, rolling part).

        >>> Wheel(0.5 * math.pi, 0.25, 0.0, 0.1).rolling_row().round(12).tolist()
        [1.0, -0.0, -0.25]
        """
        a, b, g, d = self.mount_angle, self.wheel_angle, self._roller(), self.distance
        return np.array([math.sin(a + b + g), -math.cos(a + b + g), -d * math.cos(b + g)])

    def sliding_row(self) -> np.ndarray:
        """C_i, the lateral (no-sliding) row of eq. 2.19 [c(α+β), s(α+β), d sβ].

        >>> Wheel(0.5 * math.pi, 0.25, 0.0, 0.1).sliding_row().round(12).tolist()
        [0.0, 1.0, 0.0]
        """
        a, b, d = self.mount_angle, self.wheel_angle, self.distance
        return np.array([math.cos(a + b), math.sin(a + b), d * math.sin(b)])

    def rate_factor(self) -> float:
        """Ground speed per wheel spin rate along the rolling row [m/rad]: r, or r cos γ.

        >>> round(Wheel(0.0, 1.0, 0.0, 0.1, WheelType.SWEDISH, math.pi / 4).rate_factor(), 12)
        0.070710678119
        """
        return self.radius * math.cos(self._roller())

    def constrains_sliding(self) -> bool:
        """True for fixed and steerable standard wheels.

        >>> Wheel(0.0, 1.0, 0.0, 0.1, WheelType.CASTOR, castor_offset=0.05).constrains_sliding()
        False
        """
        return self.type in (WheelType.FIXED, WheelType.STEERABLE)

    def castor_steer_rate(self, velocity: np.ndarray) -> float:
        """β̇ that keeps a castor from sliding, −C_i ξ̇ / d_c (eq. 2.20) [rad/s].

        >>> Wheel(0.0, 1.0, 0.5 * math.pi, 0.1, WheelType.CASTOR, castor_offset=0.5
        ...       ).castor_steer_rate(np.array([0.0, 0.0, 1.0]))
        -2.0
        """
        if self.type is not WheelType.CASTOR or self.castor_offset <= 0.0:
            raise ValueError("only a castor with positive offset has a steering rate")
        return -float(self.sliding_row() @ velocity) / self.castor_offset

    def _roller(self) -> float:
        return self.roller_angle if self.type is WheelType.SWEDISH else 0.0


class WheelLayout:
    """Stacked constraints of a set of wheels, with preallocated inverse and forward maps.

    Args:
        wheels: the wheels, in command order.

    Raises:
        ValueError: if a Swedish wheel has cos γ = 0 (its spin cannot drive the body) or the
            rows do not determine the body velocity.

    >>> WheelLayout([Wheel.at(0.0, 0.25, 0.0, 0.1), Wheel.at(0.0, -0.25, 0.0, 0.1)]).count
    2
    """

    def __init__(self, wheels: Sequence[Wheel]) -> None:
        self.wheels = tuple(wheels)
        self.count = len(self.wheels)
        factors = np.array([wheel.rate_factor() for wheel in self.wheels])
        if np.any(np.abs(factors) < 1e-12):
            raise ValueError("a wheel's spin does not move the body (cos γ = 0 or r = 0)")
        self.rolling = np.array([wheel.rolling_row() for wheel in self.wheels]).reshape(-1, 3)
        self.factors = factors
        sliding = [wheel.sliding_row() for wheel in self.wheels if wheel.constrains_sliding()]
        self.sliding = np.array(sliding).reshape(-1, 3)
        stacked = np.vstack([self.rolling, self.sliding])
        if np.linalg.matrix_rank(stacked) < 3:
            raise ValueError("the wheel rows do not determine the body velocity")
        # Only the rolling block of the pseudo-inverse multiplies nonzero data (sliding = 0).
        self._forward = np.linalg.pinv(stacked)[:, : self.count] * factors
        self._inverse = self.rolling / factors[:, None]
        self._velocity = np.zeros(3)

    def inverse(self, vx: float, vy: float, omega: float,
                out: np.ndarray | None = None) -> np.ndarray:
        """Wheel spin rates ψ̇_i = J_i ξ̇ / k_i [rad/s] for body velocity ξ̇ [m/s, m/s, rad/s].

        >>> WheelLayout([Wheel.at(0.0, 0.25, 0.0, 0.1), Wheel.at(0.0, -0.25, 0.0, 0.1)]
        ...             ).inverse(0.0, 0.0, 4.0).round(12).tolist()
        [-10.0, 10.0]
        """
        self._velocity[0], self._velocity[1], self._velocity[2] = vx, vy, omega
        result = np.zeros(self.count) if out is None else out
        np.matmul(self._inverse, self._velocity, out=result)
        return result

    def forward(self, rates: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Least-squares body velocity from wheel spin rates [rad/s] with sliding rows held at 0.

        >>> (WheelLayout([Wheel.at(0.0, 0.25, 0.0, 0.1), Wheel.at(0.0, -0.25, 0.0, 0.1)]
        ...             ).forward(np.array([10.0, 10.0])).round(12) + 0.0).tolist()
        [1.0, 0.0, 0.0]
        """
        result = np.zeros(3) if out is None else out
        np.matmul(self._forward, rates, out=result)
        return result

    def sliding_residuals(self, vx: float, vy: float, omega: float) -> np.ndarray:
        """C ξ̇ [m/s] for the sliding-constrained wheels; all zero for an admissible motion.

        >>> WheelLayout([Wheel.at(0.0, 0.25, 0.0, 0.1), Wheel.at(0.0, -0.25, 0.0, 0.1)]
        ...             ).sliding_residuals(0.0, 1.0, 0.0).round(12).tolist()
        [1.0, 1.0]
        """
        return self.sliding @ np.array([vx, vy, omega])

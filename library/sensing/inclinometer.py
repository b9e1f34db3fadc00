"""Inclinometer: two-axis tilt from the static specific force (book §3.2.3).

At rest an accelerometer triad reads f_b = (f_x, f_y, f_z) = R(roll, pitch)ᵀ·(0, 0, g), so
roll = atan2(f_y, f_z) and pitch = atan2(−f_x, √(f_y² + f_z²)), consistent with the strapdown
attitude matrix D = R_z(ψ)R_y(θ)R_x(φ) of §4.2.1.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the random source of a simulation; a controller needs none
    import numpy as np

STANDARD_GRAVITY = 9.80665


def tilt_from_specific_force(force_x: float, force_y: float,
                             force_z: float) -> tuple[float, float]:
    """Roll and pitch of a vehicle at rest from its measured specific force.

    Args:
        force_x: specific force along body x [m/s²].
        force_y: specific force along body y [m/s²].
        force_z: specific force along body z [m/s²].

    Returns:
        (roll, pitch) [rad].

    >>> roll, pitch = tilt_from_specific_force(-0.854705865, 0.0, 9.769332736)
    >>> round(roll, 12), round(math.degrees(pitch), 6)
    (0.0, 5.0)
    """
    roll = math.atan2(force_y, force_z)
    pitch = math.atan2(-force_x, math.hypot(force_y, force_z))
    return roll, pitch


def specific_force_at_rest(roll: float, pitch: float,
                           gravity: float = STANDARD_GRAVITY) -> tuple[float, float, float]:
    """Specific force a level-mounted triad reads at rest, the inverse of the tilt formula.

    Args:
        roll: roll angle φ [rad].
        pitch: pitch angle θ [rad].
        gravity: magnitude of gravity [m/s²].

    Returns:
        (f_x, f_y, f_z) = g·(−sin θ, cos θ sin φ, cos θ cos φ) [m/s²].

    >>> [round(f, 9) for f in specific_force_at_rest(0.0, math.radians(5.0))]
    [-0.854705865, 0.0, 9.769332736]
    """
    return (-gravity * math.sin(pitch), gravity * math.cos(pitch) * math.sin(roll),
            gravity * math.cos(pitch) * math.cos(roll))


class InclinometerModel:
    """A two-axis inclinometer with noise, quantisation and a measuring range.

    Attributes:
        sigma: standard deviation of the noise on each angle [rad].
        resolution: quantisation step [rad]; 0 disables it.
        max_tilt: readings saturate at ±max_tilt [rad].
        offset: mounting error added to (roll, pitch) [rad].

    >>> model = InclinometerModel(resolution=math.radians(0.1), max_tilt=math.radians(30.0))
    >>> [round(math.degrees(a), 6) for a in model.measure(0.1, math.radians(45.0), None)]
    [5.7, 30.0]
    """

    def __init__(self, sigma: float = 0.0, resolution: float = 0.0,
                 max_tilt: float = math.pi / 2, offset: tuple[float, float] = (0.0, 0.0)) -> None:
        if sigma < 0.0 or resolution < 0.0 or max_tilt <= 0.0:
            raise ValueError("sigma and resolution must be non-negative, max_tilt positive")
        self.sigma = float(sigma)
        self.resolution = float(resolution)
        self.max_tilt = float(max_tilt)
        self.offset = (float(offset[0]), float(offset[1]))

    def _one(self, angle: float, rng: np.random.Generator | None) -> float:
        if self.sigma > 0.0:
            if rng is None:
                raise ValueError("a random generator is needed when sigma > 0")
            angle += self.sigma * float(rng.standard_normal())
        angle = min(max(angle, -self.max_tilt), self.max_tilt)
        if self.resolution > 0.0:
            angle = self.resolution * round(angle / self.resolution)
        return angle

    def measure(self, true_roll: float, true_pitch: float,
                rng: np.random.Generator | None) -> tuple[float, float]:
        """Tilt reading.

        Args:
            true_roll: roll φ [rad].
            true_pitch: pitch θ [rad].
            rng: random source; may be None when `sigma` is 0.

        Returns:
            (roll, pitch) as measured [rad].

        >>> InclinometerModel(offset=(0.01, 0.0)).measure(0.0, 0.2, None)
        (0.01, 0.2)
        """
        return (self._one(true_roll + self.offset[0], rng),
                self._one(true_pitch + self.offset[1], rng))

"""Odometry error model: Gaussian densities and pose-covariance propagation (eqs. 4.8–4.9).

The path length s and the heading ψ are each normally distributed about their odometric
values; the density is 1/(√(2π)·σ)·exp(−(s − s_i)²/(2σ²)) — the book prints 1/(√2·σ), which
does not integrate to one (erratum 11). Along a path the errors accumulate; the heading error
dominates and stretches the error ellipse across the path. Here both variances grow in
proportion to the distance driven (a random walk in path length), so the result does not
depend on how finely the path is sampled.
"""

from __future__ import annotations

import math

import numpy as np


def gaussian_density(value: float, mean: float, sigma: float) -> float:
    """Normal probability density (eqs. 4.8/4.9, corrected normalisation).

    Args:
        value: the argument, e.g. s [m] or ψ [rad].
        mean: the odometric value s_i or ψ_i [same unit].
        sigma: standard deviation σ [same unit].

    Returns:
        p(value) [1/unit].

    >>> round(gaussian_density(0.0, 0.0, 0.1), 6)
    3.989423
    """
    z = (value - mean) / sigma
    return math.exp(-0.5 * z * z) / (math.sqrt(2.0 * math.pi) * sigma)


class OdometryCovariance:
    """Covariance of the pose (x, y, θ) propagated through arc steps.

    Per step of length Δs and turn Δθ the path length gets variance k_s·|Δs| and the heading
    variance k_θ·|Δs|; they enter through the Jacobians of the midpoint motion model.

    Attributes:
        distance_variance_rate: k_s, path-length variance per metre driven [m²/m].
        heading_variance_rate: k_θ, heading variance per metre driven [rad²/m].
        covariance: current 3×3 covariance of (x [m], y [m], θ [rad]).

    >>> model = OdometryCovariance(1e-4, 3e-4)
    >>> for _ in range(10):
    ...     model.step(0.0, 0.1, 0.0)
    >>> round(float(model.covariance[0, 0]), 9), round(float(model.covariance[2, 2]), 9)
    (0.0001, 0.0003)
    """

    def __init__(self, distance_variance_rate: float, heading_variance_rate: float,
                 covariance: np.ndarray | None = None) -> None:
        if distance_variance_rate < 0.0 or heading_variance_rate < 0.0:
            raise ValueError("variance rates must be non-negative")
        self.distance_variance_rate = float(distance_variance_rate)
        self.heading_variance_rate = float(heading_variance_rate)
        self.covariance = np.zeros((3, 3))
        self._state_jacobian = np.eye(3)
        self._input_jacobian = np.zeros((3, 2))
        self._input_variance = np.zeros((2, 2))
        self.reset(covariance)

    def reset(self, covariance: np.ndarray | None = None) -> None:
        """Start again from `covariance` (zero when omitted).

        Args:
            covariance: initial 3×3 covariance of (x, y, θ).
        """
        self.covariance[...] = 0.0 if covariance is None else covariance

    def step(self, theta: float, distance: float, turn: float) -> None:
        """Propagate through one motion step starting at heading `theta`.

        Args:
            theta: heading at the start of the step [rad].
            distance: path length Δs [m].
            turn: heading change Δθ [rad].

        >>> model = OdometryCovariance(0.0, 1e-2)
        >>> model.step(0.0, 1.0, 0.0)
        >>> round(float(model.covariance[1, 1]), 9)
        0.0025
        """
        heading = theta + 0.5 * turn
        c, s = math.cos(heading), math.sin(heading)
        f = self._state_jacobian
        f[0, 2] = -distance * s
        f[1, 2] = distance * c
        g = self._input_jacobian
        g[0, 0], g[1, 0] = c, s
        g[0, 1], g[1, 1], g[2, 1] = -0.5 * distance * s, 0.5 * distance * c, 1.0
        q = self._input_variance
        q[0, 0] = self.distance_variance_rate * abs(distance)
        q[1, 1] = self.heading_variance_rate * abs(distance)
        self.covariance[...] = f @ self.covariance @ f.T + g @ q @ g.T

    def ellipse(self) -> tuple[float, float, float]:
        """The 1σ position error ellipse.

        Returns:
            (major semi-axis [m], minor semi-axis [m], direction of the major axis [rad]).

        >>> model = OdometryCovariance(0.0, 0.0, np.diag([4.0, 1.0, 0.0]))
        >>> [round(v, 9) for v in model.ellipse()]
        [2.0, 1.0, 0.0]
        """
        values, vectors = np.linalg.eigh(self.covariance[:2, :2])
        major = vectors[:, 1]
        direction = math.atan2(major[1], major[0])
        if direction <= -math.pi / 2 or direction > math.pi / 2:
            direction = math.remainder(direction + math.pi, 2.0 * math.pi)
        return (math.sqrt(max(values[1], 0.0)), math.sqrt(max(values[0], 0.0)),
                direction + 0.0)

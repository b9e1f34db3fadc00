"""Dead reckoning from sampled speed and yaw rate with trapezoid integration (eqs. 4.5–4.7).

Heading first: ψ_i = ψ_{i−1} + (ω_{i−1} + ω_i)·Δt/2; then the position with the headings at both
ends of the interval: x_i = x_{i−1} + (v_{i−1} cos ψ_{i−1} + v_i cos ψ_i)·Δt/2 and likewise y with
sin. The same rule integrates a gyro into a heading (eq. 3.1).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ib2c.library import mathfn

if TYPE_CHECKING:  # numpy only for the batch forms: a controller's per-cycle form needs none
    import numpy as np


def integrate_trapezoid(rates: np.ndarray, dt: float, initial: float = 0.0) -> np.ndarray:
    """Cumulative trapezoid integral of equally spaced samples (eq. 3.1 for a gyro).

    Args:
        rates: samples f_0 … f_n [unit/s].
        dt: sample spacing [s].
        initial: value at sample 0 [unit].

    Returns:
        Integral at every sample, starting with `initial` [unit].

    >>> import numpy as np
    >>> integrate_trapezoid(np.array([0.0, 1.0, 2.0]), 1.0).tolist()
    [0.0, 0.5, 2.0]
    """
    import numpy as np

    rates = np.asarray(rates, dtype=float)
    out = np.empty(rates.shape)
    out[0] = initial
    np.cumsum(0.5 * dt * (rates[1:] + rates[:-1]), out=out[1:])
    out[1:] += initial
    return out


def dead_reckon(speeds: np.ndarray, yaw_rates: np.ndarray, dt: float, x: float = 0.0,
                y: float = 0.0, heading: float = 0.0) -> np.ndarray:
    """Poses of a whole recording (eqs. 4.5–4.7, vectorised).

    Args:
        speeds: v_i [m/s].
        yaw_rates: ω_i [rad/s].
        dt: sampling period Δt [s].
        x: initial x [m].
        y: initial y [m].
        heading: initial ψ [rad].

    Returns:
        Array of shape (n, 3) with rows (x_i, y_i, ψ_i) [m, m, rad].

    >>> import numpy as np
    >>> dead_reckon(np.array([1.0, 1.0]), np.zeros(2), 0.5).tolist()
    [[0.0, 0.0, 0.0], [0.5, 0.0, 0.0]]
    """
    import numpy as np

    speeds = np.asarray(speeds, dtype=float)
    headings = integrate_trapezoid(yaw_rates, dt, heading)
    poses = np.empty((speeds.shape[0], 3))
    poses[:, 0] = integrate_trapezoid(speeds * np.cos(headings), dt, x)
    poses[:, 1] = integrate_trapezoid(speeds * np.sin(headings), dt, y)
    poses[:, 2] = headings
    return poses


class TrapezoidDeadReckoning:
    """Incremental form of eqs. 4.5–4.7 for a control loop.

    The first sample after `reset()` only stores v_0 and ω_0.

    Attributes:
        x: position x [m].
        y: position y [m].
        heading: ψ, not wrapped [rad].

    >>> dr = TrapezoidDeadReckoning()
    >>> dr.step(1.0, 0.0, 0.1), [round(v, 12) for v in dr.step(1.0, 0.0, 0.1)]
    ((0.0, 0.0, 0.0), [0.1, 0.0, 0.0])
    """

    def __init__(self, x: float = 0.0, y: float = 0.0, heading: float = 0.0) -> None:
        self.reset(x, y, heading)

    def reset(self, x: float = 0.0, y: float = 0.0, heading: float = 0.0) -> None:
        """Set the pose and forget the previous sample.

        Args:
            x: position x [m].
            y: position y [m].
            heading: ψ [rad].
        """
        self.x, self.y, self.heading = float(x), float(y), float(heading)
        self._speed: float | None = None
        self._rate = 0.0

    def step(self, speed: float, yaw_rate: float, dt: float) -> tuple[float, float, float]:
        """Integrate one sample.

        Args:
            speed: v_i [m/s].
            yaw_rate: ω_i [rad/s].
            dt: time since the previous sample [s].

        Returns:
            The pose (x, y, ψ) [m, m, rad].

        >>> dr = TrapezoidDeadReckoning()
        >>> _ = dr.step(0.0, 0.0, 1.0)
        >>> dr.step(0.0, 2.0, 1.0)
        (0.0, 0.0, 1.0)
        """
        if self._speed is not None:
            previous_heading = self.heading
            self.heading += 0.5 * dt * (self._rate + yaw_rate)
            self.x += 0.5 * dt * (self._speed * mathfn.cos(previous_heading)
                                  + speed * mathfn.cos(self.heading))
            self.y += 0.5 * dt * (self._speed * mathfn.sin(previous_heading)
                                  + speed * mathfn.sin(self.heading))
        self._speed, self._rate = float(speed), float(yaw_rate)
        return self.x, self.y, self.heading

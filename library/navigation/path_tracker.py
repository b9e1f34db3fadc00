"""The Ljapunov-stable path tracker of a unicycle (book §7.3, eqs. 7.35–7.43).

The vehicle x' = v cos φ, y' = v sin φ, φ' = ω is flat in its position z = (x, y): a wanted
acceleration z'' is realised by v' = x'' cos φ + y'' sin φ (7.36) and
ω = (y'' cos φ − x'' sin φ)/v (7.38). Imposing z'' = z_r'' + Q1 z_e' + Q0 z_e with
z_e = z_r − z and diagonal gains Q0, Q1 > 0 gives the linear error law
z_e'' + Q1 z_e' + Q0 z_e = 0. With V = ½(z_eᵀQ0 z_e + z_e'ᵀz_e'),
V' = z_e'ᵀ(Q0 z_e + z_e'') = −z_e'ᵀQ1 z_e' ≤ 0 (the book prints −Q1 z_e'', a typo).

Gain rule of the book: q0 = 0.01(v'_max/v_max)², q1 = 2ξ·0.1(v'_max/v_max), ξ = 0.7 … 1,
i.e. a second-order error with ω_n = 0.1·v'_max/v_max and damping ξ.

(7.38) is singular at v = 0; the tracker keeps min_speed ≤ v ≤ max_speed and |ω| ≤ max_rate,
and the error decays exactly as above only while no limit is active.

>>> q0, q1 = tracker_gains(1.0, 10.0, 1.0)
>>> round(q0, 12), round(q1, 12)
(1.0, 2.0)
"""

from __future__ import annotations

import math
from collections.abc import MutableSequence, Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the Ljapunov functions take arrays; the tracker skill's cycle does not
    from numpy.typing import ArrayLike


def tracker_gains(max_speed: float, max_acceleration: float,
                  damping: float = 0.7) -> tuple[float, float]:
    """The book's gain rule q0 = 0.01(v'_max/v_max)², q1 = 2ξ·0.1·v'_max/v_max.

    Args:
        max_speed: v_max, the maximum of the control function [m/s].
        max_acceleration: v'_max, the maximum of its rate [m/s²].
        damping: ξ, 0.7 … 1.0 in the book.

    Returns:
        (q0 [1/s²], q1 [1/s]) for both axes.

    >>> [round(g, 12) for g in tracker_gains(2.0, 4.0, 0.7)]
    [0.04, 0.28]
    """
    natural = 0.1 * max_acceleration / max_speed
    return natural * natural, 2.0 * damping * natural


def lyapunov(error: ArrayLike, error_rate: ArrayLike, q0: ArrayLike) -> float:
    """V = ½(z_eᵀQ0 z_e + z_e'ᵀz_e') for diagonal Q0.

    Args:
        error: z_e = z_r − z [m].
        error_rate: z_e' [m/s].
        q0: the diagonal of Q0 [1/s²].

    Returns:
        V [m²/s²].

    >>> lyapunov([1.0, 0.0], [0.0, 2.0], [4.0, 4.0])
    4.0
    """
    import numpy as np

    e, de, q = (np.asarray(a, dtype=float) for a in (error, error_rate, q0))
    return 0.5 * float(e @ (q * e) + de @ de)


def lyapunov_rate(error_rate: ArrayLike, q1: ArrayLike) -> float:
    """V' = −z_e'ᵀQ1 z_e' for diagonal Q1 under the closed-loop error law.

    Args:
        error_rate: z_e' [m/s].
        q1: the diagonal of Q1 [1/s].

    Returns:
        V' ≤ 0 [m²/s³].

    >>> lyapunov_rate([1.0, 2.0], [1.0, 0.5])
    -3.0
    """
    import numpy as np

    de, q = np.asarray(error_rate, dtype=float), np.asarray(q1, dtype=float)
    return -float(de @ (q * de))


def flat_inputs(heading: float, speed: float, acceleration_x: float,
                acceleration_y: float) -> tuple[float, float]:
    """(v', ω) that realise the acceleration (x'', y'') (7.36, 7.38).

    Args:
        heading: φ [rad].
        speed: v ≠ 0 [m/s].
        acceleration_x: x'' [m/s²].
        acceleration_y: y'' [m/s²].

    Returns:
        (v' [m/s²], ω [rad/s]).

    >>> flat_inputs(0.0, 2.0, 1.0, 4.0)
    (1.0, 2.0)
    """
    cos_h, sin_h = math.cos(heading), math.sin(heading)
    return (acceleration_x * cos_h + acceleration_y * sin_h,
            (acceleration_y * cos_h - acceleration_x * sin_h) / speed)


class PathTracker:
    """Follows a moving reference point with (v, ω) commands (a future skill).

    The tracker integrates its own speed command v (7.37); the position error and its rate
    use the measured pose with z' = v(cos φ, sin φ).

    Args:
        q0: (q0x, q0y) > 0 [1/s²].
        q1: (q1x, q1y) > 0 [1/s].
        min_speed: v_min > 0 that keeps (7.38) regular [m/s].
        max_speed: v_max [m/s].
        max_rate: |ω| limit [rad/s].

    >>> tracker = PathTracker((1.0, 1.0), (2.0, 2.0), 0.1, 2.0, 3.0)
    >>> tracker.reset(1.0)
    >>> out = [0.0, 0.0]
    >>> rating = tracker.step((0.0, 0.0, 0.0), (0.0, 0.0, 1.0, 0.0, 0.0, 0.0), 0.01, out)
    >>> out, rating
    ([1.0, 0.0], 0.0)
    """

    def __init__(self, q0: Sequence[float], q1: Sequence[float], min_speed: float,
                 max_speed: float, max_rate: float) -> None:
        if min(q0) <= 0.0 or min(q1) <= 0.0 or not 0.0 < min_speed < max_speed:
            raise ValueError("need positive gains and 0 < min_speed < max_speed")
        self.q0 = (float(q0[0]), float(q0[1]))
        self.q1 = (float(q1[0]), float(q1[1]))
        self.min_speed = float(min_speed)
        self.max_speed = float(max_speed)
        self.max_rate = float(max_rate)
        self.reset()

    def reset(self, speed: float | None = None) -> None:
        """Restart with the speed command v(t0).

        Args:
            speed: v(t0) [m/s]; min_speed when None.
        """
        start = self.min_speed if speed is None else float(speed)
        self.speed = min(max(start, self.min_speed), self.max_speed)
        self.error = (0.0, 0.0)
        self.error_rate = (0.0, 0.0)

    def step(self, pose: Sequence[float], reference: Sequence[float], dt: float,
             out: MutableSequence[float]) -> float:
        """One cycle of the control law (7.40–7.42) and the flat inputs.

        Args:
            pose: measured (x [m], y [m], φ [rad]).
            reference: (x_r, y_r [m], x_r', y_r' [m/s], x_r'', y_r'' [m/s²]).
            dt: cycle period [s].
            out: preallocated [v [m/s], ω [rad/s]] to fill.

        Returns:
            the target rating 1 − exp(−|z_e|/1 m), 0 on the reference point.
        """
        x, y, heading = pose[0], pose[1], pose[2]
        cos_h, sin_h = math.cos(heading), math.sin(heading)
        error_x, error_y = reference[0] - x, reference[1] - y
        rate_x = reference[2] - self.speed * cos_h
        rate_y = reference[3] - self.speed * sin_h
        self.error = (error_x, error_y)
        self.error_rate = (rate_x, rate_y)
        wanted_x = reference[4] + self.q1[0] * rate_x + self.q0[0] * error_x
        wanted_y = reference[5] + self.q1[1] * rate_y + self.q0[1] * error_y
        acceleration, rate = flat_inputs(heading, self.speed, wanted_x, wanted_y)
        out[0] = self.speed
        out[1] = min(max(rate, -self.max_rate), self.max_rate)
        self.speed = min(max(self.speed + acceleration * dt, self.min_speed), self.max_speed)
        return 1.0 - math.exp(-math.hypot(error_x, error_y))

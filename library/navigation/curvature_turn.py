"""Curvature-steady turns between two straight legs (book §7.2.8, eqs. 7.22–7.34).

Frame: the legs meet at the corner P0 = (0, h) with slopes ±tan α (the heading changes by
2α); the curve joins them at P1 = (−x0, 0) and P2 = (x0, 0) with y' = ±tan α and y'' = 0, so
the curvature K = y''/(1 + y'²)^{3/2} (7.22, printed with the exponent 2/3) is zero at the
joints, and |K(0)| = 1/R for the smallest radius R allowed at the speed.

- Trigonometric curve y = A cos(πx/(2x0)) (7.23): x0 = (π/2)R tan α, A = R tan²α (7.24, from
  y''(0), printed as y''(x0)); h − A = (π/2 − 1)R tan²α (7.29 drops the square).
- Quartic y = x⁴/(27R³tan²α) − x²/(2R) + (15/16)R tan²α (7.26, printed with flipped signs
  and a lowercase r): x0 = (3/2)R tan α, h − A = (9/16)R tan²α.
- Commands at constant speed: x_{i+1} = x_i + vΔt/√(1 + y'(x_i)²) (7.31, the arc element is
  √(1 + y'²)Δx, printed with y'') and ω_i = v·K(x_i) (printed v·(x)).
- Clothoid-like ramp: ω grows linearly to v/R in T and back, with a = v/(R·T) (printed
  v/R·T) and φ(t) = ½a(t − t0)² on the rising part; the heading change of rise and fall is
  v·T/R.

>>> curve = TrigonometricTurn(1.0, math.radians(45.0))
>>> round(curve.half_width, 6), round(curve.amplitude, 6), round(curve.clearance, 6)
(1.570796, 1.0, 0.570796)
"""

from __future__ import annotations

import math
from collections.abc import MutableSequence


def curvature(slope: float, second: float) -> float:
    """K = y''/(1 + y'²)^{3/2} (7.22 corrected) [1/m].

    Args:
        slope: y' [1].
        second: y'' [1/m].

    Returns:
        the signed curvature [1/m].

    >>> curvature(0.0, -2.0)
    -2.0
    """
    return second / (1.0 + slope * slope) ** 1.5


class _Turn:
    """A symmetric curve y(x) on [−x0, x0]; subclasses give y, y', y''."""

    radius: float
    half_angle: float
    half_width: float
    amplitude: float

    def height(self, x: float) -> float:
        """y(x) [m]."""
        raise NotImplementedError

    def slope(self, x: float) -> float:
        """y'(x) [1]."""
        raise NotImplementedError

    def second(self, x: float) -> float:
        """y''(x) [1/m]."""
        raise NotImplementedError

    @property
    def corner_height(self) -> float:
        """Height h = x0 tan α of the legs' corner P0 [m]."""
        return self.half_width * math.tan(self.half_angle)

    @property
    def clearance(self) -> float:
        """Clearance h − A: how far the curve stays from the corner [m]."""
        return self.corner_height - self.amplitude

    @property
    def leg_length(self) -> float:
        """Leg length p = x0/cos α, the distance from P1 to the corner along the leg [m]."""
        return self.half_width / math.cos(self.half_angle)

    def curvature(self, x: float) -> float:
        """K(x) [1/m]."""
        return curvature(self.slope(x), self.second(x))

    def half_length(self) -> float:
        """Half length s = ∫_{−x0}^{0} √(1 + y'²) dx, evaluated numerically (7.30) [m]."""
        from scipy.integrate import quad

        return quad(lambda x: math.sqrt(1.0 + self.slope(x) ** 2), -self.half_width, 0.0,
                    epsabs=1e-12, epsrel=1e-12)[0]


class TrigonometricTurn(_Turn):
    """y = A cos(πx/(2x0)) with x0 = (π/2)R tan α and A = R tan²α (7.23–7.24).

    Args:
        radius: R, the smallest turning radius, at x = 0 [m].
        half_angle: α, half the heading change, 0 < α < π/2 [rad].

    >>> round(TrigonometricTurn(2.0, 0.3).curvature(0.0), 12)
    -0.5
    """

    def __init__(self, radius: float, half_angle: float) -> None:
        self.radius = float(radius)
        self.half_angle = float(half_angle)
        tangent = math.tan(half_angle)
        self.half_width = 0.5 * math.pi * radius * tangent
        self.amplitude = radius * tangent * tangent

    def height(self, x: float) -> float:
        """y(x) [m]."""
        return self.amplitude * math.cos(0.5 * math.pi * x / self.half_width)

    def slope(self, x: float) -> float:
        """y'(x) [1]."""
        k = 0.5 * math.pi / self.half_width
        return -self.amplitude * k * math.sin(k * x)

    def second(self, x: float) -> float:
        """y''(x) [1/m]."""
        k = 0.5 * math.pi / self.half_width
        return -self.amplitude * k * k * math.cos(k * x)


class QuarticTurn(_Turn):
    """y = x⁴/(27R³tan²α) − x²/(2R) + (15/16)R tan²α, x0 = (3/2)R tan α (7.25–7.28).

    Args:
        radius: R, the smallest turning radius, at x = 0 [m].
        half_angle: α, half the heading change, 0 < α < π/2 [rad].

    >>> turn = QuarticTurn(1.0, math.radians(45.0))
    >>> round(turn.half_width, 6), round(turn.clearance, 6)
    (1.5, 0.5625)
    """

    def __init__(self, radius: float, half_angle: float) -> None:
        self.radius = float(radius)
        self.half_angle = float(half_angle)
        tangent = math.tan(half_angle)
        self.half_width = 1.5 * radius * tangent
        self.amplitude = 15.0 / 16.0 * radius * tangent * tangent
        self._quartic = 1.0 / (27.0 * radius ** 3 * tangent * tangent)
        self._quadratic = -0.5 / radius

    def height(self, x: float) -> float:
        """y(x) [m]."""
        return self._quartic * x ** 4 + self._quadratic * x * x + self.amplitude

    def slope(self, x: float) -> float:
        """y'(x) [1]."""
        return 4.0 * self._quartic * x ** 3 + 2.0 * self._quadratic * x

    def second(self, x: float) -> float:
        """y''(x) [1/m]."""
        return 12.0 * self._quartic * x * x + 2.0 * self._quadratic


class CurveDriver:
    """Drives along a turn curve at constant speed with ω = v·K(x) (7.31; a future skill).

    Args:
        curve: the curve, entered at x = −x0.
        speed: v > 0 [m/s].

    >>> driver = CurveDriver(TrigonometricTurn(1.0, 0.5), 1.0)
    >>> out = [0.0, 0.0]
    >>> driver.step(0.01, out), out[0], abs(out[1]) < 1e-12  # K = 0 at the joint
    (1.0, 1.0, True)
    """

    def __init__(self, curve: _Turn, speed: float) -> None:
        self.curve = curve
        self.speed = float(speed)
        self.reset()

    def reset(self) -> None:
        """Return to the joint P1."""
        self.x = -self.curve.half_width

    @property
    def done(self) -> bool:
        """Whether the joint P2 is reached."""
        return self.x >= self.curve.half_width

    def step(self, dt: float, out: MutableSequence[float]) -> float:
        """The command at the current x, then advance x by vΔt/√(1 + y'²).

        Args:
            dt: cycle period [s].
            out: preallocated [v [m/s], ω [rad/s]]; (v, 0) once past P2.

        Returns:
            the target rating: the fraction of the width 2x0 still to drive.
        """
        out[0] = self.speed
        if self.done:
            out[1] = 0.0
            return 0.0
        out[1] = self.speed * self.curve.curvature(self.x)
        remaining = (self.curve.half_width - self.x) / (2.0 * self.curve.half_width)
        self.x += self.speed * dt / math.sqrt(1.0 + self.curve.slope(self.x) ** 2)
        return remaining


def ramp_rate(time: float, speed: float, radius: float, ramp_time: float,
              start: float = 0.0) -> float:
    """ω(t) of the clothoid-like ramp: v(t − t0)/(RT) up to v/R, then down again.

    Args:
        time: t [s].
        speed: v [m/s].
        radius: R, the radius at the peak [m].
        ramp_time: T, the duration of the rise and of the fall [s].
        start: t0 [s].

    Returns:
        ω [rad/s], zero outside [t0, t0 + 2T].

    >>> ramp_rate(1.0, 2.0, 1.0, 1.0)
    2.0
    """
    elapsed = time - start
    if not 0.0 <= elapsed <= 2.0 * ramp_time:
        return 0.0
    acceleration = speed / (radius * ramp_time)
    return acceleration * (elapsed if elapsed <= ramp_time else 2.0 * ramp_time - elapsed)


def ramp_heading(time: float, speed: float, radius: float, ramp_time: float,
                 start: float = 0.0) -> float:
    """φ(t) = ½a(t − t0)² with a = v/(RT) while rising, continued through the fall [rad].

    Args:
        time: t [s].
        speed: v [m/s].
        radius: R [m].
        ramp_time: T [s].
        start: t0 [s].

    Returns:
        the heading change since t0; v·T/R after t0 + 2T [rad].

    >>> ramp_heading(5.0, 1.0, 2.0, 1.0)
    0.5
    """
    acceleration = speed / (radius * ramp_time)
    elapsed = min(max(time - start, 0.0), 2.0 * ramp_time)
    if elapsed <= ramp_time:
        return 0.5 * acceleration * elapsed * elapsed
    falling = 2.0 * ramp_time - elapsed
    return acceleration * ramp_time * ramp_time - 0.5 * acceleration * falling * falling

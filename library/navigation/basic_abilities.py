"""Basic manoeuvres: change of direction, S-curve, docking, avoiding a wall (book §7.2.8).

- Change of direction by Δφ: the smooth turn of `turn_profile` for its time T.
- S-curve (Figs. 7.43–7.44): an arc of radius r = v/ω₀ (the book prints v·ω₀, a typo) until
  the heading has changed by φ₀, then the same arc to the other side. The lateral offset is
  d = 2r(1 − cos φ₀), the advance 2r·sin φ₀ and the path 2rφ₀; inversely
  φ₀ = arccos(1 − d/(2r)) for d ≤ 4r. Docking (Fig. 7.45) is an S-curve driven forwards or,
  with v < 0, backwards.
- Avoiding a wall (Fig. 7.46): a 90° turn with the constant rate ω₀ brings the vehicle nearer
  to the wall by r = v/ω₀ (v = 1 m/s, ω₀ = 45°/s: 4/π = 1.273240 m; the book prints 1.275 m).
  With the smooth profile over the same T the advance is smaller (`turn_displacement`).

>>> offset, advance, length = s_curve_geometry(1.0, math.radians(30.0))
>>> round(offset, 6), round(advance, 6), round(length, 6)
(0.267949, 1.0, 1.047198)
"""

from __future__ import annotations

import math
from collections.abc import MutableSequence

from ib2c.library.navigation.turn_profile import SmoothTurn


def turning_radius(speed: float, rate: float) -> float:
    """Radius r = |v/ω₀| of an arc driven at speed v with the rate ω₀ (corrected from v·ω₀).

    Args:
        speed: v [m/s].
        rate: ω₀ ≠ 0 [rad/s].

    Returns:
        r [m].

    >>> round(turning_radius(1.0, math.radians(45.0)), 6)  # 4/π
    1.27324
    """
    return abs(speed / rate)


def s_curve_geometry(radius: float, inclination: float) -> tuple[float, float, float]:
    """Lateral offset, advance and path length of an S-curve of two arcs.

    Args:
        radius: r of both arcs [m].
        inclination: φ₀, the heading change of each arc, 0 … π [rad].

    Returns:
        (d = 2r(1 − cos φ₀), 2r sin φ₀, 2rφ₀) [m].

    >>> [round(value, 12) for value in s_curve_geometry(1.0, math.pi / 2)]
    [2.0, 2.0, 3.14159265359]
    """
    return (2.0 * radius * (1.0 - math.cos(inclination)), 2.0 * radius * math.sin(inclination),
            2.0 * radius * inclination)


def s_curve_inclination(radius: float, offset: float) -> float:
    """φ₀ = arccos(1 − d/(2r)) for the lateral offset |d| ≤ 4r.

    Args:
        radius: r of both arcs [m].
        offset: lateral offset d [m].

    Returns:
        φ₀ [rad].

    >>> round(math.degrees(s_curve_inclination(1.0, 0.5)), 6)
    41.409622
    """
    if not 0.0 <= abs(offset) <= 4.0 * radius:
        raise ValueError("an S-curve of radius r shifts by at most 4r")
    return math.acos(1.0 - abs(offset) / (2.0 * radius))


class SCurve:
    """Drives an S-curve of lateral offset d: rate ±ω₀ for φ₀/|ω₀| each (a future skill).

    A positive offset shifts to the left of the direction of travel; a negative speed docks
    backwards, and the offset is then to the left of the backward travel.

    Args:
        speed: v, negative for backward docking [m/s].
        rate: |ω₀| [rad/s].
        offset: d, positive to the left [m].

    >>> curve = SCurve(1.0, 1.0, 0.5)
    >>> out = [0.0, 0.0]
    >>> curve.step(0.01, out); out
    1.0
    [1.0, 1.0]
    """

    def __init__(self, speed: float, rate: float, offset: float) -> None:
        self.speed = float(speed)
        self.rate = abs(float(rate))
        self.radius = turning_radius(speed, rate)
        self.inclination = s_curve_inclination(self.radius, offset)
        self.arc_time = self.inclination / self.rate
        self.sign = 1.0 if offset >= 0.0 else -1.0
        self.reset()

    def reset(self) -> None:
        """Start from the first arc."""
        self.elapsed = 0.0

    @property
    def done(self) -> bool:
        """Whether both arcs have been driven."""
        return self.elapsed >= 2.0 * self.arc_time

    def step(self, dt: float, out: MutableSequence[float]) -> float:
        """The command for the next cycle.

        Args:
            dt: cycle period [s].
            out: preallocated [v [m/s], ω [rad/s]]; (0, 0) once done.

        Returns:
            the target rating: the fraction of the manoeuvre still to drive.
        """
        if self.done:
            out[0] = out[1] = 0.0
            return 0.0
        first = self.elapsed < self.arc_time
        out[0] = self.speed
        out[1] = self.sign * self.rate * (1.0 if first else -1.0)
        remaining = 1.0 - self.elapsed / (2.0 * self.arc_time)
        self.elapsed += dt
        return remaining


def constant_turn_displacement(speed: float, rate: float,
                               angle: float) -> tuple[float, float]:
    """Advance and lateral shift of a turn by Δφ with the constant rate ω₀.

    Args:
        speed: v [m/s].
        rate: ω₀ ≠ 0 [rad/s].
        angle: |Δφ| [rad].

    Returns:
        (r sin Δφ, r(1 − cos Δφ)) with r = v/ω₀ [m].

    >>> [round(d, 6) for d in constant_turn_displacement(1.0, math.pi / 4, math.pi / 2)]
    [1.27324, 1.27324]
    """
    radius = turning_radius(speed, rate)
    return radius * math.sin(angle), radius * (1.0 - math.cos(angle))


def turn_displacement(speed: float, turn: SmoothTurn) -> tuple[float, float]:
    """Advance ∫v cos φ dt and lateral shift ∫v sin φ dt of a smooth turn.

    Args:
        speed: constant v [m/s].
        turn: the turn, φ(t) from its profile.

    Returns:
        (advance, lateral) [m]; lateral is signed like the turn.

    >>> [round(d, 6) for d in turn_displacement(1.0, SmoothTurn(math.pi / 2, 2.0))]
    [1.168818, 1.168818]
    """
    from scipy.integrate import quad

    advance = quad(lambda t: speed * math.cos(turn.heading(t)), 0.0, turn.duration,
                   epsabs=1e-12, epsrel=1e-12)[0]
    lateral = quad(lambda t: speed * math.sin(turn.heading(t)), 0.0, turn.duration,
                   epsabs=1e-12, epsrel=1e-12)[0]
    return advance, lateral


def wall_reaction_distance(speed: float, turn: SmoothTurn, margin: float = 0.0) -> float:
    """The last distance to a wall ahead at which a 90° avoiding turn can start.

    Args:
        speed: v [m/s].
        turn: the avoiding turn (Δφ = ±π/2).
        margin: safety margin added [m].

    Returns:
        the advance during the turn plus the margin [m].

    >>> round(wall_reaction_distance(1.0, SmoothTurn(math.pi / 2, 2.0), 0.2), 6)
    1.368818
    """
    return turn_displacement(speed, turn)[0] + margin

"""Reactive behaviour skills: turn to a bearing, stop before an obstacle, follow a wall, halt.

Every skill here is stateless, reads its params each cycle (so live tuning takes effect at
once), and uses the activity a = ι·r: with r ∈ [0, 1] this gives 0 ≤ a ≤ ι (principle 1),
a = 0 whenever r = 0 (principle 2), and r never sees ι by the base class's signature
(principle 3). The arithmetic is that of the expression language (`ib2c.library.mathfn`), so a
skill's numbers equal its formula strings evaluated by the designer; the C++ counterparts in
`ib2c/skills/behaviours.hpp` do the same operations through `ib2c/math.hpp`.

>>> from ib2c.library import registry
>>> registry.lookup("behaviour.stop_at_distance") is StopAtDistance
True
"""

from __future__ import annotations

import math
from collections.abc import MutableSequence, Sequence

from ib2c.library.mathfn import absolute, clamp, div, maximum, minimum, ramp, wrap_angle
from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import RatedBehaviourSkill

_MODULE = "ib2c.library.behaviours.reactive"
_HEADER = "ib2c/skills/behaviours.hpp"
_PRINCIPLES = frozenset({"P1", "P2", "P3"})


def _line_angle(angle: float) -> float:
    """An undirected line's direction in (−π/2, π/2] [rad]: a wall is the same after π."""
    return wrap_angle(2.0 * angle) / 2.0


@register
class TurnToBearing(RatedBehaviourSkill):
    """Turn toward an object seen at a bearing (the book's "turn to object", §8.3.1).

    omega = omega_max·clamp(β/β_max, −1, 1), r = min(|β|/β_max, 1), a = ι·r, with β the
    bearing wrapped into (−π, π] [rad].

    >>> b = TurnToBearing({"beta_max": 0.5, "omega_max": 2.0})
    >>> out = [0.0]
    >>> b.transfer([0.25], 1.0, 0.02, out); r = b.target_rating([0.25])
    >>> out, r, b.activity([0.25], 0.8, r)
    ([1.0], 0.5, 0.4)
    """

    signature = Signature(
        name="behaviour.turn_to_bearing",
        kind=SkillKind.BEHAVIOUR,
        doc="Turns the vehicle toward an object seen at a bearing; discontent grows with "
            "the bearing's magnitude (book §8.3.1, turn to object).",
        inputs=(Port("bearing", unit="rad", doc="bearing to the object, CCW positive"),),
        outputs=(Port("omega", unit="rad/s", doc="commanded turn rate, CCW positive"),),
        params=(
            Param("beta_max", 0.8, range=(1e-6, math.pi), unit="rad",
                  doc="bearing at which the turn rate and the rating saturate"),
            Param("omega_max", 1.0, range=(0.0, 100.0), unit="rad/s",
                  doc="largest commanded turn rate"),
        ),
        activity="iota * rating",
        rating="min(abs(wrap_angle(bearing)) / beta_max, 1)",
        transfer=("omega_max * clamp(wrap_angle(bearing) / beta_max, -1, 1)",),
        properties=_PRINCIPLES,
        python=f"{_MODULE}:TurnToBearing",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::TurnToBearing",
    )

    def transfer(self, inputs: Sequence[float], iota: float, dt: float,
                 outputs: MutableSequence[float]) -> None:
        """Output omega = omega_max·clamp(wrap(bearing)/beta_max, −1, 1) [rad/s]."""
        bearing = wrap_angle(inputs[0])
        outputs[0] = self.params["omega_max"] * clamp(div(bearing, self.params["beta_max"]),
                                                      -1.0, 1.0)

    def target_rating(self, inputs: Sequence[float]) -> float:
        """Rating r = min(|wrap(bearing)|/beta_max, 1)."""
        return minimum(div(absolute(wrap_angle(inputs[0])), self.params["beta_max"]), 1.0)


@register
class StopAtDistance(RatedBehaviourSkill):
    """Command standstill, with a rating that rises as an obstacle comes near.

    v = 0, r = ramp(d, d_slow, d_stop) (0 at d ≥ d_slow, 1 at d ≤ d_stop), a = ι·r; fused
    by maximum with a cruise behaviour it stops the vehicle in front of the obstacle.

    >>> b = StopAtDistance({"d_stop": 0.3, "d_slow": 1.0})
    >>> [b.target_rating([d]) for d in (2.0, 0.65, 0.1)]
    [0.0, 0.5, 1.0]
    """

    signature = Signature(
        name="behaviour.stop_at_distance",
        kind=SkillKind.BEHAVIOUR,
        doc="Commands standstill; its rating ramps from 0 at d_slow to 1 at d_stop so that "
            "its influence grows as an obstacle comes near.",
        inputs=(Port("distance", unit="m", doc="distance to the nearest obstacle ahead"),),
        outputs=(Port("v", unit="m/s", doc="commanded forward speed (always 0)"),),
        params=(
            Param("d_stop", 0.3, range=(0.0, 100.0), unit="m",
                  doc="distance at and below which the rating is 1"),
            Param("d_slow", 1.0, range=(0.0, 100.0), unit="m",
                  doc="distance at and above which the rating is 0"),
        ),
        activity="iota * rating",
        rating="ramp(distance, d_slow, d_stop)",
        transfer=("0",),
        properties=_PRINCIPLES,
        python=f"{_MODULE}:StopAtDistance",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::StopAtDistance",
    )

    def transfer(self, inputs: Sequence[float], iota: float, dt: float,
                 outputs: MutableSequence[float]) -> None:
        """Output v = 0 [m/s]."""
        outputs[0] = 0.0

    def target_rating(self, inputs: Sequence[float]) -> float:
        """Rating r = ramp(distance, d_slow, d_stop)."""
        return ramp(inputs[0], self.params["d_slow"], self.params["d_stop"])


@register
class KeepWallDistance(RatedBehaviourSkill):
    """Hold a lateral distance to a wall on one side by steering.

    With e = d − d_target and ψ the wall's direction relative to the heading wrapped into
    (−π/2, π/2] (CCW positive), omega = clamp(side·k_distance·e + k_angle·ψ, −omega_max,
    omega_max): too far from a left wall (side = +1) turns left, and the heading is turned
    toward the wall's direction. r = min(max(|e|/distance_tolerance,
    |ψ|/angle_tolerance), 1), a = ι·r.

    >>> b = KeepWallDistance({"d_target": 0.5, "distance_tolerance": 0.2})
    >>> out = [0.0]
    >>> b.transfer([0.6, 0.0], 1.0, 0.02, out)
    >>> round(out[0], 12), round(b.target_rating([0.6, 0.0]), 12)
    (0.2, 0.5)
    """

    signature = Signature(
        name="behaviour.keep_wall_distance",
        kind=SkillKind.BEHAVIOUR,
        doc="Steers to hold a lateral distance to a wall on the left (side = 1) or right "
            "(side = -1) and to align the heading with the wall.",
        inputs=(
            Port("wall_distance", unit="m", range=(0.0, math.inf),
                 doc="perpendicular distance to the wall"),
            Port("wall_angle", unit="rad",
                 doc="direction of the wall line relative to the heading, CCW positive"),
        ),
        outputs=(Port("omega", unit="rad/s", doc="commanded turn rate, CCW positive"),),
        params=(
            Param("d_target", 0.5, range=(0.0, 100.0), unit="m", doc="wanted wall distance"),
            Param("side", 1.0, range=(-1.0, 1.0), unit="1",
                  doc="1 for a wall on the left, -1 for a wall on the right"),
            Param("k_distance", 2.0, range=(0.0, 100.0), unit="rad/(m·s)",
                  doc="turn rate per metre of distance error"),
            Param("k_angle", 1.5, range=(0.0, 100.0), unit="1/s",
                  doc="turn rate per radian of heading error"),
            Param("omega_max", 1.0, range=(0.0, 100.0), unit="rad/s",
                  doc="largest commanded turn rate"),
            Param("distance_tolerance", 0.2, range=(1e-6, 100.0), unit="m",
                  doc="distance error at which the rating saturates"),
            Param("angle_tolerance", 0.5, range=(1e-6, math.pi), unit="rad",
                  doc="heading error at which the rating saturates"),
        ),
        activity="iota * rating",
        rating="min(max(abs(wall_distance - d_target) / distance_tolerance, "
               "abs(wrap_angle(2 * wall_angle) / 2) / angle_tolerance), 1)",
        transfer=("clamp(side * k_distance * (wall_distance - d_target) "
                  "+ k_angle * (wrap_angle(2 * wall_angle) / 2), -omega_max, omega_max)",),
        properties=_PRINCIPLES,
        python=f"{_MODULE}:KeepWallDistance",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::KeepWallDistance",
    )

    def transfer(self, inputs: Sequence[float], iota: float, dt: float,
                 outputs: MutableSequence[float]) -> None:
        """Output omega = clamp(side·k_distance·e + k_angle·ψ, ±omega_max) [rad/s]."""
        p = self.params
        error = inputs[0] - p["d_target"]
        angle = _line_angle(inputs[1])
        command = p["side"] * p["k_distance"] * error + p["k_angle"] * angle
        outputs[0] = clamp(command, -p["omega_max"], p["omega_max"])

    def target_rating(self, inputs: Sequence[float]) -> float:
        """Rating r = min(max(|e|/distance_tolerance, |ψ|/angle_tolerance), 1)."""
        p = self.params
        distance_part = div(absolute(inputs[0] - p["d_target"]), p["distance_tolerance"])
        angle_part = div(absolute(_line_angle(inputs[1])), p["angle_tolerance"])
        return minimum(maximum(distance_part, angle_part), 1.0)


@register
class EmergencyStop(RatedBehaviourSkill):
    """Halt when the safety fence reports an obstacle in any sector (L8, emergency level).

    v = 0, r = ramp(min(d_left, d_front, d_right), stop_distance + margin, stop_distance),
    a = ι·r: fully active from `stop_distance` (r₀₁) down, inactive beyond the margin.

    >>> b = EmergencyStop({"stop_distance": 0.3, "margin": 0.1})
    >>> b.target_rating([2.0, 0.25, 3.0]), b.target_rating([2.0, 1.0, 3.0])
    (1.0, 0.0)
    """

    signature = Signature(
        name="behaviour.emergency_stop",
        kind=SkillKind.BEHAVIOUR,
        doc="Commands standstill when any sector of the safety fence reports an obstacle "
            "nearer than stop_distance (r01 of the obstacle cone, book §4.4.1).",
        inputs=(
            Port("distance_left", unit="m", range=(0.0, math.inf),
                 doc="nearest obstacle in the left sector of the fence"),
            Port("distance_front", unit="m", range=(0.0, math.inf),
                 doc="nearest obstacle in the front sector (the obstacle cone)"),
            Port("distance_right", unit="m", range=(0.0, math.inf),
                 doc="nearest obstacle in the right sector of the fence"),
        ),
        outputs=(Port("v", unit="m/s", doc="commanded forward speed (always 0)"),),
        params=(
            Param("stop_distance", 0.3, range=(0.0, 100.0), unit="m",
                  doc="distance at and below which the rating is 1 (r01)"),
            Param("margin", 0.1, range=(1e-6, 100.0), unit="m",
                  doc="band above stop_distance over which the rating falls to 0"),
        ),
        activity="iota * rating",
        rating="ramp(min(distance_left, distance_front, distance_right), "
               "stop_distance + margin, stop_distance)",
        transfer=("0",),
        properties=_PRINCIPLES,
        python=f"{_MODULE}:EmergencyStop",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::EmergencyStop",
    )

    def transfer(self, inputs: Sequence[float], iota: float, dt: float,
                 outputs: MutableSequence[float]) -> None:
        """Output v = 0 [m/s]."""
        outputs[0] = 0.0

    def target_rating(self, inputs: Sequence[float]) -> float:
        """Rating r = ramp(nearest sector distance, stop_distance + margin, stop_distance)."""
        nearest = minimum(minimum(inputs[0], inputs[1]), inputs[2])
        stop = self.params["stop_distance"]
        return ramp(nearest, stop + self.params["margin"], stop)

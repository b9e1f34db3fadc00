"""The basic abilities of book §7.2.8 (C19.1–C19.4) as manoeuvre behaviour skills.

Each skill drives one manoeuvre of `turn_profile`, `basic_abilities` or `curvature_turn`
with the outputs (v [m/s], omega [rad/s]) of a unicycle:

- `navigation.change_direction`: a turn by Δφ with ω(t) = ω₀(1 − cos(2πt/T)), T² =
  2π|Δφ|/(dω/dt)_max (7.21) and ω₀ = Δφ/T (7.18 with 2π/T, printed 2π/t);
- `navigation.s_curve`: a lateral offset d by the arc ±ω₀ until the heading has changed by
  φ₀ = arccos(1 − |d|/(2r)), then −(±ω₀) for as long, r = |v|/ω₀ (printed v·ω₀); a negative
  speed docks backwards;
- `navigation.curvature_turn`: the trigonometric curve between two legs (7.23–7.24) with
  ω = v·|K(x)| (7.22 with the exponent 3/2) and x advanced by vΔt/√(1 + y'²) (7.31);
- `navigation.avoid_wall`: a 90° turn at the constant rate ω₀ that brings the vehicle r =
  v/ω₀ nearer to the wall ahead (4/π m at 1 m/s and 45°/s; printed 1.275 m).

The start trigger: `change_direction`, `s_curve` and `curvature_turn` start when the
activation ι rises to `start_threshold` (from below, or at the first cycle); `avoid_wall`
starts whenever it is stimulated with ι ≥ start_threshold and the wall will be within its
reach, r + margin, when the turn begins. The command (angle, offset) is latched by `commit`
at the start, so the manoeuvre runs from the next cycle on and to its end, whatever the
command or ι do meanwhile; restarting needs ι to fall below the threshold (except
`avoid_wall`). A turn's ω is the mean rate of the cycle, (φ(t + Δt) − φ(t))/Δt of its
heading schedule φ, so a unicycle turns by exactly Δφ. Between manoeuvres the skills drive
straight on, v = speed, ω = 0.

The target rating is the fraction of the manoeuvre still to drive (remaining turn over
commanded for `change_direction`), 0 between manoeuvres: a network sees r return to 0 when
the manoeuvre is done. The activity is a = ι, as for the family's other driving skills:
a ≤ ι (principle 1), a = ι when r = 0 (principle 2), and r reads the state only, which ι
merely starts, never the current ι (principle 3).

>>> turn = ChangeDirection({"speed": 0.0, "max_acceleration": 2.0 * math.pi})
>>> out = [0.0, 0.0]
>>> turn.commit([1.0], 1.0, 0.25)  # ι rises: the turn by 1 rad starts, T = 1 s
>>> turn.transfer([1.0], 1.0, 0.25, out)
>>> round(out[1], 12), turn.target_rating([1.0])
(0.363380227632, 1.0)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library.mathfn import absolute, clamp, cos, div, minimum, sin, sqrt, tan
from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import BehaviourSkill

_MODULE = "ib2c.library.navigation.skills_abilities"
_HEADER = "ib2c/skills/navigation_abilities.hpp"
_PRINCIPLES = frozenset({"P1", "P2", "P3"})
_ACTIVITY = "iota"
MAX_HALF_ANGLE = 1.4
"""Largest α of a curvature-steady turn [rad]; tan α grows without bound toward π/2."""
SMALLEST_TURN = 1e-9
"""A commanded turn this small or smaller is none [rad]: below it the manoeuvre's duration or
its curve's amplitude would underflow and its rates divide by zero or overflow."""

_OUTPUTS = (
    Port("v", unit="m/s", doc="commanded speed, `speed` throughout"),
    Port("omega", unit="rad/s", doc="commanded turn rate, CCW positive; 0 between manoeuvres"),
)
_THRESHOLD = Param("start_threshold", 0.5, range=(1e-6, 1.0), unit="1",
                   doc="activation ι at which the manoeuvre starts")


def _sign(value: float) -> float:
    return -1.0 if value < 0.0 else 1.0


class _Manoeuvre(BehaviourSkill):
    """A manoeuvre along a progress variable from 0 to `end`; idle while end = 0."""

    rising_edge = True  # whether a restart needs ι to fall below the threshold first

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})

    def reset(self) -> None:
        """Idle, armed for a start."""
        self.progress = 0.0
        self.end = 0.0
        self.sign = 1.0
        self.armed = True

    @property
    def running(self) -> bool:
        """Whether a manoeuvre is under way."""
        return self.progress < self.end

    def _start(self, inputs: Sequence[float], dt: float) -> float:
        """Latch the command; the manoeuvre's end, 0 for none."""
        raise NotImplementedError

    def _rate(self, dt: float) -> float:
        """ω of this cycle of the running manoeuvre [rad/s]."""
        raise NotImplementedError

    def _advanced(self, dt: float) -> float:
        """The progress after this cycle."""
        return self.progress + dt

    def _remaining(self) -> float:
        """The fraction of the running manoeuvre still to drive."""
        return 1.0 - div(self.progress, self.end)

    def transfer(self, inputs: Sequence[float], iota: float, dt: float,
                 outputs: MutableSequence[float]) -> None:
        """Output (v [m/s], omega [rad/s]): the manoeuvre's rate, straight on when idle."""
        outputs[0] = self.params["speed"]
        outputs[1] = self._rate(dt) if self.running else 0.0

    def target_rating(self, inputs: Sequence[float]) -> float:
        """Rating r: the fraction of the manoeuvre still to drive, 0 when idle."""
        return clamp(self._remaining(), 0.0, 1.0) if self.running else 0.0

    def activity(self, inputs: Sequence[float], iota: float, rating: float) -> float:
        """The activity a = ι: the manoeuvre drives whenever it is stimulated."""
        return iota

    def commit(self, inputs: Sequence[float], iota: float, dt: float) -> None:
        """Advance the running manoeuvre, or start one on the trigger."""
        stimulated = iota >= self.params["start_threshold"]
        if self.running:
            self.progress = self._advanced(dt)
            if not self.progress < self.end:
                self.progress = self.end = 0.0
        elif stimulated and (self.armed or not self.rising_edge):
            self.progress = 0.0
            self.end = self._start(inputs, dt)
        self.armed = not stimulated


class _TimedTurn(_Manoeuvre):
    """A manoeuvre in time t [s] with a heading schedule φ(t); ω is its mean over a cycle."""

    def _heading(self, time: float) -> float:
        """φ(t), the heading turned after t of the manoeuvre [rad]."""
        raise NotImplementedError

    def _rate(self, dt: float) -> float:
        after = minimum(self.progress + dt, self.end)
        return div(self._heading(after) - self._heading(self.progress), dt)


@register
class ChangeDirection(_TimedTurn):
    """Turn by the commanded angle with the smooth profile ω₀(1 − cos(2πt/T)) (C19.1)."""

    signature = Signature(
        name="navigation.change_direction",
        kind=SkillKind.BEHAVIOUR,
        doc="Change of direction (book §7.2.8 with §7.2.7, eqs. 7.18–7.21, 2π/T corrected, "
            "C19.1): when ι rises to start_threshold, a turn by the commanded angle with "
            "ω(t) = ω₀(1 − cos(2πt/T)), T = √(2π|Δφ|/max_acceleration), ω₀ = Δφ/T; "
            "discontent is the turn still to go.",
        inputs=(Port("angle", unit="rad", doc="Δφ, the heading change, CCW positive; read when "
                                               "the turn starts"),),
        outputs=_OUTPUTS,
        params=(
            Param("speed", 0.3, range=(0.0, 10.0), unit="m/s", doc="speed while turning"),
            Param("max_acceleration", 1.0, range=(1e-3, 100.0), unit="rad/s^2",
                  doc="(dω/dt)_max, reached at t = T/4 (7.19)"),
            _THRESHOLD,
        ),
        activity=_ACTIVITY,
        rating="1 - φ(t)/Δφ with φ(t) = ω₀(t − T/(2π)·sin(2πt/T)) while turning; 0 when idle",
        properties=_PRINCIPLES,
        python=f"{_MODULE}:ChangeDirection",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::ChangeDirection",
    )

    def reset(self) -> None:
        """Idle, armed, no turn."""
        super().reset()
        self.amplitude = 0.0

    def _start(self, inputs: Sequence[float], dt: float) -> float:
        angle = inputs[0]
        if not (absolute(angle) > SMALLEST_TURN and absolute(angle) < math.inf):
            return 0.0
        duration = sqrt(2.0 * math.pi * absolute(angle) / self.params["max_acceleration"])
        self.amplitude = angle / duration
        return duration

    def _heading(self, time: float) -> float:
        phase = 2.0 * math.pi / self.end
        return self.amplitude * (time - sin(phase * time) / phase)

    def _remaining(self) -> float:
        return 1.0 - div(self._heading(self.progress), self.amplitude * self.end)


@register
class SCurve(_TimedTurn):
    """Shift sideways by the commanded offset with two opposite arcs (C19.2)."""

    signature = Signature(
        name="navigation.s_curve",
        kind=SkillKind.BEHAVIOUR,
        doc="S-curve and docking (book §7.2.8, Figs. 7.43–7.45, r = v/ω₀ corrected, C19.2): "
            "when ι rises to start_threshold, the arc ±rate for φ₀/rate, φ₀ = arccos(1 − "
            "|d|/(2r)), then the opposite arc as long: the heading returns, the path is "
            "shifted by d; a negative speed docks backwards; discontent is the part still "
            "to drive.",
        inputs=(Port("offset", unit="m", doc="d, the lateral shift, to the left of the "
                                              "travel; read when the curve starts, limited "
                                              "to ±4r"),),
        outputs=(Port("v", unit="m/s", doc="commanded speed, `speed` throughout; < 0 "
                                            "backwards"), _OUTPUTS[1]),
        params=(
            Param("speed", 0.3, range=(-10.0, 10.0), unit="m/s",
                  doc="v of both arcs, negative to dock backwards"),
            Param("rate", 0.5, range=(1e-3, 10.0), unit="rad/s", doc="|ω₀| of both arcs"),
            _THRESHOLD,
        ),
        activity=_ACTIVITY,
        rating="1 - t/(2φ₀/rate) while driving the curve; 0 when idle",
        properties=_PRINCIPLES,
        python=f"{_MODULE}:SCurve",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::SCurve",
    )

    def _start(self, inputs: Sequence[float], dt: float) -> float:
        p = self.params
        radius = div(absolute(p["speed"]), p["rate"])
        offset = clamp(inputs[0], -4.0 * radius, 4.0 * radius)
        if not absolute(offset) > 0.0:
            return 0.0
        self.sign = _sign(offset)
        inclination = math.acos(clamp(1.0 - absolute(offset) / (2.0 * radius), -1.0, 1.0))
        return 2.0 * inclination / p["rate"]

    def _heading(self, time: float) -> float:
        half = 0.5 * self.end
        return self.sign * self.params["rate"] * (time if time <= half else self.end - time)


@register
class CurvatureTurn(_Manoeuvre):
    """Turn between two straight legs along the trigonometric curve, ω = v·|K(x)| (C19.4)."""

    signature = Signature(
        name="navigation.curvature_turn",
        kind=SkillKind.BEHAVIOUR,
        doc="Curvature-steady turn (book §7.2.8, eqs. 7.22–7.31 corrected, C19.4): when ι "
            "rises to start_threshold, the curve y = A cos(πx/(2x0)) from leg to leg, x0 = "
            "(π/2)R tan α, A = R tan²α, α = |Δφ|/2 (at most 1.4 rad), driven with ω = "
            "v·|K(x)|, K = y''/(1 + y'²)^{3/2}, x += vΔt/√(1 + y'²); discontent is the "
            "width still to drive.",
        inputs=(Port("angle", unit="rad", doc="2α, the heading change between the legs, CCW "
                                               "positive; read when the turn starts"),),
        outputs=_OUTPUTS,
        params=(
            Param("speed", 0.3, range=(1e-3, 10.0), unit="m/s", doc="v along the curve"),
            Param("radius", 1.0, range=(1e-3, 100.0), unit="m",
                  doc="R, the smallest radius, at the curve's apex"),
            _THRESHOLD,
        ),
        activity=_ACTIVITY,
        rating="(x0 - x)/(2·x0) while on the curve; 0 when idle",
        properties=_PRINCIPLES,
        python=f"{_MODULE}:CurvatureTurn",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::CurvatureTurn",
    )

    def reset(self) -> None:
        """Idle, armed, no curve."""
        super().reset()
        self.amplitude = 0.0
        self.wavenumber = 0.0

    def _start(self, inputs: Sequence[float], dt: float) -> float:
        half_angle = minimum(0.5 * absolute(inputs[0]), MAX_HALF_ANGLE)
        if not half_angle > 0.5 * SMALLEST_TURN:
            return 0.0
        self.sign = _sign(inputs[0])
        radius, tangent = self.params["radius"], tan(half_angle)
        half_width = 0.5 * math.pi * radius * tangent
        self.amplitude = radius * tangent * tangent
        self.wavenumber = 0.5 * math.pi / half_width
        return 2.0 * half_width

    def _slope(self) -> float:
        """y'(x) at the progress p = x + x0 [1]."""
        phase = self.wavenumber * (self.progress - 0.5 * self.end)
        return -self.amplitude * self.wavenumber * sin(phase)

    def _rate(self, dt: float) -> float:
        phase = self.wavenumber * (self.progress - 0.5 * self.end)
        slope = self._slope()
        second = -self.amplitude * self.wavenumber * self.wavenumber * cos(phase)
        curvature = second / (1.0 + slope * slope) ** 1.5
        return self.sign * self.params["speed"] * absolute(curvature)

    def _advanced(self, dt: float) -> float:
        slope = self._slope()
        return self.progress + self.params["speed"] * dt / sqrt(1.0 + slope * slope)


@register
class AvoidWall(_TimedTurn):
    """Turn by 90° at a constant rate before a wall ahead comes nearer than r + margin (C19.3)."""

    rising_edge = False

    signature = Signature(
        name="navigation.avoid_wall",
        kind=SkillKind.BEHAVIOUR,
        doc="Avoiding a wall (book §7.2.8, Fig. 7.46, 4/π corrected, C19.3): stimulated with "
            "ι ≥ start_threshold, when the wall ahead will be within r + margin as the turn "
            "begins, r = speed/rate, a 90° turn to `side` at the constant rate, which brings "
            "the vehicle r nearer to the wall; discontent is the turn still to go.",
        inputs=(Port("distance", unit="m", range=(0.0, math.inf),
                     doc="distance to the wall ahead; inf for none"),),
        outputs=_OUTPUTS,
        params=(
            Param("speed", 0.3, range=(0.0, 10.0), unit="m/s", doc="v, also while turning"),
            Param("rate", 0.5, range=(1e-3, 10.0), unit="rad/s", doc="ω₀ of the turn"),
            Param("margin", 0.2, range=(0.0, 10.0), unit="m",
                  doc="distance from the wall at the end of the turn, less by at most one "
                      "cycle's travel"),
            Param("side", 1.0, range=(-1.0, 1.0), unit="1",
                  doc="turn to the left when ≥ 0, else to the right"),
            _THRESHOLD,
        ),
        activity=_ACTIVITY,
        rating="1 - t/T with T = (π/2)/rate while turning; 0 when idle",
        properties=_PRINCIPLES,
        python=f"{_MODULE}:AvoidWall",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::AvoidWall",
    )

    def reach(self) -> float:
        """The distance ahead the turn needs, r + margin with r = speed/rate [m]."""
        p = self.params
        return p["speed"] / p["rate"] + p["margin"]

    def _start(self, inputs: Sequence[float], dt: float) -> float:
        # the turn begins a cycle after the trigger, v·Δt nearer to the wall
        if not inputs[0] - self.params["speed"] * dt <= self.reach():
            return 0.0
        self.sign = _sign(self.params["side"])
        return 0.5 * math.pi / self.params["rate"]

    def _heading(self, time: float) -> float:
        return self.sign * self.params["rate"] * time

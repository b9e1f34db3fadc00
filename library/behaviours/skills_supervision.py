"""Supervision from behaviour signals (book §8.3.5, "behavior signal usage").

The book lists four uses of the behaviour signals activity a and target rating r for
"detecting several important aspects of the system": deadlock detection (by supervising
obstacle detection behaviours), risk determination (by supervising slope detection
behaviours), effort (by supervising the behaviours that supervise the motors' currents) and
oscillation detection (by supervising behaviour activities over time). Each is a behaviour
skill here: its inputs are other behaviours' a and r (data, never stimulation, so principle 5
holds) and motion measurements, its rating is the discontent with what it supervises, and
its activity a = ι·r is the reaction a network wires to stimulate an escape or to inhibit
what misbehaves. The book gives no formulas; chosen here:

- **deadlock**: the conflict c is the second largest of up to four activities (two
  behaviours highly active at once); the robot is *stuck* while c ≥ activity_threshold,
  |speed| ≤ speed_tolerance and |turn_rate| ≤ turn_rate_tolerance. With τ the time it has been
  stuck before this cycle, r = min(τ/detection_time, 1) while stuck, else 0; once r = 1 the
  reaction is held, r = 1 for hold_time [s] more whatever the inputs, so an escape can carry
  the robot away before the detector looks again;
- **oscillation**: a signal (an activity, or a command divided by its scale) switches side
  about a level with a hysteresis band (`switch_history`); with n the switches within the
  last `window` seconds, this cycle's included, r = min(n/switches, 1) — `switches` is the
  size of the ring and the count that is an oscillation — and the output is the frequency
  n/(2·window) [Hz], two switches a period;
- **risk**: the hazard h = max aᵢ·rᵢ over up to three hazard-detecting behaviours (one that
  is both relevant and discontent, e.g. a slope too steep); the risk ρ follows h through a
  first-order lag, ρ ← ρ + (1 − exp(−dt/time_constant))·(h − ρ), so a bump is no risk and a
  lasting slope is; r = ramp(ρ, tolerated_risk, critical_risk), and the advised speed limit
  is max_speed·(1 − r) [m/s];
- **effort**: the load l = Σ aᵢ·rᵢ over up to four current-supervising behaviours (one per
  motor, r the current's share of its limit) is the drive's load in full motors; a budget
  E ∈ [0, 1] drains with the load beyond sustainable_load and refills below it,
  E ← clamp(E + dt·(l − sustainable_load)/endurance, 0, 1), endurance [s] being how long one
  motor's overload empties it; r = E.

Ratings read the state left by the previous cycle and this cycle's inputs, never dt or ι
(principle 3); `commit` advances the state. a = ι·r: 0 ≤ a ≤ ι (principle 1), a = 0 at r = 0
(principle 2).

>>> detector = DeadlockDetection({"detection_time": 0.04, "hold_time": 0.0})
>>> stuck = [0.9, 0.8, 0.0, 0.0, 0.0, 0.0]
>>> ratings = []
>>> for _ in range(4):
...     ratings.append(detector.target_rating(stuck)); detector.commit(stuck, 1.0, 0.02)
>>> ratings
[0.0, 0.5, 1.0, 0.0]
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library.behaviours.switch_history import UNKNOWN, SwitchHistory, side_of
from ib2c.library.mathfn import absolute, clamp, div, maximum, minimum, ramp
from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, Size, SkillKind
from ib2c.library.skill import RatedBehaviourSkill

_MODULE = "ib2c.library.behaviours.skills_supervision"
_HEADER = "ib2c/skills/supervision.hpp"
_PRINCIPLES = frozenset({"P1", "P2", "P3"})
_ORDINALS = ("first", "second", "third", "fourth")


def _activity_port(ordinal: str, supervised: str, optional: bool) -> Port:
    return Port(f"{ordinal}_activity", range=(0.0, 1.0), default=0.0 if optional else None,
                doc=f"activity of the {ordinal} supervised {supervised}")


def _rating_port(ordinal: str, supervised: str, optional: bool) -> Port:
    return Port(f"{ordinal}_rating", range=(0.0, 1.0), default=0.0 if optional else None,
                doc=f"target rating of the {ordinal} supervised {supervised}")


def _signal_pairs(count: int, supervised: str) -> tuple[Port, ...]:
    """(activity, rating) ports of `count` supervised behaviours, all but the first optional."""
    ports: list[Port] = []
    for index, ordinal in enumerate(_ORDINALS[:count]):
        ports += [_activity_port(ordinal, supervised, index > 0),
                  _rating_port(ordinal, supervised, index > 0)]
    return tuple(ports)


def second_largest(a: float, b: float, c: float, d: float) -> float:
    """The second largest of four values (the larger of the two pairs' runner-up candidates).

    >>> second_largest(0.9, 0.1, 0.8, 0.0), second_largest(0.2, 0.7, 0.0, 0.0)
    (0.8, 0.2)
    """
    return maximum(minimum(maximum(a, b), maximum(c, d)),
                   maximum(minimum(a, b), minimum(c, d)))


@register
class DeadlockDetection(RatedBehaviourSkill):
    """Detect two behaviours highly active while the robot stands still (see the module doc).

    >>> detector = DeadlockDetection({})
    >>> detector.stuck_time, detector.is_stuck([0.9, 0.6, 0.0, 0.0, 0.01, 0.0])
    (0.0, True)
    """

    signature = Signature(
        name="behaviour.deadlock_detection",
        kind=SkillKind.BEHAVIOUR,
        doc="Deadlock detection from behaviour signals (book §8.3.5): discontent grows with "
            "the time two of the supervised behaviours (e.g. obstacle avoidance to either "
            "side) have been highly active at once while the robot neither drives nor turns, "
            "and stays full for hold_time once it has reached 1.",
        inputs=(
            *(_activity_port(ordinal, "behaviour", index > 1)
              for index, ordinal in enumerate(_ORDINALS)),
            Port("speed", unit="m/s", doc="forward speed, measured or commanded"),
            Port("turn_rate", unit="rad/s", doc="turn rate, measured or commanded"),
        ),
        outputs=(Port("hold_remaining", unit="s", range=(0.0, math.inf),
                      doc="how long the full rating is still held after this cycle"),),
        params=(
            Param("activity_threshold", 0.5, range=(0.0, 1.0), unit="1",
                  doc="second largest activity at and above which the behaviours conflict"),
            Param("speed_tolerance", 0.02, range=(0.0, 10.0), unit="m/s",
                  doc="forward speed at and below which the robot does not drive"),
            Param("turn_rate_tolerance", 0.05, range=(0.0, 10.0), unit="rad/s",
                  doc="turn rate at and below which the robot does not turn"),
            Param("detection_time", 1.0, range=(1e-3, 1e3), unit="s",
                  doc="how long the robot must be stuck for the rating to reach 1"),
            Param("hold_time", 2.0, range=(0.0, 1e3), unit="s",
                  doc="how long the full rating is held after it has reached 1"),
        ),
        activity="iota * rating",
        rating="1 while held; min(stuck_time / detection_time, 1) while stuck; else 0",
        properties=_PRINCIPLES,
        python=f"{_MODULE}:DeadlockDetection",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::DeadlockDetection",
    )

    def reset(self) -> None:
        """Not stuck, nothing held."""
        self.stuck_time = 0.0
        self.hold_remaining = 0.0

    def is_stuck(self, inputs: Sequence[float]) -> bool:
        """Whether two behaviours conflict while the robot neither drives nor turns."""
        p = self.params
        conflict = second_largest(inputs[0], inputs[1], inputs[2], inputs[3])
        return (conflict >= p["activity_threshold"]
                and absolute(inputs[4]) <= p["speed_tolerance"]
                and absolute(inputs[5]) <= p["turn_rate_tolerance"])

    def transfer(self, inputs: Sequence[float], iota: float, dt: float,
                 outputs: MutableSequence[float]) -> None:
        """Output hold_remaining [s] as the previous cycle left it."""
        outputs[0] = self.hold_remaining

    def target_rating(self, inputs: Sequence[float]) -> float:
        """Rating 1 while held, min(τ/detection_time, 1) while stuck, else 0."""
        if self.hold_remaining > 0.0:
            return 1.0
        if self.is_stuck(inputs):
            return minimum(div(self.stuck_time, self.params["detection_time"]), 1.0)
        return 0.0

    def commit(self, inputs: Sequence[float], iota: float, dt: float) -> None:
        """Count the hold down, or the stuck time up (firing at detection_time), or reset it."""
        p = self.params
        if self.hold_remaining > 0.0:
            self.hold_remaining = maximum(self.hold_remaining - dt, 0.0)
            self.stuck_time = 0.0
        elif not self.is_stuck(inputs):
            self.stuck_time = 0.0
        elif self.stuck_time >= p["detection_time"]:
            self.hold_remaining = p["hold_time"]
            self.stuck_time = 0.0
        else:
            self.stuck_time += dt


SWITCHES = Size("switches", doc="switches within the window that are an oscillation, and the "
                "capacity of the ring of switch times", range=(1, 256))
"""The ring's capacity, a template argument of the C++ class."""


@register
class OscillationDetection(RatedBehaviourSkill):
    """Detect a signal switching side repeatedly within a window (see the module doc).

    >>> detector = OscillationDetection({"switches": 2, "window": 1.0, "band": 0.1})
    >>> for value in (0.5, -0.5, 0.5):
    ...     rating = detector.target_rating([value]); detector.commit([value], 1.0, 0.1)
    >>> rating, len(detector.history)
    (1.0, 2)
    """

    signature = Signature(
        name="behaviour.oscillation_detection",
        kind=SkillKind.BEHAVIOUR,
        doc="Oscillation detection from behaviour signals over time (book §8.3.5): counts "
            "the switches of a signal (an activity, or a command divided by its scale) "
            "between above level + band and below level - band; discontent grows with the "
            "switches of the last window seconds and is full at `switches` of them.",
        inputs=(Port("signal", doc="the supervised signal: an activity, or a command divided "
                                   "by its scale"),),
        outputs=(Port("frequency", unit="Hz", range=(0.0, math.inf),
                      doc="switches within the window per two window lengths"),),
        params=(
            Param("level", 0.0, range=(-1e3, 1e3), unit="1",
                  doc="the level the signal switches about (0: its sign)"),
            Param("band", 0.05, range=(0.0, 1e3), unit="1",
                  doc="half-width of the hysteresis band around the level"),
            Param("window", 2.0, range=(1e-3, 1e3), unit="s",
                  doc="how far back switches are counted"),
        ),
        sizes=(SWITCHES,),
        activity="iota * rating",
        rating="min(n / switches, 1) for the n switches of the last window seconds, this "
               "cycle's included",
        properties=_PRINCIPLES,
        python=f"{_MODULE}:OscillationDetection",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::OscillationDetection",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        self.history = SwitchHistory(int(params["switches"]))
        super().__init__(params)

    def reset(self) -> None:
        """No switch yet, the side unknown, the clock at 0."""
        self.history.clear()
        self.side = UNKNOWN
        self.clock = 0.0  # [s] since the reset, at the start of this cycle

    def _switches(self, inputs: Sequence[float]) -> tuple[float, int]:
        """(this cycle's side, the switches within the window this cycle included)."""
        p = self.params
        side = side_of(inputs[0], p["level"], p["band"], self.side)
        now = 1 if side != self.side and self.side != UNKNOWN else 0
        return side, now + self.history.count_since(self.clock - p["window"])

    def transfer(self, inputs: Sequence[float], iota: float, dt: float,
                 outputs: MutableSequence[float]) -> None:
        """Output frequency = n/(2·window) [Hz]."""
        outputs[0] = self._switches(inputs)[1] / (2.0 * self.params["window"])

    def target_rating(self, inputs: Sequence[float]) -> float:
        """Rating r = min(n/switches, 1)."""
        count = self._switches(inputs)[1]
        return minimum(count / len(self.history.times), 1.0)

    def commit(self, inputs: Sequence[float], iota: float, dt: float) -> None:
        """Keep this cycle's switch, if any, and its side; advance the clock."""
        side = side_of(inputs[0], self.params["level"], self.params["band"], self.side)
        if side != self.side and self.side != UNKNOWN:
            self.history.record(self.clock)
        self.side = side
        self.clock += dt


@register
class RiskSupervision(RatedBehaviourSkill):
    """Determine the risk from hazard-detecting behaviours' signals (see the module doc).

    >>> risk = RiskSupervision({"time_constant": 1.0})
    >>> risk.commit([1.0, 1.0, 0.0, 0.0, 0.0, 0.0], 1.0, 1.0)
    >>> round(risk.risk, 12), round(1 - math.exp(-1), 12)
    (0.632120558829, 0.632120558829)
    """

    signature = Signature(
        name="behaviour.risk_supervision",
        kind=SkillKind.BEHAVIOUR,
        doc="Risk determination from behaviour signals (book §8.3.5, e.g. supervising slope "
            "detection behaviours): the hazard max(a·r) of the supervised behaviours through "
            "a first-order lag is the risk; discontent ramps from tolerated_risk to "
            "critical_risk and lowers the advised speed limit.",
        inputs=_signal_pairs(3, "hazard detection"),
        outputs=(
            Port("risk", range=(0.0, 1.0), doc="the lagged hazard, as the previous cycle left it"),
            Port("speed_limit", unit="m/s", range=(0.0, math.inf),
                 doc="advised speed limit, max_speed·(1 - rating)"),
        ),
        params=(
            Param("time_constant", 1.0, range=(1e-3, 1e3), unit="s",
                  doc="time constant of the lag from hazard to risk"),
            Param("tolerated_risk", 0.2, range=(0.0, 1.0), unit="1",
                  doc="risk at and below which the rating is 0"),
            Param("critical_risk", 0.6, range=(0.0, 1.0), unit="1",
                  doc="risk at and above which the rating is 1"),
            Param("max_speed", 0.5, range=(0.0, 100.0), unit="m/s",
                  doc="speed limit without risk"),
        ),
        activity="iota * rating",
        rating="ramp(risk, tolerated_risk, critical_risk)",
        properties=_PRINCIPLES,
        python=f"{_MODULE}:RiskSupervision",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::RiskSupervision",
    )

    def reset(self) -> None:
        """No risk."""
        self.risk = 0.0

    def transfer(self, inputs: Sequence[float], iota: float, dt: float,
                 outputs: MutableSequence[float]) -> None:
        """Output (risk, speed_limit = max_speed·(1 − r) [m/s])."""
        outputs[0] = self.risk
        outputs[1] = self.params["max_speed"] * (1.0 - self.target_rating(inputs))

    def target_rating(self, inputs: Sequence[float]) -> float:
        """Rating r = ramp(ρ, tolerated_risk, critical_risk)."""
        return ramp(self.risk, self.params["tolerated_risk"], self.params["critical_risk"])

    def commit(self, inputs: Sequence[float], iota: float, dt: float) -> None:
        """Lag the risk toward this cycle's hazard; a NaN hazard leaves it."""
        hazard = maximum(maximum(inputs[0] * inputs[1], inputs[2] * inputs[3]),
                         inputs[4] * inputs[5])
        if hazard == hazard:
            gain = 1.0 - math.exp(-dt / self.params["time_constant"])
            self.risk += gain * (hazard - self.risk)


@register
class EffortSupervision(RatedBehaviourSkill):
    """Keep the budget of the drive's effort from current supervision (see the module doc).

    >>> effort = EffortSupervision({"sustainable_load": 1.0, "endurance": 10.0})
    >>> full = [1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0]
    >>> effort.commit(full, 1.0, 2.0); effort.effort
    0.2
    """

    signature = Signature(
        name="behaviour.effort_supervision",
        kind=SkillKind.BEHAVIOUR,
        doc="Effort from behaviour signals (book §8.3.5, supervising the behaviours that "
            "supervise the motors' currents): the load sum(a·r) beyond sustainable_load "
            "drains a budget in endurance seconds per motor of overload, and below it "
            "refills the budget; discontent is the budget used.",
        inputs=_signal_pairs(4, "current supervision"),
        outputs=(
            Port("effort", range=(0.0, 1.0),
                 doc="the budget used, as the previous cycle left it"),
            Port("load", range=(0.0, 4.0), doc="this cycle's load sum(a·r), in full motors"),
        ),
        params=(
            Param("sustainable_load", 1.0, range=(0.0, 4.0), unit="1",
                  doc="load the drive can carry for ever, in full motors"),
            Param("endurance", 10.0, range=(1e-3, 1e4), unit="s",
                  doc="time in which one motor's overload uses the whole budget"),
        ),
        activity="iota * rating",
        rating="effort",
        properties=_PRINCIPLES,
        python=f"{_MODULE}:EffortSupervision",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::EffortSupervision",
    )

    def reset(self) -> None:
        """Nothing of the budget used."""
        self.effort = 0.0

    @staticmethod
    def load(inputs: Sequence[float]) -> float:
        """The load Σ aᵢ·rᵢ, summed first to fourth."""
        return (inputs[0] * inputs[1] + inputs[2] * inputs[3] + inputs[4] * inputs[5]
                + inputs[6] * inputs[7])

    def transfer(self, inputs: Sequence[float], iota: float, dt: float,
                 outputs: MutableSequence[float]) -> None:
        """Output (effort, load)."""
        outputs[0] = self.effort
        outputs[1] = self.load(inputs)

    def target_rating(self, inputs: Sequence[float]) -> float:
        """Rating r = E."""
        return self.effort

    def commit(self, inputs: Sequence[float], iota: float, dt: float) -> None:
        """E ← clamp(E + dt·(l − sustainable_load)/endurance, 0, 1); a NaN load leaves it."""
        load = self.load(inputs)
        if load == load:
            p = self.params
            change = dt * (load - p["sustainable_load"]) / p["endurance"]
            self.effort = clamp(self.effort + change, 0.0, 1.0)

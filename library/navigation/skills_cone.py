"""Obstacle avoidance with the safety cone as a behaviour skill (book §7.2.6, §4.4.1, C15).

The law of `ib2c.library.navigation.obstacle_avoidance.ConeAvoidance` correcting a planned
(v, ω), on the end points of a laser scan seen from the body origin (distance ρ, bearing ψ,
as `sensing.safety_fence` grades them; beams without an echo or a measurement give none):

- an end point in the emergency cone, |ψ| ≤ arctan(b/(2r₀₁)), nearer than r₀₁ stops the
  vehicle: v = ω = 0, rating 1, the correction kept;
- else the points in the vehicle's corridor, |ρ sin ψ| < b/2 and 0 < ρ cos ψ < r₀₂, are in
  the way; with the nearest distance f = min ρ cos ψ along the corridor, the urgency is
  u = ramp(f, r₀₂, r₀₁) and the correction Δω = s·turn_gain·(1 − f/r₀₂), s = −1 when the
  corridor's echoes lie left of the centre on the whole (Σρ sin ψ > 0), else +1: v =
  v_planned·(1 − u), ω = ω_planned + Δω, rating u;
- with the corridor free, the last correction fades, Δω·exp(−dt/hold_time), and is added to
  the planned rate; rating 0.

The activity is a = ι·r: the avoidance acts as far as an obstacle is in the way, so 0 ≤ a ≤ ι
(principle 1), a = 0 at r = 0 (principle 2); the rating reads the inputs only (the correction
changes the outputs, never the rating), so it never sees ι (principle 3). `commit` keeps the
correction for the next cycle.

>>> import numpy as np
>>> avoid = SafetyCone({"beams": 3, "first_angle": -0.2, "angle_increment": 0.2,
...                     "width": 0.6, "emergency_distance": 0.4, "evade_distance": 1.2})
>>> inputs = [np.array([np.inf, 0.8, np.inf]), 0.5, 0.0]
>>> out = [0.0, 0.0]
>>> avoid.transfer(inputs, 1.0, 0.1, out)
>>> [round(v, 12) for v in out], round(avoid.target_rating(inputs), 12)
([0.25, 0.333333333333], 0.5)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library.localization.safety_fence import cone_half_angle
from ib2c.library.mathfn import absolute, ramp
from ib2c.library.registry import register
from ib2c.library.sensing.skills_scan import (
    BEAMS,
    RANGES_DOC,
    SCAN_PARAMS,
    BeamDirections,
    body_polar,
)
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import BehaviourSkill

_MODULE = "ib2c.library.navigation.skills_cone"
_HEADER = "ib2c/skills/navigation_behaviours.hpp"
_PRINCIPLES = frozenset({"P1", "P2", "P3"})


@register
class SafetyCone(BehaviourSkill):
    """Brake or steer around what lies in the safety cone (see the module doc)."""

    signature = Signature(
        name="navigation.safety_cone",
        kind=SkillKind.BEHAVIOUR,
        doc="Obstacle avoidance with the safety cone (book §7.2.6, §4.4.1, C15): stops for an "
            "end point in the emergency cone nearer than emergency_distance, slows down and "
            "adds a turn away from echoes in the vehicle's corridor nearer than "
            "evade_distance, and lets the turn fade once the corridor is free; discontent "
            "is the urgency, 1 at an emergency stop.",
        inputs=(
            Port("ranges", unit="m", range=(0.0, math.inf), shape=("beams",), doc=RANGES_DOC),
            Port("v_planned", unit="m/s", doc="forward speed the planner wants"),
            Port("omega_planned", unit="rad/s", doc="turn rate the planner wants, CCW positive"),
        ),
        outputs=(
            Port("v", unit="m/s", doc="corrected forward speed"),
            Port("omega", unit="rad/s", doc="corrected turn rate, CCW positive"),
        ),
        params=SCAN_PARAMS + (
            Param("width", 0.6, range=(1e-3, 10.0), unit="m", doc="vehicle width b"),
            Param("emergency_distance", 0.4, range=(1e-3, 100.0), unit="m",
                  doc="r₀₁: stop for an end point in its cone nearer than this"),
            Param("evade_distance", 1.2, range=(1e-3, 100.0), unit="m",
                  doc="r₀₂: evade echoes in the corridor nearer than this"),
            Param("turn_gain", 1.0, range=(0.0, 100.0), unit="rad/s",
                  doc="the largest correction of the turn rate"),
            Param("hold_time", 1.0, range=(1e-3, 100.0), unit="s",
                  doc="time constant of the fading correction once the corridor is free"),
        ),
        sizes=(BEAMS,),
        activity="iota * rating",
        rating="ramp(f, evade_distance, emergency_distance) for the nearest distance f along "
               "the corridor (0 when it is free); 1 at an emergency stop",
        properties=_PRINCIPLES,
        python=f"{_MODULE}:SafetyCone",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::SafetyCone",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})
        self._beams = BeamDirections(int(self.params["beams"]))

    def reset(self) -> None:
        """Forget the last correction."""
        self.correction = 0.0

    def _grade(self, inputs: Sequence) -> tuple[bool, float, float]:
        """(emergency, nearest distance along the corridor [m] (inf: free), Σρ sin ψ [m])."""
        p = self.params
        beams = self._beams
        beams.update(p["mount_yaw"] + p["first_angle"], p["angle_increment"])
        near, far, half_width = p["emergency_distance"], p["evade_distance"], 0.5 * p["width"]
        emergency_half = cone_half_angle(p["width"], near)
        ranges, front, lateral = inputs[0], math.inf, 0.0
        for index in range(beams.count):
            distance = float(ranges[index])
            if not (distance >= 0.0 and distance < math.inf):
                continue
            radius, bearing = body_polar(distance, beams.cos[index], beams.sin[index],
                                         p["mount_x"], p["mount_y"])
            if absolute(bearing) <= emergency_half and radius < near:
                return True, 0.0, 0.0
            along, across = radius * math.cos(bearing), radius * math.sin(bearing)
            if absolute(across) < half_width and 0.0 < along < far:
                front = min(front, along)
                lateral += across
        return False, front, lateral

    def _correction(self, inputs: Sequence, dt: float) -> tuple[bool, float, float]:
        """(emergency, urgency, this cycle's correction of the turn rate [rad/s])."""
        p = self.params
        emergency, front, lateral = self._grade(inputs)
        if emergency:
            return True, 1.0, self.correction
        if front == math.inf:
            return False, 0.0, self.correction * math.exp(-dt / p["hold_time"])
        # the bulk of the echoes in the corridor, not the nearest one, decides the side
        side = -1.0 if lateral > 0.0 else 1.0
        far = p["evade_distance"]
        urgency = ramp(front, far, p["emergency_distance"])
        return False, urgency, side * p["turn_gain"] * (1.0 - front / far)

    def transfer(self, inputs: Sequence, iota: float, dt: float,
                 outputs: MutableSequence[float]) -> None:
        """Output the corrected (v [m/s], omega [rad/s]); standstill at an emergency."""
        emergency, urgency, correction = self._correction(inputs, dt)
        if emergency:
            outputs[0] = outputs[1] = 0.0
            return
        outputs[0] = inputs[1] * (1.0 - urgency)
        outputs[1] = inputs[2] + correction

    def target_rating(self, inputs: Sequence) -> float:
        """Rating r = the urgency: 0 free, ramping to 1 at r₀₁, 1 at an emergency stop."""
        return self._correction(inputs, 0.0)[1]

    def activity(self, inputs: Sequence, iota: float, rating: float) -> float:
        """The activity a = ι·r, in [0, ι]."""
        return iota * rating

    def commit(self, inputs: Sequence, iota: float, dt: float) -> None:
        """Keep this cycle's correction (faded while the corridor is free)."""
        self.correction = self._correction(inputs, dt)[2]

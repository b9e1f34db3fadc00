"""Potential-field steering on a range scan as a behaviour skill (book §7.2.7, Fig. 7.40, C17).

The field of `ib2c.library.navigation.potential_field` with one obstacle per beam of a laser
scan (the beam geometry of `ib2c.library.sensing.skills_scan`):

- beam i's end point, seen from the body origin, lies at distance dᵢ and bearing φᵢ
  (`body_polar`); a beam with no echo, no measurement (NaN, negative) or dᵢ ≥ influence
  exerts no force, nor does one behind the vehicle (cos φᵢ ≤ 0); an end point nearer than
  1 mm counts as 1 mm away;
- the others push with Fᵢ = −obstacle_gain·(cos φᵢ/dᵢ)·(cos φᵢ, sin φᵢ), the goal pulls with
  F_Z = goal_gain·(cos β, sin β) for the goal bearing β, and the vehicle drives along
  F_g = F_Z + ΣFᵢ (body frame);
- for the direction θ = atan2(F_g): v = speed·max(0, cos θ), omega = turn_gain·θ; when
  |F_g| < stall_force the field has no direction (a local minimum): v = omega = 0.

The target rating is the library's stall measure r = max(0, 1 − |F_g|/goal_gain), 1 at a
local minimum, so that a network can hand over to wall following or the wandering standpoint
algorithm; the activity is a = ι, the field being the behaviour that drives toward the goal
whenever it is stimulated. In the goal state (r = 0) a = ι depends on ι alone (principle 2),
a ≤ ι (principle 1), and r never sees ι (principle 3). Without a goal — a goal bearing that
is not finite, as a planner without a plan hands over — there is no field to follow:
v = omega = 0, r = 1 and a = 0, so a fusion downstream weighs 0, not NaN, by the activity 0.
Stateless; the per-beam distances and bearings live in preallocated arrays.

>>> import numpy as np
>>> field = PotentialField({"beams": 3, "first_angle": -0.5, "angle_increment": 0.5,
...                         "obstacle_gain": 0.5, "goal_gain": 1.0, "influence": 2.0})
>>> scan = np.array([np.inf, 1.0, np.inf])
>>> out = [0.0, 0.0]
>>> field.transfer([scan, 0.0], 1.0, 0.02, out)
>>> out, field.target_rating([scan, 0.0])
([0.3, 0.0], 0.5)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

import numpy as np

from ib2c.library.mathfn import div, maximum
from ib2c.library.navigation.potential_field import PotentialFieldSteering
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

_MODULE = "ib2c.library.navigation.skills_field"
_HEADER = "ib2c/skills/navigation_behaviours.hpp"
_PRINCIPLES = frozenset({"P1", "P2", "P3"})
NEAREST = 1e-3
"""Smallest distance an end point counts with [m]: nearer ones push as hard as this."""


@register
class PotentialField(BehaviourSkill):
    """Drive along the sum of goal attraction and obstacle repulsion (see the module doc)."""

    signature = Signature(
        name="navigation.potential_field",
        kind=SkillKind.BEHAVIOUR,
        doc="Potential-field steering (book §7.2.7, Fig. 7.40, C17): the goal pulls with "
            "goal_gain, every beam's end point ahead nearer than influence pushes with "
            "obstacle_gain·cos φ/d, and the vehicle turns toward the sum; discontent is how "
            "stalled the field is, 1 at a local minimum.",
        inputs=(
            Port("ranges", unit="m", range=(0.0, math.inf), shape=("beams",), doc=RANGES_DOC),
            Port("goal_bearing", unit="rad",
                 doc="direction of the goal in the body frame, CCW positive"),
        ),
        outputs=(
            Port("v", unit="m/s", range=(0.0, math.inf),
                 doc="commanded forward speed, speed·max(0, cos θ)"),
            Port("omega", unit="rad/s", doc="commanded turn rate toward the field, CCW positive"),
        ),
        params=SCAN_PARAMS + (
            Param("goal_gain", 1.0, range=(1e-6, 100.0), unit="1/m",
                  doc="k_Z, the magnitude of the goal's pull"),
            Param("obstacle_gain", 0.05, range=(0.0, 100.0), unit="1",
                  doc="scale of every beam's push cos φ/d"),
            Param("influence", 1.5, range=(0.0, 100.0), unit="m",
                  doc="end points at or beyond this distance push no more"),
            Param("speed", 0.3, range=(0.0, 10.0), unit="m/s",
                  doc="forward speed when the field points straight ahead"),
            Param("turn_gain", 1.0, range=(0.0, 100.0), unit="1/s",
                  doc="turn rate per radian between the field and the heading"),
            Param("stall_force", 1e-3, range=(0.0, 100.0), unit="1/m",
                  doc="field strength below which the field has no direction"),
        ),
        sizes=(BEAMS,),
        activity="iota, 0 without a goal (goal_bearing not finite)",
        rating="max(0, 1 - |F_g| / goal_gain) for the field F_g; 1 when |F_g| < stall_force "
               "and without a goal",
        properties=_PRINCIPLES,
        python=f"{_MODULE}:PotentialField",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::PotentialField",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})
        count = int(self.params["beams"])
        self._beams = BeamDirections(count)
        self._distance = np.zeros(count)
        self._bearing = np.zeros(count)
        self._steering = PotentialFieldSteering(1.0, 0.0, 0.0)
        self._scratch = [0.0, 0.0]

    def _field(self, inputs: Sequence, out: MutableSequence[float]) -> float:
        """Fill (v, omega) and return the rating through the library's steering."""
        p = self.params
        beams = self._beams
        beams.update(p["mount_yaw"] + p["first_angle"], p["angle_increment"])
        ranges, influence, gain = inputs[0], p["influence"], p["obstacle_gain"]
        for index in range(beams.count):
            distance = float(ranges[index])
            radius, bearing = (body_polar(distance, beams.cos[index], beams.sin[index],
                                          p["mount_x"], p["mount_y"])
                               if distance >= 0.0 else (math.inf, 0.0))
            # the library's push is cos φ/d: the gain scales it through the distance, and
            # d = inf (also for a zero gain) leaves the beam out; an end point on the body
            # origin would push infinitely hard, so it counts as NEAREST away
            radius = maximum(radius, NEAREST)
            self._distance[index] = div(radius, gain) if radius < influence else math.inf
            self._bearing[index] = bearing
        steering = self._steering
        steering.goal_gain = p["goal_gain"]
        steering.speed = p["speed"]
        steering.turn_gain = p["turn_gain"]
        steering.stall_force = p["stall_force"]
        return steering.step(self._distance, self._bearing, inputs[1], out)

    def transfer(self, inputs: Sequence, iota: float, dt: float,
                 outputs: MutableSequence[float]) -> None:
        """Output (v [m/s], omega [rad/s]) along the field; standstill at a local minimum."""
        if not math.isfinite(inputs[1]):
            outputs[0] = outputs[1] = 0.0
            return
        self._field(inputs, outputs)

    def target_rating(self, inputs: Sequence) -> float:
        """Rating r = max(0, 1 − |F_g|/goal_gain), 1 at a local minimum and without a goal."""
        if not math.isfinite(inputs[1]):
            return 1.0
        return self._field(inputs, self._scratch)

    def activity(self, inputs: Sequence, iota: float, rating: float) -> float:
        """The activity a = ι: the field drives whenever it is stimulated and has a goal."""
        return iota if math.isfinite(inputs[1]) else 0.0

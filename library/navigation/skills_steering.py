"""Polar-histogram steering through the free valley of a range scan as a behaviour skill (C18).

The histogram of `ib2c.library.navigation.polar_histogram` (book §7.2.7, Fig. 7.41) with one
sector per beam of a laser scan (the beam geometry of `ib2c.library.sensing.skills_scan`):

- beam i points along φᵢ = mount_yaw + first_angle + i·angle_increment; its clearance is the
  end point's distance from the body origin minus the body's extent along the beam (as
  `sensing.scan_clearances`). Its obstacle density max(0, 1 − clearance/horizon) is 0 — the
  beam is free — when the clearance is at least `horizon` or the beam has no echo (+inf); a
  beam without a measurement (NaN, negative) is not free;
- a valley is a run of consecutive free beams (runs do not wrap around the scan's ends); the
  vehicle needs the opening `gap`, so only beams at least gap/2 from both ends of their run,
  (i − first)·|angle_increment| ≥ gap/2 and (last − i)·|angle_increment| ≥ gap/2, are
  candidates. The candidate whose direction is nearest the goal bearing wins (ties to the
  lower index); the control angle φ* is the goal bearing itself when it lies within half a
  beam step of the winner, else the winner's direction, both wrapped into (−π, π];
- v = speed·max(cos φ*, 0), omega = omega_max·clamp(φ*/beta_max, −1, 1); without a candidate
  v = omega = 0.

The target rating is the deviation the valley forces, r = |wrap(φ* − goal)|/π (0 when φ* is
the goal bearing), and 1 when no valley is wide enough; a = ι·r, so the skill acts only when
the goal direction is blocked: 0 ≤ a ≤ ι (principle 1), a = 0 at r = 0 (principle 2), and r
never sees ι (principle 3). The skill is stateless; beam directions and body extents are
cached and recomputed only when the geometry params change, and the per-beam flags live in a
preallocated list.

>>> import numpy as np
>>> steer = PolarHistogramSteering({"beams": 5, "first_angle": -1.0, "angle_increment": 0.5,
...                                 "horizon": 1.0, "gap": 0.9})
>>> ranges = np.array([3.0, 3.0, 3.0, 0.5, 3.0])
>>> out = [0.0, 0.0]
>>> steer.transfer([ranges, 0.0], 1.0, 0.02, out)
>>> [round(v, 12) for v in out], round(steer.target_rating([ranges, 0.0]), 12)
([0.263274768567, -0.625], 0.159154943092)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library.mathfn import absolute, clamp, div, maximum, wrap_angle
from ib2c.library.registry import register
from ib2c.library.sensing.skills_scan import (
    BEAMS,
    BODY_PARAMS,
    RANGES_DOC,
    SCAN_PARAMS,
    BeamDirections,
    beam_clearance,
    body_extent,
)
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import BehaviourSkill

_MODULE = "ib2c.library.navigation.skills_steering"
_HEADER = "ib2c/skills/navigation_behaviours.hpp"
_PRINCIPLES = frozenset({"P1", "P2", "P3"})


@register
class PolarHistogramSteering(BehaviourSkill):
    """Steer toward the goal bearing through the nearest wide enough free valley of a scan."""

    signature = Signature(
        name="navigation.polar_histogram",
        kind=SkillKind.BEHAVIOUR,
        doc="Polar-histogram steering (book §7.2.7, Fig. 7.41, C18): one histogram sector per "
            "beam, free when its clearance reaches horizon; among the beams at least gap/2 "
            "inside a run of free beams, the one nearest the goal bearing gives the control "
            "angle; discontent is the deviation from the goal it forces, 1 when no valley "
            "is wide enough.",
        inputs=(
            Port("ranges", unit="m", range=(0.0, math.inf), shape=("beams",), doc=RANGES_DOC),
            Port("goal_bearing", unit="rad", doc="direction of the goal in the body frame, "
                                                  "CCW positive"),
        ),
        outputs=(
            Port("v", unit="m/s", range=(0.0, math.inf),
                 doc="commanded forward speed, speed·max(cos φ*, 0)"),
            Port("omega", unit="rad/s", doc="commanded turn rate toward φ*, CCW positive"),
        ),
        params=SCAN_PARAMS + BODY_PARAMS + (
            Param("horizon", 1.5, range=(0.0, 100.0), unit="m",
                  doc="clearance from which a beam is free (the density's look-ahead)"),
            Param("gap", 0.6, range=(0.0, 2.0 * math.pi), unit="rad",
                  doc="angular opening a valley needs for the vehicle to pass"),
            Param("speed", 0.3, range=(0.0, 10.0), unit="m/s",
                  doc="forward speed when φ* points straight ahead"),
            Param("beta_max", 0.8, range=(1e-6, math.pi), unit="rad",
                  doc="control angle at which the turn rate saturates"),
            Param("omega_max", 1.0, range=(0.0, 100.0), unit="rad/s",
                  doc="largest commanded turn rate"),
        ),
        sizes=(BEAMS,),
        activity="iota * rating",
        rating="|wrap_angle(φ* − goal_bearing)| / π for the control angle φ* of the valley; "
               "1 when no valley is wide enough",
        properties=_PRINCIPLES,
        python=f"{_MODULE}:PolarHistogramSteering",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::PolarHistogramSteering",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})
        count = int(self.params["beams"])
        self._beams = BeamDirections(count)
        self._extent = [0.0] * count
        self._extent_key: tuple | None = None
        self._free = [False] * count

    def _refresh(self) -> None:
        """Recompute beam directions and body extents when their params changed."""
        p = self.params
        changed = self._beams.update(p["mount_yaw"] + p["first_angle"], p["angle_increment"])
        body = (p["body_radius"], p["body_half_length"], p["body_half_width"])
        if changed or body != self._extent_key:
            for index in range(self._beams.count):
                self._extent[index] = body_extent(self._beams.cos[index],
                                                  self._beams.sin[index], *body)
            self._extent_key = body

    def steering(self, inputs: Sequence) -> tuple[float, float]:
        """(φ* [rad], its deviation |wrap(φ* − goal)| [rad]); (NaN, π) without a valley."""
        self._refresh()
        p = self.params
        beams, free, ranges = self._beams, self._free, inputs[0]
        horizon, mount_x, mount_y = p["horizon"], p["mount_x"], p["mount_y"]
        for index in range(beams.count):
            distance = float(ranges[index])
            # NaN and negative ranges carry no measurement: such a beam is not free
            free[index] = distance >= 0.0 and beam_clearance(
                distance, beams.cos[index], beams.sin[index], mount_x, mount_y,
                self._extent[index]) >= horizon
        goal, step = inputs[1], absolute(p["angle_increment"])
        half_gap = 0.5 * p["gap"]
        best, best_deviation = -1, math.inf
        first = 0
        while first < beams.count:
            if not free[first]:
                first += 1
                continue
            last = first
            while last + 1 < beams.count and free[last + 1]:
                last += 1
            for index in range(first, last + 1):
                if (index - first) * step >= half_gap and (last - index) * step >= half_gap:
                    deviation = absolute(wrap_angle(beams.angles[index] - goal))
                    if deviation < best_deviation:
                        best, best_deviation = index, deviation
            first = last + 1
        if best < 0:
            return math.nan, math.pi
        if best_deviation <= 0.5 * step:
            return wrap_angle(goal), 0.0
        return wrap_angle(beams.angles[best]), best_deviation

    def transfer(self, inputs: Sequence, iota: float, dt: float,
                 outputs: MutableSequence[float]) -> None:
        """Output (v [m/s], omega [rad/s]) toward φ*; standstill without a valley."""
        p = self.params
        direction, _ = self.steering(inputs)
        if direction != direction:
            outputs[0] = outputs[1] = 0.0
            return
        outputs[0] = p["speed"] * maximum(math.cos(direction), 0.0)
        outputs[1] = p["omega_max"] * clamp(div(direction, p["beta_max"]), -1.0, 1.0)

    def target_rating(self, inputs: Sequence) -> float:
        """Rating r = |wrap(φ* − goal)|/π, 1 without a valley."""
        return self.steering(inputs)[1] / math.pi

    def activity(self, inputs: Sequence, iota: float, rating: float) -> float:
        """The activity a = ι·r, in [0, ι]."""
        return iota * rating

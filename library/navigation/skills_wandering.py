"""The wandering standpoint algorithm as a behaviour skill (book §7.2.6, Algorithm 7.12).

The controller of `ib2c.library.navigation.wandering_standpoint.WanderingStandpoint` with the
corrected distance band r_0 < r < r_s and the 360° fix, on the end points of a laser scan
seen from the body origin (distance ρᵢ, bearing ψᵢ; the beam geometry of
`ib2c.library.sensing.skills_scan`, beams in counter-clockwise order), without its per-step
arrays. Each cycle, with the goal at distance D and bearing β from the pose:

1. the turning is counted: the heading's change, wrapped, is summed; after a full turn the
   goal distance is compared with the last check's — nearer by more than goal_tolerance
   carries on, else the side followed flips and the larger edge angle is preferred for
   preference_time [s];
2. D ≤ goal_tolerance: arrived, v = ω = 0;
3. the nearest echo in the vehicle's corridor toward the goal, 0 < ρ cos(ψ − β) <
   min(r_s, D) with |ρ sin(ψ − β)| < width/2, blocks the goal: while following, a free
   corridor returns to the goal; otherwise a block at or within follow_distance starts
   following, on the side of the smaller edge angle of the obstacle around the beam nearest
   β (the larger one while preferred), the obstacle's edges being the ends of the run of hits
   (ρ < r_s) whose neighbours differ by less than gap;
4. the direction is β toward the goal, or while following the tangent at the nearest echo,
   ψ + s·(π/2 − clamp(2(ρ − follow_distance)/follow_distance, ±π/4)); v = speed·max(0,
   cos direction), ω = turn_gain·direction.

`transfer` computes the cycle from the state and the inputs, `commit` stores what it
decided. The target rating is 1 − exp(−D/r_s), 0 once arrived: it reads the inputs only and
never sees ι (principle 3). The activity is a = ι, the algorithm driving toward the goal
whenever it is stimulated: a ≤ ι (principle 1), and at the goal (r = 0) a = ι depends on ι
alone (principle 2). Without a pose or a goal (x, y, heading, goal_x or goal_y not finite, as
a planner without a plan hands over) there is nowhere to go: v = ω = 0, r = 1, a = 0, and the
memory stays as it was, so a fusion downstream weighs 0, not NaN, by the activity 0.

>>> import numpy as np
>>> wsa = WanderingStandpoint({"beams": 3, "first_angle": -0.2, "angle_increment": 0.2,
...                            "sensor_range": 3.0, "speed": 0.5})
>>> inputs = [np.full(3, np.inf), 0.0, 0.0, 0.0, 5.0, 0.0]
>>> out = [0.0, 0.0]
>>> wsa.transfer(inputs, 1.0, 0.1, out)
>>> out, round(wsa.target_rating(inputs), 6)
([0.5, 0.0], 0.811124)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence
from typing import NamedTuple

from ib2c.library.mathfn import absolute, clamp, maximum, wrap_angle
from ib2c.library.navigation.wandering_standpoint import WandererState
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

_MODULE = "ib2c.library.navigation.skills_wandering"
_HEADER = "ib2c/skills/navigation_behaviours.hpp"
_PRINCIPLES = frozenset({"P1", "P2", "P3"})
_FULL_TURN = 2.0 * math.pi


class _Memory(NamedTuple):
    """What the algorithm carries from one cycle to the next."""

    state: int
    side: float  # +1: obstacle kept on the right (turned left)
    turning: float  # [rad] since the last check
    checkpoint: float  # goal distance at the last check [m]
    larger_for: float  # how long the larger angle stays preferred [s]
    last_heading: float  # [rad], NaN before the first cycle


_START = _Memory(WandererState.TO_GOAL, 1.0, 0.0, math.nan, 0.0, math.nan)


@register
class WanderingStandpoint(BehaviourSkill):
    """Head for the goal, follow an obstacle's boundary where it blocks (see the module doc)."""

    signature = Signature(
        name="navigation.wandering_standpoint",
        kind=SkillKind.BEHAVIOUR,
        doc="Wandering standpoint algorithm (book §7.2.6, Algorithm 7.12 with the corrected "
            "band r_0 < r < r_s and the 360° fix): drives toward the goal, follows an "
            "obstacle blocking the goal direction on the side of its nearer edge until the "
            "direction is free, and flips the side after a full turn without progress; "
            "discontent grows with the goal distance.",
        inputs=(
            Port("ranges", unit="m", range=(0.0, math.inf), shape=("beams",), doc=RANGES_DOC),
            Port("x", unit="m", doc="robot position x"),
            Port("y", unit="m", doc="robot position y"),
            Port("heading", unit="rad", doc="robot heading, CCW positive, not wrapped"),
            Port("goal_x", unit="m", doc="goal position x"),
            Port("goal_y", unit="m", doc="goal position y"),
        ),
        outputs=(
            Port("v", unit="m/s", range=(0.0, math.inf), doc="commanded forward speed"),
            Port("omega", unit="rad/s", doc="commanded turn rate, CCW positive"),
        ),
        params=SCAN_PARAMS + (
            Param("sensor_range", 3.0, range=(1e-3, 100.0), unit="m",
                  doc="r_s, echoes beyond it are no obstacle"),
            Param("follow_distance", 0.6, range=(1e-3, 100.0), unit="m",
                  doc="distance kept while following, r_0 < it < r_s"),
            Param("width", 0.4, range=(0.0, 10.0), unit="m",
                  doc="vehicle width, the corridor checked toward the goal"),
            Param("speed", 0.3, range=(0.0, 10.0), unit="m/s", doc="forward speed"),
            Param("turn_gain", 2.0, range=(0.0, 100.0), unit="1/s",
                  doc="turn rate per radian of heading error"),
            Param("goal_tolerance", 0.1, range=(0.0, 100.0), unit="m",
                  doc="goal distance at which the goal counts as reached"),
            Param("gap", 0.3, range=(0.0, 100.0), unit="m",
                  doc="range jump that separates two obstacles"),
            Param("preference_time", 20.0, range=(0.0, 1e4), unit="s",
                  doc="how long the larger angle is preferred after a failed check"),
        ),
        sizes=(BEAMS,),
        activity="iota",
        rating="1 - exp(-D / sensor_range) for the goal distance D; 0 once D ≤ goal_tolerance; "
               "1 without a pose or goal",
        properties=_PRINCIPLES,
        python=f"{_MODULE}:WanderingStandpoint",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::WanderingStandpoint",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})
        count = int(self.params["beams"])
        self._beams = BeamDirections(count)
        self._radius = [math.inf] * count
        self._bearing = [0.0] * count

    def reset(self) -> None:
        """Start toward the goal with no turning counted."""
        self.memory = _START

    # one cycle ------------------------------------------------------------------------------
    def _polar(self, ranges) -> None:
        """Fill the end points' (ρ, ψ); inf for no echo or no measurement."""
        p = self.params
        beams = self._beams
        beams.update(p["mount_yaw"] + p["first_angle"], p["angle_increment"])
        for index in range(beams.count):
            distance = float(ranges[index])
            if distance >= 0.0 and distance < math.inf:
                self._radius[index], self._bearing[index] = body_polar(
                    distance, beams.cos[index], beams.sin[index], p["mount_x"], p["mount_y"])
            else:
                self._radius[index], self._bearing[index] = math.inf, beams.angles[index]

    def _corridor(self, goal_bearing: float, goal_distance: float) -> float:
        """Nearest echo along the corridor toward the goal [m], inf when free."""
        p = self.params
        reach = min(p["sensor_range"], goal_distance)
        nearest = math.inf
        for radius, bearing in zip(self._radius, self._bearing, strict=True):
            if radius == math.inf:
                continue
            along = radius * math.cos(bearing - goal_bearing)
            lateral = radius * math.sin(bearing - goal_bearing)
            if 0.0 < along < reach and absolute(lateral) < 0.5 * p["width"]:
                nearest = min(nearest, along)
        return nearest

    def _hit(self, index: int) -> bool:
        return self._radius[index] < self.params["sensor_range"]

    def _edges(self, goal_bearing: float) -> tuple[float, float]:
        """(α_l, α_r) [rad] of the obstacle around the beam nearest the goal; NaN: none."""
        count, radius, gap = len(self._radius), self._radius, self.params["gap"]
        centre, best = 0, math.inf
        for index in range(count):
            offset = absolute(wrap_angle(self._bearing[index] - goal_bearing))
            if offset < best:
                centre, best = index, offset
        if not self._hit(centre):
            return math.nan, math.nan
        left = centre
        while left + 1 < count and self._hit(left + 1) and \
                absolute(radius[left + 1] - radius[left]) < gap:
            left += 1
        right = centre
        while right > 0 and self._hit(right - 1) and \
                absolute(radius[right - 1] - radius[right]) < gap:
            right -= 1
        return (wrap_angle(self._bearing[left] - goal_bearing),
                wrap_angle(goal_bearing - self._bearing[right]))

    def _boundary(self, side: float, goal_bearing: float) -> float:
        """Direction along the boundary at the nearest echo [rad]; the goal without one."""
        follow = self.params["follow_distance"]
        index, nearest = -1, math.inf
        for k, radius in enumerate(self._radius):
            if radius < nearest:
                index, nearest = k, radius
        if index < 0:
            return goal_bearing
        correction = clamp(2.0 * (nearest - follow) / follow, -0.25 * math.pi, 0.25 * math.pi)
        return wrap_angle(self._bearing[index] + side * (0.5 * math.pi - correction))

    def _cycle(self, inputs: Sequence, dt: float) -> tuple[_Memory, float, float]:
        """(the memory after this cycle, v [m/s], ω [rad/s])."""
        p = self.params
        state, side, turning, checkpoint, larger_for, last = self.memory
        x, y, heading = inputs[1], inputs[2], inputs[3]
        goal_distance = math.hypot(inputs[4] - x, inputs[5] - y)
        goal_bearing = wrap_angle(math.atan2(inputs[5] - y, inputs[4] - x) - heading)
        # the 360° fix: count the turning, check the progress after every full turn
        if last != last:
            last, checkpoint = heading, goal_distance
        change = wrap_angle(heading - last)
        if change == change:  # a pose lost to NaN must not poison the count for good
            turning += change
        if absolute(turning) >= _FULL_TURN:
            turning = 0.0
            if not goal_distance < checkpoint - p["goal_tolerance"]:
                larger_for, side = p["preference_time"], -side
            checkpoint = goal_distance
        larger_for = maximum(0.0, larger_for - dt)
        if goal_distance <= p["goal_tolerance"]:
            return (_Memory(WandererState.ARRIVED, side, turning, checkpoint, larger_for,
                            heading), 0.0, 0.0)
        self._polar(inputs[0])
        blocking = self._corridor(goal_bearing, goal_distance)
        if state == WandererState.FOLLOW:
            if blocking == math.inf:
                state = WandererState.TO_GOAL  # the goal direction is free again
        elif blocking <= p["follow_distance"]:
            left, right = self._edges(goal_bearing)
            if left == left:
                turn_left = (left <= right) != (larger_for > 0.0)
                side = 1.0 if turn_left else -1.0
            state = WandererState.FOLLOW
        else:
            state = WandererState.TO_GOAL
        direction = self._boundary(side, goal_bearing) if state == WandererState.FOLLOW \
            else goal_bearing
        memory = _Memory(state, side, turning, checkpoint, larger_for, heading)
        return memory, p["speed"] * maximum(0.0, math.cos(direction)), p["turn_gain"] * direction

    # the behaviour interface ----------------------------------------------------------------
    @staticmethod
    def _heading_for_goal(inputs: Sequence) -> bool:
        """Whether the pose and the goal (inputs 1–5) are all finite."""
        for index in range(1, 6):  # a loop, not all(...): the cycle allocates nothing
            if not math.isfinite(inputs[index]):
                return False
        return True

    def transfer(self, inputs: Sequence, iota: float, dt: float,
                 outputs: MutableSequence[float]) -> None:
        """Output (v [m/s], omega [rad/s]) toward the goal or along the boundary."""
        if not self._heading_for_goal(inputs):
            outputs[0] = outputs[1] = 0.0
            return
        _, outputs[0], outputs[1] = self._cycle(inputs, dt)

    def target_rating(self, inputs: Sequence) -> float:
        """Rating r = 1 − exp(−D/sensor_range), 0 within goal_tolerance of the goal."""
        if not self._heading_for_goal(inputs):
            return 1.0
        distance = math.hypot(inputs[4] - inputs[1], inputs[5] - inputs[2])
        if distance <= self.params["goal_tolerance"]:
            return 0.0
        return 1.0 - math.exp(-distance / self.params["sensor_range"])

    def activity(self, inputs: Sequence, iota: float, rating: float) -> float:
        """The activity a = ι: the algorithm drives whenever it is stimulated and has a goal."""
        return iota if self._heading_for_goal(inputs) else 0.0

    def commit(self, inputs: Sequence, iota: float, dt: float) -> None:
        """Store this cycle's decisions: phase, side, turning and preference."""
        if self._heading_for_goal(inputs):
            self.memory = self._cycle(inputs, dt)[0]

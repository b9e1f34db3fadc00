"""The Ljapunov-stable path tracker as a behaviour skill (book §7.3, eqs. 7.35–7.43, C20).

A planner hands the tracker the segment it is on, from (from_x, from_y) to (to_x, to_y), and
the robot's pose (x, y, heading). The tracker runs the book's reference point along the
segment at path_speed and drives the unicycle onto it with the control law of
`ib2c.library.navigation.path_tracker`:

- u = (to − from)/|to − from|; the robot's foot point on the segment is at
  s_robot = clamp((z − from)·u, 0, |to − from|) [m];
- the reference z_r = from + s·u moves at z_r' = path_speed·u (at rest, z_r' = 0, once s has
  reached the segment's end, or for a segment of length 0), z_r'' = 0. A new segment starts
  its reference at the robot's foot point; each cycle s advances by path_speed·dt but stays
  within [s_robot, s_robot + lead], so an inhibited or slow robot is never left behind by a
  reference it could only reach by a detour;
- with z_e = z_r − z and z_e' = z_r' − v(cos φ, sin φ), the wanted acceleration
  z'' = q1·z_e' + q0·z_e gives v' and ω by (7.36, 7.38); ω is limited to ±max_rate, and the
  speed command integrates v' (7.37) within [min_speed, max_speed] after each cycle. While
  no limit is active the error obeys z_e'' + q1·z_e' + q0·z_e = 0, and
  V = ½(q0|z_e|² + |z_e'|²) has V' = −q1|z_e'|² ≤ 0 (the book prints −Q1 z_e'', an erratum).

The target rating is the discontent with the tracking error, r = min(|z_e|/error_tolerance,
1). The activity is a = ι: the tracker is the behaviour that drives the path whenever it is
stimulated, also on the path, where a = ι·r would switch it off and halt the vehicle; in the
goal state (r = 0) a = ι depends on ι alone (principle 2), a ≤ ι (principle 1), and the
rating reads the inputs and the state, which `commit` advances from the inputs alone, never
from ι (principle 3).

Without a segment — a planner without a plan hands over NaN, and so does a pose not yet
known: any input not finite — there is nothing to track: (v, ω) = (0, 0), r = 1, a = 0, and
the next segment starts afresh from min_speed. A fusion downstream then weighs a command of 0
by 0 instead of NaN by 0, which is NaN and would stop every other channel's command with it;
r = 1 keeps principle 2, as the goal state r = 0 has a segment and a = ι.

>>> tracker = PathTrackerBehaviour({"path_speed": 0.5, "min_speed": 0.1, "max_speed": 1.0})
>>> pose_and_segment = [0.0, 0.0, 0.0, 0.0, 0.0, 4.0, 0.0]
>>> out = [0.0, 0.0]
>>> tracker.transfer(pose_and_segment, 1.0, 0.1, out)
>>> out, tracker.target_rating(pose_and_segment)
([0.1, 0.0], 0.0)
>>> tracker.commit(pose_and_segment, 1.0, 0.1)
>>> round(tracker.speed, 12), round(tracker.progress, 12)
(0.18, 0.05)
>>> no_plan = [0.0, 0.0, 0.0, math.nan, math.nan, math.nan, math.nan]
>>> tracker.transfer(no_plan, 1.0, 0.1, out)
>>> out, tracker.target_rating(no_plan), tracker.activity(no_plan, 1.0, 1.0)
([0.0, 0.0], 1.0, 0.0)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library.mathfn import clamp, div, hypot, minimum
from ib2c.library.navigation.path_tracker import flat_inputs
from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import BehaviourSkill

_MODULE = "ib2c.library.navigation.skills_tracking"
_HEADER = "ib2c/skills/navigation_behaviours.hpp"
_PRINCIPLES = frozenset({"P1", "P2", "P3"})
_NO_SEGMENT = (math.nan, math.nan, math.nan, math.nan)


@register
class PathTrackerBehaviour(BehaviourSkill):
    """Track the current segment of a planned path with (v, ω) (see the module doc).

    Inputs: x [m], y [m], heading [rad], from_x, from_y, to_x, to_y [m]; outputs v [m/s],
    omega [rad/s].
    """

    signature = Signature(
        name="navigation.path_tracker",
        kind=SkillKind.BEHAVIOUR,
        doc="Ljapunov-stable path tracker (book §7.3, eqs. 7.35–7.43): a reference point runs "
            "along the segment from (from_x, from_y) to (to_x, to_y) at path_speed, and "
            "z'' = q1·z_e' + q0·z_e with the flat inputs v' (integrated) and ω drives the "
            "robot onto it; discontent grows with the distance to the reference.",
        inputs=(
            Port("x", unit="m", doc="robot position x in the path's frame"),
            Port("y", unit="m", doc="robot position y in the path's frame"),
            Port("heading", unit="rad", doc="robot heading in the path's frame, CCW positive"),
            Port("from_x", unit="m", doc="x of the start of the current path segment"),
            Port("from_y", unit="m", doc="y of the start of the current path segment"),
            Port("to_x", unit="m", doc="x of the end of the current segment (next waypoint)"),
            Port("to_y", unit="m", doc="y of the end of the current segment (next waypoint)"),
        ),
        outputs=(
            Port("v", unit="m/s", doc="commanded forward speed, within [min_speed, max_speed]"),
            Port("omega", unit="rad/s", doc="commanded turn rate, CCW positive"),
        ),
        params=(
            Param("q0", 1.0, range=(1e-6, 100.0), unit="1/s^2",
                  doc="position gain of both axes (book: 0.01·(v'_max/v_max)²)"),
            Param("q1", 2.0, range=(1e-6, 100.0), unit="1/s",
                  doc="velocity gain of both axes (book: 2ξ·0.1·v'_max/v_max)"),
            Param("path_speed", 0.3, range=(0.0, 10.0), unit="m/s",
                  doc="speed of the reference point along the segment"),
            Param("min_speed", 0.05, range=(1e-3, 10.0), unit="m/s",
                  doc="lowest speed command, keeps ω = (y'' cos φ − x'' sin φ)/v regular"),
            Param("max_speed", 0.6, range=(1e-3, 10.0), unit="m/s",
                  doc="highest speed command (wins over a larger min_speed)"),
            Param("max_rate", 1.5, range=(0.0, 100.0), unit="rad/s",
                  doc="largest commanded turn rate"),
            Param("lead", 0.5, range=(0.0, 100.0), unit="m",
                  doc="how far the reference may run ahead of the robot's foot point"),
            Param("error_tolerance", 0.5, range=(1e-6, 100.0), unit="m",
                  doc="tracking error at which the rating saturates"),
        ),
        activity="iota, 0 without a segment (an input not finite)",
        rating="min(hypot(x_r - x, y_r - y) / error_tolerance, 1), with (x_r, y_r) the "
               "reference point on the segment; 1 without a segment",
        properties=_PRINCIPLES,
        python=f"{_MODULE}:PathTrackerBehaviour",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::PathTracker",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})

    def reset(self) -> None:
        """Start at min_speed without a segment."""
        self.speed = clamp(self.params["min_speed"], self.params["min_speed"],
                           self.params["max_speed"])
        self.progress = 0.0
        self.segment = _NO_SEGMENT

    # the reference point and the errors ---------------------------------------------------
    @staticmethod
    def _tracking(inputs: Sequence[float]) -> bool:
        """Whether there is a segment to track: the pose and the segment are finite."""
        for value in inputs:  # a loop, not all(...): the cycle allocates nothing
            if not math.isfinite(value):
                return False
        return True

    def _geometry(self, inputs: Sequence[float]) -> tuple[float, float, float, float, float]:
        """(u_x, u_y, length [m], s_robot [m], s [m]) of this cycle's segment and reference."""
        from_x, from_y, to_x, to_y = inputs[3], inputs[4], inputs[5], inputs[6]
        length = hypot(to_x - from_x, to_y - from_y)
        unit_x = div(to_x - from_x, length) if length > 0.0 else 0.0
        unit_y = div(to_y - from_y, length) if length > 0.0 else 0.0
        along = (inputs[0] - from_x) * unit_x + (inputs[1] - from_y) * unit_y
        robot = clamp(along, 0.0, length)
        # a segment equal to the last one keeps its reference; any other starts at the robot
        same = (from_x, from_y, to_x, to_y) == self.segment
        return unit_x, unit_y, length, robot, self.progress if same else robot

    def _errors(self, inputs: Sequence[float]) -> tuple[float, float, float, float]:
        """(e_x, e_y [m], e_x', e_y' [m/s]) of the reference against the robot."""
        unit_x, unit_y, length, _, progress = self._geometry(inputs)
        moving = self.params["path_speed"] if progress < length else 0.0
        heading = inputs[2]
        error_x = inputs[3] + progress * unit_x - inputs[0]
        error_y = inputs[4] + progress * unit_y - inputs[1]
        rate_x = moving * unit_x - self.speed * math.cos(heading)
        rate_y = moving * unit_y - self.speed * math.sin(heading)
        return error_x, error_y, rate_x, rate_y

    def _acceleration(self, inputs: Sequence[float]) -> tuple[float, float]:
        """(v' [m/s²], ω [rad/s]) of the control law (7.40–7.42) through (7.36, 7.38)."""
        p = self.params
        error_x, error_y, rate_x, rate_y = self._errors(inputs)
        wanted_x = p["q1"] * rate_x + p["q0"] * error_x
        wanted_y = p["q1"] * rate_y + p["q0"] * error_y
        return flat_inputs(inputs[2], self.speed, wanted_x, wanted_y)

    # the behaviour interface ----------------------------------------------------------------
    def transfer(self, inputs: Sequence[float], iota: float, dt: float,
                 outputs: MutableSequence[float]) -> None:
        """Output (v [m/s], omega [rad/s]): the speed command and the limited turn rate."""
        if not self._tracking(inputs):
            outputs[0] = outputs[1] = 0.0
            return
        limit = self.params["max_rate"]
        outputs[0] = self.speed
        outputs[1] = clamp(self._acceleration(inputs)[1], -limit, limit)

    def target_rating(self, inputs: Sequence[float]) -> float:
        """Rating r = min(|z_e|/error_tolerance, 1) for the error z_e to the reference."""
        if not self._tracking(inputs):
            return 1.0
        error_x, error_y, _, _ = self._errors(inputs)
        return minimum(div(hypot(error_x, error_y), self.params["error_tolerance"]), 1.0)

    def activity(self, inputs: Sequence[float], iota: float, rating: float) -> float:
        """The activity a = ι: the tracker drives whenever it is stimulated and has a segment."""
        return iota if self._tracking(inputs) else 0.0

    def commit(self, inputs: Sequence[float], iota: float, dt: float) -> None:
        """Integrate the speed command (7.37) and advance the reference along the segment."""
        if not self._tracking(inputs):
            self.reset()
            return
        p = self.params
        acceleration = self._acceleration(inputs)[0]
        _, _, length, robot, progress = self._geometry(inputs)
        ahead = minimum(robot + p["lead"], length)
        self.progress = clamp(progress + p["path_speed"] * dt, robot, ahead)
        self.segment = (inputs[3], inputs[4], inputs[5], inputs[6])
        self.speed = clamp(self.speed + acceleration * dt, p["min_speed"], p["max_speed"])

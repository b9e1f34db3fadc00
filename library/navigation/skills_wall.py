"""Wall following on a range scan as a behaviour skill (book §7.2.8, Fig. 7.56, C19.7).

The law of `ib2c.library.navigation.wall_following.WallFollower`, on the end points of a
laser scan instead of a sector map and without allocating per cycle (the library class builds
masks and a point array every step):

- beam i's end point p = mount + r·(cos φᵢ, sin φᵢ) (the beam geometry of
  `ib2c.library.sensing.skills_scan`) lies at |p| and bearing ψ = atan2(p) from the body
  origin; beams without an echo or a measurement give no point;
- an inside corner: a point with |ψ| < window/2 nearer than front_distance turns the vehicle
  away from the wall, v = speed/2, ω = −s·max_rate, with s = +1 for a wall on the left (side
  ≥ 0) and −1 on the right;
- else the points with |wrap(ψ − s·π/2)| ≤ window are the wall's; fewer than three (an outside
  corner, or no wall yet): v = speed, ω = s·search_rate;
- else the orthogonal regression line through them (§5.1.1 with the corrected (5.15):
  direction γ = ½·atan2(2Sxy, Sxx − Syy) ∈ (−π/2, π/2] from the centred moments) at
  distance d from the body origin gives v = speed, ω = clamp(k_d·s·(d − d*) + k_h·γ,
  ±max_rate).

The target rating is min(|d − d*|/d*, 1), and 1 at a corner or without a wall; the activity
is a = ι, since the behaviour drives along the wall whenever it is stimulated. In the goal
state (r = 0) a = ι depends on ι alone (principle 2), a ≤ ι (principle 1), and r never sees ι
(principle 3).

>>> import numpy as np
>>> follow = WallFollowing({"beams": 5, "first_angle": 0.6, "angle_increment": 0.5,
...                         "distance": 0.5})
>>> scan = 0.5 / np.sin(0.6 + 0.5 * np.arange(5))  # a wall 0.5 m to the left
>>> out = [0.0, 0.0]
>>> follow.transfer([scan], 1.0, 0.02, out)
>>> [round(v, 9) for v in out], round(follow.target_rating([scan]), 9)
([0.3, 0.0], 0.0)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library.mathfn import absolute, clamp, div, minimum, wrap_angle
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

_MODULE = "ib2c.library.navigation.skills_wall"
_HEADER = "ib2c/skills/navigation_behaviours.hpp"
_PRINCIPLES = frozenset({"P1", "P2", "P3"})
MIN_WALL_POINTS = 3
"""Fewer wall points than this are no wall (the library's rule)."""


def moment_direction(sxx: float, sxy: float, syy: float) -> float:
    """Direction γ ∈ (−π/2, π/2] of the orthogonal regression line from centred moments.

    The line minimising Σh² is the principal axis of the scatter, γ = ½·atan2(2Sxy,
    Sxx − Syy): the root of Sxy·z² + (Sxx − Syy)·z − Sxy = 0 (z = tan γ, the corrected 5.15)
    of smaller Σh², without the cancellation of the quadratic formula when Sxy is tiny.
    Equal spreads without correlation (every direction fits) give 0.

    Args:
        sxx: Σ(x − x̄)² [m²].
        sxy: Σ(x − x̄)(y − ȳ) [m²].
        syy: Σ(y − ȳ)² [m²].

    Returns:
        γ [rad].

    >>> round(math.degrees(moment_direction(2.0, 2.0, 2.0)), 9)
    45.0
    >>> moment_direction(0.0, -0.0, 1.0) == math.pi / 2
    True
    """
    direction = 0.5 * math.atan2(2.0 * sxy, sxx - syy)
    return direction + math.pi if direction <= -0.5 * math.pi else direction


@register
class WallFollowing(BehaviourSkill):
    """Keep the distance d* to a wall on one side (see the module doc)."""

    signature = Signature(
        name="navigation.wall_following",
        kind=SkillKind.BEHAVIOUR,
        doc="Wall following (book §7.2.8, Fig. 7.56, C19.7) on the end points of a scan: a PD "
            "law on the regression line through the points on the wall's side, a turn away "
            "from the wall at an inside corner, a curve toward it without a wall; discontent "
            "is the distance error, 1 at a corner or without a wall.",
        inputs=(Port("ranges", unit="m", range=(0.0, math.inf), shape=("beams",),
                     doc=RANGES_DOC),),
        outputs=(
            Port("v", unit="m/s", range=(0.0, math.inf), doc="commanded forward speed"),
            Port("omega", unit="rad/s", doc="commanded turn rate, CCW positive"),
        ),
        params=SCAN_PARAMS + (
            Param("side", 1.0, range=(-1.0, 1.0), unit="1",
                  doc="≥ 0 for a wall on the left, < 0 for a wall on the right"),
            Param("distance", 0.5, range=(1e-3, 100.0), unit="m",
                  doc="d*, the wanted distance of the wall line from the body origin"),
            Param("speed", 0.3, range=(0.0, 10.0), unit="m/s", doc="forward speed"),
            Param("distance_gain", 1.0, range=(0.0, 100.0), unit="1/(m·s)",
                  doc="k_d, turn rate per metre of distance error"),
            Param("heading_gain", 2.0, range=(0.0, 100.0), unit="1/s",
                  doc="k_h, turn rate per radian of the wall line's direction"),
            Param("max_rate", 1.0, range=(0.0, 100.0), unit="rad/s",
                  doc="turn rate limit, also the rate at an inside corner"),
            Param("front_distance", 0.6, range=(0.0, 100.0), unit="m",
                  doc="points ahead nearer than this start the inside-corner turn"),
            Param("search_rate", 0.3, range=(0.0, 100.0), unit="rad/s",
                  doc="turn rate toward the wall side while no wall is seen"),
            Param("window", math.radians(60.0), range=(0.0, math.pi), unit="rad",
                  doc="points within ±window of the side direction are the wall's; "
                      "within ±window/2 of ahead they are in front"),
        ),
        sizes=(BEAMS,),
        activity="iota",
        rating="min(|d - distance| / distance, 1) for the wall line's distance d; 1 at an "
               "inside corner or with fewer than 3 wall points",
        properties=_PRINCIPLES,
        python=f"{_MODULE}:WallFollowing",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::WallFollowing",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})
        count = int(self.params["beams"])
        self._beams = BeamDirections(count)
        self._x = [0.0] * count
        self._y = [0.0] * count
        self._wall = [False] * count
        self._scratch = [0.0, 0.0]

    def _follow(self, inputs: Sequence, out: MutableSequence[float]) -> float:
        """Fill (v, omega) and return the rating."""
        p = self.params
        beams = self._beams
        beams.update(p["mount_yaw"] + p["first_angle"], p["angle_increment"])
        side = 1.0 if p["side"] >= 0.0 else -1.0
        half_window, window = 0.5 * p["window"], p["window"]
        ranges, xs, ys, wall = inputs[0], self._x, self._y, self._wall
        count, sum_x, sum_y, corner = 0, 0.0, 0.0, False
        for index in range(beams.count):
            distance = float(ranges[index])
            wall[index] = False
            if not (distance >= 0.0 and distance < math.inf):
                continue  # no measurement, or no echo: no point
            radius, bearing = body_polar(distance, beams.cos[index], beams.sin[index],
                                         p["mount_x"], p["mount_y"])
            if absolute(bearing) < half_window and radius < p["front_distance"]:
                corner = True
            if absolute(wrap_angle(bearing - side * 0.5 * math.pi)) <= window:
                xs[index] = p["mount_x"] + distance * beams.cos[index]
                ys[index] = p["mount_y"] + distance * beams.sin[index]
                wall[index] = True
                count += 1
                sum_x += xs[index]
                sum_y += ys[index]
        if corner:
            out[0] = 0.5 * p["speed"]
            out[1] = -side * p["max_rate"]
            return 1.0
        if count < MIN_WALL_POINTS:
            out[0] = p["speed"]
            out[1] = side * p["search_rate"]
            return 1.0
        mean_x, mean_y = sum_x / count, sum_y / count
        sxx = sxy = syy = 0.0
        for index in range(beams.count):
            if wall[index]:
                dx, dy = xs[index] - mean_x, ys[index] - mean_y
                sxx += dx * dx
                sxy += dx * dy
                syy += dy * dy
        direction = moment_direction(sxx, sxy, syy)
        # distance of the body origin from the line through the centroid along γ
        wall_distance = absolute(mean_y * math.cos(direction) - mean_x * math.sin(direction))
        error = wall_distance - p["distance"]
        rate = p["distance_gain"] * side * error + p["heading_gain"] * direction
        out[0] = p["speed"]
        out[1] = clamp(rate, -p["max_rate"], p["max_rate"])
        return minimum(div(absolute(error), p["distance"]), 1.0)

    def transfer(self, inputs: Sequence, iota: float, dt: float,
                 outputs: MutableSequence[float]) -> None:
        """Output (v [m/s], omega [rad/s]) of the wall-following law."""
        self._follow(inputs, outputs)

    def target_rating(self, inputs: Sequence) -> float:
        """Rating r = min(|d − d*|/d*, 1); 1 at a corner or without a wall."""
        return self._follow(inputs, self._scratch)

    def activity(self, inputs: Sequence, iota: float, rating: float) -> float:
        """The activity a = ι: the behaviour drives along the wall whenever stimulated."""
        return iota

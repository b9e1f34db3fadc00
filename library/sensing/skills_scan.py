"""Sensing modules on a range scan: sector clearances and the safety fence (book §3.4, §4.4.1).

These modules move the clearance readings of the simulator (`ib2c.runtime.readings`) into the
network, so a controller computes them from the scan it gets on the robot as well. Conventions
shared by every scan skill (the feature skills of
`ib2c.library.localization.skills_features` too):

- **Laser scan.** Beam i of `beams` points along φᵢ = (mount_yaw + first_angle) +
  i·angle_increment in the body frame (x forward, y left, CCW positive) and starts at the
  mount (mount_x, mount_y); its end point is pᵢ = mount + rᵢ·(cos φᵢ, sin φᵢ).
- **Sonar ring.** Sonar k of `count` sits on a circle of ring_radius about the body origin at
  φₖ = first_angle + k·2π/count, its beam radial.
- **Measurements.** A range that is not ≥ 0 (NaN, negative) carries no measurement and is
  ignored. +inf means "no echo": the beam is open and its clearance is +inf.
- **Clearance of a beam**: |pᵢ| − extent(φᵢ), never below 0, the end point's distance from the
  body origin minus the body's extent along the beam. The body is the union of a circle of
  body_radius and a box of half extents body_half_length (along x) and body_half_width (along
  y), both centred on the body origin: a round robot sets body_radius and leaves the halves 0,
  a box robot sets the halves and leaves body_radius 0. The defaults (all 0) make a point body,
  whose clearance is the end point's distance from the origin.
- **Sectors** are closed bearing intervals running counter-clockwise from `from` to `to`, with
  a tolerance of 1e-12 rad at both ends, so a beam exactly on a border belongs to both
  neighbouring sectors; a sector of 2π or more holds every beam. The named sectors are those of
  the simulator: front |φ| ≤ 25°, front_left 25°…70°, left 70°…110°, front_right and right
  mirrored, rear |φ| ≥ 135°, nearest every beam. Membership uses the beam's direction φᵢ, as
  the simulator does.
- **A sector's clearance** is the smallest clearance of its beams that carry a measurement: a
  NaN beam never makes a sector NaN. A sector without such a beam — every beam NaN, or no
  beam pointing into it at all — gives NaN ("no measurement"), never a free +inf.

Params are read every cycle (live tuning); beam directions and sector memberships are cached
and recomputed only when the geometry params change. Nothing is allocated per cycle beyond
Python's own floats.

>>> module = ScanClearances({"beams": 5, "first_angle": -math.pi / 2,
...                          "angle_increment": math.pi / 4, "body_radius": 0.2})
>>> out = [0.0] * 7
>>> module.step([[1.0, 2.0, 0.7, 2.0, 1.0]], 0.02, out)
>>> [round(v, 12) for v in out]
[0.5, 1.8, 0.8, 1.8, 0.8, nan, 0.5]
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library.localization.cones import cone_half_angle
from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, Size, SkillKind
from ib2c.library.skill import Module

_MODULE = "ib2c.library.sensing.skills_scan"
_HEADER = "ib2c/skills/scan_modules.hpp"
TWO_PI = 2.0 * math.pi
SECTOR_TOLERANCE = 1e-12
"""Tolerance of a sector's borders [rad]."""
AXIS_TOLERANCE = 1e-12
"""Below this |cos| or |sin| a beam counts as parallel to a side of the box [1]."""

NAMED_SECTORS: tuple[tuple[str, float, float], ...] = (
    ("front", -math.radians(25.0), math.radians(25.0)),
    ("front_left", math.radians(25.0), math.radians(70.0)),
    ("left", math.radians(70.0), math.radians(110.0)),
    ("front_right", -math.radians(70.0), -math.radians(25.0)),
    ("right", -math.radians(110.0), -math.radians(70.0)),
    ("rear", math.radians(135.0), math.radians(225.0)),
    ("nearest", -math.pi, math.pi),
)
"""The simulator's clearance sectors as (name, from, to) bearings [rad]; `nearest` is every
beam (the simulator calls it `clearance`)."""

RANGES_DOC = ("range of every beam, first beam first; NaN or negative: no measurement, +inf: "
              "no echo")

SCAN_PARAMS: tuple[Param, ...] = (
    Param("first_angle", -math.pi / 2, range=(-TWO_PI, TWO_PI), unit="rad",
          doc="direction of the first beam from the mount's x axis, CCW positive"),
    Param("angle_increment", math.pi / 180.0, range=(-math.pi, math.pi), unit="rad",
          doc="angle from one beam to the next, CCW positive"),
    Param("mount_x", 0.0, range=(-10.0, 10.0), unit="m",
          doc="scanner position x in the body frame"),
    Param("mount_y", 0.0, range=(-10.0, 10.0), unit="m",
          doc="scanner position y in the body frame"),
    Param("mount_yaw", 0.0, range=(-TWO_PI, TWO_PI), unit="rad",
          doc="scanner heading in the body frame, CCW positive"),
)
"""The geometry params of a laser scan, shared by every scan skill."""

BODY_PARAMS: tuple[Param, ...] = (
    Param("body_radius", 0.0, range=(0.0, 10.0), unit="m",
          doc="radius of the round body about the body origin (0: none)"),
    Param("body_half_length", 0.0, range=(0.0, 10.0), unit="m",
          doc="half the box body's extent along x, centred on the body origin (0: none)"),
    Param("body_half_width", 0.0, range=(0.0, 10.0), unit="m",
          doc="half the box body's extent along y, centred on the body origin (0: none)"),
)
"""The body outline: the union of a circle and a box, both centred on the body origin."""

BEAMS = Size("beams", doc="number of beams of the scan", range=(2, 4096))

_CLEARANCE_OUTPUTS = tuple(
    Port(name, unit="m", range=(0.0, math.inf),
         doc=f"clearance of the {label} (NaN: no beam with a measurement)")
    for name, label in (("front", "front sector, |bearing| ≤ 25°"),
                        ("front_left", "front-left sector, 25°…70°"),
                        ("left", "left sector, 70°…110°"),
                        ("front_right", "front-right sector, −70°…−25°"),
                        ("right", "right sector, −110°…−70°"),
                        ("rear", "rear sector, |bearing| ≥ 135°"),
                        ("nearest", "nearest obstacle over every beam")))

SECTORS_OUTPUT = Port("sectors", unit="m", range=(0.0, math.inf), shape=(len(NAMED_SECTORS),),
                      doc="the seven clearances above as one vector, in that order (for "
                          "sensing.clearance_fusion)")
_NAMED_OUTPUTS = _CLEARANCE_OUTPUTS + (SECTORS_OUTPUT,)


def floor_mod(value: float, divisor: float) -> float:
    """Python's float remainder, the sign of the divisor (what the C++ `floor_mod` computes).

    Args:
        value: dividend.
        divisor: divisor, ≠ 0.

    Returns:
        value − divisor·⌊value/divisor⌋, in [0, divisor) for divisor > 0.

    >>> floor_mod(-0.5, 2.0)
    1.5
    """
    return value % divisor


def in_sector(bearing: float, low: float, high: float) -> bool:
    """Tell whether a bearing lies in the closed sector running CCW from `low` to `high`.

    Args:
        bearing: direction [rad].
        low: the sector's first border [rad].
        high: its last border, reached CCW from `low` [rad]; high − low ≥ 2π: every bearing.

    Returns:
        True inside or within 1e-12 rad of a border.

    >>> r = math.radians
    >>> in_sector(r(-25.0), r(-25.0), r(25.0)), in_sector(r(180.0), r(135.0), r(225.0))
    (True, True)
    >>> in_sector(r(30.0), r(-25.0), r(25.0))
    False
    """
    if high - low >= TWO_PI - SECTOR_TOLERANCE:
        return True
    offset = floor_mod(bearing - low, TWO_PI)
    return (offset <= floor_mod(high - low, TWO_PI) + SECTOR_TOLERANCE
            or offset >= TWO_PI - SECTOR_TOLERANCE)


def body_extent(cosine: float, sine: float, radius: float, half_length: float,
                half_width: float) -> float:
    """Distance from the body origin to the outline along a direction (circle ∪ box) [m].

    Args:
        cosine: cos of the direction [1].
        sine: sin of the direction [1].
        radius: the circle's radius [m].
        half_length: half the box's extent along x [m].
        half_width: half the box's extent along y [m].

    Returns:
        max(radius, min(half_length/|cos|, half_width/|sin|)) [m].

    >>> body_extent(1.0, 0.0, 0.1, 0.3, 0.2), round(body_extent(0.6, 0.8, 0.0, 0.3, 0.2), 12)
    (0.3, 0.25)
    """
    box = math.inf
    if abs(cosine) > AXIS_TOLERANCE:
        box = half_length / abs(cosine)
    if abs(sine) > AXIS_TOLERANCE:
        box = min(box, half_width / abs(sine))
    return max(radius, box)


def beam_clearance(distance: float, cosine: float, sine: float, mount_x: float, mount_y: float,
                   extent: float) -> float:
    """Clearance of one beam: end point's distance from the origin minus the body's extent.

    Args:
        distance: the measured range r ≥ 0, or +inf for no echo [m].
        cosine: cos of the beam direction [1].
        sine: sin of the beam direction [1].
        mount_x: x of the beam's start in the body frame [m].
        mount_y: y of the beam's start in the body frame [m].
        extent: the body's extent along the beam [m].

    Returns:
        max(|mount + r·(cos, sin)| − extent, 0) [m]; +inf for an open beam.

    >>> beam_clearance(1.0, 1.0, 0.0, 0.2, 0.0, 0.25)
    0.95
    """
    if distance == math.inf:
        return math.inf
    x = mount_x + distance * cosine
    y = mount_y + distance * sine
    gap = math.sqrt(x * x + y * y) - extent
    return gap if gap > 0.0 else 0.0


class BeamDirections:
    """Directions φᵢ = start + i·increment of a scan's beams with their cos and sin, cached.

    Args:
        count: number of beams.

    >>> beams = BeamDirections(3)
    >>> beams.update(0.0, math.pi / 2), beams.update(0.0, math.pi / 2)
    (True, False)
    >>> [round(v, 12) for v in beams.cos]
    [1.0, 0.0, -1.0]
    """

    def __init__(self, count: int) -> None:
        self.count = count
        self.angles: list[float] = [0.0] * count
        self.cos: list[float] = [0.0] * count
        self.sin: list[float] = [0.0] * count
        self._key: tuple[float, float] | None = None

    def update(self, start: float, increment: float) -> bool:
        """Recompute the directions for `start`, `increment` [rad]; True when they changed."""
        key = (start, increment)
        if key == self._key:
            return False
        for index in range(self.count):
            angle = start + index * increment
            self.angles[index] = angle
            self.cos[index] = math.cos(angle)
            self.sin[index] = math.sin(angle)
        self._key = key
        return True


def nearest_of(clearances: Sequence[float], members: Sequence[int]) -> float:
    """The smallest of the clearances at `members` that is not NaN; NaN when none is.

    Args:
        clearances: the clearance of every beam, NaN for no measurement [m].
        members: the indices of the beams of one sector.

    Returns:
        the sector's clearance [m].

    >>> nearest_of([2.0, math.nan, 0.5, 1.0], (0, 1, 3)), nearest_of([math.nan], (0,)) != 0.0
    (1.0, True)
    """
    best = math.nan
    for index in members:
        value = clearances[index]
        # `not best <= value` also takes the first measurement while best is still NaN
        if not best <= value and value == value:
            best = value
    return best


class _ClearanceModule(Module):
    """Clearances of sectors of a scan, one loop over the beams; subclasses say the geometry.

    Pure Python on preallocated lists: its vector ports may be lists or numpy arrays, read
    and written by index, so a generated controller needs no numpy for it.
    """

    numpy_ports = False
    _size = "beams"

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})
        count = int(self.params[self._size])
        self._beams = BeamDirections(count)
        sectors = sum(1 for port in self.signature.outputs if not port.shape)
        self._mount_x = [0.0] * count
        self._mount_y = [0.0] * count
        self._extent = [0.0] * count
        self._members: list[tuple[int, ...]] = [()] * sectors
        self._clearance = [0.0] * count
        self._mask_key: tuple | None = None
        self._mount_key: tuple | None = None
        self._extent_key: tuple | None = None

    # geometry of the subclass -------------------------------------------------------------
    def _directions(self) -> tuple[float, float]:
        raise NotImplementedError

    def _sector_bounds(self) -> tuple[tuple[float, float], ...]:
        raise NotImplementedError

    def _mounts(self) -> tuple:
        """A key of the mount geometry; fills self._mount_x/_mount_y when it changes."""
        raise NotImplementedError

    # --------------------------------------------------------------------------------------
    def _refresh(self) -> None:
        p = self.params
        changed = self._beams.update(*self._directions())
        bounds = self._sector_bounds()
        if changed or bounds != self._mask_key:
            angles = self._beams.angles
            for row, (low, high) in enumerate(bounds):
                self._members[row] = tuple(index for index, angle in enumerate(angles)
                                           if in_sector(angle, low, high))
            self._mask_key = bounds
        self._mounts()
        body = (p["body_radius"], p["body_half_length"], p["body_half_width"])
        if changed or body != self._extent_key:
            for index in range(self._beams.count):
                self._extent[index] = body_extent(self._beams.cos[index], self._beams.sin[index],
                                                  *body)
            self._extent_key = body

    def step(self, inputs: Sequence, dt: float, outputs: MutableSequence) -> None:
        """Write the sector clearances [m] for input (ranges [m]), in output order."""
        self._refresh()
        ranges = inputs[0]
        beams, clearance = self._beams, self._clearance
        cos, sin, mount_x, mount_y, extent = (beams.cos, beams.sin, self._mount_x,
                                              self._mount_y, self._extent)
        for index in range(beams.count):
            distance = float(ranges[index])
            # NaN and negative ranges carry no measurement; huge ones overflow to inf as in C++
            clearance[index] = (beam_clearance(distance, cos[index], sin[index], mount_x[index],
                                               mount_y[index], extent[index])
                                if distance >= 0.0 else math.nan)
        sectors = outputs[len(self._members)] if len(outputs) > len(self._members) else None
        for k, members in enumerate(self._members):
            value = nearest_of(clearance, members)
            outputs[k] = value
            if sectors is not None:  # the `sectors` vector
                sectors[k] = value


class _LaserClearanceModule(_ClearanceModule):
    def _directions(self) -> tuple[float, float]:
        p = self.params
        return p["mount_yaw"] + p["first_angle"], p["angle_increment"]

    def _mounts(self) -> tuple:
        key = (self.params["mount_x"], self.params["mount_y"])
        if key != self._mount_key:
            self._mount_x[:] = [key[0]] * self._beams.count
            self._mount_y[:] = [key[1]] * self._beams.count
            self._mount_key = key
        return key


@register
class ScanClearances(_LaserClearanceModule):
    """The simulator's named sector clearances from a laser scan (see the module doc).

    >>> module = ScanClearances({"beams": 3, "first_angle": -0.1, "angle_increment": 0.1})
    >>> out = [0.0] * 7 + [[0.0] * 7]
    >>> module.step([[math.nan, 2.0, math.inf]], 0.02, out)
    >>> out[0], out[1], out[6]
    (2.0, nan, 2.0)
    """

    signature = Signature(
        name="sensing.scan_clearances",
        kind=SkillKind.SENSING,
        doc="Clearances of the named sectors (front, front_left, left, front_right, right, "
            "rear, nearest) from a laser scan: the smallest distance of a beam's end point "
            "from the body origin minus the body's extent along the beam, never below 0; NaN "
            "beams are ignored, a sector without a measurement gives NaN (book §3.4.4 laser "
            "scanner, eqs. 4.34–4.35 end points; sectors as in the simulator's readings).",
        inputs=(Port("ranges", unit="m", range=(0.0, math.inf), shape=("beams",),
                     doc=RANGES_DOC),),
        outputs=_NAMED_OUTPUTS,
        params=SCAN_PARAMS + BODY_PARAMS,
        sizes=(BEAMS,),
        python=f"{_MODULE}:ScanClearances",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::ScanClearancesModule",
    )

    def _sector_bounds(self) -> tuple[tuple[float, float], ...]:
        return tuple((low, high) for _, low, high in NAMED_SECTORS)


@register
class SectorClearance(_LaserClearanceModule):
    """Clearance of one custom sector, from_angle to to_angle CCW, from a laser scan.

    >>> module = SectorClearance({"beams": 4, "first_angle": 0.0, "angle_increment": 0.5,
    ...                           "from_angle": 0.4, "to_angle": 1.1})
    >>> out = [0.0]
    >>> module.step([[1.0, 3.0, 2.0, 0.5]], 0.02, out); out
    [2.0]
    """

    signature = Signature(
        name="sensing.sector_clearance",
        kind=SkillKind.SENSING,
        doc="Clearance of one sector, from from_angle counter-clockwise to to_angle (closed, "
            "bearings of the beams in the body frame), from a laser scan; NaN beams are "
            "ignored, a sector without a measurement gives NaN (book §3.4.4; clearance as in "
            "sensing.scan_clearances).",
        inputs=(Port("ranges", unit="m", range=(0.0, math.inf), shape=("beams",),
                     doc=RANGES_DOC),),
        outputs=(Port("clearance", unit="m", range=(0.0, math.inf),
                      doc="clearance of the sector (NaN: no beam with a measurement)"),),
        params=SCAN_PARAMS + BODY_PARAMS + (
            Param("from_angle", -math.radians(25.0), range=(-TWO_PI, TWO_PI), unit="rad",
                  doc="first border of the sector, body frame"),
            Param("to_angle", math.radians(25.0), range=(-TWO_PI, TWO_PI), unit="rad",
                  doc="last border, reached counter-clockwise from from_angle"),
        ),
        sizes=(BEAMS,),
        python=f"{_MODULE}:SectorClearance",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::SectorClearanceModule",
    )

    def _sector_bounds(self) -> tuple[tuple[float, float], ...]:
        return ((self.params["from_angle"], self.params["to_angle"]),)


@register
class RingClearances(_ClearanceModule):
    """The named sector clearances from a ring of radial sonars (see the module doc).

    >>> module = RingClearances({"count": 4, "ring_radius": 0.2, "body_radius": 0.25})
    >>> out = [0.0] * 7 + [[0.0] * 7]
    >>> module.step([[1.0, 2.0, 3.0, math.nan]], 0.02, out)
    >>> [round(v, 12) for v in out[:7]]
    [0.95, nan, 1.95, nan, nan, 2.95, 0.95]
    """

    signature = Signature(
        name="sensing.ring_clearances",
        kind=SkillKind.SENSING,
        doc="Clearances of the named sectors (front, front_left, left, front_right, right, "
            "rear, nearest) from a ring of count sonars evenly spaced on a circle of "
            "ring_radius, each beam radial; NaN readings are ignored, a sector without a "
            "measurement gives NaN (book §3.4.2 ultrasonic sensors; sectors as in the "
            "simulator's readings).",
        inputs=(Port("ranges", unit="m", range=(0.0, math.inf), shape=("count",),
                     doc="range of every sonar, sonar 0 first; NaN or negative: no "
                         "measurement, +inf: no echo"),),
        outputs=_NAMED_OUTPUTS,
        params=(
            Param("first_angle", 0.0, range=(-TWO_PI, TWO_PI), unit="rad",
                  doc="bearing of sonar 0 in the body frame, CCW positive"),
            Param("ring_radius", 0.2, range=(0.0, 10.0), unit="m",
                  doc="radius of the circle the sonars sit on, about the body origin"),
        ) + BODY_PARAMS,
        sizes=(Size("count", doc="number of sonars of the ring", range=(1, 256)),),
        python=f"{_MODULE}:RingClearances",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::RingClearancesModule",
    )

    _size = "count"

    def _directions(self) -> tuple[float, float]:
        return self.params["first_angle"], TWO_PI / self._beams.count

    def _sector_bounds(self) -> tuple[tuple[float, float], ...]:
        return tuple((low, high) for _, low, high in NAMED_SECTORS)

    def _mounts(self) -> tuple:
        key = (self.params["ring_radius"], self._beams.angles[0])
        if key != self._mount_key:
            radius = key[0]
            for index in range(self._beams.count):
                self._mount_x[index] = radius * self._beams.cos[index]
                self._mount_y[index] = radius * self._beams.sin[index]
            self._mount_key = key
        return key


def body_polar(distance: float, cosine: float, sine: float, mount_x: float,
               mount_y: float) -> tuple[float, float]:
    """Distance and bearing of a beam's end point from the body origin (L8's (rᵢ, φᵢ)).

    Args:
        distance: the measured range r ≥ 0, or +inf for no echo [m].
        cosine: cos of the beam direction [1].
        sine: sin of the beam direction [1].
        mount_x: x of the beam's start in the body frame [m].
        mount_y: y of the beam's start in the body frame [m].

    Returns:
        (|p| [m], atan2(p_y, p_x) [rad]); an open beam gives (+inf, its direction).

    >>> body_polar(1.0, 0.0, 1.0, 1.0, 0.0)
    (1.4142135623730951, 0.7853981633974483)
    """
    if distance == math.inf:
        return math.inf, math.atan2(sine, cosine)
    x = mount_x + distance * cosine
    y = mount_y + distance * sine
    return math.sqrt(x * x + y * y), math.atan2(y, x)


@register
class ScanSafetyFence(Module):
    """Obstacle cones of the safety fence graded on a laser scan (book §4.4.1, L8).

    >>> fence = ScanSafetyFence({"beams": 3, "first_angle": -0.5, "angle_increment": 0.5})
    >>> out = [0.0] * 3
    >>> fence.step([[3.0, 1.0, 3.0]], 0.02, out); out
    [1.0, 1.0, 1.0]
    >>> fence.step([[3.0, 0.4, 3.0]], 0.02, out); out
    [2.0, 0.4, 0.4]
    """

    numpy_ports = False

    signature = Signature(
        name="sensing.safety_fence",
        kind=SkillKind.SENSING,
        doc="Safety fence (book §4.4.1, catalogue L8): a scan point (r, φ), taken from the "
            "body origin, lies in the obstacle cone of reach r₀ when |φ| ≤ atan2(b, 2r₀); "
            "state 2 (emergency stop) when a point of the emergency cone is nearer than "
            "emergency_distance, else 1 (evade) when a point of the evade cone is nearer than "
            "evade_distance, else 0 (free); NaN beams are ignored, and without a measurement in "
            "a cone the state is NaN unless the emergency cone already demands a stop.",
        inputs=(Port("ranges", unit="m", range=(0.0, math.inf), shape=("beams",),
                     doc=RANGES_DOC),),
        outputs=(
            Port("state", unit="1", range=(0.0, 2.0),
                 doc="0 free, 1 evade, 2 emergency stop; NaN when a cone has no measurement"),
            Port("nearest_in_emergency_cone", unit="m", range=(0.0, math.inf),
                 doc="smallest distance r of a point in the emergency cone (NaN: none)"),
            Port("nearest_in_evade_cone", unit="m", range=(0.0, math.inf),
                 doc="smallest distance r of a point in the evade cone (NaN: none)"),
        ),
        params=SCAN_PARAMS + (
            Param("width", 0.6, range=(1e-3, 10.0), unit="m", doc="vehicle width b"),
            Param("emergency_distance", 0.5, range=(1e-3, 100.0), unit="m",
                  doc="r₀₁: brake when an obstacle in its cone is nearer"),
            Param("evade_distance", 1.5, range=(1e-3, 100.0), unit="m",
                  doc="r₀₂ > r₀₁: evade when an obstacle in its cone is nearer"),
        ),
        sizes=(BEAMS,),
        python=f"{_MODULE}:ScanSafetyFence",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::ScanSafetyFenceModule",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})
        self._beams = BeamDirections(int(self.params["beams"]))

    def step(self, inputs: Sequence[Sequence[float]], dt: float,
             outputs: MutableSequence[float]) -> None:
        """Write (state [1], nearest_in_emergency_cone [m], nearest_in_evade_cone [m])."""
        p = self.params
        beams = self._beams
        beams.update(p["mount_yaw"] + p["first_angle"], p["angle_increment"])
        emergency_reach, evade_reach = p["emergency_distance"], p["evade_distance"]
        emergency_half = cone_half_angle(p["width"], emergency_reach)
        evade_half = cone_half_angle(p["width"], evade_reach)
        mount_x, mount_y = p["mount_x"], p["mount_y"]
        nearest_emergency = nearest_evade = math.nan
        emergency = evade = False
        ranges = inputs[0]
        for index in range(beams.count):
            distance = float(ranges[index])
            if not distance >= 0.0:
                continue
            radius, bearing = body_polar(distance, beams.cos[index], beams.sin[index],
                                         mount_x, mount_y)
            magnitude = abs(bearing)
            if magnitude <= emergency_half:
                if not nearest_emergency <= radius:
                    nearest_emergency = radius
                if radius < emergency_reach:
                    emergency = True
            if magnitude <= evade_half:
                if not nearest_evade <= radius:
                    nearest_evade = radius
                if radius < evade_reach:
                    evade = True
        if emergency:
            state = 2.0
        elif math.isnan(nearest_emergency) or math.isnan(nearest_evade):
            state = math.nan
        else:
            state = 1.0 if evade else 0.0
        outputs[0] = state
        outputs[1] = nearest_emergency
        outputs[2] = nearest_evade


def nearer(first: float, second: float) -> float:
    """The smaller of two clearances, a NaN (no measurement) giving way to the other.

    >>> nearer(1.0, 2.0), nearer(math.nan, 2.0), nearer(math.nan, math.nan) != 0.0
    (1.0, 2.0, True)
    """
    if first != first:
        return second
    if second != second:
        return first
    return first if first <= second else second


@register
class ClearanceFusion(Module):
    """The nearer of two sensors' named clearances, sector by sector.

    Each sensor's `sectors` vector (sensing.scan_clearances, sensing.ring_clearances, or an
    earlier fusion) holds front, front_left, left, front_right, right, rear, nearest; a sector
    one sensor does not see (NaN) takes the other's clearance.

    >>> fusion = ClearanceFusion({})
    >>> out = [0.0] * 7 + [[0.0] * 7]
    >>> laser = [1.0, 2.0, 3.0, 2.5, 0.8, math.nan, 0.8]
    >>> sonar = [1.2, 1.5, math.nan, 2.0, 1.0, 0.6, 0.6]
    >>> fusion.step([laser, sonar], 0.02, out)
    >>> out[:7]
    [1.0, 1.5, 3.0, 2.0, 0.8, 0.6, 0.6]
    """

    numpy_ports = False

    signature = Signature(
        name="sensing.clearance_fusion",
        kind=SkillKind.SENSING,
        doc="The nearer of two sensors' clearances in every named sector (front, front_left, "
            "left, front_right, right, rear, nearest), so a laser ahead and a sonar ring all "
            "round give one set; a sector one sensor does not see (NaN) takes the other's, "
            "NaN only when neither measures it (book §3.4 range sensors combined).",
        inputs=(Port("first", unit="m", range=(0.0, math.inf), shape=(len(NAMED_SECTORS),),
                     doc="the `sectors` of one sensor's clearances"),
                Port("second", unit="m", range=(0.0, math.inf), shape=(len(NAMED_SECTORS),),
                     doc="the `sectors` of the other sensor's clearances")),
        outputs=_NAMED_OUTPUTS,
        python=f"{_MODULE}:ClearanceFusion",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::ClearanceFusionModule",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        super().__init__(params)

    def step(self, inputs: Sequence[Sequence[float]], dt: float,
             outputs: MutableSequence) -> None:
        """Write the fused clearances [m] and their `sectors` vector for (first, second)."""
        first, second, sectors = inputs[0], inputs[1], outputs[len(NAMED_SECTORS)]
        for k in range(len(NAMED_SECTORS)):
            value = nearer(float(first[k]), float(second[k]))
            outputs[k] = value
            sectors[k] = value

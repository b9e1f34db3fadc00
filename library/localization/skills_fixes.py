"""Absolute position fixes and visual odometry as network modules (book §4.3, §4.5.3–4.6).

`localization.three_bearings` fixes position and heading from bearings to three landmarks,
`localization.trilateration` the position from ranges to two, `localization.twin_laser_beacon`
distance, bearing and position from the pulses of a twin-laser beacon, `localization.gps_local`
converts a WGS-84 fix into local east-north-up coordinates, and `localization.visual_odometry`
integrates the planar rigid motion of matched ground-plane features. Each wraps the library's
functions (`landmarks`, `active_landmarks`, `gps`, `optical_flow`); their C++ counterparts
are in `ib2c/skills/fixes.hpp`. Angles are radians everywhere, also latitude and longitude.

A reading that cannot give a fix — a non-finite or out-of-domain input, a degenerate
geometry — writes NaN on the outputs it affects; nothing raises. Params are read each cycle.

>>> module = Trilateration({"landmark2_x": 4.0})
>>> out = [0.0, 0.0]
>>> module.step([5.0, math.sqrt(17.0), math.nan, math.nan], 0.02, out); out
[3.0, 4.0]
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

import numpy as np

from ib2c.library.kinematics.pose import body_to_world_velocity
from ib2c.library.localization.active_landmarks import (
    bearing_to_beacon,
    position_from_beacon,
    twin_laser_bearing,
    twin_laser_distance,
)
from ib2c.library.localization.gps import LocalTangentPlane, geodetic_to_ecef
from ib2c.library.localization.landmarks import circle_intersections, pose_from_three_bearings
from ib2c.library.localization.optical_flow import planar_motion, planar_point_motion
from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, Size, SkillKind
from ib2c.library.skill import Module

_MODULE = "ib2c.library.localization.skills_fixes"
_HEADER = "ib2c/skills/fixes.hpp"
_NAN = math.nan
_PI = math.pi
_COORDINATE = (-1e6, 1e6)
_ANGLE = (-_PI, _PI)


def _finite(*values: float) -> bool:
    """True when every value is finite."""
    return all(math.isfinite(v) for v in values)


def _landmark_params(count: int, defaults: Sequence[tuple[float, float]]) -> tuple[Param, ...]:
    """Params landmarkK_x, landmarkK_y [m] for K = 1 … count."""
    params = []
    for k in range(1, count + 1):
        x, y = defaults[k - 1]
        params += [Param(f"landmark{k}_x", x, range=_COORDINATE, unit="m",
                         doc=f"world x of landmark {k}"),
                   Param(f"landmark{k}_y", y, range=_COORDINATE, unit="m",
                         doc=f"world y of landmark {k}")]
    return tuple(params)


class _FixModule(Module):
    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})


@register
class ThreeBearings(_FixModule):
    """Position and heading from bearings to three landmarks (§4.5.3, corrected 4.40–4.58).

    Bearings are relative to the robot's heading, CCW positive. The outputs are NaN on the
    circle through the three landmarks (there both bearing circles coincide), within
    `min_angle` of the line through landmarks 1 and 2 or 2 and 3 (for collinear landmarks:
    on their common line, which is their "circle"), and for non-finite bearings.

    >>> module = ThreeBearings({"landmark1_x": 4.0, "landmark1_y": 0.0, "landmark2_x": 0.0,
    ...                         "landmark2_y": 4.0, "landmark3_x": -4.0, "landmark3_y": 0.0})
    >>> out = [0.0, 0.0, 0.0]
    >>> module.step([-math.pi / 2, 0.0, math.pi / 2], 0.02, out)
    >>> [round(v, 9) + 0.0 for v in out]
    [0.0, 0.0, 1.570796327]
    """

    signature = Signature(
        name="localization.three_bearings",
        kind=SkillKind.SENSING,
        doc="Robot position and heading from the bearings to three landmarks at known "
            "positions: the angle between two bearings puts the robot on a circle through "
            "the landmark pair (inscribed angle); the circles through landmarks 1, 2 and "
            "2, 3 meet in landmark 2 and the robot, which is landmark 2 mirrored across the "
            "line of the centres; heading θ = atan2(y₁ − y, x₁ − x) − α (book §4.5.3, "
            "eqs. 4.40–4.58 with the printed midpoints 4.42/4.43 and 4.52/4.53, the centre "
            "direction 4.46/4.47, b* 4.49 and R₂ 4.50 corrected, catalogue Appendix B "
            "erratum 15). NaN on the landmarks' circumcircle (circle centres closer than "
            "min_centre_distance), within min_angle of the line through a landmark pair, "
            "and for non-finite bearings.",
        inputs=(Port("bearing1", unit="rad", range=_ANGLE,
                     doc="bearing of landmark 1 relative to the heading, CCW positive; any "
                         "angle is accepted (differences are wrapped)"),
                Port("bearing2", unit="rad", range=_ANGLE, doc="bearing of landmark 2"),
                Port("bearing3", unit="rad", range=_ANGLE, doc="bearing of landmark 3")),
        outputs=(Port("x", unit="m", doc="robot x in the landmarks' world frame; NaN: no fix"),
                 Port("y", unit="m", doc="robot y in the world frame; NaN: no fix"),
                 Port("theta", unit="rad", range=_ANGLE,
                      doc="robot heading, CCW positive, wrapped to [−π, π]; NaN: no fix")),
        params=(*_landmark_params(3, ((0.0, 5.0), (5.0, 5.0), (5.0, 0.0))),
                Param("min_angle", 1e-6, range=(0.0, 0.5), unit="rad",
                      doc="an angle between two bearings nearer than this to 0 or π is "
                          "singular (robot on the line through the pair): NaN"),
                Param("min_centre_distance", 1e-6, range=(1e-12, 1e3), unit="m",
                      doc="circle centres nearer than this mean the robot is on the "
                          "landmarks' circumcircle: NaN; raise it to reject fixes that "
                          "bearing noise makes unreliable there")),
        python=f"{_MODULE}:ThreeBearings",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::ThreeBearingsModule",
    )

    def reset(self) -> None:
        """Allocate the landmark and bearing buffers (the module keeps no state)."""
        self._marks = np.zeros((3, 2))
        self._bearings = np.zeros(3)

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (x [m], y [m], theta [rad]) for inputs (bearing1, bearing2, bearing3 [rad])."""
        params = self.params
        x = y = theta = _NAN
        if _finite(inputs[0], inputs[1], inputs[2]):
            for k in range(3):
                self._marks[k, 0] = params[f"landmark{k + 1}_x"]
                self._marks[k, 1] = params[f"landmark{k + 1}_y"]
                self._bearings[k] = inputs[k]
            try:
                pose = pose_from_three_bearings(self._marks, self._bearings,
                                                params["min_centre_distance"],
                                                params["min_angle"])
            except ValueError:
                pass
            else:
                x, y, theta = float(pose[0]), float(pose[1]), float(pose[2])
        outputs[0], outputs[1], outputs[2] = x, y, theta


@register
class Trilateration(_FixModule):
    """Position from ranges to two landmarks (§4.5.4, 4.59 with R₁/R₂ swap fixed).

    The circles around the landmarks meet in two points mirrored across the line landmark 1
    → landmark 2. With a finite prior (both prior_x and prior_y) the one nearer the prior is
    taken; without (unconnected or NaN), the one on the side given by `side` (≥ 0: left of
    landmark 1 → landmark 2, < 0: right). Circles that miss each other by more than
    `range_tolerance` give NaN; up to it they are taken as touching (y′ = 0).

    >>> module = Trilateration({"landmark2_x": 4.0})
    >>> out = [0.0, 0.0]
    >>> module.step([5.0, math.sqrt(17.0), 2.0, -3.0], 0.02, out); out   # prior right of it
    [3.0, -4.0]
    """

    signature = Signature(
        name="localization.trilateration",
        kind=SkillKind.SENSING,
        doc="Robot position from the ranges to two landmarks at known positions: in the "
            "frame with origin landmark 1 and x′ toward landmark 2 (baseline L), "
            "x′ = (R₁² − R₂² + L²)/(2L) and y′ = ±√(R₁² − x′²) (book §4.5.4, eqs. 4.59–4.60 "
            "with the printed 4.59's swap of R₁ and R₂ corrected, catalogue Appendix B "
            "erratum 16). Of the two mirror solutions the one nearer a finite prior "
            "position is taken, else the one on the side `side` of landmark 1 → landmark 2. "
            "NaN when the circles miss each other by more than range_tolerance (no "
            "intersection), for a negative or non-finite range, and when the landmarks "
            "coincide.",
        inputs=(Port("range1", unit="m", range=(0.0, 1e6), doc="measured distance to "
                     "landmark 1"),
                Port("range2", unit="m", range=(0.0, 1e6), doc="measured distance to "
                     "landmark 2"),
                Port("prior_x", unit="m", default=_NAN,
                     doc="x of a prior position (odometry, last fix) choosing between the "
                         "mirror solutions; NaN or unconnected: use `side`"),
                Port("prior_y", unit="m", default=_NAN,
                     doc="y of the prior position; NaN or unconnected: use `side`")),
        outputs=(Port("x", unit="m", doc="robot x in the world frame; NaN: no fix"),
                 Port("y", unit="m", doc="robot y in the world frame; NaN: no fix")),
        params=(*_landmark_params(2, ((0.0, 0.0), (5.0, 0.0))),
                Param("side", 1.0, range=(-1.0, 1.0), unit="1",
                      doc="without a prior: ≥ 0 the solution left of landmark 1 → landmark "
                          "2, < 0 the one on the right; also breaks ties of the prior"),
                Param("range_tolerance", 0.0, range=(0.0, 1e3), unit="m",
                      doc="circles missing each other by up to this much (noisy ranges) "
                          "are taken as touching; beyond it the output is NaN")),
        python=f"{_MODULE}:Trilateration",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::TrilaterationModule",
    )

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (x [m], y [m]) for inputs (range1, range2, prior_x, prior_y [m])."""
        params = self.params
        range_1, range_2, prior_x, prior_y = inputs[0], inputs[1], inputs[2], inputs[3]
        x = y = _NAN
        if _finite(range_1, range_2) and range_1 >= 0.0 and range_2 >= 0.0:
            first = (params["landmark1_x"], params["landmark1_y"])
            second = (params["landmark2_x"], params["landmark2_y"])
            along_x, along_y = second[0] - first[0], second[1] - first[1]
            baseline = math.sqrt(along_x * along_x + along_y * along_y)
            gap = max(baseline - (range_1 + range_2), abs(range_1 - range_2) - baseline)
            if baseline > 0.0 and gap <= params["range_tolerance"]:
                left, right = circle_intersections(first, range_1, second, range_2)
                use_left = params["side"] >= 0.0
                if _finite(prior_x, prior_y):
                    left_x, left_y = left[0] - prior_x, left[1] - prior_y
                    right_x, right_y = right[0] - prior_x, right[1] - prior_y
                    to_left = left_x * left_x + left_y * left_y
                    to_right = right_x * right_x + right_y * right_y
                    if to_left != to_right:
                        use_left = to_left < to_right
                chosen = left if use_left else right
                x, y = float(chosen[0]), float(chosen[1])
        outputs[0], outputs[1] = x, y


@register
class TwinLaserBeacon(_FixModule):
    """Distance, bearing and robot position from a twin-laser beacon (§4.5.5, 4.61–4.62).

    Valid readings have 0 < twin_interval ≤ period/2 (the robot outside the twin beams) and
    0 ≤ twin_to_single_interval < period; others give NaN on every output. The bearing of
    the beacon relative to the robot needs the robot's heading and is NaN without it.

    >>> module = TwinLaserBeacon({"beacon_x": 1.0, "beacon_y": 2.0})
    >>> twin = 0.2 / math.pi * math.asin(0.1 / (2 * 5.0))        # 5 m away, 5 Hz
    >>> out = [0.0] * 5
    >>> module.step([0.2, twin, 0.1 - twin / 2, math.nan], 0.02, out)
    >>> [round(v, 9) for v in out[:4]], out[4]
    ([5.0, 1.570796327, 1.0, 7.0], nan)
    """

    signature = Signature(
        name="localization.twin_laser_beacon",
        kind=SkillKind.SENSING,
        doc="Artificial active landmark: a beacon whose two parallel lasers, `separation` "
            "apart, rotate with the measured period T while a single laser counter-rotates. "
            "The time T_Zw between the twin pulses gives the distance d = a/(2 sin(π·T_Zw/T)) "
            "(book §4.5.5, eq. 4.61 in its exact form; the printed one places π elsewhere and "
            "agrees only to first order, catalogue Appendix B erratum 17), the time T_Zw−E "
            "from the twin to the single pulse the robot's bearing in the beacon frame "
            "ω = π·(T_Zw−E + T_Zw/2)/T (eq. 4.62, π since the disks counter-rotate), and with "
            "the beacon's pose the robot position beacon + d·(cos(ψ₀ + ω), sin(ψ₀ + ω)). "
            "NaN for T_Zw outside (0, T/2], T_Zw−E outside [0, T) or non-finite readings; "
            "the ambiguous zones of fig. 4.26 are not detected.",
        inputs=(Port("period", unit="s", range=(1e-3, 10.0),
                     doc="measured rotation period T of the beacon (1/f)"),
                Port("twin_interval", unit="s", range=(0.0, 5.0),
                     doc="T_Zw, time between the two twin-laser pulses"),
                Port("twin_to_single_interval", unit="s", range=(0.0, 10.0),
                     doc="T_Zw−E, time from the twin pulses to the single-laser pulse"),
                Port("heading", unit="rad", range=_ANGLE, default=_NAN,
                     doc="robot heading in the world frame, for `bearing`; NaN or "
                         "unconnected: `bearing` is NaN")),
        outputs=(Port("distance", unit="m", range=(0.0, math.inf),
                      doc="distance d from the beacon's rotation axis; NaN: invalid reading"),
                 Port("beacon_bearing", unit="rad", range=_ANGLE,
                      doc="ω, direction of the robot in the beacon frame, wrapped to [−π, π]"),
                 Port("x", unit="m", doc="robot x in the world frame"),
                 Port("y", unit="m", doc="robot y in the world frame"),
                 Port("bearing", unit="rad", range=_ANGLE,
                      doc="bearing of the beacon relative to the robot heading, CCW "
                          "positive; NaN without a heading")),
        params=(Param("separation", 0.1, range=(1e-3, 10.0), unit="m",
                      doc="a, distance between the twin lasers (the forklift system's 100 mm)"),
                Param("beacon_x", 0.0, range=_COORDINATE, unit="m",
                      doc="world x of the beacon's rotation axis"),
                Param("beacon_y", 0.0, range=_COORDINATE, unit="m",
                      doc="world y of the beacon's rotation axis"),
                Param("beacon_heading", 0.0, range=(-2.0 * _PI, 2.0 * _PI), unit="rad",
                      doc="world direction of the beacon's zero bearing (where twin and "
                          "single beams coincide)")),
        python=f"{_MODULE}:TwinLaserBeacon",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::TwinLaserBeaconModule",
    )

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (distance [m], beacon_bearing [rad], x [m], y [m], bearing [rad]).

        Inputs are (period [s], twin_interval [s], twin_to_single_interval [s], heading [rad]).
        """
        params = self.params
        period, twin, single, heading = inputs[0], inputs[1], inputs[2], inputs[3]
        distance = beacon_bearing = x = y = bearing = _NAN
        if (_finite(period, twin, single) and period > 0.0 and 0.0 < twin <= 0.5 * period
                and 0.0 <= single < period):
            distance = twin_laser_distance(params["separation"], period, twin)
            omega = twin_laser_bearing(period, twin, single)
            beacon_bearing = math.remainder(omega, 2.0 * _PI)
            position = position_from_beacon((params["beacon_x"], params["beacon_y"]),
                                            params["beacon_heading"], distance, omega)
            x, y = float(position[0]), float(position[1])
            if math.isfinite(heading):
                bearing = bearing_to_beacon(params["beacon_heading"], omega, heading)
        outputs[0], outputs[1], outputs[2] = distance, beacon_bearing, x
        outputs[3], outputs[4] = y, bearing


@register
class GpsLocal(_FixModule):
    """WGS-84 latitude, longitude [rad] and height [m] → local east, north, up [m] (§4.6).

    The fix and the origin go through Earth-centred, Earth-fixed coordinates; their
    difference is rotated into the tangent plane at the origin. Latitude and longitude are
    radians like every angle of the library (convert degrees with `math.radians`); a
    latitude beyond ±π/2 — a degree value passed by mistake, mostly — or a non-finite input
    gives NaN.

    >>> module = GpsLocal({"origin_latitude": math.radians(49.44),
    ...                    "origin_longitude": math.radians(7.77)})
    >>> out = [0.0, 0.0, 0.0]
    >>> module.step([math.radians(49.44 + 1e-4), math.radians(7.77), 0.0], 1.0, out)
    >>> abs(round(out[0], 6)), round(out[1], 3), abs(out[2]) < 1e-4
    (0.0, 11.122, True)
    """

    signature = Signature(
        name="localization.gps_local",
        kind=SkillKind.SENSING,
        doc="Local tangent-plane coordinates of a GPS fix: geodetic (latitude, longitude, "
            "height) on the WGS-84 ellipsoid (a = 6378137 m, f = 1/298.257223563) to "
            "Earth-centred Earth-fixed coordinates, then east, north, up about the origin "
            "given by the params, for fusion with odometry (book §4.6; the ellipsoid and "
            "the tangent plane are standard geodesy, not in the book). Angles in rad. NaN "
            "for a non-finite input or a latitude outside [−π/2, π/2].",
        inputs=(Port("latitude", unit="rad", range=(-0.5 * _PI, 0.5 * _PI),
                     doc="geodetic latitude, north positive"),
                Port("longitude", unit="rad", range=_ANGLE,
                     doc="longitude, east positive; any angle (periodic)"),
                Port("height", unit="m", range=(-1e4, 1e5),
                     doc="height above the WGS-84 ellipsoid")),
        outputs=(Port("east", unit="m", doc="east of the origin in its tangent plane"),
                 Port("north", unit="m", doc="north of the origin in its tangent plane"),
                 Port("up", unit="m", doc="above the origin's tangent plane")),
        params=(Param("origin_latitude", 0.0, range=(-0.5 * _PI, 0.5 * _PI), unit="rad",
                      doc="geodetic latitude of the local frame's origin"),
                Param("origin_longitude", 0.0, range=_ANGLE, unit="rad",
                      doc="longitude of the local frame's origin"),
                Param("origin_height", 0.0, range=(-1e4, 1e5), unit="m",
                      doc="ellipsoidal height of the local frame's origin")),
        python=f"{_MODULE}:GpsLocal",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::GpsLocalModule",
    )

    def reset(self) -> None:
        """Forget the cached tangent plane (rebuilt when the origin params change)."""
        self._origin: tuple[float, float, float] | None = None
        self._plane: LocalTangentPlane | None = None

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (east, north, up [m]) for inputs (latitude [rad], longitude [rad], height [m])."""
        params = self.params
        origin = (params["origin_latitude"], params["origin_longitude"], params["origin_height"])
        if self._plane is None or origin != self._origin:
            self._plane = LocalTangentPlane(*origin)
            self._origin = origin
        latitude, longitude, height = inputs[0], inputs[1], inputs[2]
        east = north = up = _NAN
        if _finite(latitude, longitude, height) and abs(latitude) <= 0.5 * _PI:
            enu = self._plane.ecef_to_enu(geodetic_to_ecef(latitude, longitude, height))
            east, north, up = float(enu[0]), float(enu[1]), float(enu[2])
        outputs[0], outputs[1], outputs[2] = east, north, up


@register
class VisualOdometry(_FixModule):
    """Pose from the planar rigid motion of matched features between frames (§4.3, L7).

    Each cycle the features matched between the previous and the current frame (a NaN
    coordinate marks a slot without a match) that agree with an optional wheel-odometry
    prediction give the least-squares motion increment; the pose integrates it and holds
    in cycles without a fit. `reset()` returns to the origin.

    >>> import numpy as np
    >>> module = VisualOdometry({"features": 3})
    >>> a = np.array([[2.0, 0.0], [0.0, 1.0], [1.0, -1.0]])
    >>> b = np.array([planar_point_motion(0.5, 0.0, 0.1, x, y) for x, y in a])
    >>> out = [0.0] * 7
    >>> nan = math.nan
    >>> module.step([a[:, 0], a[:, 1], b[:, 0], b[:, 1], nan, nan, nan], 0.1, out)
    >>> module.step([a[:, 0], a[:, 1], b[:, 0], b[:, 1], nan, nan, nan], 0.1, out)
    >>> [round(v, 9) + 0.0 for v in out]
    [0.5, 0.0, 0.1, 0.997502083, 0.049916708, 0.2, 3.0]
    """

    signature = Signature(
        name="localization.visual_odometry",
        kind=SkillKind.SENSING,
        doc="Visual odometry: the motion increment of the robot from feature points matched "
            "between two consecutive frames (stereo points in the robot frame, projected onto "
            "the ground plane), minimising e² = (1/N)·Σ‖bᵢ − (R·aᵢ + T)‖² (book §4.3, eqs. "
            "4.32–4.33 with 4.33's stray 'L −' and missing square corrected, catalogue "
            "Appendix B erratum 13) for a rotation about the vertical axis, in closed form: "
            "dθ = −atan2(Σ a′×b′, Σ a′·b′) of the centred points, (dx, dy) = ā − R(dθ)·b̄. "
            "The planar form replaces the library's 3-D SVD (Kabsch) because a ground "
            "vehicle turns about the vertical axis only and the closed form repeats exactly "
            "in C++. Features deviating from a wheel-odometry prediction by more than "
            "outlier_threshold are dropped first (§4.3). The pose integrates the increments "
            "(heading not wrapped) and holds in a cycle without a fit (fewer than "
            "min_features usable features, or all at one point), whose increment is NaN.",
        inputs=(Port("previous_x", unit="m", shape=("features",),
                     doc="feature x (forward) in the previous robot frame; NaN: no match"),
                Port("previous_y", unit="m", shape=("features",),
                     doc="feature y (left) in the previous robot frame; NaN: no match"),
                Port("current_x", unit="m", shape=("features",),
                     doc="the same feature's x in the current robot frame; NaN: no match"),
                Port("current_y", unit="m", shape=("features",),
                     doc="the same feature's y in the current robot frame; NaN: no match"),
                Port("predicted_dx", unit="m", default=_NAN,
                     doc="forward motion predicted by wheel odometry, previous frame; NaN or "
                         "unconnected (any of the three): no outlier filter"),
                Port("predicted_dy", unit="m", default=_NAN,
                     doc="leftward motion predicted by wheel odometry, previous frame"),
                Port("predicted_dtheta", unit="rad", default=_NAN,
                     doc="heading change predicted by wheel odometry")),
        outputs=(Port("dx", unit="m", doc="forward motion this cycle, previous frame; NaN: "
                      "no fit"),
                 Port("dy", unit="m", doc="leftward motion this cycle; NaN: no fit"),
                 Port("dtheta", unit="rad", range=_ANGLE,
                      doc="heading change this cycle, CCW positive; NaN: no fit"),
                 Port("x", unit="m", doc="integrated x since the reset"),
                 Port("y", unit="m", doc="integrated y since the reset"),
                 Port("theta", unit="rad", doc="integrated heading since the reset, not "
                      "wrapped"),
                 Port("features_used", unit="1", range=(0.0, 4096.0),
                      doc="features matched and passing the outlier filter this cycle")),
        params=(Param("outlier_threshold", 0.2, range=(0.0, math.inf), unit="m",
                      doc="largest distance of a current point from its predicted position "
                          "(used only with a finite prediction); inf keeps all"),
                Param("min_features", 2.0, range=(2.0, 4096.0), unit="1",
                      doc="fewest usable features for a fit")),
        sizes=(Size("features", doc="number of feature slots per frame", range=(2, 4096)),),
        python=f"{_MODULE}:VisualOdometry",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::VisualOdometryModule",
    )

    def reset(self) -> None:
        """Return to the origin."""
        self._x = self._y = self._theta = 0.0

    def step(self, inputs: Sequence, dt: float, outputs: MutableSequence[float]) -> None:
        """Write (dx, dy [m], dtheta [rad], x, y [m], theta [rad], features_used [1]).

        Inputs are the vectors previous_x, previous_y, current_x, current_y [m] and the
        prediction predicted_dx, predicted_dy [m], predicted_dtheta [rad].
        """
        params = self.params
        previous_x, previous_y = inputs[0].tolist(), inputs[1].tolist()
        current_x, current_y = inputs[2].tolist(), inputs[3].tolist()
        predicted_dx, predicted_dy, predicted_dtheta = inputs[4], inputs[5], inputs[6]
        predicted = _finite(predicted_dx, predicted_dy, predicted_dtheta)
        limit = params["outlier_threshold"] * params["outlier_threshold"]
        previous: list[tuple[float, float]] = []
        current: list[tuple[float, float]] = []
        for before_x, before_y, after_x, after_y in zip(previous_x, previous_y, current_x,
                                                        current_y, strict=True):
            if not _finite(before_x, before_y, after_x, after_y):
                continue
            if predicted:
                expected_x, expected_y = planar_point_motion(
                    predicted_dx, predicted_dy, predicted_dtheta, before_x, before_y)
                error_x, error_y = after_x - expected_x, after_y - expected_y
                if not error_x * error_x + error_y * error_y <= limit:
                    continue
            previous.append((before_x, before_y))
            current.append((after_x, after_y))
        dx = dy = dtheta = _NAN
        if len(previous) >= params["min_features"]:
            try:
                dx, dy, dtheta = planar_motion(previous, current)
            except ValueError:
                dx = dy = dtheta = _NAN
            if _finite(dx, dy, dtheta):
                world_x, world_y = body_to_world_velocity(self._theta, dx, dy)
                self._x += world_x
                self._y += world_y
                self._theta += dtheta
            else:  # coordinates so large that the sums overflow: no fit either
                dx = dy = dtheta = _NAN
        outputs[0], outputs[1], outputs[2] = dx, dy, dtheta
        outputs[3], outputs[4], outputs[5] = self._x, self._y, self._theta
        outputs[6] = float(len(previous))

"""Range-sensor modules for networks: infrared, ultrasonic and laser ranges, scan points.

`sensing.infrared_range` converts the spot position of a triangulating infrared sensor into
a range (book §3.4.1), `sensing.sonar_range` and `sensing.sonar_ring` the echo time of
ultrasound (§3.4.2) with the speed of sound of the measured air temperature, and
`sensing.laser_range` the round-trip time of a light pulse (§3.4.4). `sensing.scan_points`
turns a laser scan into Cartesian points in the body frame (§3.4.4 with eqs. 4.34–4.35).

Conventions shared by the range modules: a reading at or beyond `max_range` means that the
sensor saw nothing (the Polaroid sonar and the Sick scanner report their maximum on a miss),
so the range is +inf; a non-finite or negative input gives NaN. Params are read each cycle;
nothing allocates per cycle except numpy's temporaries in `sensing.scan_points`.

>>> module = SonarRange({})
>>> out = [0.0]
>>> module.step([0.02, 20.0], 0.02, out); round(out[0], 12)
3.4342
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

import numpy as np

from ib2c.library.registry import register
from ib2c.library.sensing.infrared import triangulation_range
from ib2c.library.sensing.laser import range_from_pulse_time, scan_to_points
from ib2c.library.sensing.ultrasonic import range_from_time_of_flight, speed_of_sound
from ib2c.library.signature import Param, Port, Signature, Size, SkillKind
from ib2c.library.skill import Module

_MODULE = "ib2c.library.sensing.skills_ranges"
_HEADER = "ib2c/skills/sensing_modules.hpp"
_NAN = math.nan
_INF = math.inf
_RANGE = (0.0, math.inf)
_TEMPERATURE = Port("temperature", unit="degC", range=(-50.0, 80.0), default=20.0,
                    doc="air temperature; 20 °C when not connected")


def _sonar_max_range(default: float) -> Param:
    return Param("max_range", default, range=(0.01, 100.0), unit="m",
                 doc="farthest range; a reading at or beyond it is no echo (+inf)")


class _RangeModule(Module):
    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})


def sonar_range(time_of_flight: float, speed: float, max_range: float) -> float:
    """Range L = c·t/2 of one echo, with the module conventions for misses and bad input.

    Args:
        time_of_flight: round-trip time t_L [s].
        speed: speed of sound c [m/s].
        max_range: farthest range [m].

    Returns:
        The range [m]; +inf at or beyond `max_range`, NaN for a non-finite or negative time
        or a speed that is not finite and positive.

    >>> sonar_range(0.02, 340.0, 10.5), sonar_range(0.1, 330.0, 10.5), sonar_range(-1.0, 330.0, 1)
    (3.4, inf, nan)
    """
    if not (math.isfinite(time_of_flight) and time_of_flight >= 0.0 and math.isfinite(speed)
            and speed > 0.0):
        return _NAN
    distance = range_from_time_of_flight(time_of_flight, speed)
    return _INF if distance >= max_range else distance


@register
class InfraredRange(_RangeModule):
    """Range d = f·l/x of a triangulating (Sharp-type) infrared sensor.

    x ≤ 0 (no spot) and ranges at or beyond `max_range` give +inf; a non-finite x gives
    NaN. Below the sensor's minimum range the real output folds back and reads like a farther
    object; one reading cannot tell, so that is left to the sensor's placement.

    >>> out = [0.0]
    >>> InfraredRange({}).step([0.5e-3], 0.02, out); round(out[0], 12)
    0.4
    """

    signature = Signature(
        name="sensing.infrared_range",
        kind=SkillKind.SENSING,
        doc="Range of a triangulating infrared sensor from the spot position on its "
            "detector, d = f·l/x (book §3.4.1); no spot (x ≤ 0) or a range at or beyond "
            "max_range is +inf, a non-finite x NaN.",
        inputs=(Port("spot_position", unit="m",
                     doc="offset x of the echo spot on the position-sensitive detector"),),
        outputs=(Port("range", unit="m", range=_RANGE, doc="distance to the object, +inf: none"),),
        params=(
            Param("focal_length", 0.01, range=(1e-4, 0.1), unit="m", doc="lens focal length f"),
            Param("baseline", 0.02, range=(1e-3, 0.5), unit="m",
                  doc="distance l between emitter and detector"),
            Param("max_range", 0.8, range=(0.01, 10.0), unit="m",
                  doc="farthest reliable range; at or beyond it nothing is seen (+inf)"),
        ),
        python=f"{_MODULE}:InfraredRange",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::InfraredRangeModule",
    )

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (range [m]) for input (spot_position [m])."""
        spot = inputs[0]
        if not math.isfinite(spot):
            outputs[0] = _NAN
            return
        distance = triangulation_range(spot, self.params["focal_length"],
                                       self.params["baseline"])
        outputs[0] = _INF if distance >= self.params["max_range"] else distance


@register
class SonarRange(_RangeModule):
    """Range L = c(T)·t/2 of an ultrasonic echo, c(T) = 331.3 + 0.606·T m/s.

    The book's constant c = 330 m/s is the speed at about −2 °C; at room temperature it reads
    4 % short, so the speed follows the air temperature (catalogue S9).

    >>> out = [0.0]
    >>> SonarRange({}).step([0.02, 0.0], 0.02, out); round(out[0], 12)
    3.313
    """

    signature = Signature(
        name="sensing.sonar_range",
        kind=SkillKind.SENSING,
        doc="Range of an ultrasonic sensor from the echo's round-trip time, L = c·t/2 with "
            "the speed of sound of the air temperature, c = 331.3 + 0.606·T m/s instead of "
            "the book's constant 330 m/s (book §3.4.2; catalogue S9); a range at or beyond "
            "max_range is no echo (+inf), a non-finite or negative time NaN.",
        inputs=(Port("time_of_flight", unit="s", doc="round-trip time of the echo"),
                _TEMPERATURE),
        outputs=(Port("range", unit="m", range=_RANGE, doc="distance to the echo, +inf: none"),),
        params=(_sonar_max_range(10.5),),
        python=f"{_MODULE}:SonarRange",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::SonarRangeModule",
    )

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (range [m]) for inputs (time_of_flight [s], temperature [°C])."""
        outputs[0] = sonar_range(inputs[0], speed_of_sound(inputs[1]), self.params["max_range"])


@register
class SonarRing(_RangeModule):
    """The ranges of a ring of ultrasonic sensors, each as `sensing.sonar_range`.

    >>> out = [np.zeros(3)]
    >>> SonarRing({"count": 3}).step([np.array([0.01, 0.2, np.nan]), 20.0], 0.02, out)
    >>> out[0].round(12).tolist()
    [1.7171, inf, nan]
    """

    signature = Signature(
        name="sensing.sonar_ring",
        kind=SkillKind.SENSING,
        doc="Ranges of a ring of ultrasonic sensors from their echo times, each L = c·t/2 "
            "with c = 331.3 + 0.606·T m/s of the one air temperature (book §3.4.2; catalogue "
            "S9); at or beyond max_range +inf, a non-finite or negative time NaN.",
        inputs=(Port("times_of_flight", unit="s", shape=("count",),
                     doc="round-trip time of every sensor's echo"),
                _TEMPERATURE),
        outputs=(Port("ranges", unit="m", range=_RANGE, shape=("count",),
                      doc="distance of every sensor's echo, +inf: none"),),
        params=(_sonar_max_range(10.5),),
        sizes=(Size("count", doc="number of sensors", range=(1, 64)),),
        python=f"{_MODULE}:SonarRing",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::SonarRingModule",
    )

    def step(self, inputs: Sequence, dt: float, outputs: MutableSequence) -> None:
        """Write (ranges [m]) for inputs (times_of_flight [s], temperature [°C])."""
        times, ranges = inputs[0], outputs[0]
        speed = speed_of_sound(inputs[1])
        max_range = self.params["max_range"]
        for k in range(len(ranges)):
            ranges[k] = sonar_range(float(times[k]), speed, max_range)


@register
class LaserRange(_RangeModule):
    """Range R = c·t/2 of a laser pulse, c the speed of light.

    >>> out = [0.0]
    >>> LaserRange({}).step([20e-9], 0.02, out); round(out[0], 9)
    2.99792458
    """

    signature = Signature(
        name="sensing.laser_range",
        kind=SkillKind.SENSING,
        doc="Range of a pulsed laser from the round-trip time of its pulse, R = c·t/2 "
            "(book §3.4.4); at or beyond max_range no target (+inf), a non-finite or "
            "negative time NaN.",
        inputs=(Port("time_of_flight", unit="s", doc="round-trip time of the pulse"),),
        outputs=(Port("range", unit="m", range=_RANGE, doc="distance to the target, +inf: none"),),
        params=(Param("max_range", 8.0, range=(0.1, 1000.0), unit="m",
                      doc="farthest range (Sick: 8, 16, 32 or 80 m); at or beyond it no "
                          "target (+inf)"),),
        python=f"{_MODULE}:LaserRange",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::LaserRangeModule",
    )

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (range [m]) for input (time_of_flight [s])."""
        time_of_flight = inputs[0]
        if not (math.isfinite(time_of_flight) and time_of_flight >= 0.0):
            outputs[0] = _NAN
            return
        distance = range_from_pulse_time(time_of_flight)
        outputs[0] = _INF if distance >= self.params["max_range"] else distance


@register
class ScanPoints(_RangeModule):
    """Points of a laser scan in the body frame.

    Beam i points at φ_i = first_angle + i·angle_increment in the scanner frame, its point is
    (r_i cos φ_i, r_i sin φ_i) there (eqs. 4.34–4.35) and the scanner's mount pose
    (x_m, y_m, ψ_m) moves it into the body frame: x = x_m + cos ψ_m·p_x − sin ψ_m·p_y,
    y = y_m + sin ψ_m·p_x + cos ψ_m·p_y. A range that is non-finite, negative or not nearer
    than `max_range` (a miss, which the scanner reports as its maximum) gives a NaN point.

    >>> module = ScanPoints({"beams": 3, "first_angle": -math.pi / 2,
    ...                      "angle_increment": math.pi / 2, "mount_x": 0.5})
    >>> out = [np.zeros(3), np.zeros(3)]
    >>> module.step([np.array([1.0, 2.0, 8.0])], 0.02, out)
    >>> out[0].round(12).tolist(), out[1].round(12).tolist()
    ([0.5, 2.5, nan], [-1.0, 0.0, nan])
    """

    signature = Signature(
        name="sensing.scan_points",
        kind=SkillKind.SENSING,
        doc="Cartesian points of a laser scan in the body frame: beam i at first_angle + "
            "i·angle_increment, (r cos φ, r sin φ) in the scanner frame (book §3.4.4, "
            "eqs. 4.34–4.35) moved by the scanner's mount pose; a non-finite or negative "
            "range, or one at or beyond max_range (a miss), gives a NaN point.",
        inputs=(Port("ranges", unit="m", shape=("beams",),
                     doc="range of every beam, first beam first"),),
        outputs=(Port("x", unit="m", shape=("beams",), doc="body-frame x of every beam's point"),
                 Port("y", unit="m", shape=("beams",), doc="body-frame y of every beam's point")),
        params=(
            Param("first_angle", -0.5 * math.pi, range=(-2.0 * math.pi, 2.0 * math.pi),
                  unit="rad", doc="direction of the first beam in the scanner frame"),
            Param("angle_increment", math.pi / 360.0, range=(-math.pi, math.pi), unit="rad",
                  doc="angle from one beam to the next, CCW positive"),
            Param("mount_x", 0.0, range=(-10.0, 10.0), unit="m",
                  doc="scanner position along body x"),
            Param("mount_y", 0.0, range=(-10.0, 10.0), unit="m",
                  doc="scanner position along body y"),
            Param("mount_yaw", 0.0, range=(-math.pi, math.pi), unit="rad",
                  doc="scanner x axis relative to body x, CCW positive"),
            Param("max_range", 8.0, range=(0.1, 1000.0), unit="m",
                  doc="ranges at or beyond it are misses (NaN points)"),
        ),
        sizes=(Size("beams", doc="number of beams", range=(1, 4096)),),
        python=f"{_MODULE}:ScanPoints",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::ScanPointsModule",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        beams = int(params["beams"])
        self._index = np.arange(beams, dtype=float)
        self._angles = np.empty(beams)
        self._ranges = np.empty(beams)
        self._points = np.empty((beams, 2))
        self._scratch = np.empty(beams)
        self._invalid = np.empty(beams, dtype=bool)
        self._test = np.empty(beams, dtype=bool)
        super().__init__(params)

    def step(self, inputs: Sequence[np.ndarray], dt: float,
             outputs: MutableSequence[np.ndarray]) -> None:
        """Write (x, y) [m] of every beam for input (ranges [m])."""
        ranges, x, y = inputs[0], outputs[0], outputs[1]
        np.multiply(self._index, self.params["angle_increment"], out=self._angles)
        self._angles += self.params["first_angle"]
        invalid, test = self._invalid, self._test
        np.isfinite(ranges, out=invalid)
        np.greater_equal(ranges, 0.0, out=test)
        invalid &= test
        np.less(ranges, self.params["max_range"], out=test)
        invalid &= test
        np.logical_not(invalid, out=invalid)
        # Misses become zero ranges first so that no inf·0 arises, then NaN points.
        np.copyto(self._ranges, ranges)
        self._ranges[invalid] = 0.0
        scan_to_points(self._ranges, self._angles, out=self._points)
        cosine = math.cos(self.params["mount_yaw"])
        sine = math.sin(self.params["mount_yaw"])
        scan_x, scan_y = self._points[:, 0], self._points[:, 1]
        np.multiply(scan_x, cosine, out=x)
        np.multiply(scan_y, sine, out=self._scratch)
        x -= self._scratch
        x += self.params["mount_x"]
        np.multiply(scan_x, sine, out=y)
        np.multiply(scan_y, cosine, out=self._scratch)
        y += self._scratch
        y += self.params["mount_y"]
        x[invalid] = _NAN
        y[invalid] = _NAN

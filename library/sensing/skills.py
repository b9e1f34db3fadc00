"""Sensing modules for networks: wheel encoders, magnetic compass and inclinometer.

`sensing.encoder_speed` differentiates a cumulative tick count over the module's cycle and
`sensing.encoder_distance` turns it into the wheel angle and the distance rolled since the
reset (book §3.2.1); the first finite count after a reset is the reference.
`sensing.compass_heading` turns the horizontal magnetic field in the body frame into a heading
relative to true north (§3.2.2) and `sensing.inclinometer` the static specific force into
roll and pitch (§3.2.3). Params are read each cycle, so live tuning takes effect at once;
nothing allocates per cycle. A non-finite reading gives NaN on every output it feeds; a
counter module keeps its reference and the time since it, so the next finite count measures
across the gap.

>>> module = EncoderSpeed({"ticks_per_revolution": 100, "wheel_radius": 0.5})
>>> out = [0.0, 0.0]
>>> module.step([0.0], 0.1, out); module.step([10.0], 0.1, out); [round(v, 9) for v in out]
[6.283185307, 3.141592654]
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library.registry import register
from ib2c.library.sensing.compass import heading_from_field, true_heading_from_magnetic
from ib2c.library.sensing.encoder import ticks_to_angle, ticks_to_distance
from ib2c.library.sensing.inclinometer import tilt_from_specific_force
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import Module

_MODULE = "ib2c.library.sensing.skills"
_HEADER = "ib2c/skills/sensing.hpp"
_MODULES_HEADER = "ib2c/skills/sensing_modules.hpp"
TWO_PI = 2.0 * math.pi
_NAN = math.nan
_ENCODER = (
    Param("ticks_per_revolution", 4096.0, range=(1.0, 1e7), unit="1",
          doc="counts per wheel revolution after decoding"),
    Param("wheel_radius", 0.1, range=(1e-3, 5.0), unit="m", doc="wheel radius"),
)


class _SensingModule(Module):
    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})


@register
class EncoderSpeed(_SensingModule):
    """Wheel spin rate 2π·Δn/(n₀·Δt) and rim speed r·ω from a cumulative tick count.

    The first finite count after a reset only stores the reference and reports zero. A
    non-finite count reports NaN and is skipped: the next finite count is differenced
    against the last finite one over the whole time since it.

    >>> module = EncoderSpeed({})
    >>> out = [0.0, 0.0]
    >>> module.step([5.0], 0.02, out); out
    [0.0, 0.0]
    >>> module.step([float("nan")], 0.02, out); out
    [nan, nan]
    """

    signature = Signature(
        name="sensing.encoder_speed",
        kind=SkillKind.SENSING,
        doc="Wheel spin rate and rim speed from a cumulative encoder count, differentiated "
            "over the module's cycle (book §3.2.1, s = 2π·r·n/n₀); a non-finite count gives "
            "NaN and the next finite one is differenced over the time since the last.",
        inputs=(Port("ticks", unit="1", doc="cumulative encoder count"),),
        outputs=(Port("wheel_speed", unit="rad/s", doc="wheel spin rate"),
                 Port("speed", unit="m/s", doc="speed of the wheel rim over the ground")),
        params=_ENCODER,
        python=f"{_MODULE}:EncoderSpeed",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::EncoderSpeedModule",
    )

    def reset(self) -> None:
        """Forget the reference count."""
        self._previous = 0.0
        self._elapsed = 0.0
        self._started = False

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (wheel_speed [rad/s], speed [m/s]) for input (ticks [1])."""
        ticks = inputs[0]
        self._elapsed += dt
        if not math.isfinite(ticks):
            outputs[0] = _NAN
            outputs[1] = _NAN
            return
        if self._started and self._elapsed > 0.0:
            wheel_speed = TWO_PI * (ticks - self._previous) / (
                self.params["ticks_per_revolution"] * self._elapsed)
        else:
            wheel_speed = 0.0
        outputs[0] = wheel_speed
        outputs[1] = self.params["wheel_radius"] * wheel_speed
        self._previous = ticks
        self._elapsed = 0.0
        self._started = True


@register
class EncoderDistance(_SensingModule):
    """Wheel angle 2π·n/n₀ and distance s = 2π·r·n/n₀ rolled since the reset.

    n counts from the first finite reading after a reset, so the module is a trip meter
    that a reset zeroes; a non-finite count gives NaN and keeps the reference.

    >>> module = EncoderDistance({"ticks_per_revolution": 100, "wheel_radius": 0.5})
    >>> out = [0.0, 0.0]
    >>> module.step([20.0], 0.02, out); module.step([45.0], 0.02, out)
    >>> [round(v, 12) for v in out]
    [1.570796326795, 0.785398163397]
    """

    signature = Signature(
        name="sensing.encoder_distance",
        kind=SkillKind.SENSING,
        doc="Wheel angle 2π·n/n₀ and distance rolled 2π·r·n/n₀ from a cumulative encoder "
            "count, n counted from the first finite reading after the reset (book §3.2.1); "
            "a non-finite count gives NaN.",
        inputs=(Port("ticks", unit="1", doc="cumulative encoder count"),),
        outputs=(Port("wheel_angle", unit="rad", doc="wheel angle turned since the reset"),
                 Port("distance", unit="m",
                      doc="distance the wheel rim rolled since the reset, backwards negative")),
        params=_ENCODER,
        python=f"{_MODULE}:EncoderDistance",
        cpp_header=_MODULES_HEADER,
        cpp_class="ib2c::skills::EncoderDistanceModule",
    )

    def reset(self) -> None:
        """Forget the reference count."""
        self._reference = 0.0
        self._started = False

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (wheel_angle [rad], distance [m]) for input (ticks [1])."""
        ticks = inputs[0]
        if not math.isfinite(ticks):
            outputs[0] = _NAN
            outputs[1] = _NAN
            return
        if not self._started:
            self._reference = ticks
            self._started = True
        counted = ticks - self._reference
        outputs[0] = ticks_to_angle(counted, self.params["ticks_per_revolution"])
        outputs[1] = ticks_to_distance(counted, self.params["ticks_per_revolution"],
                                       self.params["wheel_radius"])


@register
class CompassHeading(_SensingModule):
    """Heading ψ = wrap(−atan2(B_y − h_y, B_x − h_x) − δ) from a two-axis magnetometer.

    The hard-iron field (h_x, h_y) of the vehicle is subtracted in the body frame, the field
    direction gives the yaw relative to magnetic north and the declination δ (positive east)
    turns it into the yaw relative to true north, CCW positive. The vehicle is assumed level
    (no tilt compensation). A non-finite component, or a corrected field of exactly zero,
    gives NaN.

    >>> module = CompassHeading({"declination": math.radians(2.0)})
    >>> out = [0.0, 0.0]
    >>> angle = math.radians(-32.0)
    >>> module.step([20e-6 * math.cos(angle), 20e-6 * math.sin(angle)], 0.02, out)
    >>> round(math.degrees(out[0]), 9), round(out[1] * 1e6, 9)
    (30.0, 20.0)
    """

    signature = Signature(
        name="sensing.compass_heading",
        kind=SkillKind.SENSING,
        doc="True heading from the horizontal magnetic field in the body frame of a level "
            "vehicle: hard-iron offsets subtracted, ψ = −atan2(B_y, B_x) − declination, "
            "wrapped into (−π, π] (book §3.2.2 flux-gate compass; formula from the "
            "catalogue, S3).",
        inputs=(Port("field_x", unit="T", doc="field component along the body x axis (forward)"),
                Port("field_y", unit="T", doc="field component along the body y axis (left)")),
        outputs=(Port("heading", unit="rad", range=(-math.pi, math.pi),
                      doc="yaw relative to true north, CCW positive, in (−π, π]"),
                 Port("field_strength", unit="T", range=(0.0, math.inf),
                      doc="magnitude of the corrected horizontal field (disturbance check)")),
        params=(
            Param("hard_iron_x", 0.0, range=(-0.01, 0.01), unit="T",
                  doc="constant field of the vehicle along body x, subtracted"),
            Param("hard_iron_y", 0.0, range=(-0.01, 0.01), unit="T",
                  doc="constant field of the vehicle along body y, subtracted"),
            Param("declination", 0.0, range=(-math.pi, math.pi), unit="rad",
                  doc="angle from true to magnetic north, positive east"),
        ),
        python=f"{_MODULE}:CompassHeading",
        cpp_header=_MODULES_HEADER,
        cpp_class="ib2c::skills::CompassHeadingModule",
    )

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (heading [rad], field_strength [T]) for inputs (field_x, field_y) [T]."""
        field_x = inputs[0] - self.params["hard_iron_x"]
        field_y = inputs[1] - self.params["hard_iron_y"]
        if not (math.isfinite(field_x) and math.isfinite(field_y)) or (
                field_x == 0.0 and field_y == 0.0):
            outputs[0] = _NAN
            outputs[1] = _NAN
            return
        magnetic = heading_from_field(field_x, field_y)
        outputs[0] = true_heading_from_magnetic(magnetic, self.params["declination"])
        outputs[1] = math.hypot(field_x, field_y)


@register
class Inclinometer(_SensingModule):
    """Roll atan2(f_y, f_z) and pitch atan2(−f_x, √(f_y² + f_z²)) from the specific force.

    Valid while the vehicle does not accelerate, when the accelerometers read gravity only.
    A non-finite component, or a zero specific force (free fall), gives NaN.

    >>> out = [0.0, 0.0]
    >>> Inclinometer({}).step([-0.854705865, 0.0, 9.769332736], 0.02, out)
    >>> round(out[0], 12), round(math.degrees(out[1]), 6)
    (0.0, 5.0)
    """

    signature = Signature(
        name="sensing.inclinometer",
        kind=SkillKind.SENSING,
        doc="Two-axis tilt from the static specific force of an accelerometer triad: "
            "roll = atan2(f_y, f_z), pitch = atan2(−f_x, √(f_y² + f_z²)), consistent with "
            "D = R_z(ψ)R_y(θ)R_x(φ) (book §3.2.3 with eq. 4.18; catalogue S4).",
        inputs=(Port("force_x", unit="m/s^2", doc="specific force along body x (forward)"),
                Port("force_y", unit="m/s^2", doc="specific force along body y (left)"),
                Port("force_z", unit="m/s^2", doc="specific force along body z (up), +g level")),
        outputs=(Port("roll", unit="rad", range=(-math.pi, math.pi), doc="roll φ about body x"),
                 Port("pitch", unit="rad", range=(-0.5 * math.pi, 0.5 * math.pi),
                      doc="pitch θ about body y, nose down positive")),
        python=f"{_MODULE}:Inclinometer",
        cpp_header=_MODULES_HEADER,
        cpp_class="ib2c::skills::InclinometerModule",
    )

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (roll, pitch) [rad] for inputs (force_x, force_y, force_z) [m/s²]."""
        force_x, force_y, force_z = inputs[0], inputs[1], inputs[2]
        if not (math.isfinite(force_x) and math.isfinite(force_y) and math.isfinite(force_z)) \
                or (force_x == 0.0 and force_y == 0.0 and force_z == 0.0):
            outputs[0] = _NAN
            outputs[1] = _NAN
            return
        outputs[0], outputs[1] = tilt_from_specific_force(force_x, force_y, force_z)

"""Drive-kinematics modules of the car-like drives: tricycle, Ackermann, double Ackermann.

Each drive steers a virtual centre wheel: its commands are `steer` φ [rad], folded into
[−π/2, π/2], and `speed` [rad/s]; none can move sideways, so the body command is (v, omega).
The inverse modules scale `speed` to `max_wheel_rate` and clip `steer` to ±`max_steer`, count
a non-finite command as 0 and keep the previous steering angle while the command is zero (the
angle is undefined then). The forward modules are for the sensing side (odometry).

The track width spreads the centre-wheel command over the real wheels
(`car_drives.ackermann_wheel_speeds`) but enters neither the commands nor the body velocity,
so the Ackermann modules have no track_width param.

>>> module = TricycleInverse({"wheelbase": 1.0, "wheel_radius": 0.5})
>>> out = [0.0, 0.0]
>>> module.step([0.0, 1.0], 0.02, out); [round(v, 12) for v in out]
[1.570796326795, 2.0]
"""

from __future__ import annotations

import math
from typing import ClassVar

from ib2c.library.kinematics.car_drives import AckermannDrive, DoubleAckermannDrive, TricycleDrive
from ib2c.library.kinematics.skill_support import (
    BODY_V_OMEGA,
    HEADER,
    DriveForwardModule,
    DriveInverseModule,
    geometry_param,
    limit_params,
)
from ib2c.library.registry import register
from ib2c.library.signature import Port, Signature, SkillKind

_MODULE = "ib2c.library.kinematics.skills_car"
_HALF_PI = 0.5 * math.pi
_COMMANDS = (Port("steer", unit="rad", range=(-_HALF_PI, _HALF_PI),
                  doc="steering angle of the virtual centre wheel, CCW positive"),
             Port("speed", unit="rad/s", doc="spin rate of the driven (virtual) wheel"))
_CENTRE_TRACK_WIDTH = 1.0
"""Track width [m] the Ackermann drive objects are built with: it enters neither the
centre-wheel commands nor the body velocity, so any positive value gives the same results."""


def _body(centre: str) -> tuple[Port, ...]:
    return (Port("v", unit="m/s", doc=f"forward speed of the {centre}"), BODY_V_OMEGA[1])


_REAR_AXLE = _body("rear-axle midpoint (the kinematic centre)")
_MIDDLE = _body("vehicle middle, half-way between the axles (the kinematic centre)")


class _TricycleDrive:
    geometry = ("wheelbase", "wheel_radius")

    def make_drive(self) -> TricycleDrive:
        """A tricycle of the current params, steering angle 0."""
        params = self.params  # type: ignore[attr-defined]
        return TricycleDrive(float(params["wheelbase"]), float(params["wheel_radius"]))


_TRICYCLE = (geometry_param("wheelbase", 0.5, "rear axle → steered front wheel, the book's l"),
             geometry_param("wheel_radius", 0.1, "radius of the driven front wheel"))


@register
class TricycleInverse(_TricycleDrive, DriveInverseModule):
    """Front wheel steer φ = atan2(ω l, v) folded to [−π/2, π/2], speed ±√(v² + (ω l)²)/r.

    The singularity-free form of eq. 2.44 (φ = atan(l/R), v' = v/cos φ with R = v/ω); turning
    on the spot gives φ = ±π/2. The speed is scaled to `max_wheel_rate` [rad/s], φ clipped to
    ±`max_steer` [rad]; with v = ω = 0 the previous φ is kept.

    >>> module = TricycleInverse({"wheelbase": 1.0, "wheel_radius": 0.5, "max_steer": 0.5})
    >>> out = [0.0, 0.0]
    >>> module.step([1.0, 1.0], 0.02, out); module.step([0.0, 0.0], 0.02, out); out
    [0.5, 0.0]
    """

    car_like = True
    signature = Signature(
        name="kinematics.tricycle.inverse",
        kind=SkillKind.ACTUATION,
        doc="Tricycle inverse kinematics: body speed and yaw rate to steering angle and spin "
            "rate of the driven front wheel (book §2.3.2, eq. 2.44 in singularity-free form); "
            "speed scaled to max_wheel_rate, steering clipped to ±max_steer, the previous "
            "angle kept while the command is zero, a non-finite command counted as 0.",
        inputs=_REAR_AXLE,
        outputs=_COMMANDS,
        params=(*_TRICYCLE, *limit_params(True)),
        python=f"{_MODULE}:TricycleInverse",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::TricycleInverseModule",
    )


@register
class TricycleForward(_TricycleDrive, DriveForwardModule):
    """Body motion v = r ψ̇ cos φ, ω = r ψ̇ sin φ / l (eq. 2.44, no singularity at φ = ±90°).

    >>> out = [0.0, 0.0]
    >>> TricycleForward({"wheelbase": 1.0, "wheel_radius": 0.5}).step([0.0, 2.0], 0.02, out)
    >>> out
    [1.0, 0.0]
    """

    signature = Signature(
        name="kinematics.tricycle.forward",
        kind=SkillKind.SENSING,
        doc="Tricycle forward kinematics for odometry: measured steering angle and spin rate "
            "of the front wheel to body speed and yaw rate (book §2.3.2, eq. 2.44; the rear "
            "wheel speeds follow from v ∓ ω d, erratum B.4).",
        inputs=_COMMANDS,
        outputs=_REAR_AXLE,
        params=_TRICYCLE,
        python=f"{_MODULE}:TricycleForward",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::TricycleForwardModule",
    )


class _AckermannDrive:
    geometry = ("wheelbase", "wheel_radius")
    drive_type: ClassVar[type[AckermannDrive]] = AckermannDrive

    def make_drive(self) -> AckermannDrive:
        """An Ackermann drive of the current params, steering angle 0."""
        params = self.params  # type: ignore[attr-defined]
        return self.drive_type(float(params["wheelbase"]), _CENTRE_TRACK_WIDTH,
                               float(params["wheel_radius"]))


_ACKERMANN = (geometry_param("wheelbase", 0.5, "rear axle → front axle, the book's l"),
              geometry_param("wheel_radius"))


@register
class AckermannInverse(_AckermannDrive, DriveInverseModule):
    """Centre wheel steer φ = atan(ω l / v), speed v / r (eq. 2.45 with R = v/ω), limited.

    With v = 0 a yaw rate cannot be realised: φ = ±π/2 and the speed is 0; with v = ω = 0 the
    previous φ is kept. The speed is scaled to `max_wheel_rate`, φ clipped to ±`max_steer`.

    >>> out = [0.0, 0.0]
    >>> AckermannInverse({"wheelbase": 2.0, "wheel_radius": 0.5}).step([1.0, 0.5], 0.02, out)
    >>> [round(v, 12) for v in out]
    [0.785398163397, 2.0]
    """

    car_like = True
    signature = Signature(
        name="kinematics.ackermann.inverse",
        kind=SkillKind.ACTUATION,
        doc="Ackermann inverse kinematics: body speed and yaw rate to the steering angle of "
            "the virtual centre wheel and the spin rate v/r (book §2.3.3, eqs. 2.45–2.46); "
            "speed scaled to max_wheel_rate, steering clipped to ±max_steer, the previous "
            "angle kept while the command is zero, a non-finite command counted as 0.",
        inputs=_REAR_AXLE,
        outputs=_COMMANDS,
        params=(*_ACKERMANN, *limit_params(True)),
        python=f"{_MODULE}:AckermannInverse",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::AckermannInverseModule",
    )


@register
class AckermannForward(_AckermannDrive, DriveForwardModule):
    """Body motion v = r ψ̇, ω = v tan(φ) / l (eq. 2.45).

    >>> out = [0.0, 0.0]
    >>> AckermannForward({"wheelbase": 2.0, "wheel_radius": 0.5}).step([0.0, 4.0], 0.02, out)
    >>> out
    [2.0, 0.0]
    """

    signature = Signature(
        name="kinematics.ackermann.forward",
        kind=SkillKind.SENSING,
        doc="Ackermann forward kinematics for odometry: measured centre-wheel steering angle "
            "and spin rate to body speed and yaw rate (book §2.3.3, eq. 2.45).",
        inputs=_COMMANDS,
        outputs=_REAR_AXLE,
        params=_ACKERMANN,
        python=f"{_MODULE}:AckermannForward",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::AckermannForwardModule",
    )


class _DoubleAckermannDrive(_AckermannDrive):
    drive_type = DoubleAckermannDrive


_DOUBLE = (geometry_param("wheelbase", 0.5, "front axle → rear axle, the book's l"),
           geometry_param("wheel_radius"))


@register
class DoubleAckermannInverse(_DoubleAckermannDrive, DriveInverseModule):
    """Front centre wheel steer φ = atan(ω l / (2v)), speed v / r (eq. 2.47), limited.

    The rear axle steers −φ; the ICR lies at R/2 = l/(2 tan φ) beside the vehicle middle,
    whose speed is v. Limits and the zero command as for the Ackermann module.

    >>> out = [0.0, 0.0]
    >>> DoubleAckermannInverse({"wheelbase": 2.0, "wheel_radius": 0.5}).step(
    ...     [1.0, 1.0], 0.02, out)
    >>> [round(v, 12) for v in out]
    [0.785398163397, 2.0]
    """

    car_like = True
    signature = Signature(
        name="kinematics.double_ackermann.inverse",
        kind=SkillKind.ACTUATION,
        doc="Double-Ackermann inverse kinematics: speed of the vehicle middle and yaw rate to "
            "the front centre-wheel steering angle (the rear steers the opposite way) and the "
            "spin rate v/r (book §2.3.4, eq. 2.47); speed scaled to max_wheel_rate, steering "
            "clipped to ±max_steer, the previous angle kept while the command is zero, a "
            "non-finite command counted as 0.",
        inputs=_MIDDLE,
        outputs=_COMMANDS,
        params=(*_DOUBLE, *limit_params(True)),
        python=f"{_MODULE}:DoubleAckermannInverse",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::DoubleAckermannInverseModule",
    )


@register
class DoubleAckermannForward(_DoubleAckermannDrive, DriveForwardModule):
    """Body motion v = r ψ̇, ω = 2 v tan(φ) / l (eq. 2.47).

    >>> out = [0.0, 0.0]
    >>> DoubleAckermannForward({"wheelbase": 2.0, "wheel_radius": 0.5}).step(
    ...     [math.pi / 4, 2.0], 0.02, out)
    >>> [round(v, 12) for v in out]
    [1.0, 1.0]
    """

    signature = Signature(
        name="kinematics.double_ackermann.forward",
        kind=SkillKind.SENSING,
        doc="Double-Ackermann forward kinematics for odometry: measured front centre-wheel "
            "steering angle and spin rate to the speed of the vehicle middle and the yaw rate "
            "(book §2.3.4, eq. 2.47).",
        inputs=_COMMANDS,
        outputs=_MIDDLE,
        params=_DOUBLE,
        python=f"{_MODULE}:DoubleAckermannForward",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::DoubleAckermannForwardModule",
    )

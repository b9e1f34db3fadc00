"""Drive-kinematics modules of the fixed-wheel drives: differential and Mecanum.

`kinematics.differential.inverse` turns a fused (v, omega) command into wheel spin rates,
`kinematics.differential.forward` measured wheel rates back into (v, omega) on the sensing
side (odometry); `kinematics.mecanum.inverse` / `.forward` do the same for a Mecanum base with
(vx, vy, omega). The car-like drives are in `skills_car`, the steered-wheel drives in
`skills_steered`; what all share is in `skill_support`. Inverse modules scale the wheel rates
together to `max_wheel_rate` and count a non-finite command as 0. Params are read each cycle,
so live tuning takes effect at once; nothing allocates per cycle.

>>> module = DifferentialInverse({"track_width": 0.5, "wheel_radius": 0.1})
>>> out = [0.0, 0.0]
>>> module.step([1.0, 2.0], 0.02, out); out
[5.0, 15.0]
"""

from __future__ import annotations

from ib2c.library.kinematics.differential import DifferentialDrive
from ib2c.library.kinematics.mecanum import MecanumDrive
from ib2c.library.kinematics.skill_support import (
    BODY_V_OMEGA,
    BODY_VX_VY_OMEGA,
    HEADER,
    DriveForwardModule,
    DriveInverseModule,
    geometry_param,
    limit_params,
)
from ib2c.library.registry import register
from ib2c.library.signature import Port, Signature, SkillKind

_MODULE = "ib2c.library.kinematics.skills"
_DIFFERENTIAL = (geometry_param("track_width"), geometry_param("wheel_radius"))
_BODY = (Port("v", unit="m/s", doc="forward speed of the axle midpoint"),
         BODY_V_OMEGA[1])
_WHEELS = (Port("left", unit="rad/s", doc="left wheel spin rate"),
           Port("right", unit="rad/s", doc="right wheel spin rate"))
_MECANUM = (geometry_param("half_length"), geometry_param("half_width"),
            geometry_param("wheel_radius", 0.05))
_MECANUM_WHEELS = tuple(Port(name, unit="rad/s", doc=f"{name.replace('_', ' ')} wheel spin rate")
                        for name in ("front_left", "front_right", "rear_left", "rear_right"))
_MECANUM_DOC = ("with 45° rollers in the X arrangement at (±half_length, ±half_width), "
                "re-derived from the Swedish-wheel constraint eq. 2.21 (book §2.2.3); the "
                "printed eqs. 2.30–2.33 are wrong (erratum B.2: +dθ̇ for wheels 3 and 4, yaw "
                "row (−1, −1, 1, 1)·r/(4√2 d) instead of (1, −1, −1, 1)·r/(√2 d))")


class _DifferentialDrive:
    geometry = ("track_width", "wheel_radius")

    def make_drive(self) -> DifferentialDrive:
        """A differential drive of the current params."""
        params = self.params  # type: ignore[attr-defined]
        return DifferentialDrive(float(params["track_width"]), float(params["wheel_radius"]))


@register
class DifferentialInverse(_DifferentialDrive, DriveInverseModule):
    """Wheel rates left = (v − ω·b/2)/r, right = (v + ω·b/2)/r (eq. 2.24 inverted), limited.

    b is `track_width` [m], r `wheel_radius` [m]. Both rates are scaled by one factor so
    neither exceeds `max_wheel_rate` [rad/s]; a non-finite v or ω counts as 0.

    >>> out = [0.0, 0.0]
    >>> DifferentialInverse({}).step([0.0, 1.0], 0.02, out); out
    [-2.5, 2.5]
    >>> DifferentialInverse({"max_wheel_rate": 7.5}).step([1.0, 2.0], 0.02, out); out
    [2.5, 7.5]
    """

    signature = Signature(
        name="kinematics.differential.inverse",
        kind=SkillKind.ACTUATION,
        doc="Differential-drive inverse kinematics: body speed and yaw rate to wheel spin "
            "rates, scaled together to max_wheel_rate (book §2.2.1, eqs. 2.23–2.24); a "
            "non-finite command counts as 0.",
        inputs=_BODY,
        outputs=_WHEELS,
        params=(*_DIFFERENTIAL, *limit_params(False)),
        python=f"{_MODULE}:DifferentialInverse",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::DifferentialInverseModule",
    )


@register
class DifferentialForward(_DifferentialDrive, DriveForwardModule):
    """Body motion v = r(left + right)/2, ω = r(right − left)/b (eq. 2.24).

    >>> out = [0.0, 0.0]
    >>> DifferentialForward({}).step([-2.5, 2.5], 0.02, out); out
    [0.0, 1.0]
    """

    signature = Signature(
        name="kinematics.differential.forward",
        kind=SkillKind.SENSING,
        doc="Differential-drive forward kinematics for odometry: measured wheel spin rates "
            "to body speed and yaw rate (book §2.2.1, eq. 2.24).",
        inputs=_WHEELS,
        outputs=_BODY,
        params=_DIFFERENTIAL,
        python=f"{_MODULE}:DifferentialForward",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::DifferentialForwardModule",
    )


class _MecanumDrive:
    geometry = ("half_length", "half_width", "wheel_radius")

    def make_drive(self) -> MecanumDrive:
        """A Mecanum drive of the current params."""
        params = self.params  # type: ignore[attr-defined]
        return MecanumDrive(float(params["half_length"]), float(params["half_width"]),
                            float(params["wheel_radius"]))


@register
class MecanumInverse(_MecanumDrive, DriveInverseModule):
    """Wheel rates ψ̇ = (vx ∓ vy ∓ kω)/r with k = half_length + half_width, limited.

    front_left = (vx − vy − kω)/r, front_right = (vx + vy + kω)/r, rear_left =
    (vx + vy − kω)/r, rear_right = (vx − vy + kω)/r; k is the book's √2·d for a square
    layout. All four rates are scaled together to `max_wheel_rate` [rad/s].

    >>> out = [0.0] * 4
    >>> MecanumInverse({}).step([0.0, 0.5, 0.0], 0.02, out); out
    [-10.0, 10.0, 10.0, -10.0]
    """

    signature = Signature(
        name="kinematics.mecanum.inverse",
        kind=SkillKind.ACTUATION,
        doc="Mecanum-drive inverse kinematics: body velocity to the four wheel spin rates "
            f"{_MECANUM_DOC}; scaled together to max_wheel_rate, a non-finite command counts "
            "as 0.",
        inputs=BODY_VX_VY_OMEGA,
        outputs=_MECANUM_WHEELS,
        params=(*_MECANUM, *limit_params(False)),
        python=f"{_MODULE}:MecanumInverse",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::MecanumInverseModule",
    )


@register
class MecanumForward(_MecanumDrive, DriveForwardModule):
    """Least-squares body velocity of four measured wheel rates (pseudo-inverse of eq. 2.21).

    vx = r(ψ̇_FL + ψ̇_FR + ψ̇_RL + ψ̇_RR)/4, vy = r(−ψ̇_FL + ψ̇_FR + ψ̇_RL − ψ̇_RR)/4,
    ω = r(−ψ̇_FL + ψ̇_FR − ψ̇_RL + ψ̇_RR)/(4k); wheel slip (a violated consistency condition)
    is averaged out.

    >>> out = [0.0] * 3
    >>> MecanumForward({}).step([-10.0, 10.0, -10.0, 10.0], 0.02, out); out
    [0.0, 0.0, 1.0]
    """

    signature = Signature(
        name="kinematics.mecanum.forward",
        kind=SkillKind.SENSING,
        doc="Mecanum-drive forward kinematics for odometry: the least-squares body velocity "
            f"of four measured wheel spin rates, {_MECANUM_DOC}.",
        inputs=_MECANUM_WHEELS,
        outputs=BODY_VX_VY_OMEGA,
        params=_MECANUM,
        python=f"{_MODULE}:MecanumForward",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::MecanumForwardModule",
    )

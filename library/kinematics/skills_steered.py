"""Drive-kinematics modules of steered wheels: synchro, two- and three-wheel omnidrives.

Every wheel i at (x_i, y_i) is steered along its contact-point velocity (vx − ω y_i,
vy + ω x_i) and spun at |v_i| / r ≥ 0: the rigid-body form of the generalized omnidrive
(book §2.3.6, eqs. 2.53–2.54 corrected, erratum B.5), equal to eqs. 2.26–2.27 for the
three-wheel drive (§2.2.2) and to eqs. 2.50–2.52 for two steered wheels. A wheel whose velocity
vanishes (the ICR at its contact point, or no command) keeps its previous steering angle;
that memory lives in the module and `reset()` sets it back to 0. A steering angle is the
direction of the wheel's rolling from the body x-axis [rad]. The forward modules fit the
rigid-body velocity to all measured wheel velocities in the least-squares sense.

Inverse modules count a non-finite command as 0 and scale all spin rates together to
`max_wheel_rate` (which keeps every wheel's direction); steered wheels have no steering stop.

>>> module = OmniTwoSteeredInverse({"wheel_distance": 0.5, "wheel_radius": 0.1})
>>> out = [0.0] * 4
>>> module.step([0.0, 1.0, 0.0], 0.02, out); [round(v, 12) for v in out]
[1.570796326795, 1.570796326795, 10.0, 10.0]
"""

from __future__ import annotations

import math

from ib2c.library.kinematics.skill_support import (
    BODY_VX_VY,
    BODY_VX_VY_OMEGA,
    HEADER,
    STEER_RANGE,
    DriveForwardModule,
    DriveInverseModule,
    SteeredForwardModule,
    TunableSteeredWheels,
    geometry_param,
    limit_params,
)
from ib2c.library.kinematics.steered_drives import SynchroDrive
from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, SkillKind

_MODULE = "ib2c.library.kinematics.skills_steered"


# ---- synchro drive ---------------------------------------------------------------------------

_SYNCHRO_COMMANDS = (Port("steer", unit="rad", range=STEER_RANGE,
                          doc="common wheel direction from the body x-axis"),
                     Port("speed", unit="rad/s", doc="common wheel spin rate"))
_SYNCHRO = (geometry_param("wheel_radius", 0.1, "radius of all wheels"),)


class _SynchroDrive:
    geometry = ("wheel_radius",)

    def make_drive(self) -> SynchroDrive:
        """A synchro drive of the current params, steering angle 0."""
        return SynchroDrive(float(self.params["wheel_radius"]))  # type: ignore[attr-defined]


@register
class SynchroInverse(_SynchroDrive, DriveInverseModule):
    """Common steer φ = atan2(vy, vx) and spin √(vx² + vy²)/r (eq. 2.49); φ kept at rest.

    The chassis never turns, so the body command has no yaw rate. The spin rate is scaled to
    `max_wheel_rate` [rad/s]; a non-finite command counts as 0.

    >>> out = [0.0, 0.0]
    >>> SynchroInverse({"wheel_radius": 0.5}).step([0.0, 1.0], 0.02, out)
    >>> [round(v, 12) for v in out]
    [1.570796326795, 2.0]
    """

    signature = Signature(
        name="kinematics.synchro.inverse",
        kind=SkillKind.ACTUATION,
        doc="Synchro-drive inverse kinematics: body translation to the common steering angle "
            "and spin rate of all wheels (book §2.3.5, eqs. 2.48–2.49 with atan2); the chassis "
            "does not rotate. Speed scaled to max_wheel_rate, the previous angle kept while the "
            "command is zero, a non-finite command counted as 0.",
        inputs=BODY_VX_VY,
        outputs=_SYNCHRO_COMMANDS,
        params=(*_SYNCHRO, *limit_params(False)),
        python=f"{_MODULE}:SynchroInverse",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::SynchroInverseModule",
    )


@register
class SynchroForward(_SynchroDrive, DriveForwardModule):
    """Body translation r ψ̇ (cos φ, sin φ) (eq. 2.48); the yaw rate is always 0.

    >>> out = [0.0, 0.0]
    >>> SynchroForward({"wheel_radius": 0.5}).step([0.0, 2.0], 0.02, out); out
    [1.0, 0.0]
    """

    signature = Signature(
        name="kinematics.synchro.forward",
        kind=SkillKind.SENSING,
        doc="Synchro-drive forward kinematics for odometry: measured common steering angle "
            "and spin rate to the body translation (book §2.3.5, eq. 2.48); the chassis "
            "heading stays constant.",
        inputs=_SYNCHRO_COMMANDS,
        outputs=BODY_VX_VY,
        params=_SYNCHRO,
        python=f"{_MODULE}:SynchroForward",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::SynchroForwardModule",
    )


# ---- two steered wheels (§2.3.6) ------------------------------------------------------------

def _numbered_ports(count: int) -> tuple[Port, ...]:
    return (*(Port(f"steer{i + 1}", unit="rad", range=STEER_RANGE,
                   doc=f"rolling direction of wheel {i + 1} from the body x-axis")
              for i in range(count)),
            *(Port(f"speed{i + 1}", unit="rad/s", doc=f"spin rate of wheel {i + 1}")
              for i in range(count)))


_TWO_COMMANDS = _numbered_ports(2)
_TWO = (geometry_param("wheel_distance", 0.3, "centre → each steered wheel (left wheel 1 at "
                       "(0, +d), right wheel 2 at (0, −d)), the book's d"),
        geometry_param("wheel_radius", 0.1, "radius of the steered wheels"))


class _TwoSteeredDrive:
    def _layout(self) -> tuple[list[float], list[float], float]:
        params = self.params  # type: ignore[attr-defined]
        distance = float(params["wheel_distance"])
        self._x[0], self._x[1] = 0.0, 0.0
        self._y[0], self._y[1] = distance, -distance
        return self._x, self._y, float(params["wheel_radius"])

    def make_drive(self) -> TunableSteeredWheels:
        """The two steered wheels of the current params, steering angles 0."""
        self._x, self._y = [0.0, 0.0], [0.0, 0.0]
        return TunableSteeredWheels(*self._layout())

    def configure(self, drive: TunableSteeredWheels) -> None:
        """Place the wheels at (0, ±wheel_distance)."""
        drive.configure(*self._layout())


@register
class OmniTwoSteeredInverse(_TwoSteeredDrive, DriveInverseModule):
    """Steer each wheel along its contact velocity, spin it at |v_i| / r (eqs. 2.50–2.52).

    Wheel 1 sits at (0, +d), wheel 2 at (0, −d); a wheel at the ICR keeps its angle. All spin
    rates are scaled together to `max_wheel_rate` [rad/s].

    >>> out = [0.0] * 4
    >>> OmniTwoSteeredInverse({"wheel_distance": 0.5, "wheel_radius": 0.1}).step(
    ...     [1.0, 0.0, 0.0], 0.02, out); out
    [0.0, 0.0, 10.0, 10.0]
    """

    signature = Signature(
        name="kinematics.omni_two_steered.inverse",
        kind=SkillKind.ACTUATION,
        doc="Inverse kinematics of the omnidrive with two steered, driven wheels at (0, ±d): "
            "body velocity to steering angles and spin rates (book §2.3.6, eqs. 2.50–2.52 in "
            "rigid-body form); spin rates scaled together to max_wheel_rate, a wheel at the "
            "ICR keeps its angle, a non-finite command counts as 0.",
        inputs=BODY_VX_VY_OMEGA,
        outputs=_TWO_COMMANDS,
        params=(*_TWO, *limit_params(False)),
        python=f"{_MODULE}:OmniTwoSteeredInverse",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::OmniTwoSteeredInverseModule",
    )


@register
class OmniTwoSteeredForward(_TwoSteeredDrive, SteeredForwardModule):
    """Least-squares body velocity of the two measured wheel velocities.

    >>> out = [0.0] * 3
    >>> OmniTwoSteeredForward({"wheel_distance": 0.5, "wheel_radius": 0.1}).step(
    ...     [0.0, math.pi, 5.0, 5.0], 0.02, out); [round(v, 12) for v in out]
    [0.0, 0.0, -1.0]
    """

    signature = Signature(
        name="kinematics.omni_two_steered.forward",
        kind=SkillKind.SENSING,
        doc="Forward kinematics of the omnidrive with two steered wheels for odometry: the "
            "least-squares rigid-body velocity of the measured wheel velocities (book §2.3.6, "
            "eqs. 2.50–2.52).",
        inputs=_TWO_COMMANDS,
        outputs=BODY_VX_VY_OMEGA,
        params=_TWO,
        python=f"{_MODULE}:OmniTwoSteeredForward",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::OmniTwoSteeredForwardModule",
    )


# ---- three steered wheels, CROMSCI (§2.2.2) --------------------------------------------------

_THREE_COMMANDS = _numbered_ports(3)
_THREE = (
    geometry_param("wheel_distance", 0.3, "centre → each wheel contact point, the book's d"),
    geometry_param("wheel_radius", 0.1, "radius of all wheels"),
    Param("wheel_angle1", 0.5 * math.pi, range=(-6.3, 6.3), unit="rad",
          doc="polar angle of wheel 1 from the body x-axis (the book's CROMSCI: 0)"),
    Param("wheel_angle2", 7.0 * math.pi / 6.0, range=(-6.3, 6.3), unit="rad",
          doc="polar angle of wheel 2 (the book's CROMSCI: 2π/3)"),
    Param("wheel_angle3", 11.0 * math.pi / 6.0, range=(-6.3, 6.3), unit="rad",
          doc="polar angle of wheel 3 (the book's CROMSCI: −2π/3)"),
)


class _ThreeSteeredDrive:
    def _layout(self) -> tuple[list[float], list[float], float]:
        params = self.params  # type: ignore[attr-defined]
        distance = float(params["wheel_distance"])
        for i, name in enumerate(("wheel_angle1", "wheel_angle2", "wheel_angle3")):
            angle = float(params[name])
            self._x[i] = distance * math.cos(angle)
            self._y[i] = distance * math.sin(angle)
        return self._x, self._y, float(params["wheel_radius"])

    def make_drive(self) -> TunableSteeredWheels:
        """The three steered wheels of the current params, steering angles 0."""
        self._x, self._y = [0.0] * 3, [0.0] * 3
        return TunableSteeredWheels(*self._layout())

    def configure(self, drive: TunableSteeredWheels) -> None:
        """Place the wheels at wheel_distance·(cos α_i, sin α_i)."""
        drive.configure(*self._layout())


@register
class OmniSteeredInverse(_ThreeSteeredDrive, DriveInverseModule):
    """Three steered wheels on a circle: steer along the contact velocity (eqs. 2.26–2.27).

    The book's β_i of eq. 2.26 is the rolling direction α_i + β_i − 90° given here; the
    speed is eq. 2.27 on the atan2 branch (≥ 0). All spin rates are scaled together to
    `max_wheel_rate` [rad/s]; a wheel at the ICR keeps its angle.

    >>> out = [0.0] * 6
    >>> OmniSteeredInverse({"wheel_distance": 0.3, "wheel_radius": 0.1}).step(
    ...     [1.0, 0.0, 0.0], 0.02, out); out
    [0.0, 0.0, 0.0, 10.0, 10.0, 10.0]
    """

    signature = Signature(
        name="kinematics.omni_steered.inverse",
        kind=SkillKind.ACTUATION,
        doc="Inverse kinematics of the omnidrive with three steered standard wheels on a "
            "circle (CROMSCI): body velocity to the wheels' rolling directions and spin rates "
            "(book §2.2.2, eqs. 2.25–2.27); spin rates scaled together to max_wheel_rate, a "
            "wheel at the ICR keeps its angle, a non-finite command counts as 0.",
        inputs=BODY_VX_VY_OMEGA,
        outputs=_THREE_COMMANDS,
        params=(*_THREE, *limit_params(False)),
        python=f"{_MODULE}:OmniSteeredInverse",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::OmniSteeredInverseModule",
    )


@register
class OmniSteeredForward(_ThreeSteeredDrive, SteeredForwardModule):
    """Least-squares body velocity of the three measured wheel velocities (eq. 2.19 rows).

    >>> out = [0.0] * 3
    >>> OmniSteeredForward({}).step([0.0, 0.0, 0.0, 10.0, 10.0, 10.0], 0.02, out)
    >>> [round(v, 12) for v in out]
    [1.0, 0.0, 0.0]
    """

    signature = Signature(
        name="kinematics.omni_steered.forward",
        kind=SkillKind.SENSING,
        doc="Forward kinematics of the three-steered-wheel omnidrive (CROMSCI) for odometry: "
            "the least-squares rigid-body velocity of the measured wheel velocities, both "
            "rows of eq. 2.19 per wheel (book §2.2.2).",
        inputs=_THREE_COMMANDS,
        outputs=BODY_VX_VY_OMEGA,
        params=_THREE,
        python=f"{_MODULE}:OmniSteeredForward",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::OmniSteeredForwardModule",
    )

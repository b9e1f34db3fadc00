"""Shared parts of the drive-kinematics skills: body ports, limit params, module bases.

Every drive kind of the library (`drives.DRIVE_KINDS` and the generalized omnidrive) is a
pair of network modules: `kinematics.<kind>.inverse` (actuation: body command in, limited
actuator commands out) and `kinematics.<kind>.forward` (sensing: measured actuator values in,
body velocity out, e.g. for odometry). The modules wrap the library's drive classes; they set
the drive's geometry from their params every cycle, so live tuning takes effect at once, and
keep one drive object (with its remembered steering angles) between cycles.

Inverse modules treat a non-finite body command as 0 (`limits.finite_or_zero`), then apply
`limits.limit_commands`: wheel spin rates scaled together to `max_wheel_rate`, car-like
steering clipped to ±`max_steer`. Forward modules pass non-finite measurements on: a NaN or
infinite reading gives NaN on the outputs it affects.

>>> [port.name for port in BODY_V_OMEGA], [param.name for param in limit_params(True)]
(['v', 'omega'], ['max_wheel_rate', 'max_steer'])
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence
from typing import ClassVar

from ib2c.library.kinematics.drive_base import DriveKinematics
from ib2c.library.kinematics.limits import finite_or_zero, limit_commands
from ib2c.library.kinematics.steered_drives import SteeredWheelDrive
from ib2c.library.signature import Param, Port
from ib2c.library.skill import Module

__all__ = ["BODY_VX_VY", "BODY_VX_VY_OMEGA", "BODY_V_OMEGA", "STEER_RANGE", "DriveForwardModule",
           "DriveInverseModule", "SteeredForwardModule", "TunableSteeredWheels", "geometry_param",
           "limit_params"]

HEADER = "ib2c/skills/kinematics_modules.hpp"
"""The C++ header of every drive-kinematics module."""

BODY_V_OMEGA = (Port("v", unit="m/s", doc="forward speed of the kinematic centre"),
                Port("omega", unit="rad/s", doc="yaw rate, counter-clockwise positive"))
"""Body command of a drive that cannot move sideways."""

BODY_VX_VY = (Port("vx", unit="m/s", doc="forward velocity of the kinematic centre"),
              Port("vy", unit="m/s", doc="leftward velocity of the kinematic centre"))
"""Body command of a drive that translates in every direction but cannot turn (synchro)."""

BODY_VX_VY_OMEGA = (*BODY_VX_VY, BODY_V_OMEGA[1])
"""Body command of a holonomic drive."""

STEER_RANGE = (-math.pi, math.pi)
"""Range of a steered wheel's rolling direction [rad] (atan2)."""

_BODY_SLOT = {"v": 0, "vx": 0, "vy": 1, "omega": 2}

_GEOMETRY = {
    "track_width": Param("track_width", 0.5, range=(1e-3, 10.0), unit="m",
                         doc="wheel separation, twice the book's d"),
    "wheel_radius": Param("wheel_radius", 0.1, range=(1e-3, 5.0), unit="m",
                          doc="wheel radius"),
    "wheelbase": Param("wheelbase", 0.5, range=(1e-3, 20.0), unit="m",
                       doc="axis distance, the book's l"),
    "wheel_distance": Param("wheel_distance", 0.3, range=(1e-3, 10.0), unit="m",
                            doc="centre → each steered wheel, the book's d"),
    "half_length": Param("half_length", 0.3, range=(1e-3, 10.0), unit="m",
                         doc="centre → front (and rear) axle"),
    "half_width": Param("half_width", 0.2, range=(1e-3, 10.0), unit="m",
                        doc="centre → left (and right) wheel plane"),
}


def geometry_param(name: str, default: float | None = None, doc: str | None = None) -> Param:
    """The geometry param `name` with its range and unit, optionally another default or doc.

    Args:
        name: one of track_width, wheel_radius, wheelbase, wheel_distance, half_length,
            half_width.
        default: the default [m] if not the library's usual one.
        doc: the description if not the usual one.

    >>> param = geometry_param("wheel_radius", 0.05)
    >>> param.default, param.range, param.unit
    (0.05, (0.001, 5.0), 'm')
    """
    param = _GEOMETRY[name]
    return Param(name, param.default if default is None else default, range=param.range,
                 unit=param.unit, doc=param.doc if doc is None else doc)


def limit_params(car_like: bool) -> tuple[Param, ...]:
    """The limit params of an inverse module: `max_wheel_rate`, and `max_steer` if car-like.

    Both default to inf (no limit); a robot file gives them as `robot.limits.max_wheel_rate`
    and `robot.limits.max_steer`.

    Args:
        car_like: True for drives with a steering stop (tricycle, Ackermann, double Ackermann).

    >>> [p.default for p in limit_params(False)]
    [inf]
    """
    rate = Param("max_wheel_rate", math.inf, range=(0.0, math.inf), unit="rad/s",
                 doc="largest wheel spin rate; all spin commands are scaled together to it "
                     "(inf: no limit)")
    steer = Param("max_steer", math.inf, range=(0.0, math.inf), unit="rad",
                  doc="steering angle limit, commands are clipped to ±max_steer (inf: no limit)")
    return (rate, steer) if car_like else (rate,)


class _DriveModule(Module):
    """A module wrapping one drive object whose geometry comes from the params each cycle."""

    geometry: ClassVar[tuple[str, ...]] = ()

    def __init__(self, params: Mapping[str, float | list[float] | int]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})

    def make_drive(self) -> DriveKinematics:
        """A new drive from the params (no remembered state)."""
        raise NotImplementedError

    def configure(self, drive: DriveKinematics) -> None:
        """Set the drive's geometry from the params, in place: the `geometry` attributes."""
        for name in self.geometry:
            setattr(drive, name, float(self.params[name]))  # type: ignore[arg-type]

    def reset(self) -> None:
        """Start again with a fresh drive: remembered steering angles back to 0."""
        self.drive = self.make_drive()
        self.commands = [0.0] * len(self.drive.commands)


class DriveInverseModule(_DriveModule):
    """Base of the `kinematics.<kind>.inverse` modules: body command → limited commands.

    A subclass sets `signature` (its inputs named from v/vx, vy, omega, its outputs named like
    the drive's commands), `geometry` (params that are drive attributes) and `make_drive`.
    Each step reads the params into the drive, counts a non-finite command as 0, calls the
    drive's inverse, then `limit_commands` with `max_wheel_rate` on every rad/s command and,
    if `car_like`, `max_steer` on every rad command.

    >>> from ib2c.library.kinematics.skills import DifferentialInverse
    >>> module = DifferentialInverse({"max_wheel_rate": 6.0})
    >>> out = [0.0, 0.0]
    >>> module.step([float("nan"), 1.0], 0.02, out); out
    [-2.5, 2.5]
    """

    car_like: ClassVar[bool] = False

    def reset(self) -> None:
        """Start again with a fresh drive: remembered steering angles back to 0."""
        super().reset()
        assert self.signature is not None
        self._slots = tuple(_BODY_SLOT[name] for name in self.signature.input_names)
        self._body = [0.0, 0.0, 0.0]
        ports = self.drive.commands
        self._spin = tuple(k for k, port in enumerate(ports) if port.unit == "rad/s")
        self._steer = tuple(k for k, port in enumerate(ports)
                            if port.unit == "rad") if self.car_like else ()

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence) -> None:
        """Write the limited actuator commands [rad/s, rad] for the body command inputs.

        Args:
            inputs: the body command in port order (v or vx [m/s], vy [m/s], omega [rad/s]);
                NaN or ±inf counts as 0.
            dt: cycle period [s] (unused: the kinematics is instantaneous).
            outputs: the actuator commands in the order of the drive's commands.
        """
        self.configure(self.drive)
        body = self._body
        body[0] = body[1] = body[2] = 0.0
        for k, slot in enumerate(self._slots):
            body[slot] = finite_or_zero(inputs[k])
        self.drive.inverse(body[0], body[1], body[2], out=self.commands)
        limit_commands(self.commands, self._spin, self._steer,
                       float(self.params["max_wheel_rate"]),  # type: ignore[arg-type]
                       float(self.params.get("max_steer", math.inf)))  # type: ignore[arg-type]
        self.write(outputs)

    def write(self, outputs: MutableSequence) -> None:
        """Copy the command buffer to the output ports (one scalar port per command)."""
        for k in range(len(self.commands)):
            outputs[k] = float(self.commands[k])


class DriveForwardModule(_DriveModule):
    """Base of the `kinematics.<kind>.forward` modules: measured commands → body velocity.

    The inputs are named like the drive's commands, the outputs from v/vx, vy, omega. A
    non-finite steering angle is passed on as NaN, so every output it affects is NaN.

    >>> from ib2c.library.kinematics.skills import DifferentialForward
    >>> out = [0.0, 0.0]
    >>> DifferentialForward({}).step([float("nan"), 1.0], 0.02, out); out
    [nan, nan]
    """

    def reset(self) -> None:
        """Start again with a fresh drive."""
        super().reset()
        assert self.signature is not None
        self._slots = tuple(_BODY_SLOT[name] for name in self.signature.output_names)
        self._angles = tuple(k for k, port in enumerate(self.drive.commands)
                             if port.unit == "rad")

    def read(self, inputs: Sequence) -> None:
        """Copy the input ports to the command buffer (one scalar port per command)."""
        for k in range(len(self.commands)):
            self.commands[k] = inputs[k]

    def body_velocity(self) -> tuple[float, float, float]:
        """The drive's forward kinematics of the command buffer (vx, vy [m/s], omega [rad/s])."""
        return self.drive.forward(self.commands)

    def step(self, inputs: Sequence, dt: float, outputs: MutableSequence[float]) -> None:
        """Write the body velocity for the measured actuator values.

        Args:
            inputs: the measured commands in the order of the drive's commands [rad, rad/s].
            dt: cycle period [s] (unused).
            outputs: the body velocity in port order (v or vx [m/s], vy [m/s], omega [rad/s]).
        """
        self.configure(self.drive)
        self.read(inputs)
        for k in self._angles:
            if not math.isfinite(self.commands[k]):
                self.commands[k] = math.nan
        body = self.body_velocity()
        for k, slot in enumerate(self._slots):
            outputs[k] = float(body[slot])


class TunableSteeredWheels(SteeredWheelDrive):
    """A `SteeredWheelDrive` whose layout is set in place every cycle.

    The base class fixes its layout when constructed; this one keeps the base class's
    `inverse`, `forward` and remembered steering angles and refreshes the wheel positions, their
    centroid and spread (Σ |p_i − c|²) from the module's params each cycle without allocating.
    The spread is summed like the C++ `SteeredWheels::forward` does.

    Args:
        wheel_x: x of every wheel contact point [m].
        wheel_y: y of every wheel contact point [m].
        wheel_radius: radius of all wheels [m].

    >>> drive = TunableSteeredWheels([0.0, 0.0], [0.5, -0.5], 0.1)
    >>> drive.configure([0.5, -0.5], [0.0, 0.0], 0.1)
    >>> drive.spread, drive.inverse(0.0, 0.0, 1.0).round(12).tolist()
    (0.5, [1.570796326795, -1.570796326795, 5.0, 5.0])
    """

    def __init__(self, wheel_x: Sequence[float], wheel_y: Sequence[float],
                 wheel_radius: float) -> None:
        # The base constructor is not called: it validates a fixed layout and rejects
        # coincident wheels, which a live-tuned layout may pass through (the forward module
        # then answers NaN). The attributes its methods use are set here and in `configure`.
        count = len(wheel_x)
        self.wheel_x = [0.0] * count  # type: ignore[assignment]
        self.wheel_y = [0.0] * count  # type: ignore[assignment]
        self._centroid = [0.0, 0.0]  # type: ignore[assignment]
        self._spread = 0.0
        self._steer = [0.0] * count
        self.commands = (
            *(Port(f"steer{i + 1}", "rad", doc=f"rolling direction of wheel {i + 1}")
              for i in range(count)),
            *(Port(f"speed{i + 1}", "rad/s", doc=f"spin rate of wheel {i + 1}")
              for i in range(count)),
        )
        self.configure(wheel_x, wheel_y, wheel_radius)

    def configure(self, wheel_x: Sequence[float], wheel_y: Sequence[float],
                  wheel_radius: float) -> None:
        """Set the wheel positions [m] and radius [m]; recompute centroid and spread."""
        count = len(self.wheel_x)
        centre_x = centre_y = 0.0
        for i in range(count):
            self.wheel_x[i] = float(wheel_x[i])  # type: ignore[index]
            self.wheel_y[i] = float(wheel_y[i])  # type: ignore[index]
            centre_x += self.wheel_x[i]
            centre_y += self.wheel_y[i]
        centre_x /= count
        centre_y /= count
        spread = 0.0
        for i in range(count):
            dx = self.wheel_x[i] - centre_x
            dy = self.wheel_y[i] - centre_y
            spread += dx * dx + dy * dy
        self._centroid[0], self._centroid[1] = centre_x, centre_y  # type: ignore[index]
        self._spread = spread
        self.wheel_radius = float(wheel_radius)

    @property
    def spread(self) -> float:
        """Σ |p_i − c|² of the wheel positions [m²]; 0 when all wheels coincide."""
        return self._spread


class SteeredForwardModule(DriveForwardModule):
    """Base of the forward modules of steered wheels (a `TunableSteeredWheels` drive).

    The least-squares fit cannot tell a rotation when all wheels sit at one point; the body
    velocity is NaN then.

    >>> from ib2c.library.kinematics.skills_omni import GeneralizedOmniForward
    >>> out = [0.0] * 3
    >>> GeneralizedOmniForward({"wheels": 2}).step([[0.0, 0.0], [1.0, 1.0]], 0.02, out); out
    [nan, nan, nan]
    """

    def body_velocity(self) -> tuple[float, float, float]:
        """The least-squares body velocity, or NaN when the rotation is undetermined."""
        if not self.drive.spread > 0.0:  # type: ignore[attr-defined]
            return math.nan, math.nan, math.nan
        return super().body_velocity()

r"""Robot description files: drive, body, limits, mounted sensors, readings and bindings.

A robot file is YAML validated like a network file (errors at file:line:column, `E1xx`
codes, did-you-mean hints). Angles are radians, lengths metres, poses `[x, y, yaw]` in the
body frame (x forward, y left, origin at the drive's kinematic centre)::

    ib2c: 1                       # optional format version
    robot: diff_small
    drive:                        # `kind` is one of DRIVE_KINDS, the rest its parameters
      kind: differential
      track_width: 0.30
      wheel_radius: 0.05
    body: {shape: circle, radius: 0.18, mass: 4.0}    # or shape: box, length, width
    limits: {max_speed: 0.6, max_omega: 2.5, max_wheel_rate: 15, max_force: 60}
    sensors:
      laser: {type: laser, pose: [0.1, 0, 0], beams: 181, field_of_view: 3.1416, rate: 10}
      sonar: {type: sonar_ring, count: 8, radius: 0.18}
      bumper: {type: bumper}
      gyro: {type: gyro, bias_drift: 0.0005}
    readings:                     # extra sector clearances (see ib2c.runtime.readings)
      ahead: {sector: [-0.2, 0.2]}
    bind:                         # network name → reading / body command, when names differ
      inputs: {distance: front}
      outputs: {omega: {from: rot, scale: 1.5}}

Sensor types and their model parameters (ib2c.library.sensing.models): `laser`
(LaserScannerModel), `sonar` and `sonar_ring` (SonarModel, cast with `rays` rays across the
beam cone), `infrared` (InfraredModel), `bumper` (BumperModel; `sector` limits the contact
directions), `encoders` (EncoderModel on every driven wheel), `gyro` (GyroModel), `accelerometer`
(AccelerometerModel) and `compass` (CompassModel); `steering` measures the angle of every
steering command of the drive (a potentiometer or absolute encoder on each steering axis, the
counterpart of `encoders` for steered drives); `landmarks` measures range and bearing to
the world's cylinders in sight (`ib2c.runtime.landmark_sensor`); `cliff` (a floor sensor) and
`wheel_drop` (a switch on every driven wheel) read 0 on the simulator's flat floor. Every sensor
has a `rate` [Hz] (default: every control cycle) and is sampled and held between updates.

An optional `create2:` section describes an iRobot Create 2 behind its Open Interface: the mode
a run drives in, the sensor packets it streams and what stops it (`Create2Spec`). `ib2c run
--protocol create2` needs it (`ib2c.runtime.create2`, `docs/create2.md`), and `validate` checks
that the description is one a Create 2 can be: a differential drive whose sensors are the
Create 2's.

>>> from ib2c.designer.yaml_source import parse_text
>>> robot = validate(parse_text(
...     "robot: r\ndrive: {kind: differential, track_width: 0.4, wheel_radius: 0.05}\n"
...     "body: {radius: 0.2, mass: 3}\n", "r.yaml"))
>>> robot.kinematics().inverse(0.5, 0.0, 2.5).tolist()
[0.0, 20.0]
"""

from __future__ import annotations

import inspect
import math
from pathlib import Path
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, Field, create_model, model_validator

from ib2c.designer.diagnostics import DiagnosticError
from ib2c.designer.model_base import Identifier, Strict
from ib2c.designer.model_validation import locate, validate_mapping
from ib2c.designer.quantities import (
    MAX_COUNT,
    Angle,
    Finite,
    Length,
    Mass,
    NonNegative,
    Offset,
    Positive,
)
from ib2c.designer.yaml_source import YamlDocument, YMap, read_file
from ib2c.library.kinematics.drives import DRIVE_KINDS, DriveKinematics, drive_class, make_drive

Pose = tuple[Offset, Offset, Angle]
Rate = Annotated[float, Field(gt=0.0, le=10_000.0)]
MAX_CENTER_OFFSET = 10.0  # footprint centre from the body origin, in body sizes


def _drive_model(kind: str) -> type[Strict]:
    """A model for one drive kind with exactly its constructor's parameters."""
    fields: dict[str, Any] = {"kind": (Literal[kind], ...)}  # type: ignore[valid-type]
    for name, parameter in inspect.signature(drive_class(kind).__init__).parameters.items():
        if name == "self":
            continue
        default = ... if parameter.default is inspect.Parameter.empty else parameter.default
        kind_of = Angle if name.startswith("wheel_angle") else Length
        fields[name] = (kind_of, default)
    return create_model(f"{kind.title().replace('_', '')}DriveSpec", __base__=Strict, **fields)


DRIVE_MODELS = tuple(_drive_model(kind) for kind in DRIVE_KINDS if kind != "generalized_omni")
# Under their names in this module, where pickle looks a class up: a robot description goes
# through a pipe to the process drawing the plots (`ib2c.runtime.background_plots`).
globals().update({model.__name__: model for model in DRIVE_MODELS})
DriveSpec = Annotated[Union[DRIVE_MODELS], Field(discriminator="kind")]  # type: ignore  # noqa: UP007


class BodySpec(Strict):
    """The chassis footprint and mass.

    Attributes:
        shape: `circle` or `box`.
        radius: circle radius [m].
        length: box extent along x [m].
        width: box extent along y [m].
        center: footprint centre in the body frame [m].
        mass: total mass [kg].
        height: chassis height, for the 3-D backend [m].
    """

    shape: Literal["circle", "box"] = "circle"
    radius: Length | None = None
    length: Length | None = None
    width: Length | None = None
    center: tuple[Offset, Offset] = (0.0, 0.0)
    mass: Mass = 5.0
    height: Length = 0.15

    @model_validator(mode="after")
    def _dimensions(self) -> BodySpec:
        if self.shape == "circle" and self.radius is None:
            raise ValueError("a circular body needs `radius`")
        if self.shape == "box" and (self.length is None or self.width is None):
            raise ValueError("a box body needs `length` and `width`")
        # A tiny footprint far from the origin has a moment of inertia that rounding makes
        # negative, which aborts the physics engine.
        sides = (self.radius,) if self.shape == "circle" else (self.length, self.width)
        size = max(float(side) for side in sides if side is not None)
        if math.hypot(*self.center) > MAX_CENTER_OFFSET * size:
            raise ValueError(f"`center` lies more than {MAX_CENTER_OFFSET:g} times the body's "
                             "size from the body origin")
        return self

    def bounding_radius(self) -> float:
        """Radius of the smallest circle about the body origin enclosing the footprint [m]."""
        offset = math.hypot(*self.center)
        if self.shape == "circle":
            return offset + float(self.radius)  # type: ignore[arg-type]
        return offset + 0.5 * math.hypot(float(self.length), float(self.width))  # type: ignore

    def extent(self, direction: float) -> float:
        """Distance from the body origin to the outline along `direction` [rad] → [m].

        Exact for a centred footprint; an offset footprint uses the ray from the origin.
        """
        c, s = math.cos(direction), math.sin(direction)
        cx, cy = self.center
        if self.shape == "circle":
            radius = float(self.radius)  # type: ignore[arg-type]
            along = c * cx + s * cy
            return along + math.sqrt(max(radius * radius - (cx * cx + cy * cy) + along * along,
                                         0.0))
        half_x, half_y = 0.5 * float(self.length), 0.5 * float(self.width)  # type: ignore
        limits = []
        if abs(c) > 1e-12:
            limits.append(max((cx + half_x) / c, (cx - half_x) / c))
        if abs(s) > 1e-12:
            limits.append(max((cy + half_y) / s, (cy - half_y) / s))
        return max(min(limits), 0.0)


class LimitsSpec(Strict):
    """Motion and motor limits.

    Attributes:
        max_speed: body speed limit (|vx| and |vy|) [m/s].
        max_omega: yaw-rate limit [rad/s].
        max_wheel_rate: spin-rate limit of every wheel motor [rad/s].
        max_steer: steering angle limit of car-like drives [rad].
        max_force: force the drive can exert to follow its command (traction) [N].
        max_torque: yaw torque the drive can exert [N m].
    """

    max_speed: Positive = 1.0
    max_omega: Positive = 3.0
    max_wheel_rate: Positive = 50.0
    max_steer: Positive = 1.2
    max_force: Positive = 100.0
    max_torque: Positive = 20.0


class SensorBase(Strict):
    """What every sensor has: a mounting pose and an update rate."""

    pose: Pose = (0.0, 0.0, 0.0)
    rate: Rate | None = None

    @model_validator(mode="after")
    def _range_order(self) -> SensorBase:
        low, high = getattr(self, "min_range", None), getattr(self, "max_range", None)
        if low is not None and high is not None and not low < high:
            raise ValueError(f"`min_range` ({low}) must be less than `max_range` ({high})")
        return self


class LaserSpec(SensorBase):
    """A scanning laser; beams spread evenly over the field of view about the mount's x axis."""

    type: Literal["laser"]
    beams: Annotated[int, Field(ge=2, le=4096)] = 181
    field_of_view: Annotated[float, Field(gt=0.0, le=2.0 * math.pi)] = math.pi
    max_range: Length = 8.0
    min_range: NonNegative = 0.05
    sigma: NonNegative = 0.005
    resolution: NonNegative = 0.01
    bias: Finite = 0.0


class LandmarksSpec(SensorBase):
    """A range–bearing landmark sensor: it recognises the world's cylinders (id = file index).

    Attributes:
        count: landmark slots of each reading; the nearest `count` visible ones fill them.
        max_range: farthest centre distance it recognises [m].
        field_of_view: full opening angle about the mount's x axis [rad].
        range_sigma: standard deviation of the measured range [m].
        bearing_sigma: standard deviation of the measured bearing [rad].
    """

    type: Literal["landmarks"]
    count: Annotated[int, Field(ge=1, le=256)] = 5
    max_range: Length = 4.0
    field_of_view: Annotated[float, Field(gt=0.0, le=2.0 * math.pi)] = 2.0 * math.pi
    range_sigma: NonNegative = 0.0
    bearing_sigma: Annotated[float, Field(ge=0.0, le=math.pi)] = 0.0


class SonarSpec(SensorBase):
    """One ultrasonic sensor; `rays` rays are cast across its cone."""

    type: Literal["sonar"]
    rays: Annotated[int, Field(ge=1, le=64)] = 5
    min_range: NonNegative = 0.2
    max_range: Length = 10.5
    beam_width: Annotated[float, Field(gt=0.0, lt=math.pi)] = math.radians(30.0)
    specular_angle: Annotated[float, Field(gt=0.0, le=0.5 * math.pi)] = math.radians(25.0)
    sigma: NonNegative = 0.0
    relative_sigma: NonNegative = 0.0
    crosstalk_probability: Annotated[float, Field(ge=0.0, le=1.0)] = 0.0


class SonarRingSpec(SonarSpec):
    """`count` sonars evenly spaced on a circle of `radius`, the first at `first_angle`."""

    type: Literal["sonar_ring"]  # type: ignore[assignment]
    count: Annotated[int, Field(ge=1, le=64)] = 8
    radius: Offset = 0.2
    first_angle: Angle = 0.0


class InfraredSpec(SensorBase):
    """A triangulating infrared distance sensor (one ray)."""

    type: Literal["infrared"]
    min_range: Length = 0.08
    max_range: Length = 0.8
    focal_length: Length = 0.01
    baseline: Length = 0.02
    spot_sigma: NonNegative = 0.0


class BumperSpec(SensorBase):
    """A bumper shield; `sector` [from, to] [rad] limits the contact directions it covers."""

    type: Literal["bumper"]
    release_cycles: Annotated[int, Field(ge=0, le=1000)] = 0
    sector: tuple[Angle, Angle] = (-math.pi, math.pi)


class EncodersSpec(SensorBase):
    """Incremental encoders on every wheel motor of the drive.

    `ticks_per_revolution` need not be whole: a count may be taken behind a gear (the Create 2's
    508.8 counts per wheel turn).
    """

    type: Literal["encoders"]
    ticks_per_revolution: Annotated[float, Field(allow_inf_nan=False, gt=0.0,
                                                 le=MAX_COUNT)] = 2048
    missed_tick_probability: Annotated[float, Field(ge=0.0, le=1.0)] = 0.0


class SteeringSpec(SensorBase):
    """An angle sensor on every steering command of the drive (`steer`, `steer1`, …).

    The simulated wheels turn to their commanded (limited) angle within the control period,
    so the sensor reads that angle, with `sigma` noise and in steps of `resolution` (an
    absolute encoder's; 0: continuous). The simulators measure it; `ib2c run` over the serial
    protocol does not yet expect a robot to announce it.

    Attributes:
        sigma: standard deviation of the measured angle [rad].
        resolution: the smallest step of the measured angle [rad].
    """

    type: Literal["steering"]
    sigma: Annotated[float, Field(ge=0.0, le=math.pi)] = 0.0
    resolution: Annotated[float, Field(ge=0.0, le=math.pi)] = 0.0


class InertialSpec(SensorBase):
    """What gyros and accelerometers share: bias and its random-walk drift, noise, scale."""

    bias: Finite = 0.0
    bias_drift: NonNegative = 0.0
    noise: NonNegative = 0.0
    scale_factor: Finite = 0.0
    resolution: NonNegative = 0.0


class GyroSpec(InertialSpec):
    """A yaw-rate gyro with a drifting bias."""

    type: Literal["gyro"]
    max_rate: Positive = math.radians(300.0)


class AccelerometerSpec(InertialSpec):
    """A planar (x, y) accelerometer with a drifting bias."""

    type: Literal["accelerometer"]
    max_acceleration: Positive = 49.03325


class CompassSpec(SensorBase):
    """A flux-gate compass; the world x axis points to true north."""

    type: Literal["compass"]
    declination: Angle = 0.0
    field_strength: Positive = 20e-6
    hard_iron: tuple[Finite, Finite] = (0.0, 0.0)
    field_noise: NonNegative = 0.0


class CliffSpec(SensorBase):
    """A downward-looking floor sensor at `pose`: `S` is 1 over a drop-off (stairs, a table edge).

    The simulated floor is flat and endless, so a simulated cliff sensor reads 0.
    """

    type: Literal["cliff"]


class WheelDropSpec(SensorBase):
    """A switch on every wheel motor of the drive, 1 while its wheel hangs down (robot lifted).

    Readings `S.PORT` (`S.left`, `S.right` on a differential drive) and the vector `S`; the
    simulated wheels stay on the floor, so they read 0.
    """

    type: Literal["wheel_drop"]


SensorSpec = Annotated[
    LaserSpec | SonarRingSpec | SonarSpec | InfraredSpec | BumperSpec | EncodersSpec | GyroSpec
    | AccelerometerSpec | CompassSpec | CliffSpec | WheelDropSpec | LandmarksSpec | SteeringSpec,
    Field(discriminator="type"),
]

# What the Create 2's Open Interface measures, as the sensors of a robot file may read it.
CREATE2_BUMPER_SIGNALS = ("bump_left", "bump_right", "bump")
CREATE2_CLIFF_SIGNALS = ("cliff_left", "cliff_front_left", "cliff_front_right", "cliff_right")
CREATE2_SENSOR_TYPES = ("bumper", "cliff", "wheel_drop", "encoders")
Create2Signal = Literal["bump_left", "bump_right", "bump", "cliff_left", "cliff_front_left",
                        "cliff_front_right", "cliff_right"]


class Create2Spec(Strict):
    """An iRobot Create 2 behind its Open Interface (OI) serial port.

    Attributes:
        mode: the OI mode a run drives in: `safe` (the robot stops itself and falls back to
            Passive on a cliff, a wheel drop or the charger) or `full` (no such checks).
        packets: the sensor packets to stream, every 15 ms: group 100 (everything) or a list
            of packet ids and groups, which must hold every packet the description's sensors and
            the host's own checks need (`ib2c.runtime.create2.create2_backend.required_packets`).
        stop_on: what stops the wheels and ends a run on the host, whatever the network
            commands: `cliff` (any of the four cliff sensors) and `wheel_drop` (either wheel).
            Only a `full` mode run may leave one out (a bench test with the wheels in the air).
        on_exit: what follows the final stop (Drive Direct 0 0): `passive` (Start: the robot
            sleeps after 5 minutes and charges), `off` (Stop: the OI stops listening but for
            Start) or `stay` (remain in the run's mode, wheels stopped).
        sensors: the OI signal a `bumper` or `cliff` sensor reads, when its name is not that
            signal's (`bump_left`, `bump_right`, `bump` (either switch), `cliff_left`,
            `cliff_front_left`, `cliff_front_right`, `cliff_right`).
    """

    mode: Literal["safe", "full"] = "safe"
    packets: Annotated[list[Annotated[int, Field(ge=0, le=255)]], Field(min_length=1)] = [100]
    stop_on: list[Literal["cliff", "wheel_drop"]] = ["cliff", "wheel_drop"]
    on_exit: Literal["passive", "off", "stay"] = "passive"
    sensors: dict[Identifier, Create2Signal] = {}

    def signal(self, name: str, kind: str) -> str | None:
        """The OI signal the `kind` (`bumper` or `cliff`) sensor `name` reads, or None.

        >>> Create2Spec(sensors={"front": "bump"}).signal("front", "bumper")
        'bump'
        >>> Create2Spec().signal("cliff_left", "cliff")
        'cliff_left'
        """
        signals = CREATE2_BUMPER_SIGNALS if kind == "bumper" else CREATE2_CLIFF_SIGNALS
        signal = self.sensors.get(name, name)
        return signal if signal in signals else None


class SectorSpec(Strict):
    """A named clearance reading over the bearings [from, to] [rad] of the body frame."""

    sector: tuple[Angle, Angle]


class OutputBinding(Strict):
    """A body command taken from a network output times `scale`."""

    source: Identifier = Field(alias="from")
    scale: Finite = 1.0


class BindSpec(Strict):
    """Explicit bindings: network input → reading, body command → network output."""

    inputs: dict[Identifier, str] = {}
    outputs: dict[Identifier, OutputBinding] = {}


class RobotSpec(Strict):
    """A robot description file."""

    ib2c: Literal[1] = 1
    robot: Identifier
    doc: str = ""
    drive: DriveSpec
    body: BodySpec
    limits: LimitsSpec = LimitsSpec()
    sensors: dict[Identifier, SensorSpec] = {}
    readings: dict[Identifier, SectorSpec] = {}
    bind: BindSpec = BindSpec()
    create2: Create2Spec | None = None

    def drive_params(self) -> dict[str, float]:
        """The drive's constructor parameters [m, rad]."""
        drive: BaseModel = self.drive  # one of DRIVE_MODELS
        return {k: float(v) for k, v in drive.model_dump().items() if k != "kind"}

    def kinematics(self) -> DriveKinematics:
        """A fresh kinematics object for the drive (stateful drives remember steering)."""
        return make_drive(str(getattr(self.drive, "kind")), **self.drive_params())  # noqa: B009


# Readings the simulator derives beside the sensors' own (`ib2c.runtime.readings`); a sensor
# of one of these names would be hidden by it.
DERIVED_READINGS = {
    "front": "the front sector clearance", "front_left": "a sector clearance",
    "left": "a sector clearance", "front_right": "a sector clearance",
    "right": "a sector clearance", "rear": "the rear sector clearance",
    "clearance": "the least clearance", "bump": "the maximum of every bumper",
    "heading": "the first compass' heading", "yaw_rate": "the first gyro's rate",
    "goal_distance": "the goal's distance", "goal_bearing": "the goal's bearing",
    "bearing": "the goal's bearing", "goals_left": "the goals left", "go": "the mission's go",
    "goal_x": "the goal's x", "goal_y": "the goal's y", "start_x": "the start's x",
    "start_y": "the start's y", "start_theta": "the start's heading", "x": "the true x",
    "y": "the true y", "theta": "the true heading", "time": "the simulated time"}


def _hidden_sensors(spec: RobotSpec, root: YMap) -> list:
    """Sensors named like a derived reading or one of the file's own `readings:` sectors."""
    derived = {**DERIVED_READINGS, **{name: "a sector of `readings:`" for name in spec.readings}}
    return [locate(root, ("sensors", name), key=True).diagnostic(
        "E210", f"sensor `{name}` is named like the reading `{name}` the simulator derives "
                f"({derived[name]}), which would hide it",
        hint=f"rename the sensor, e.g. `{name}_{spec.sensors[name].type}`")
        for name in spec.sensors if name in derived]


def validate(document: YamlDocument) -> RobotSpec:
    """Validate a parsed robot document.

    Raises:
        DiagnosticError: with every problem, positioned.
    """
    spec = validate_mapping(document, RobotSpec, "`robot:`, `drive:`, `body:`, …")
    root = document.root
    hidden = _hidden_sensors(spec, root)
    if hidden:
        raise DiagnosticError(hidden)
    try:
        drive = spec.kinematics()
    except ValueError as error:
        raise DiagnosticError([locate(root, ("drive",)).diagnostic("E106", str(error))]) from None
    if not any(port.unit == "rad" for port in drive.commands):
        steering = [name for name, sensor in spec.sensors.items()
                    if isinstance(sensor, SteeringSpec)]
        if steering:
            raise DiagnosticError([locate(root, ("sensors", name, "type")).diagnostic(
                "E106", f"sensor `{name}`: a {drive.kind} drive steers no wheel",
                hint="a steering sensor reads a drive's steering commands, such as "
                     "ackermann's `steer` or omni_steered's `steer1`..`steer3`")
                for name in steering])
    if spec.create2 is not None:
        problems = _create2_problems(spec, root)
        if problems:
            raise DiagnosticError(problems)
    return spec


def _create2_problems(spec: RobotSpec, root: YMap) -> list:
    """Why the description cannot be a Create 2 behind its Open Interface (empty: it can)."""
    create2 = spec.create2
    assert create2 is not None
    problems = []
    if getattr(spec.drive, "kind") != "differential":  # noqa: B009 - one of DRIVE_MODELS
        problems.append(locate(root, ("drive", "kind")).diagnostic(
            "E106", "a Create 2 has a differential drive",
            hint="`drive: {kind: differential, track_width: 0.235, wheel_radius: 0.036}`"))
    for name, sensor in spec.sensors.items():
        kind = sensor.type
        if kind not in CREATE2_SENSOR_TYPES:
            problems.append(locate(root, ("sensors", name, "type")).diagnostic(
                "E106", f"sensor `{name}`: a Create 2 has no {kind} on its Open Interface",
                hint=f"its sensors are of the types {', '.join(CREATE2_SENSOR_TYPES)}"))
        elif kind in ("bumper", "cliff") and create2.signal(name, kind) is None:
            signals = CREATE2_BUMPER_SIGNALS if kind == "bumper" else CREATE2_CLIFF_SIGNALS
            where = ("create2", "sensors", name) if name in create2.sensors else ("sensors", name)
            problems.append(locate(root, where).diagnostic(
                "E106", f"{kind} `{name}` reads no Create 2 signal",
                hint=f"name it after one, or map it: `create2: {{sensors: {{{name}: "
                     f"{signals[0]}}}}}`; {kind} signals: {', '.join(signals)}"))
    for name, signal in create2.sensors.items():
        if name not in spec.sensors:
            problems.append(locate(root, ("create2", "sensors", name), key=True).diagnostic(
                "E106", f"`create2.sensors` maps `{name}` to {signal}, but the robot has no "
                        f"sensor `{name}`"))
    if create2.mode != "full" and set(create2.stop_on) != {"cliff", "wheel_drop"}:
        problems.append(locate(root, ("create2", "stop_on")).diagnostic(
            "E106", "only a `mode: full` run may leave cliff or wheel_drop out of `stop_on`",
            hint="Safe mode stops the robot on them anyway; a bench test with the wheels in the "
                 "air needs `mode: full`"))
    return problems


def load_robot(path: Path | str) -> RobotSpec:
    """Read and validate the robot file at `path`.

    Raises:
        DiagnosticError: on an unreadable file or any validation problem.
    """
    return validate(read_file(Path(path), str(path)))


__all__ = ["Create2Spec", "RobotSpec", "SensorSpec", "load_robot", "validate"]


def body_reach(body) -> float:
    """How far the body reaches from the robot's origin, its outline's farthest point [m]."""
    cx, cy = (float(v) for v in body.center)
    if body.shape == "circle":
        return float(body.radius) + math.hypot(cx, cy)
    return math.hypot(0.5 * float(body.length) + abs(cx), 0.5 * float(body.width) + abs(cy))

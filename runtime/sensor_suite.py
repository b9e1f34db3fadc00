"""The mounted sensors of a robot: geometric truth from a backend in, modelled readings out.

Each sensor of the robot description is paired with its library model
(`ib2c.library.sensing.models`) and updated at its own `rate` on the simulated clock; between
updates its readings are held. The range sensors due at the same time cast their rays in one
batch (one backend call), then each measures its share in the robot file's order, so the noise
is drawn as if each had cast alone. Raw readings, by sensor name `S` — scalars in `values`, vectors
(numpy arrays, the same array object between updates) in `vectors`:

- laser: the vector `S` of every beam's range [m], first beam first (at the mount's yaw minus
  half the field of view), and `S.min` (nearest beam [m]); the scan is also kept in `scans[S]`.
- sonar: `S` [m]; sonar_ring: the vector `S` and the scalars `S.0` … `S.{count-1}` [m],
  counter-clockwise from `first_angle`.
- infrared: `S` [m].   bumper: `S` (0 or 1).   gyro: `S` [rad/s].
- compass: `S`, the heading it reports [rad], and its raw field `S.field_x`, `S.field_y` in
  the body frame [T].
- accelerometer: `S.x`, `S.y` specific force in the body frame [m/s²], and the vector `S`.
- encoders: the vector `S` and the scalars `S.PORT`: tick counts, one per wheel-spin command
  port of the drive (`S.left`, …); the wheels turn with the commanded (limited) spin rates, so
  they slip when the body is held.
- steering: the vector `S` and the scalars `S.PORT`, one per steering command port of the
  drive (`S.steer`, `S.steer1`, …) [rad]: the commanded (limited) angle, which the simulated
  wheels take within the period, with the sensor's noise and resolution.
- cliff: `S`; wheel_drop: the vector `S` and the scalars `S.PORT`, one per wheel-spin port —
  0 on the simulator's flat floor, where no wheel ever hangs (a real robot's backend reports
  its own, `ib2c.runtime.create2_backend`).
- landmarks: the vectors `S.ranges` [m], `S.bearings` [rad] and `S.ids` of the world's
  cylinders in sight, nearest first, NaN (id -1) in the slots left
  (`ib2c.runtime.landmark_sensor`).

Every range beam also lands in the `points` list used by the derived readings layer
(`ib2c.runtime.readings`). All randomness comes from one generator seeded by the run's seed,
drawn in a fixed order, so a run is reproducible bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from ib2c.designer.robot_description import (
    AccelerometerSpec,
    BumperSpec,
    CliffSpec,
    CompassSpec,
    EncodersSpec,
    GyroSpec,
    InfraredSpec,
    LandmarksSpec,
    LaserSpec,
    RobotSpec,
    SonarRingSpec,
    SonarSpec,
    SteeringSpec,
    WheelDropSpec,
)
from ib2c.library.sensing.models import (
    AccelerometerModel,
    BumperModel,
    CompassModel,
    EncoderModel,
    GyroModel,
    InfraredModel,
    LaserScannerModel,
    SonarModel,
)
from ib2c.runtime.landmark_sensor import LandmarkSensor

CastRays = Callable[[np.ndarray, np.ndarray, float | np.ndarray],
                    tuple[np.ndarray, np.ndarray]]


@dataclass
class Truth:
    """What a backend reports about the robot after a control period.

    Attributes:
        time: simulated time [s].
        pose: (x [m], y [m], heading [rad]) of the kinematic centre in the world.
        velocity: (vx [m/s], vy [m/s], omega [rad/s]) of the kinematic centre, world frame.
        contacts: bearings of current contact points in the body frame [rad].
        cast: the backend's ray caster (world origins, unit directions, max range, one or
            one per ray).
    """

    time: float
    pose: tuple[float, float, float]
    velocity: tuple[float, float, float]
    contacts: list[float]
    cast: CastRays


@dataclass
class _RangeSensor:
    name: str
    origins: np.ndarray  # (n, 2) body frame [m]
    angles: np.ndarray  # (n,) body-frame ray directions [rad]
    max_range: float
    measure: Callable[[np.ndarray, np.ndarray, np.random.Generator], np.ndarray]
    keys: list[str]
    rays_per_reading: int = 1
    readings: np.ndarray = field(default_factory=lambda: np.zeros(0))
    laser: bool = False


class SensorSuite:
    """All sensors of one robot.

    Args:
        robot: the robot description.
        spin_ports: indices of the drive's wheel-spin commands (for the encoders).
        port_names: names of those commands.
        control_period: the control cycle [s] (the default sensor period).
        landmarks: (k, 3) the world's cylinders, centre x, y and radius [m], for landmark
            sensors (none: they see nothing).
        steer_ports: indices of the drive's steering commands (for the steering sensors).
        steer_names: names of those commands.
    """

    def __init__(self, robot: RobotSpec, spin_ports: list[int], port_names: list[str],
                 control_period: float, landmarks: np.ndarray | None = None,
                 steer_ports: Sequence[int] = (), steer_names: Sequence[str] = ()) -> None:
        self.robot = robot
        self.control_period = control_period
        self.spin_ports = spin_ports
        self.steer_ports = list(steer_ports)
        self.steer_names = list(steer_names)
        self.steering: list[tuple[str, SteeringSpec]] = []
        self.range_sensors: list[_RangeSensor] = []
        self.others: list[tuple[str, object, object]] = []
        self.floor: list[tuple[str, CliffSpec | WheelDropSpec]] = []
        self.landmark_sensors: list[tuple[str, LandmarksSpec, LandmarkSensor]] = []
        cylinders = np.zeros((0, 3)) if landmarks is None else landmarks
        self.port_names = list(port_names)
        for name, spec in robot.sensors.items():
            if isinstance(spec, LaserSpec | SonarSpec | InfraredSpec):
                self.range_sensors.append(_range_sensor(name, spec))
            elif isinstance(spec, BumperSpec):
                self.others.append((name, spec, BumperModel(spec.release_cycles)))
            elif isinstance(spec, EncodersSpec):
                models = [EncoderModel(spec.ticks_per_revolution, 0.0,
                                       spec.missed_tick_probability) for _ in spin_ports]
                self.others.append((name, spec, (models, port_names)))
            elif isinstance(spec, GyroSpec):
                self.others.append((name, spec, GyroModel(
                    spec.bias, spec.bias_drift, spec.noise, spec.scale_factor, spec.max_rate,
                    spec.resolution)))
            elif isinstance(spec, AccelerometerSpec):
                self.others.append((name, spec, AccelerometerModel(
                    np.full(2, spec.bias), spec.bias_drift, spec.noise, spec.scale_factor,
                    spec.max_acceleration, spec.resolution)))
            elif isinstance(spec, CompassSpec):
                self.others.append((name, spec, CompassModel(
                    spec.declination, spec.field_strength, spec.hard_iron, spec.field_noise)))
            elif isinstance(spec, CliffSpec | WheelDropSpec):
                self.floor.append((name, spec))
            elif isinstance(spec, SteeringSpec):
                self.steering.append((name, spec))
            elif isinstance(spec, LandmarksSpec):
                self.landmark_sensors.append((name, spec, LandmarkSensor(
                    cylinders, spec.count, spec.max_range, spec.field_of_view, spec.range_sigma,
                    spec.bearing_sigma, spec.pose)))
        # A reading's beam axis, mount and direction are fixed by the robot: computed once.
        self.beams = [_beam_layout(sensor) for sensor in self.range_sensors]
        self.bearings = (np.concatenate([axis for axis, _, _ in self.beams]) if self.beams
                         else np.zeros(0))
        self.ranges_updated = True
        self._batches: dict[tuple[int, ...], tuple] = {}
        self._range_rates = [(sensor.name, robot.sensors[sensor.name].rate)
                             for sensor in self.range_sensors]
        self.reset(0)

    def reset(self, seed: int) -> None:
        """Forget every reading and model state; reseed the noise."""
        self.rng = np.random.default_rng(seed)
        self.values: dict[str, float] = {}
        self.vectors: dict[str, np.ndarray] = {}
        self.scans: dict[str, np.ndarray] = {}
        self.last_update: dict[str, float] = {}
        self.wheel_angles = np.zeros(len(self.spin_ports))
        self.steer_angles = np.zeros(len(self.steer_ports))
        self.previous_velocity: tuple[float, float] | None = None
        for sensor in self.range_sensors:
            sensor.readings = np.full(len(sensor.angles) // sensor.rays_per_reading,
                                      sensor.max_range)
            for key in sensor.keys:
                self.values[key] = sensor.max_range
            if isinstance(self.robot.sensors[sensor.name], LaserSpec | SonarRingSpec):
                self.vectors[sensor.name] = sensor.readings
        for name, spec, model in self.others:
            if isinstance(model, tuple):
                for encoder in model[0]:
                    encoder.reset()
                for port in model[1]:
                    self.values[f"{name}.{port}"] = 0.0
                self.vectors[name] = np.zeros(len(model[1]))
            else:
                if hasattr(model, "reset"):
                    model.reset()
                for key in _keys(name, spec):
                    self.values[key] = 0.0
                if isinstance(spec, AccelerometerSpec):
                    self.vectors[name] = np.zeros(2)
        for name, _, sensor in self.landmark_sensors:
            self._store_landmarks(name, sensor.empty())
        for name, _ in self.steering:
            for port in self.steer_names:
                self.values[f"{name}.{port}"] = 0.0
            self.vectors[name] = np.zeros(len(self.steer_names))
        # The floor is flat: no cliff, no hanging wheel, so these hold 0 for the whole run.
        for name, spec in self.floor:
            if isinstance(spec, WheelDropSpec):
                for port in self.port_names:
                    self.values[f"{name}.{port}"] = 0.0
                self.vectors[name] = np.zeros(len(self.port_names))
            else:
                self.values[name] = 0.0

    def advance_wheels(self, commands: np.ndarray, duration: float) -> None:
        """Turn the wheels at the commanded spin rates for `duration` [s] and steer them."""
        for k, port in enumerate(self.spin_ports):
            self.wheel_angles[k] += float(commands[port]) * duration
        for k, port in enumerate(self.steer_ports):
            self.steer_angles[k] = float(commands[port])

    def _due(self, name: str, rate: float | None, time: float) -> float | None:
        """Seconds since the sensor's last update if it is due now, else None."""
        period = self.control_period if rate is None else 1.0 / rate
        last = self.last_update.get(name)
        if last is not None and time - last < period - 1e-9:
            return None
        self.last_update[name] = time
        return self.control_period if last is None else time - last

    def read(self, truth: Truth) -> dict[str, float]:
        """Update the sensors due at `truth.time` and return every raw reading."""
        x, y, heading = truth.pose
        c, s = math.cos(heading), math.sin(heading)
        self.ranges_updated = False
        due = tuple(k for k, (name, rate) in enumerate(self._range_rates)
                    if self._due(name, rate, truth.time) is not None)
        if due:
            self.ranges_updated = True
            self._read_ranges(due, x, y, c, s, heading, truth.cast)
        for name, spec, sensor in self.landmark_sensors:
            if self._due(name, spec.rate, truth.time) is not None:
                self._store_landmarks(name, sensor.measure(truth.pose, truth.cast, self.rng))
        for name, spec in self.steering:
            if self._due(name, spec.rate, truth.time) is not None:
                self._measure_steering(name, spec)
        world_vx, world_vy, omega = truth.velocity
        for name, spec, model in self.others:
            elapsed = self._due(name, spec.rate, truth.time)  # type: ignore[attr-defined]
            if elapsed is None:
                continue
            if isinstance(model, BumperModel):
                low, high = spec.sector  # type: ignore[attr-defined]
                touched = any(_in_sector(b, low, high) for b in truth.contacts)
                self.values[name] = model.measure(touched)
            elif isinstance(model, tuple):
                ticks = np.empty(len(model[1]))
                for k, (encoder, port) in enumerate(zip(*model, strict=True)):
                    ticks[k] = float(encoder.measure(float(self.wheel_angles[k]), self.rng))
                    self.values[f"{name}.{port}"] = float(ticks[k])
                self.vectors[name] = ticks
            elif isinstance(model, GyroModel):
                self.values[name] = float(model.measure(omega, elapsed, self.rng))
            elif isinstance(model, AccelerometerModel):
                previous = self.previous_velocity or (world_vx, world_vy)
                ax = (world_vx - previous[0]) / elapsed
                ay = (world_vy - previous[1]) / elapsed
                self.previous_velocity = (world_vx, world_vy)
                body = np.array([c * ax + s * ay, -s * ax + c * ay])
                measured = model.measure(body, elapsed, self.rng)
                self.values[f"{name}.x"], self.values[f"{name}.y"] = (float(measured[0]),
                                                                      float(measured[1]))
                self.vectors[name] = np.array([float(measured[0]), float(measured[1])])
            elif isinstance(model, CompassModel):
                field_x, field_y = model.measure_field(heading, self.rng)
                self.values[name] = float(model.heading(field_x, field_y))
                self.values[f"{name}.field_x"], self.values[f"{name}.field_y"] = field_x, field_y
        return self.values

    def _read_ranges(self, due: tuple[int, ...], x: float, y: float, c: float, s: float,
                     heading: float, cast: CastRays) -> None:
        """Cast the rays of the range sensors `due` in one batch, then measure each in order."""
        rays = self._batches.get(due)
        if rays is None:
            # The batch's ray layout is fixed by the robot: built once per set of due sensors.
            chosen = [self.range_sensors[k] for k in due]
            bounds = np.cumsum([0] + [len(sensor.angles) for sensor in chosen])
            rays = (np.concatenate([sensor.origins for sensor in chosen]),
                    np.concatenate([sensor.angles for sensor in chosen]),
                    np.concatenate([np.full(len(sensor.angles), sensor.max_range)
                                    for sensor in chosen]),
                    list(zip(chosen, bounds[:-1], bounds[1:], strict=True)))
            self._batches[due] = rays
        mounts, angles, max_range, spans = rays
        origins = np.column_stack([x + c * mounts[:, 0] - s * mounts[:, 1],
                                   y + s * mounts[:, 0] + c * mounts[:, 1]])
        world = angles + heading
        directions = np.column_stack([np.cos(world), np.sin(world)])
        ranges, incidence = cast(origins, directions,
                                 max_range if len(spans) > 1 else spans[0][0].max_range)
        # Measured in the sensors' order, so the noise is drawn as when each cast alone.
        for sensor, first, last in spans:
            sensor.readings = sensor.measure(ranges[first:last], incidence[first:last], self.rng)
            if sensor.name in self.vectors:
                self.vectors[sensor.name] = sensor.readings
            if sensor.laser:
                self.scans[sensor.name] = sensor.readings
                self.values[sensor.keys[0]] = float(sensor.readings.min())
            else:
                for key, value in zip(sensor.keys, sensor.readings.tolist(), strict=True):
                    self.values[key] = value

    def _measure_steering(self, name: str, spec: SteeringSpec) -> None:
        """The steering angles with the sensor's noise, in steps of its resolution [rad]."""
        angles = self.steer_angles.copy()  # a new array per update, as every vector reading
        if spec.sigma > 0.0:
            angles += self.rng.normal(0.0, spec.sigma, len(angles))
        if spec.resolution > 0.0:
            angles = np.round(angles / spec.resolution) * spec.resolution
        for port, angle in zip(self.steer_names, angles.tolist(), strict=True):
            self.values[f"{name}.{port}"] = angle
        self.vectors[name] = angles

    def _store_landmarks(self, name: str,
                         reading: tuple[np.ndarray, np.ndarray, np.ndarray]) -> None:
        for part, vector in zip(("ranges", "bearings", "ids"), reading, strict=True):
            self.vectors[f"{name}.{part}"] = vector

    def points(self) -> tuple[np.ndarray, np.ndarray]:
        """Body-frame end points of every current range reading and their beam axes [m, rad]."""
        if not self.range_sensors:
            return np.zeros((0, 2)), np.zeros(0)
        chunks = [origin + sensor.readings[:, None] * direction
                  for sensor, (_, origin, direction) in zip(self.range_sensors, self.beams,
                                                            strict=True)]
        return np.concatenate(chunks), self.bearings


def _beam_layout(sensor: _RangeSensor) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Axis [rad], origin (n, 2) [m] and unit direction (n, 2) of each reading of a sensor."""
    count = len(sensor.angles) // sensor.rays_per_reading
    # A sonar casts several rays per reading; its reading lies on the cone's axis.
    axis = sensor.angles.reshape(count, -1).mean(axis=1)
    origin = sensor.origins.reshape(count, -1, 2).mean(axis=1)
    return axis, origin, np.column_stack([np.cos(axis), np.sin(axis)])


def _in_sector(bearing: float, low: float, high: float) -> bool:
    if high - low >= 2.0 * math.pi:
        return True
    offset = (bearing - low) % (2.0 * math.pi)
    return offset <= (high - low) % (2.0 * math.pi) + 1e-12


def _keys(name: str, spec: object) -> list[str]:
    if isinstance(spec, AccelerometerSpec):
        return [f"{name}.x", f"{name}.y"]
    if isinstance(spec, CompassSpec):
        return [name, f"{name}.field_x", f"{name}.field_y"]
    return [name]


def _range_sensor(name: str, spec: LaserSpec | SonarSpec | InfraredSpec) -> _RangeSensor:
    """Ray layout and measurement function of one range sensor (a ring is several sonars)."""
    if isinstance(spec, LaserSpec):
        model = LaserScannerModel(spec.max_range, spec.min_range, spec.sigma, spec.resolution,
                                  spec.bias)
        fov = spec.field_of_view
        angles = (np.linspace(-0.5 * fov, 0.5 * fov, spec.beams) if fov < 2.0 * math.pi
                  else np.arange(spec.beams) * (2.0 * math.pi / spec.beams)) + spec.pose[2]
        origins = np.tile(np.array(spec.pose[:2]), (spec.beams, 1))

        def laser(ranges: np.ndarray, incidence: np.ndarray, rng: np.random.Generator
                  ) -> np.ndarray:
            return model.measure(ranges, rng).copy()

        return _RangeSensor(name, origins, angles, spec.max_range, laser, [f"{name}.min"],
                            laser=True)
    if isinstance(spec, InfraredSpec):
        infrared = InfraredModel(spec.min_range, spec.max_range, spec.focal_length,
                                 spec.baseline, spec.spot_sigma)

        def measure_infrared(ranges: np.ndarray, incidence: np.ndarray,
                             rng: np.random.Generator) -> np.ndarray:
            return np.array([infrared.measure(float(ranges[0]), rng)])

        return _RangeSensor(name, np.array([spec.pose[:2]]), np.array([spec.pose[2]]),
                            spec.max_range, measure_infrared, [name])
    sonar = SonarModel(spec.min_range, spec.max_range, spec.beam_width, spec.specular_angle,
                       spec.sigma, spec.relative_sigma,
                       crosstalk_probability=spec.crosstalk_probability)
    cone = sonar.ray_angles(spec.rays)
    if isinstance(spec, SonarRingSpec):
        axes = spec.first_angle + np.arange(spec.count) * (2.0 * math.pi / spec.count)
        mounts = np.column_stack([spec.radius * np.cos(axes), spec.radius * np.sin(axes)])
        keys = [f"{name}.{k}" for k in range(spec.count)]
    else:
        axes = np.array([spec.pose[2]])
        mounts = np.array([spec.pose[:2]])
        keys = [name]
    angles = (axes[:, None] + cone[None, :]).reshape(-1)
    origins = np.repeat(mounts, len(cone), axis=0)
    rays = len(cone)

    def measure_sonar(ranges: np.ndarray, incidence: np.ndarray, rng: np.random.Generator
                      ) -> np.ndarray:
        # The echo comes from the nearest object inside the cone.
        per_sensor = ranges.reshape(-1, rays)
        nearest = np.argmin(per_sensor, axis=1)
        angle = incidence.reshape(-1, rays)[np.arange(len(nearest)), nearest]
        return np.array([sonar.measure(float(per_sensor[k, nearest[k]]), float(angle[k]), rng)
                         for k in range(len(nearest))])

    return _RangeSensor(name, origins, angles, spec.max_range, measure_sonar, keys, rays)

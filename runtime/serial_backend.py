"""A real robot behind a serial link, with the interface of the simulator backends.

The host and the robot's microcontroller speak protocol version 3 (`docs/serial-protocol.md`;
frames in `ib2c.runtime.serial_protocol`, payloads in `ib2c.runtime.serial_messages`, the port
in `ib2c.runtime.serial_link`):

1. handshake: the host sends HELLO (again every second, since many boards reboot when the port
   opens) until the robot answers with its IDENTITY; the announced name table must be exactly
   the drive's actuator commands and the raw readings of the robot description's sensors
   (`expected_fields`), otherwise `HandshakeError` says what differs.
2. the robot streams READINGS every control period and a HEARTBEAT every 200 ms; the host
   sends one COMMAND per control cycle and a HEARTBEAT every 200 ms.

`SerialBackend` offers what `ib2c.runtime.simulation.Simulation` uses of a simulator backend
(`robot`, `world`, `control_period`, `readings`, `suite`, `reset`, `step`, `pose`, `time`,
`collisions`, `close`), so the same binding, readings layer and inverse kinematics serve
simulation and hardware. Differences: `step` paces on the wall clock (cycle k ends at
t₀ + (k + 1)·dt on `time.monotonic`); the pose is odometry from the encoder counts through the
drive's forward kinematics (the start pose when the robot has no encoders), so goal readings
are only as good as dead reckoning; `collisions` counts bumper presses.

Safety: a READINGS frame with a NaN or infinite value is rejected and counted, and more than
`max_invalid` in a row raise `ReadingError`; when no valid reading has arrived for `watchdog`
seconds `WatchdogError` is raised; an ESTOP from the robot raises `RobotStopError`. Each is
raised after the stop command went out. `close()` sends the stop command and an ESTOP, so a
caller that closes on every exit leaves the robot standing and latched.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from ib2c.designer.robot_description import EncodersSpec, LaserSpec, RobotSpec
from ib2c.library.localization.odometry import arc_step
from ib2c.runtime import serial_messages as messages
from ib2c.runtime import serial_protocol as protocol
from ib2c.runtime.readings import Readings
from ib2c.runtime.sensor_suite import SensorSuite
from ib2c.runtime.serial_link import LinkError, LinkStatistics, SerialFault, SerialLink
from ib2c.runtime.wall_clock import WallClockCycles
from ib2c.runtime.world_description import WorldSpec

__all__ = ["HandshakeError", "LinkError", "LinkStatistics", "ReadingError", "RobotStopError",
           "SerialBackend", "SerialFault", "WatchdogError", "expected_fields"]

HELLO_INTERVAL = 1.0
HEARTBEAT_INTERVAL = 0.2
DEADMAN_MS = 200  # the firmware caps it at 250; margin for the link latency
MAX_INVALID = 5


class HandshakeError(SerialFault):
    """The robot did not answer the hello, or announced another name table than described."""


class WatchdogError(SerialFault):
    """No valid reading arrived within the watchdog timeout (the stop command was sent)."""


class ReadingError(SerialFault):
    """Too many readings in a row had NaN or infinite values (the stop command was sent)."""


class RobotStopError(SerialFault):
    """The robot sent an ESTOP or reported one latched (the stop command was sent)."""


def expected_fields(robot: RobotSpec, suite: SensorSuite) -> tuple[list[str], dict[str, int]]:
    """The actuator commands and the raw readings (name → element count) the robot announces.

    Every scalar raw reading of the suite counts one; a laser is one array of its beams (its
    `NAME.min` is computed on the host).
    """
    lasers = {name: spec.beams for name, spec in robot.sensors.items()
              if isinstance(spec, LaserSpec)}
    readings = {name: 1 for name in suite.values
                if not (name.endswith(".min") and name[:-4] in lasers)}
    readings.update(lasers)
    return [port.name for port in robot.kinematics().commands], readings


def _mismatch(what: str, announced: list[str], expected: list[str]) -> list[str]:
    missing = [n for n in expected if n not in announced]
    extra = [n for n in announced if n not in expected]
    parts = [f"missing {', '.join(missing)}"] if missing else []
    parts += [f"unexpected {', '.join(extra)}"] if extra else []
    return [f"{what}: {'; '.join(parts)}"] if parts else []


def check_identity(identity: messages.Identity, robot: RobotSpec, commands: list[str],
                   readings: dict[str, int]) -> None:
    """Compare the announced table with the description's.

    Raises:
        HandshakeError: naming every difference.
    """
    if identity.version != protocol.VERSION:
        raise HandshakeError(f"the robot speaks protocol version {identity.version}, this host "
                             f"{protocol.VERSION}")
    problems = _mismatch("commands", [f.name for f in identity.commands], commands)
    problems += _mismatch("readings", [f.name for f in identity.readings], list(readings))
    if not problems:
        problems += [f"command {f.name} is {messages.TYPES[f.type]}"
                     f"{'' if f.count == 1 else f'[{f.count}]'}, expected f32 or f64"
                     for f in identity.commands
                     if f.type not in messages.FLOAT_TYPES or f.count != 1]
        problems += [f"reading {f.name} has {f.count} elements, expected {readings[f.name]}"
                     for f in identity.readings if f.count != readings[f.name]]
    if not problems:
        size = messages.Layout(identity.commands).size
        if size > identity.max_payload:
            problems.append(f"commands need {size} bytes, the robot accepts {identity.max_payload}")
    if problems:
        raise HandshakeError(f"robot `{identity.robot}` does not match robot description "
                             f"`{robot.robot}`: {'; '.join(problems)}")


class SerialBackend(WallClockCycles):
    """A robot on a serial port, driven one control cycle at a time on the wall clock.

    Args:
        port: an open pyserial port (anything with `read`, `write`, `in_waiting`, `close`).
        robot: the robot description.
        control_period: the network's cycle period dt [s].
        world: goals and start pose for the readings layer (default: none, start at origin).
        watchdog: longest time without a valid reading before stopping [s] (default 3.5
            control periods: 70 ms at 50 Hz).
        handshake_timeout: longest wait for the robot's IDENTITY and first reading [s].
        max_invalid: READINGS frames with non-finite values tolerated in a row.
        clock: the wall clock [s] (monotonic).
        interrupt: called several times per cycle while waiting; raises to end the run at a
            safe point (stop signals, `ib2c.cli.stop_signals`).
    """

    name = "serial"

    def __init__(self, port: Any, robot: RobotSpec, control_period: float, *,
                 world: WorldSpec | None = None, watchdog: float | None = None,
                 handshake_timeout: float = 5.0, max_invalid: int = MAX_INVALID,
                 clock: Callable[[], float] = time.monotonic,
                 interrupt: Callable[[], None] = lambda: None) -> None:
        self.interrupt = interrupt
        self.link = SerialLink(port)
        self.robot = robot
        self.world = world if world is not None else WorldSpec(world="empty")
        self.control_period = float(control_period)
        self.watchdog = float(watchdog) if watchdog is not None else 3.5 * self.control_period
        self.handshake_timeout = float(handshake_timeout)
        self.max_invalid = max_invalid
        self.clock = clock
        self.drive = robot.kinematics()
        self.spin = [k for k, p in enumerate(self.drive.commands) if p.unit == "rad/s"]
        spin_names = [self.drive.commands[k].name for k in self.spin]
        self.suite = SensorSuite(robot, self.spin, spin_names, self.control_period)
        self.readings = Readings(robot, self.world, self.suite)
        self.command_names, self.reading_counts = expected_fields(robot, self.suite)
        self.lasers = [name for name, spec in robot.sensors.items()
                       if isinstance(spec, LaserSpec)]
        self.ranges = {key: (sensor, k) for sensor in self.suite.range_sensors
                       if sensor.name not in self.lasers for k, key in enumerate(sensor.keys)}
        self.encoders = [(name, spec) for name, spec in robot.sensors.items()
                         if isinstance(spec, EncodersSpec)]
        self.encoder_keys = [[f"{name}.{port}" for port in spin_names]
                             for name, _ in self.encoders]
        self.identity: messages.Identity | None = None
        self.sent = np.zeros(len(self.command_names))
        self.collisions = 0
        self.cycle = 0
        self.robot_uptime: int | None = None
        self.next_heartbeat = 0.0
        self._reset_state(self.world.start)

    @property
    def stats(self) -> LinkStatistics:
        """The link's counters."""
        return self.link.stats

    def _reset_state(self, start: tuple[float, float, float]) -> None:
        self.odometry = [float(v) for v in start]
        self.latest: dict[str, Any] | None = None
        self.previous_ticks: list[float] | None = None
        self.robot_time = 0.0
        self.fresh = False
        self.bumped = False
        self.invalid_run = 0
        self.invalid_name = ""
        self.started = self.clock()
        self.last_valid = self.started
        self.now = self.started

    @property
    def time(self) -> float:
        """Wall-clock time since `reset` [s]."""
        return self.now - self.started

    def pose(self) -> tuple[float, float, float]:
        """Odometry pose (x [m], y [m], heading [rad]) since `reset`."""
        return self.odometry[0], self.odometry[1], self.odometry[2]

    def handshake(self) -> messages.Identity:
        """Say hello until the robot identifies itself; check its table (once per connection).

        Raises:
            HandshakeError: on no answer within `handshake_timeout` or any table mismatch.
        """
        if self.identity is not None:
            return self.identity
        period_ms = max(int(round(self.control_period * 1000.0)), 1)
        hello = messages.encode_hello(messages.Hello(protocol.VERSION, period_ms, DEADMAN_MS))
        deadline = self.clock() + self.handshake_timeout
        next_hello = self.clock()
        while True:
            self.interrupt()
            now = self.clock()
            if now >= next_hello:
                self.link.send(protocol.HELLO, hello, resync=True)
                next_hello = now + HELLO_INTERVAL
            for frame in self.link.receive():
                if frame.kind != protocol.IDENTITY:
                    continue
                try:
                    identity = messages.decode_identity(frame.payload)
                except messages.MessageError as error:
                    raise HandshakeError(f"the robot's identity does not parse: {error}"
                                         ) from None
                check_identity(identity, self.robot, self.command_names, self.reading_counts)
                self.identity = identity
                self.command_layout = messages.Layout(identity.commands)
                self.reading_layout = messages.Layout(identity.readings, stamped=True)
                return identity
            if self.clock() >= deadline:
                raise HandshakeError(
                    f"no answer to the hello on {getattr(self.link.port, 'name', 'the port')} "
                    f"within {self.handshake_timeout:g} s; check the port, the baud rate and "
                    f"the firmware")

    def reset(self, seed: int = 0, start: tuple[float, float, float] | None = None
              ) -> dict[str, float]:
        """Handshake, stop the motors, wait for the first reading; return the readings.

        `seed` is unused (a real robot has its own noise).

        Raises:
            HandshakeError: see `handshake`, or when no valid reading follows it in time.
        """
        self.handshake()
        self.stop()
        self.cycle = 0
        self.collisions = 0
        self.readings.reset(start)
        self._reset_state(start if start is not None else self.world.start)
        deadline = self.clock() + self.handshake_timeout
        while self.latest is None:
            self.interrupt()
            self._take(self.link.receive())
            if self.latest is None and self.clock() >= deadline:
                raise HandshakeError(f"the robot identified itself but sent no valid reading "
                                     f"within {self.handshake_timeout:g} s")
        self.started = self.now = self.clock()
        return self._compute()

    def step(self, commands: np.ndarray) -> dict[str, float]:
        """Send this cycle's commands, wait for the cycle's end; return the newest readings.

        Raises:
            WatchdogError: when no valid reading arrives for `watchdog` seconds.
            ReadingError: when more than `max_invalid` readings in a row were not finite.
            RobotStopError: when the robot reports an e-stop.
            LinkError: on a serial I/O failure.
        """
        self._send(commands)
        self.cycle += 1
        deadline = self.started + self.cycle * self.control_period
        self.fresh = False
        while True:
            self.interrupt()
            self._take(self.link.receive())
            now = self.clock()
            if now - self.last_valid > self.watchdog:
                if self.invalid_run:  # the link is alive, the readings are not
                    self._halt(ReadingError(self._invalid_message()))
                self._halt(WatchdogError(f"no valid reading from the robot for "
                                         f"{now - self.last_valid:.3f} s (watchdog "
                                         f"{self.watchdog:g} s)"))
            if now >= self.next_heartbeat:
                self._heartbeat(now)
            if now >= deadline:
                break
        self._end_cycle(now, deadline)
        return self._compute()

    def _halt(self, error: SerialFault) -> None:
        """Send the stop command, then raise `error` saying whether it went out."""
        sent = self.stop()
        raise type(error)(f"{error}; {'sent' if sent else 'COULD NOT SEND'} the stop command")

    def stop(self) -> bool:
        """Send the stop command (wheel spin 0, steering held); False when the link failed."""
        if self.identity is None:
            return True  # nothing was ever commanded
        commands = self.sent.copy()
        commands[self.spin] = 0.0
        try:
            self._send(commands)
        except LinkError:
            return False
        return True

    def close(self, reason: messages.Reason = messages.Reason.END_OF_RUN) -> bool:
        """Send the stop command and an ESTOP, close the port; False when the stop failed."""
        try:
            stopped = self.stop()
            if stopped and self.identity is not None:
                try:
                    self.link.send(protocol.ESTOP, messages.ESTOP.pack(int(reason)))
                except LinkError:
                    pass  # the stop command went out; the deadman covers the rest
            return stopped
        finally:
            self.link.close()

    def _send(self, commands: np.ndarray) -> None:
        self.link.send(protocol.COMMAND, self.command_layout.pack(commands.tolist()))
        self.sent[:] = commands
        self.stats.commands += 1

    def _heartbeat(self, now: float) -> None:
        self.next_heartbeat = now + HEARTBEAT_INTERVAL
        rejected = self.stats.framing + self.stats.crc + self.stats.malformed
        self.link.send(protocol.HEARTBEAT, messages.encode_heartbeat(
            messages.Heartbeat(int(now * 1000.0), 0, rejected)))

    def _take(self, frames: list[protocol.Frame]) -> None:
        """Act on the robot's new frames: readings, heartbeats and e-stops."""
        for frame in frames:
            try:
                if frame.kind == protocol.READINGS:
                    self._reading(self.reading_layout.unpack(frame.payload))
                elif frame.kind == protocol.HEARTBEAT:
                    self._robot_heartbeat(messages.decode_heartbeat(frame.payload))
                elif frame.kind == protocol.ESTOP:
                    reason = messages.decode_estop(frame.payload)
                    self._halt(RobotStopError(f"the robot sent an e-stop ({_reason(reason)})"))
            except messages.MessageError:
                self.link.malformed()

    def _invalid_message(self) -> str:
        return (f"{self.invalid_run} readings in a row with a value that is not finite (last: "
                f"{self.invalid_name})")

    def _robot_heartbeat(self, heartbeat: messages.Heartbeat) -> None:
        self.stats.robot_rejected = heartbeat.rejected
        if heartbeat.flags & messages.FLAG_DEADMAN:
            self.stats.deadman += 1
        previous, self.robot_uptime = self.robot_uptime, heartbeat.uptime_ms
        if previous is not None and 0 < (previous - heartbeat.uptime_ms) % (1 << 32) < 1 << 31:
            self._halt(RobotStopError("the robot rebooted (its uptime went backwards)"))
        if heartbeat.flags & messages.FLAG_ESTOP:
            self._halt(RobotStopError("the robot reports its e-stop latched"))

    def _reading(self, values: tuple) -> None:
        bad = messages.first_non_finite(self.identity.readings, values, 1)  # type: ignore
        if bad is not None:
            self.stats.invalid += 1
            self.invalid_run += 1
            self.invalid_name = bad
            if self.invalid_run > self.max_invalid:
                self._halt(ReadingError(self._invalid_message()))
            return
        self.invalid_run = 0
        latest: dict[str, Any] = {}
        index = 1
        for entry in self.identity.readings:  # type: ignore[union-attr]
            if entry.count == 1:
                latest[entry.name] = float(values[index])
            else:
                latest[entry.name] = np.array(values[index:index + entry.count], dtype=float)
            index += entry.count
        self.robot_time = values[0] / 1000.0
        self.stats.readings += 1
        self.latest = latest
        self.fresh = True
        self.last_valid = self.clock()
        self._integrate(latest)

    def _integrate(self, values: dict[str, Any]) -> None:
        """Dead-reckon the pose from the first encoders' counts since the previous reading."""
        if not self.encoders:
            return
        spec = self.encoders[0][1]
        ticks = [values[key] for key in self.encoder_keys[0]]
        if self.previous_ticks is not None:
            # Forward kinematics is linear in the spin rates, so wheel angle increments give
            # body displacements directly; steering angles are the commanded ones.
            increments = self.sent.copy()
            scale = 2.0 * math.pi / spec.ticks_per_revolution
            for k, port in enumerate(self.spin):
                increments[port] = (ticks[k] - self.previous_ticks[k]) * scale
            dx, dy, turn = self.drive.forward(increments)
            x, y, theta = self.odometry
            x, y, heading = arc_step(x, y, theta, dx, turn)
            middle = theta + 0.5 * turn
            self.odometry = [x - math.sin(middle) * dy, y + math.cos(middle) * dy, heading]
        self.previous_ticks = ticks

    def _compute(self) -> dict[str, float]:
        assert self.latest is not None
        for name in self.reading_counts:
            value = self.latest[name]
            if name in self.lasers:
                scan = self.suite.vectors[name]
                if not np.array_equal(scan, value):
                    scan[:] = value
                    self.suite.scans[name] = scan
                    self.suite.last_update[name] = self.time
                self.suite.values[f"{name}.min"] = float(value.min())
                continue
            self.suite.values[name] = value
            if name in self.ranges:
                sensor, k = self.ranges[name]
                sensor.readings[k] = value
        for (name, _), keys in zip(self.encoders, self.encoder_keys, strict=True):
            self.suite.vectors[name][:] = [self.latest[key] for key in keys]
        return self._robot_readings()


def _reason(code: int) -> str:
    try:
        return messages.Reason(code).name.lower().replace("_", " ")
    except ValueError:
        return f"reason {code}"


"""A real robot behind a serial link, with the interface of the simulator backends.

The host and the robot's microcontroller speak the line protocol of
`ib2c.runtime.serial_protocol` (also described in `docs/serial-protocol.md`):

1. handshake: the host sends `H 1 <period_ms>` (again every second, since many boards reboot
   when the port opens) until the robot answers `I 1 <robot> commands=... readings=...`; the
   announced names must be exactly the drive's actuator commands and the raw readings of the
   robot description's sensors (`ib2c.runtime.sensor_suite` names them: `wheels.left`,
   `bumper`, `sonar.0`, …), otherwise `HandshakeError` says which names differ. A laser cannot
   be described: a scan does not fit a line.
2. the robot streams `S <seq> <t_ms> name=value ...` every `period_ms`; the host sends one
   `C <seq> name=value ...` per control cycle.

`SerialBackend` offers what `ib2c.runtime.simulation.Simulation` uses of a simulator backend
(`robot`, `world`, `control_period`, `readings`, `suite`, `reset`, `step`, `pose`, `time`,
`collisions`, `close`), so the same binding, readings layer and inverse kinematics serve
simulation and hardware. Differences: `step` paces on the wall clock (the one place in ib2c that
reads it: cycle k ends at t₀ + (k + 1)·dt on `time.monotonic`); the pose is odometry from the
encoder counts through the drive's forward kinematics (the start pose when the robot has no
encoders), so goal readings are only as good as dead reckoning; `collisions` counts bumper
presses.

Robustness: lines with a bad checksum or that do not parse are skipped and counted in `stats`,
gaps in the robot's sequence numbers count lost lines; when no valid reading has arrived for
`watchdog` seconds the host sends the stop command (every wheel-spin command 0, steering held)
and raises `WatchdogError`. Serial I/O failures raise `LinkError`. `stop()` and `close()` send
the stop command too, so a caller that stops on any exception leaves the robot standing.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ib2c.designer.robot_description import EncodersSpec, LaserSpec, RobotSpec
from ib2c.library.localization.odometry import arc_step
from ib2c.runtime import serial_protocol as protocol
from ib2c.runtime.readings import Readings
from ib2c.runtime.sensor_suite import SensorSuite, Truth
from ib2c.runtime.world_description import WorldSpec

HELLO_INTERVAL = 1.0


class SerialFault(RuntimeError):
    """Running on the robot failed; the message is one line saying why."""


class HandshakeError(SerialFault):
    """The robot did not answer the hello, or announced other names than described."""


class WatchdogError(SerialFault):
    """No valid reading arrived within the watchdog timeout (the stop command was sent)."""


class LinkError(SerialFault):
    """Reading from or writing to the serial port failed."""


@dataclass
class LinkStatistics:
    """Counters of one connection.

    Attributes:
        readings: valid `S` lines received.
        bad_checksum: lines with a missing or wrong checksum.
        malformed: lines that did not parse, were too long, or lacked announced readings.
        lost: `S` lines missing from the robot's sequence numbers.
        commands: `C` lines sent.
        stale_cycles: control cycles in which no new reading arrived.
        late_cycles: control cycles that ended after their deadline.
    """

    readings: int = 0
    bad_checksum: int = 0
    malformed: int = 0
    lost: int = 0
    commands: int = 0
    stale_cycles: int = 0
    late_cycles: int = 0

    def summary(self) -> str:
        """One line of the counters."""
        return (f"{self.readings} readings, {self.commands} commands, {self.bad_checksum} bad "
                f"checksums, {self.malformed} malformed, {self.lost} lost, {self.stale_cycles} "
                f"stale and {self.late_cycles} late cycles")


@dataclass(frozen=True)
class Identity:
    """What the robot announced in its `I` line."""

    robot: str
    commands: tuple[str, ...]
    readings: tuple[str, ...]


def expected_names(robot: RobotSpec, suite: SensorSuite) -> tuple[list[str], list[str]]:
    """The actuator commands and raw readings the robot must announce.

    Raises:
        HandshakeError: when the description has a laser.
    """
    for name, spec in robot.sensors.items():
        if isinstance(spec, LaserSpec):
            raise HandshakeError(f"robot `{robot.robot}`: laser `{name}` cannot be read over "
                                 f"the serial line protocol; describe the robot without it")
    return [port.name for port in robot.kinematics().commands], list(suite.values)


def open_port(url: str, baud: int) -> Any:
    """Open a serial port (a device path or a pyserial URL such as `loop://`).

    Raises:
        LinkError: when the port cannot be opened.
    """
    import serial

    try:
        return serial.serial_for_url(url, baudrate=baud, timeout=0.01, write_timeout=1.0)
    except (serial.SerialException, OSError, ValueError) as error:
        raise LinkError(f"cannot open {url}: {error}") from None


def _mismatch(what: str, announced: tuple[str, ...], expected: list[str]) -> str | None:
    missing = [n for n in expected if n not in announced]
    extra = [n for n in announced if n not in expected]
    if not missing and not extra:
        return None
    parts = [f"missing {', '.join(missing)}"] if missing else []
    parts += [f"unexpected {', '.join(extra)}"] if extra else []
    return f"{what}: {'; '.join(parts)}"


class SerialBackend:
    """A robot on a serial port, driven one control cycle at a time on the wall clock.

    Args:
        port: an open pyserial port (anything with `read`, `write`, `in_waiting`, `close`).
        robot: the robot description.
        control_period: the network's cycle period dt [s].
        world: goals and start pose for the readings layer (default: none, start at origin).
        watchdog: longest time without a valid reading before stopping [s].
        handshake_timeout: longest wait for the robot's `I` line and first reading [s].
        clock: the wall clock [s] (monotonic).
    """

    name = "serial"

    def __init__(self, port: Any, robot: RobotSpec, control_period: float, *,
                 world: WorldSpec | None = None, watchdog: float = 0.5,
                 handshake_timeout: float = 5.0,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.port = port
        self.robot = robot
        self.world = world if world is not None else WorldSpec(world="empty")
        self.control_period = float(control_period)
        self.watchdog = float(watchdog)
        self.handshake_timeout = float(handshake_timeout)
        self.clock = clock
        self.drive = robot.kinematics()
        self.spin = [k for k, p in enumerate(self.drive.commands) if p.unit == "rad/s"]
        spin_names = [self.drive.commands[k].name for k in self.spin]
        self.suite = SensorSuite(robot, self.spin, spin_names, self.control_period)
        self.readings = Readings(robot, self.world, self.suite)
        self.command_names, self.reading_names = expected_names(robot, self.suite)
        self.ranges = {key: (sensor, k) for sensor in self.suite.range_sensors
                       for k, key in enumerate(sensor.keys)}
        self.encoders = [(name, spec) for name, spec in robot.sensors.items()
                         if isinstance(spec, EncodersSpec)]
        self.encoder_keys = [[f"{name}.{port}" for port in spin_names]
                             for name, _ in self.encoders]
        self.stats = LinkStatistics()
        self.splitter = protocol.LineSplitter()
        self.identity: Identity | None = None
        self.sent = np.zeros(len(self.command_names))
        self.sequence = 0
        self.collisions = 0
        self.cycle = 0
        self._reset_state(self.world.start)

    def _reset_state(self, start: tuple[float, float, float]) -> None:
        self.odometry = [float(v) for v in start]
        self.latest: dict[str, float] | None = None
        self.previous_ticks: list[float] | None = None
        self.remote_sequence: int | None = None
        self.robot_time = 0.0
        self.fresh = False
        self.bumped = False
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

    def handshake(self) -> Identity:
        """Say hello until the robot identifies itself; check its names (once per connection).

        Raises:
            HandshakeError: on no answer within `handshake_timeout` or any name mismatch.
        """
        if self.identity is not None:
            return self.identity
        period_ms = max(int(round(self.control_period * 1000.0)), 1)
        deadline = self.clock() + self.handshake_timeout
        next_hello = self.clock()
        while True:
            now = self.clock()
            if now >= next_hello:
                self._write(protocol.encode("H", [protocol.VERSION, period_ms]))
                next_hello = now + HELLO_INTERVAL
            for message in self._receive():
                if message.kind == "I":
                    self.identity = self._identify(message)
                    return self.identity
            if self.clock() >= deadline:
                raise HandshakeError(
                    f"no answer to the hello on {getattr(self.port, 'name', 'the port')} within "
                    f"{self.handshake_timeout:g} s; check the port, the baud rate and the "
                    f"firmware")

    def _identify(self, message: protocol.Message) -> Identity:
        if message.fields[:1] != (str(protocol.VERSION),):
            raise HandshakeError(f"the robot speaks protocol version "
                                 f"{message.fields[0] if message.fields else '?'}, this host "
                                 f"{protocol.VERSION}")
        identity = Identity(message.fields[1] if len(message.fields) > 1 else "?",
                            message.lists.get("commands", ()), message.lists.get("readings", ()))
        problems = [p for p in (_mismatch("commands", identity.commands, self.command_names),
                                _mismatch("readings", identity.readings, self.reading_names))
                    if p]
        if problems:
            raise HandshakeError(f"robot `{identity.robot}` does not match robot description "
                                 f"`{self.robot.robot}`: {'; '.join(problems)}")
        return identity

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
            self._take(self._receive())
            if self.latest is None and self.clock() >= deadline:
                raise HandshakeError(f"the robot identified itself but sent no valid reading "
                                     f"within {self.handshake_timeout:g} s")
        self.started = self.now = self.clock()
        return self._compute()

    def step(self, commands: np.ndarray) -> dict[str, float]:
        """Send this cycle's commands, wait for the cycle's end; return the newest readings.

        Raises:
            WatchdogError: when no valid reading arrives for `watchdog` seconds.
            LinkError: on a serial I/O failure.
        """
        self._send(commands)
        self.cycle += 1
        deadline = self.started + self.cycle * self.control_period
        self.fresh = False
        while True:
            self._take(self._receive())
            now = self.clock()
            if now - self.last_valid > self.watchdog:
                self.stop()
                raise WatchdogError(f"no valid reading from the robot for "
                                    f"{now - self.last_valid:.2f} s (watchdog "
                                    f"{self.watchdog:g} s); sent the stop command")
            if now >= deadline:
                break
        if now - deadline > self.control_period:
            self.stats.late_cycles += 1
            # Far behind: start counting cycles afresh rather than racing to catch up.
            self.started = now - self.cycle * self.control_period
        if not self.fresh:
            self.stats.stale_cycles += 1
        self.now = now
        return self._compute()

    def stop(self) -> bool:
        """Send the stop command (wheel spin 0, steering held); False when the link failed."""
        commands = self.sent.copy()
        commands[self.spin] = 0.0
        try:
            self._send(commands)
        except LinkError:
            return False
        return True

    def close(self) -> bool:
        """Send the stop command and close the port; False when the stop could not be sent."""
        try:
            return self.stop()
        finally:
            try:
                self.port.close()
            except Exception:  # noqa: BLE001 - closing a failed port must not mask the fault
                pass

    def _send(self, commands: np.ndarray) -> None:
        values = {name: float(commands[k]) for k, name in enumerate(self.command_names)}
        self._write(protocol.encode("C", [self.sequence], values))
        self.sent[:] = commands
        self.sequence += 1
        self.stats.commands += 1

    def _write(self, line: bytes) -> None:
        try:
            self.port.write(line)
            self.port.flush()
        except Exception as error:  # noqa: BLE001 - pyserial raises several types
            raise LinkError(f"writing to the robot failed: {error}") from None

    def _receive(self) -> list[protocol.Message]:
        """Every valid message received now (waits at most the port's read timeout)."""
        try:
            data = self.port.read(max(1, self.port.in_waiting))
        except Exception as error:  # noqa: BLE001 - pyserial raises several types
            raise LinkError(f"reading from the robot failed: {error}") from None
        overlong = self.splitter.overlong
        lines = self.splitter.feed(data)
        self.stats.malformed += self.splitter.overlong - overlong
        messages = []
        for line in lines:
            try:
                messages.append(protocol.parse(line))
            except protocol.ChecksumError:
                self.stats.bad_checksum += 1
            except protocol.ProtocolError:
                self.stats.malformed += 1
        return messages

    def _take(self, messages: list[protocol.Message]) -> None:
        """Accept the valid reading lines among `messages`."""
        for message in messages:
            if message.kind != "S":
                continue
            try:
                sequence = protocol.integer_field(message, 0, "sequence number")
                robot_time = protocol.integer_field(message, 1, "time stamp")
            except protocol.ProtocolError:
                self.stats.malformed += 1
                continue
            if any(name not in message.values for name in self.reading_names):
                self.stats.malformed += 1
                continue
            if self.remote_sequence is not None:
                self.stats.lost += (sequence - self.remote_sequence - 1) \
                    % protocol.SEQUENCE_MODULUS
            self.remote_sequence = sequence
            self.robot_time = robot_time / 1000.0
            self.stats.readings += 1
            self.latest = message.values
            self.fresh = True
            self.last_valid = self.clock()
            self._integrate(message.values)

    def _integrate(self, values: dict[str, float]) -> None:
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
        for name in self.reading_names:
            value = self.latest[name]
            self.suite.values[name] = value
            if name in self.ranges:
                sensor, k = self.ranges[name]
                sensor.readings[k] = value
        for (name, _), keys in zip(self.encoders, self.encoder_keys, strict=True):
            self.suite.vectors[name][:] = [self.latest[key] for key in keys]
        values = self.readings.compute(Truth(self.time, self.pose(), (0.0, 0.0, 0.0), [],
                                             _no_rays))
        bumped = values["bump"] > 0.0
        if bumped and not self.bumped:
            self.collisions += 1
        self.bumped = bumped
        return values


def _no_rays(origins: np.ndarray, directions: np.ndarray, max_range: float
             ) -> tuple[np.ndarray, np.ndarray]:
    """A real robot measures its ranges itself; nothing is cast."""
    count = len(origins)
    return np.full(count, math.inf), np.zeros(count)

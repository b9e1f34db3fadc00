"""An iRobot Create 2 driven over its Open Interface, with the interface of the simulator backends.

`ib2c run --protocol create2` uses it in place of the ib2c line protocol; the robot file needs a
`create2:` section (`ib2c.designer.robot_description.Create2Spec`). The session:

1. handshake: Drive Direct 0 0, Start 128, Safe 131 (or Full 132) and Stream 148 of the
   section's packets (group 100 by default), repeated every second until a valid stream frame
   reports the requested mode in packet 35;
2. every control cycle: one Drive Direct 145 of the wheel-spin commands as surface speeds
   [mm/s] (ω·r, whole, within ±500; the right wheel first), then the stream frames of the cycle
   (one every 15 ms) are parsed, resynchronising on the header, the length, the packet ids and
   the checksum (`oi_codec.StreamParser`);
3. on every exit — the end, Ctrl-C, a fault, a safety stop — `close()` sends Drive Direct 0 0,
   pauses the stream and then Start (Passive) or Stop (Off), as `create2.on_exit` says.

Readings, by the robot file's sensor names: a `bumper` reads its switch from packet 7
(`bump_left`, `bump_right`, or `bump` for either; held `release_cycles` as in the simulator), a
`cliff` one of packets 9–12, a `wheel_drop` sensor `S` reads `S.left` and `S.right` (and the
vector `S`) from packet 7, and `encoders` `S.left`, `S.right` the encoder counts 43/44 unwrapped
across their 16-bit roll-over. A press or a cliff
that lasts a single 15 ms frame still shows in the cycle's readings. The pose is odometry of the
counts through the library's `TickOdometry`.

Safety, on the host because the Create 2 has no watchdog of its own (it keeps its last drive
command for ever):
- the run stops (Drive Direct 0 0) and ends with a one-line reason when packet 35 leaves the
  requested mode (in Safe mode the robot itself stops and falls back to Passive on a cliff, a
  wheel drop or the charger), when a cliff or wheel drop listed in `create2.stop_on` is seen,
  when no valid frame arrives for `watchdog` seconds, or when a wheel speed is not a number;
- a deadman thread sends Drive Direct 0 0 when the controller has sent no command for
  `deadman` seconds (a stalled host), as create_robot's `latch_cmd_duration` does.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ib2c.designer.robot_description import (
    BumperSpec,
    CliffSpec,
    Create2Spec,
    EncodersSpec,
    RobotSpec,
    WheelDropSpec,
)
from ib2c.library.localization.odometry import TickOdometry
from ib2c.library.sensing.encoder import ticks_to_distance
from ib2c.library.sensing.tactile import BumperModel
from ib2c.runtime.create2 import oi_codec as oi
from ib2c.runtime.readings import Readings
from ib2c.runtime.sensor_suite import SensorSuite
from ib2c.runtime.serial_link import SerialFault
from ib2c.runtime.serial_messages import Field, Identity, Reason
from ib2c.runtime.wall_clock import WallClockCycles
from ib2c.runtime.world_description import WorldSpec

RETRY_INTERVAL = 1.0  # between repeated mode and stream requests while none is answered [s]
MODE_PAUSE = 0.02  # after a mode change, before the next command (the Roomba ROI's advice) [s]
_BUMP_MASKS = {"bump_left": oi.BUMP_LEFT, "bump_right": oi.BUMP_RIGHT,
               "bump": oi.BUMP_LEFT | oi.BUMP_RIGHT}
_CLIFF_PACKETS = {"cliff_left": oi.CLIFF_LEFT, "cliff_front_left": oi.CLIFF_FRONT_LEFT,
                  "cliff_front_right": oi.CLIFF_FRONT_RIGHT, "cliff_right": oi.CLIFF_RIGHT}
_CLIFF_NAMES = {packet: name for name, packet in _CLIFF_PACKETS.items()}
_MODES = {"safe": oi.MODE_SAFE, "full": oi.MODE_FULL}


class Create2Fault(SerialFault):
    """Driving the Create 2 failed or was stopped; the message says why in one line."""


class Create2LinkError(Create2Fault):
    """Reading from or writing to the serial port failed."""


class SafetyStop(Create2Fault):
    """The robot's own safety or the host's `stop_on` stopped the wheels."""


@dataclass
class Create2Statistics:
    """Counters of one connection.

    Attributes:
        frames: valid stream frames.
        junk: bytes skipped outside frames.
        bad_checksum: candidate frames with a wrong checksum.
        bad_frames: candidate frames with a wrong length or other packet ids.
        commands: Drive Direct commands sent.
        deadman_stops: stops sent by the deadman because the controller stalled.
        stale_cycles: control cycles without a new frame.
        late_cycles: control cycles that ended after their deadline.
        travel: distance rolled by the wheels, mean of both [m].
    """

    frames: int = 0
    junk: int = 0
    bad_checksum: int = 0
    bad_frames: int = 0
    commands: int = 0
    deadman_stops: int = 0
    stale_cycles: int = 0
    late_cycles: int = 0
    travel: float = 0.0

    def summary(self) -> str:
        """One line of the counters."""
        return (f"{self.frames} frames, {self.commands} commands, {self.bad_checksum} bad "
                f"checksums, {self.bad_frames} bad frames, {self.junk} junk bytes, "
                f"{self.deadman_stops} deadman stops, {self.stale_cycles} stale and "
                f"{self.late_cycles} late cycles, {self.travel:.2f} m rolled")


def required_packets(robot: RobotSpec, settings: Create2Spec) -> set[int]:
    """The sensor packets the robot file's sensors and the host's own checks read.

    >>> from ib2c.designer.robot_description import RobotSpec
    >>> robot = RobotSpec.model_validate({"robot": "r", "drive": {"kind": "differential",
    ...     "track_width": 0.235, "wheel_radius": 0.036}, "body": {"radius": 0.171},
    ...     "create2": {"stop_on": [], "mode": "full"}})
    >>> sorted(required_packets(robot, robot.create2))
    [7, 35, 43, 44]
    """
    packets = {oi.BUMPS_WHEEL_DROPS, oi.OI_MODE, oi.ENCODER_LEFT, oi.ENCODER_RIGHT}
    if "cliff" in settings.stop_on:
        packets.update(oi.CLIFFS)
    for name, spec in robot.sensors.items():
        if isinstance(spec, CliffSpec):
            packets.add(_CLIFF_PACKETS[settings.signal(name, "cliff") or name])
    return packets


class Create2Backend(WallClockCycles):
    """A Create 2 on a serial port, driven one control cycle at a time on the wall clock.

    Args:
        port: an open pyserial port (anything with `read`, `write`, `in_waiting`, `close`).
        robot: the robot description, with its `create2:` section.
        control_period: the network's cycle period dt [s].
        world: goals and start pose for the readings layer (default: none, start at origin).
        watchdog: longest time without a valid stream frame before stopping [s] (default
            3.5 control cycles, at least 0.1 s).
        handshake_timeout: longest wait for the robot to stream in the requested mode [s].
        deadman: longest time without a command from the controller before the deadman
            stops the wheels [s] (default: the larger of 0.2 s and three cycles).
        clock: the wall clock [s] (monotonic).

    Raises:
        Create2Fault: when the robot file cannot describe a Create 2 run.
    """

    name = "create2"

    def __init__(self, port: Any, robot: RobotSpec, control_period: float, *,
                 world: WorldSpec | None = None, watchdog: float | None = None,
                 handshake_timeout: float = 5.0, deadman: float | None = None,
                 clock: Callable[[], float] = time.monotonic,
                 interrupt: Callable[[], None] | None = None) -> None:
        if robot.create2 is None:
            raise Create2Fault(f"robot `{robot.robot}` has no `create2:` section, which "
                               f"`--protocol create2` needs (see docs/create2.md)")
        self.settings = robot.create2
        self.port = port
        self.robot = robot
        self.world = world if world is not None else WorldSpec(world="empty")
        self.control_period = float(control_period)
        # The stream comes every 15 ms; a few cycles of silence mean the link is gone.
        self.watchdog = float(watchdog) if watchdog is not None \
            else max(0.1, 3.5 * self.control_period)
        self.handshake_timeout = float(handshake_timeout)
        self.deadman = max(0.2, 3.0 * self.control_period) if deadman is None else deadman
        self.clock = clock
        # Called while waiting on the port: it raises to end the run (a stop signal).
        self.interrupt = interrupt if interrupt is not None else (lambda: None)
        self.drive = robot.kinematics()
        names = [port.name for port in self.drive.commands]
        if names != ["left", "right"]:
            raise Create2Fault(f"robot `{robot.robot}`: a Create 2 has a differential drive")
        self.mode = _MODES[self.settings.mode]
        self.packets = list(self.settings.packets)
        missing = required_packets(robot, self.settings) - set(_expand(self.packets))
        if missing:
            raise Create2Fault(f"robot `{robot.robot}`: `create2.packets` lacks packet(s) "
                               f"{', '.join(map(str, sorted(missing)))}; stream them or "
                               f"group 100")
        frame = oi.stream_length(self.packets) + 3
        if frame > oi.STREAM_BYTE_BUDGET:
            raise Create2Fault(f"robot `{robot.robot}`: a stream frame of `create2.packets` has "
                               f"{frame} bytes, more than the {oi.STREAM_BYTE_BUDGET} that fit "
                               f"15 ms at 115200 baud")
        self.parser = oi.StreamParser(self.packets, self._on_frame)
        params = robot.drive_params()
        self.wheel_radius = params["wheel_radius"]
        self.suite = SensorSuite(robot, [0, 1], names, self.control_period)
        self.readings = Readings(robot, self.world, self.suite)
        self.reading_names = list(self.suite.values)
        self._map_sensors(robot)
        self.odometry = TickOdometry(self.ticks_per_revolution, self.wheel_radius,
                                     params["track_width"])
        self.stats = Create2Statistics()
        self.identity: Identity | None = None
        self.sent = np.zeros(2)
        self.collisions = 0
        self.cycle = 0
        self.lock = threading.Lock()
        self.stopping = threading.Event()
        self.deadman_thread: threading.Thread | None = None
        self._reset_state(self.world.start)

    def _map_sensors(self, robot: RobotSpec) -> None:
        self.bumpers = [(name, _BUMP_MASKS[self.settings.signal(name, "bumper") or name],
                         BumperModel(spec.release_cycles))
                        for name, spec in robot.sensors.items() if isinstance(spec, BumperSpec)]
        self.cliffs = [(name, _CLIFF_PACKETS[self.settings.signal(name, "cliff") or name])
                       for name, spec in robot.sensors.items() if isinstance(spec, CliffSpec)]
        self.wheel_drops = [name for name, spec in robot.sensors.items()
                            if isinstance(spec, WheelDropSpec)]
        encoders = [(name, spec) for name, spec in robot.sensors.items()
                    if isinstance(spec, EncodersSpec)]
        self.encoders = [name for name, _ in encoders]
        self.ticks_per_revolution = (float(encoders[0][1].ticks_per_revolution) if encoders
                                     else oi.COUNTS_PER_REVOLUTION)

    def _reset_state(self, start: tuple[float, float, float]) -> None:
        self.odometry.reset(*start)
        for _, _, bumper in self.bumpers:
            bumper.reset()
        self.pose_now = tuple(float(v) for v in start)
        self.raw_counts: tuple[int, int] | None = None
        self.counts = [0, 0]
        self.reported_mode: int | None = None
        self.bits = 0  # packet 7, every bit set in a frame since the last readings
        self.cliffs_seen = 0  # bit k: cliff packet 9 + k read 1 since the last readings
        self.fresh = False
        self.bumped = False
        self.started = self.clock()
        self.last_valid = self.started
        self.now = self.started
        self.last_command = self.started

    @property
    def time(self) -> float:
        """Wall-clock time since `reset` [s]."""
        return self.now - self.started

    def pose(self) -> tuple[float, float, float]:
        """Odometry pose (x [m], y [m], heading [rad]) since `reset`."""
        return self.pose_now  # type: ignore[return-value]

    # -- the session ------------------------------------------------------------------------

    def handshake(self) -> Identity:
        """Wake the OI, enter the run's mode and start the stream (once per connection).

        Raises:
            Create2Fault: when no valid frame in the requested mode arrives in time.
        """
        if self.identity is not None:
            return self.identity
        deadline = self.clock() + self.handshake_timeout
        retry = self.clock()
        mode_command = oi.SAFE if self.mode == oi.MODE_SAFE else oi.FULL
        while self.reported_mode != self.mode:
            now = self.clock()
            if now >= deadline:
                raise Create2Fault(self._no_mode_reason())
            if now >= retry:
                # Stop first: a robot left driving by a killed host obeys until told otherwise.
                self._write(oi.drive_direct(0, 0) + bytes([oi.START]))
                time.sleep(MODE_PAUSE)
                self._write(bytes([mode_command]))
                time.sleep(MODE_PAUSE)
                self._write(oi.packet_list(oi.STREAM, self.packets))
                retry = now + RETRY_INTERVAL
            self._pump()
        self.identity = Identity(
            version=0, max_payload=oi.STREAM_BYTE_BUDGET,
            robot=f"Create 2 ({oi.MODE_NAMES[self.mode]} mode, packets "
                  f"{', '.join(map(str, self.packets))})",
            commands=(Field("left", "d"), Field("right", "d")),
            readings=tuple(Field(name, "d") for name in self.reading_names))
        self.deadman_thread = threading.Thread(target=self._watch_commands, daemon=True)
        self.deadman_thread.start()
        return self.identity

    def _no_mode_reason(self) -> str:
        if self.reported_mode is None:
            return (f"no valid stream frame from the Create 2 on "
                    f"{getattr(self.port, 'name', 'the port')} within "
                    f"{self.handshake_timeout:g} s ({self.parser.junk} other bytes); check the "
                    f"cable and the baud rate (115200), and wake the robot with its Clean "
                    f"button (docs/create2.md)")
        return (f"the Create 2 stays in {oi.MODE_NAMES.get(self.reported_mode, '?')} mode, not "
                f"{oi.MODE_NAMES[self.mode]}: a wheel hangs, a cliff sensor sees no floor or "
                f"the charger is on (a bench run with the wheels in the air needs `create2: "
                f"{{mode: full, stop_on: []}}`)")

    def reset(self, seed: int = 0, start: tuple[float, float, float] | None = None
              ) -> dict[str, float]:
        """Handshake, stop the wheels, wait for the first frame; return the readings.

        `seed` is unused (a real robot has its own noise).
        """
        self.handshake()
        self.stop()
        self.cycle = 0
        self.collisions = 0
        self.readings.reset(start)
        self._reset_state(start if start is not None else self.world.start)
        deadline = self.clock() + self.handshake_timeout
        while self.raw_counts is None:
            self._pump()
            if self.raw_counts is None and self.clock() >= deadline:
                raise Create2Fault(f"the Create 2 sent no valid stream frame within "
                                   f"{self.handshake_timeout:g} s after the handshake")
        self._check()
        self.started = self.now = self.clock()
        return self._compute()

    def step(self, commands: np.ndarray) -> dict[str, float]:
        """Send this cycle's wheel speeds, wait for the cycle's end; return the newest readings.

        Raises:
            SafetyStop: the robot left the run's mode, or a cliff or wheel drop of `stop_on`.
            Create2Fault: no valid frame for `watchdog` seconds, or a wheel speed not a number.
            Create2LinkError: on a serial I/O failure.
        """
        self._send(commands)
        self.cycle += 1
        deadline = self.started + self.cycle * self.control_period
        self.fresh = False
        while True:
            self._pump()
            self._check()
            now = self.clock()
            if now - self.last_valid > self.watchdog:
                self.stop()
                raise Create2Fault(f"no valid stream frame from the Create 2 for "
                                   f"{now - self.last_valid:.2f} s (watchdog "
                                   f"{self.watchdog:g} s)")
            if now >= deadline:
                break
        self._end_cycle(now, deadline)
        return self._compute()

    def stop(self) -> bool:
        """Send Drive Direct 0 0; False when the link failed."""
        try:
            self._write(oi.drive_direct(0, 0))
        except Create2LinkError:
            return False
        self.sent[:] = 0.0
        return True

    def close(self, reason: Reason = Reason.END_OF_RUN) -> bool:
        """Stop the wheels, pause the stream, leave the mode; close the port.

        Args:
            reason: why the run ends (the Open Interface has no frame to tell it).

        Returns:
            False when the stop could not be sent.
        """
        self.stopping.set()
        if self.deadman_thread is not None:
            self.deadman_thread.join(1.0)
        stopped = self.stop()
        try:
            farewell = {"passive": bytes([oi.START]), "off": bytes([oi.STOP]), "stay": b""}
            self._write(oi.pause_resume(False) + farewell[self.settings.on_exit])
        except Create2LinkError:
            pass
        try:
            self.port.close()
        except Exception:  # noqa: BLE001 - closing a failed port must not mask the fault
            pass
        return stopped

    # -- the link ---------------------------------------------------------------------------

    def _send(self, commands: np.ndarray) -> None:
        left, right = (float(commands[k]) * self.wheel_radius * 1000.0 for k in (0, 1))
        if math.isnan(left) or math.isnan(right):
            self.stop()
            raise Create2Fault(f"the controller commanded a wheel speed that is not a number "
                               f"(left {left}, right {right} mm/s)")
        self._write(oi.drive_direct(right, left))
        self.sent[:] = commands
        self.stats.commands += 1
        self.last_command = self.clock()

    def _write(self, data: bytes) -> None:
        try:
            with self.lock:
                self.port.write(data)
                self.port.flush()
        except Exception as error:  # noqa: BLE001 - pyserial raises several types
            raise Create2LinkError(f"writing to the Create 2 failed: {error}") from None

    def _watch_commands(self) -> None:
        """The deadman: stop the wheels once when the controller has gone quiet."""
        stopped = False
        while not self.stopping.wait(0.05):
            quiet = self.clock() - self.last_command > self.deadman
            if quiet and not stopped and self.sent.any():
                try:
                    self._write(oi.drive_direct(0, 0))
                except Create2LinkError:
                    return
                self.stats.deadman_stops += 1
            stopped = quiet

    def _pump(self) -> None:
        """Parse whatever has arrived (waits at most the port's read timeout)."""
        self.interrupt()
        try:
            data = self.port.read(max(1, self.port.in_waiting))
        except Exception as error:  # noqa: BLE001 - pyserial raises several types
            raise Create2LinkError(f"reading from the Create 2 failed: {error}") from None
        if data:
            self.parser.feed(data)
            parser = self.parser
            self.stats.junk = parser.junk
            self.stats.bad_checksum = parser.bad_checksum
            self.stats.bad_frames = parser.bad_length + parser.bad_layout

    def _on_frame(self, values: dict[int, int]) -> None:
        raw = (values[oi.ENCODER_LEFT], values[oi.ENCODER_RIGHT])
        if self.raw_counts is not None:
            rolled = 0
            for side in (0, 1):
                delta = oi.encoder_delta(raw[side], self.raw_counts[side])
                self.counts[side] += delta
                rolled += abs(delta)
            self.stats.travel += ticks_to_distance(0.5 * rolled, self.ticks_per_revolution,
                                                   self.wheel_radius)
        self.raw_counts = raw
        self.pose_now = self.odometry.update(self.counts[0], self.counts[1])
        self.reported_mode = values[oi.OI_MODE]
        self.bits |= values[oi.BUMPS_WHEEL_DROPS]
        self.cliffs_seen |= _cliff_bits(values)
        self.stats.frames += 1
        self.fresh = True
        self.last_valid = self.clock()

    def _check(self) -> None:
        """Stop and end the run on what must not be driven through."""
        stop_on = self.settings.stop_on
        if "cliff" in stop_on and self.cliffs_seen:
            names = ", ".join(_CLIFF_NAMES[p] for p in oi.CLIFFS
                              if self.cliffs_seen & _cliff_bit(p))
            self._safety_stop(f"the Create 2's cliff sensor {names} sees no floor")
        drops = self.bits & (oi.WHEEL_DROP_LEFT | oi.WHEEL_DROP_RIGHT)
        if "wheel_drop" in stop_on and drops:
            wheels = " and ".join(side for side, bit in (("left", oi.WHEEL_DROP_LEFT),
                                                         ("right", oi.WHEEL_DROP_RIGHT))
                                  if drops & bit)
            self._safety_stop(f"the Create 2's {wheels} wheel dropped")
        if self.reported_mode is not None and self.reported_mode != self.mode:
            self._safety_stop(
                f"the Create 2 left {oi.MODE_NAMES[self.mode]} mode for "
                f"{oi.MODE_NAMES.get(self.reported_mode, '?')} (its own safety on a cliff, a "
                f"wheel drop or the charger, or a button)")

    def _safety_stop(self, reason: str) -> None:
        self.stop()
        raise SafetyStop(reason)

    def _compute(self) -> dict[str, float]:
        values = self.suite.values
        bits = self.bits
        for name, mask, bumper in self.bumpers:
            values[name] = bumper.measure(bool(bits & mask))
        for name, packet in self.cliffs:
            values[name] = 1.0 if self.cliffs_seen & _cliff_bit(packet) else 0.0
        for name in self.wheel_drops:
            left = 1.0 if bits & oi.WHEEL_DROP_LEFT else 0.0
            right = 1.0 if bits & oi.WHEEL_DROP_RIGHT else 0.0
            values[f"{name}.left"], values[f"{name}.right"] = left, right
            self.suite.vectors[name][:] = (left, right)
        for name in self.encoders:
            values[f"{name}.left"], values[f"{name}.right"] = map(float, self.counts)
            self.suite.vectors[name][:] = self.counts
        # Events are held for one set of readings; the next starts from the newest frame.
        self.bits = self.parser.values.get(oi.BUMPS_WHEEL_DROPS, 0)
        self.cliffs_seen = _cliff_bits(self.parser.values)
        return self._robot_readings()


def _cliff_bit(packet: int) -> int:
    return 1 << (packet - oi.CLIFF_LEFT)


def _cliff_bits(values: dict[int, int]) -> int:
    """The cliff packets 9–12 of a frame that read 1, as bits 0–3."""
    return sum(_cliff_bit(p) for p in oi.CLIFFS if values.get(p))


def _expand(packets: list[int]) -> list[int]:
    try:
        return oi.expand(packets)
    except oi.OIError as error:
        raise Create2Fault(f"`create2.packets`: {error}") from None


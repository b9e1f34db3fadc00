"""An iRobot Create 2 Open Interface emulated on a pseudo-terminal, after the published OI spec.

`OIEmulator` is the robot's side of the OI as a state machine without I/O: bytes in
(`receive`), time passes (`advance`), bytes out (`take_output`). It follows the specification
where the host can tell:

- modes Off, Passive, Safe and Full, entered by Start 128, Safe 131 (and Control 130), Full 132,
  Stop 173 and Reset 7 (which also prints a boot banner), Power 133 and the cleaning commands
  (both to Passive, without cleaning); in Off only Start and Reset are heard; actuator commands
  are obeyed in Safe and Full only; Safe mode stops the wheels and falls back to Passive on a
  wheel drop, on the charger, and on a cliff while driving forward or backing on a small radius;
- every command takes exactly its data bytes and waits for missing ones without a timeout;
- Drive 137 (with the special radii), Drive Direct 145 and Drive PWM 146 (scaled to ±500 mm/s)
  turn the wheels; the requested speeds are reported in packets 39–42;
- Sensors 142, Query List 149, Stream 148 (a frame every 15 ms, checksum as specified, an empty
  list ends it) and Pause/Resume Stream 150, with every packet 7–58 and every group;
- encoder counts 43/44 from the wheels' motion (direction from the commanded speed, as on the
  robot's square-wave encoders), wrapping at 2¹⁶; Distance 19 and Angle 20 since the last report.

The emulated robot drives on a floor with, optionally, a wall across its way at x = `wall` (the
bumpers press when the body's front reaches it, the wheels slip) and a drop-off at x = `cliff`
(a cliff sensor past it reads 1). Geometry and sensor positions are approximations of the
robot's (`BODY_RADIUS`, `CLIFF_SENSORS`); power readings are plausible constants.

`PtyEmulator` runs an `OIEmulator` on a pty in a thread, on the wall clock; its `port` is what
`ib2c run --protocol create2 --port` opens. `python -m ib2c.runtime.create2.emulator` serves
one until Ctrl-C.
"""

from __future__ import annotations

import math
import os
import select
import signal
import threading
import time
import tty
from dataclasses import dataclass

from ib2c.runtime.create2 import oi_codec as oi

BODY_RADIUS = 0.171  # [m]
# Cliff sensor positions in the body frame [m], x forward, y left.
CLIFF_SENSORS = {oi.CLIFF_LEFT: (0.07, 0.14), oi.CLIFF_FRONT_LEFT: (0.155, 0.05),
                 oi.CLIFF_FRONT_RIGHT: (0.155, -0.05), oi.CLIFF_RIGHT: (0.07, -0.14)}
MILLIMETRES_PER_COUNT = math.pi * oi.WHEEL_DIAMETER * 1000.0 / oi.COUNTS_PER_REVOLUTION
BANNER = b"bl-start\r\nSTR730\r\nr3_robot/tags/release-3.3.0 (emulated)\r\n"
_ACTUATORS = {oi.DRIVE, oi.DRIVE_DIRECT, oi.DRIVE_PWM, oi.MOTORS, oi.PWM_MOTORS, oi.LEDS,
              oi.PLAY, oi.SCHEDULING_LEDS, oi.DIGIT_LEDS_RAW, oi.DIGIT_LEDS_ASCII, oi.BUTTONS}
_TO_PASSIVE = {oi.START, oi.POWER, oi.SPOT, oi.CLEAN, oi.MAX_CLEAN, oi.SEEK_DOCK}


@dataclass
class Floor:
    """What the emulated robot drives on.

    Attributes:
        wall: x of a wall across the floor [m] (None: no wall).
        cliff: x beyond which the floor drops away [m] (None: no drop-off).
    """

    wall: float | None = None
    cliff: float | None = None


class OIEmulator:
    """The Create 2's Open Interface as a state machine (no I/O, no clock of its own).

    Args:
        floor: the wall and drop-off ahead.
        counts: the encoder counters at power-on (left, right) [1], e.g. near the wrap.

    Attributes:
        mode: the OI mode (`oi.MODE_OFF` …).
        right, left: the wheel speeds in effect [mm/s].
        x, y, heading: the robot's pose on the floor [m, m, rad].
        wheel_drop: (left, right) wheels hanging; `lift()` raises both.
        charger: the charger is plugged in and powered.
        executed: every command obeyed or refused, as (opcode, data bytes, obeyed).
        frames: stream frames sent.
    """

    def __init__(self, floor: Floor | None = None, counts: tuple[int, int] = (0, 0)) -> None:
        self.floor = floor if floor is not None else Floor()
        self.mode = oi.MODE_OFF
        self.pending = bytearray()
        self.output = bytearray()
        self.right = self.left = 0.0
        self.velocity = self.radius = 0
        self.counts = [float(counts[0]), float(counts[1])]
        self.x = self.y = self.heading = 0.0
        self.distance = self.angle = 0.0
        self.wheel_drop = [False, False]
        self.lifted = False
        self.charger = False
        self.stream: list[int] = []
        self.streaming = False
        self.since_frame = 0.0
        self.songs: dict[int, bytes] = {}
        self.baud_code = 11
        self.executed: list[tuple[int, bytes, bool]] = []
        self.frames = 0

    # -- bytes in ---------------------------------------------------------------------------

    def receive(self, data: bytes) -> None:
        """Take bytes from the host and obey every command that is complete."""
        self.pending += data
        while self.pending:
            opcode = self.pending[0]
            if opcode not in oi.COMMAND_DATA_BYTES or (
                    self.mode == oi.MODE_OFF and opcode not in (oi.START, oi.RESET)):
                del self.pending[:1]  # not a command the OI hears now
                continue
            size = self._command_size(opcode)
            if size is None or len(self.pending) < size:
                return  # the OI waits for the rest, however long it takes
            data = bytes(self.pending[1:size])
            del self.pending[:size]
            self._obey(opcode, data)

    def _command_size(self, opcode: int) -> int | None:
        """Bytes of the command at the head of `pending`, opcode included (None: not known)."""
        fixed = oi.COMMAND_DATA_BYTES[opcode]
        if fixed is not None:
            return 1 + fixed
        if opcode == oi.SONG:
            return 3 + 2 * self.pending[2] if len(self.pending) >= 3 else None
        return 2 + self.pending[1] if len(self.pending) >= 2 else None

    def _obey(self, opcode: int, data: bytes) -> None:
        obeyed = self.mode in (oi.MODE_SAFE, oi.MODE_FULL) or opcode not in _ACTUATORS
        self.executed.append((opcode, data, obeyed))
        if not obeyed:
            return
        if opcode in _TO_PASSIVE:
            self._enter(oi.MODE_PASSIVE)
        elif opcode in (oi.SAFE, oi.CONTROL):
            self._enter(oi.MODE_SAFE)
        elif opcode == oi.FULL:
            self._enter(oi.MODE_FULL)
        elif opcode in (oi.STOP, oi.RESET):
            self._enter(oi.MODE_OFF)
            self.stream, self.streaming = [], False
            if opcode == oi.RESET:
                self.output += BANNER
        elif opcode == oi.BAUD and data[0] <= 11:
            self.baud_code = data[0]
        elif opcode == oi.DRIVE_DIRECT:
            right, left = _signed(data[0:2]), _signed(data[2:4])
            self._set_wheels(right, left)
            self.velocity, self.radius = 0, 0
        elif opcode == oi.DRIVE:
            self.velocity, self.radius = _signed(data[0:2]), _signed(data[2:4])
            self._set_wheels(*_drive_wheels(self.velocity, self.radius))
        elif opcode == oi.DRIVE_PWM:
            scale = oi.MAX_WHEEL_SPEED / 255.0
            self._set_wheels(_signed(data[0:2]) * scale, _signed(data[2:4]) * scale)
        elif opcode == oi.SONG:
            self.songs[data[0]] = data[2:]
        elif opcode == oi.SENSORS:
            if oi.is_packet(data[0]):
                self.output += self._packets([data[0]], with_ids=False)
        elif opcode == oi.QUERY_LIST:
            self.output += self._packets(data[1:], with_ids=False)
        elif opcode == oi.STREAM:
            self.stream = [p for p in data[1:] if oi.is_packet(p)]
            self.streaming = bool(self.stream)
            self.since_frame = 0.0
        elif opcode == oi.PAUSE_RESUME_STREAM:
            self.streaming = data[0] == 1 and bool(self.stream)

    def _enter(self, mode: int) -> None:
        if mode != self.mode and mode in (oi.MODE_OFF, oi.MODE_PASSIVE):
            self.right = self.left = 0.0
            self.velocity = self.radius = 0
        self.mode = mode

    def _set_wheels(self, right: float, left: float) -> None:
        limit = oi.MAX_WHEEL_SPEED
        self.right = float(min(max(right, -limit), limit))
        self.left = float(min(max(left, -limit), limit))
        self._check_safety()

    # -- time passes ------------------------------------------------------------------------

    def advance(self, dt: float) -> None:
        """Let `dt` [s] pass: the wheels turn, Safe mode watches, stream frames fall due."""
        self._move(dt)
        self._check_safety()
        self.since_frame += dt
        if self.streaming and self.since_frame >= oi.SENSOR_PERIOD:
            # Behind by several periods (a stalled thread): one frame, as the robot sends.
            self.since_frame = min(self.since_frame - oi.SENSOR_PERIOD, oi.SENSOR_PERIOD)
            self.output += oi.stream_frame(self._packets(self.stream, with_ids=True))
            self.frames += 1

    def _move(self, dt: float) -> None:
        right = self.right * dt / 1000.0
        left = self.left * dt / 1000.0
        for side, travel in ((0, left), (1, right)):
            self.counts[side] += travel * 1000.0 / MILLIMETRES_PER_COUNT
        if self.lifted or any(self.wheel_drop):
            return  # wheels spin in the air
        forward = 0.5 * (right + left)
        turn = (right - left) / oi.WHEEL_BASE
        self.distance += forward * 1000.0
        self.angle += math.degrees(turn)
        middle = self.heading + 0.5 * turn
        x = self.x + forward * math.cos(middle)
        if self.floor.wall is not None:
            x = min(x, self.floor.wall - BODY_RADIUS)  # held by the wall, the wheels slip
        self.x = x
        self.y += forward * math.sin(middle)
        self.heading += turn

    def _check_safety(self) -> None:
        if self.mode != oi.MODE_SAFE:
            return
        forward = self.right + self.left
        # |R| = (b/2)·|vr + vl| / |vr − vl| below the body radius
        small_radius = 0.5 * oi.WHEEL_BASE * abs(forward) < BODY_RADIUS * abs(
            self.right - self.left)
        cliff = any(self.cliff(packet) for packet in oi.CLIFFS)
        if (any(self.wheel_drop) or self.lifted or self.charger
                or (cliff and (forward > 0 or (forward < 0 and small_radius)))):
            self._enter(oi.MODE_PASSIVE)

    # -- what the sensors see ---------------------------------------------------------------

    def lift(self, lifted: bool = True) -> None:
        """Pick the robot up (its wheels drop, its cliff sensors lose the floor) or set it down."""
        self.lifted = lifted
        self._check_safety()

    def cliff(self, packet: int) -> bool:
        """Whether the cliff sensor of `packet` (9–12) sees no floor."""
        if self.lifted:
            return True
        if self.floor.cliff is None:
            return False
        px, py = CLIFF_SENSORS[packet]
        return self.x + math.cos(self.heading) * px - math.sin(self.heading) * py \
            >= self.floor.cliff

    def bumps(self) -> tuple[bool, bool]:
        """The (left, right) bumper switches, pressed where the wall touches the body."""
        wall = self.floor.wall
        if wall is None or self.x < wall - BODY_RADIUS - 1e-6:
            return False, False
        bearing = math.remainder(-self.heading, 2.0 * math.pi)  # the wall's normal, body frame
        if abs(bearing) >= 0.5 * math.pi:
            return False, False
        return bearing > -0.3, bearing < 0.3

    def packet_value(self, packet: int) -> int:
        """The value packet `packet` (7–58) reports now; Distance and Angle restart from 0."""
        if packet == oi.BUMPS_WHEEL_DROPS:
            left, right = self.bumps()
            drop_left, drop_right = (True, True) if self.lifted else self.wheel_drop
            return ((oi.BUMP_RIGHT if right else 0) | (oi.BUMP_LEFT if left else 0)
                    | (oi.WHEEL_DROP_RIGHT if drop_right else 0)
                    | (oi.WHEEL_DROP_LEFT if drop_left else 0))
        if packet in CLIFF_SENSORS:
            return int(self.cliff(packet))
        if 28 <= packet <= 31:
            return 0 if self.cliff(packet - 19) else 2600  # reflected light from the floor
        if packet == oi.DISTANCE:
            self.distance, value = _report(self.distance)
            return value
        if packet == oi.ANGLE:
            self.angle, value = _report(self.angle)
            return value
        if packet in (oi.ENCODER_LEFT, oi.ENCODER_RIGHT):
            return math.floor(self.counts[packet - oi.ENCODER_LEFT]) & 0xFFFF
        values = {
            8: 0, 21: 0, 22: 15200, 23: -180 - int(abs(self.right) + abs(self.left)) // 2,
            24: 24, 25: 2400, 26: 2696, 34: int(self.charger), 35: self.mode,
            38: len(self.stream), 39: self.velocity, 40: self.radius, 41: int(self.right),
            42: int(self.left), 54: int(abs(self.left)) // 3, 55: int(abs(self.right)) // 3,
            58: int(self.right + self.left > 0 and not self.lifted),
        }
        return values.get(packet, 0)

    def _packets(self, packet_ids, with_ids: bool) -> bytes:
        """The data of `packet_ids` (and groups), each after its id when `with_ids`."""
        data = bytearray()
        for packet_id in packet_ids:
            if not oi.is_packet(packet_id):
                continue
            if with_ids:
                data.append(packet_id)
            for member in oi.GROUPS.get(packet_id, (packet_id,)):
                data += oi.encode_packet(member, self.packet_value(member))
        return bytes(data)

    def take_output(self) -> bytes:
        """The bytes the robot has sent since the last call."""
        data = bytes(self.output)
        self.output.clear()
        return data


def _signed(data: bytes) -> int:
    return int.from_bytes(data, "big", signed=True)


def _report(accumulated: float) -> tuple[float, int]:
    """A since-last-request value as a signed 16-bit whole number, and what is left over."""
    value = int(min(max(round(accumulated), -32768), 32767))
    return accumulated - value, value


def _drive_wheels(velocity: int, radius: int) -> tuple[float, float]:
    """(right, left) wheel speeds [mm/s] of Drive 137's velocity [mm/s] and radius [mm]."""
    if radius in (-32768, 32767):
        return float(velocity), float(velocity)
    if radius == -1:
        return float(-velocity), float(velocity)
    if radius == 1:
        return float(velocity), float(-velocity)
    radius = min(max(radius, -2000), 2000)
    half = oi.WHEEL_BASE * 500.0  # half the wheel base [mm]
    return velocity * (radius + half) / radius, velocity * (radius - half) / radius


class PtyEmulator:
    """An `OIEmulator` behind a pseudo-terminal, running on the wall clock in a thread.

    Use it as a context manager; `port` is the device the host opens. Between bytes it lets
    time pass in steps of at most `step` [s]. Tests change the robot's world under `lock`.

    Attributes:
        robot: the emulated OI.
        port: the pty's device path.
        received: every byte the host sent.
    """

    def __init__(self, robot: OIEmulator | None = None, step: float = 0.005) -> None:
        self.robot = robot if robot is not None else OIEmulator()
        self.step = step
        self.lock = threading.Lock()
        self.master, self.slave = os.openpty()
        tty.setraw(self.slave)
        os.set_blocking(self.master, False)
        self.port = os.ttyname(self.slave)
        self.received = bytearray()
        self.corrupt = 0
        self.dropped = 0
        self.done = threading.Event()
        self.thread = threading.Thread(target=self._serve, daemon=True)

    def __enter__(self) -> PtyEmulator:
        self.thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Stop serving and close the pty."""
        self.done.set()
        if self.thread.is_alive():
            self.thread.join(5.0)
        for fd in (self.master, self.slave):
            try:
                os.close(fd)
            except OSError:
                pass

    def inject(self, data: bytes) -> None:
        """Send `data` to the host as it is (line noise)."""
        self._write(data)

    def corrupt_frames(self, count: int = 1) -> None:
        """Damage the checksum of the next `count` stream frames."""
        with self.lock:
            self.corrupt += count

    def _serve(self) -> None:
        last = time.monotonic()
        while not self.done.is_set():
            ready, _, _ = select.select([self.master], [], [], self.step)
            data = b""
            if ready:
                try:
                    data = os.read(self.master, 4096)
                except BlockingIOError:
                    pass
                except OSError:
                    return
            now = time.monotonic()
            with self.lock:
                if data:
                    self.received += data
                    self.robot.receive(data)
                frames = self.robot.frames
                self.robot.advance(now - last)
                output = self.robot.take_output()
                if self.corrupt and self.robot.frames > frames and output:
                    self.corrupt -= 1
                    output = output[:-1] + bytes([(output[-1] + 1) & 0xFF])
            last = now
            if output:
                self._write(output)

    def _write(self, data: bytes) -> None:
        try:
            os.write(self.master, data)
        except OSError:
            self.dropped += len(data)  # the host does not read; a UART would lose them too


def main(argv: list[str] | None = None) -> int:
    """Serve an emulated Create 2 on a pty until Ctrl-C; print the port to open."""
    import argparse

    parser = argparse.ArgumentParser(prog="python -m ib2c.runtime.create2.emulator",
                                     description="An emulated iRobot Create 2 on a pty.")
    parser.add_argument("--wall", type=float, metavar="X", help="a wall at x = X [m]")
    parser.add_argument("--cliff", type=float, metavar="X", help="a drop-off at x = X [m]")
    args = parser.parse_args(argv)
    ended = threading.Event()
    for number in (signal.SIGINT, signal.SIGTERM):
        signal.signal(number, lambda *_: ended.set())
    with PtyEmulator(OIEmulator(Floor(args.wall, args.cliff))) as emulator:
        print(f"emulated Create 2 on {emulator.port} (Ctrl-C ends it)", flush=True)
        while not ended.wait(0.5):
            pass
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""The C reference firmware (`firmware/ib2c_firmware.c`) compiled on the host and driven here.

`build_library` compiles the firmware with the system C compiler into a shared library;
`Firmware` loads it, hands it a name table made from a robot description (`firmware_table`)
and a HAL whose callbacks are Python functions, and exposes `poll`, `estop` and the firmware's
counters. The emulator (`ib2c.runtime.firmware_emulator`) bridges that HAL to the simulator;
the tests drive it with a hand-made clock. The firmware code that runs is exactly the code a
robot's microcontroller runs.
"""

from __future__ import annotations

import ctypes
import hashlib
import importlib
import os
import shutil
import subprocess
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ib2c.designer.robot_description import BumperSpec, EncodersSpec, LaserSpec, RobotSpec
from ib2c.runtime.sensor_suite import SensorSuite
from ib2c.runtime.serial_backend import expected_fields

# The sources are package data of `ib2c.firmware`: found in the source tree and when installed.
SOURCE = Path(str(importlib.import_module("ib2c.firmware").__file__)).resolve().parent
# The host build takes the largest frames the protocol allows (a laser scan fits).
DEFINES = {"IB2C_MAX_PAYLOAD": 1019, "IB2C_MAX_SENSORS": 512, "IB2C_MAX_ENCODERS": 8}


class FirmwareError(RuntimeError):
    """The firmware could not be built or refused its configuration."""


MOTORS = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.POINTER(ctypes.c_float), ctypes.c_uint8)
ENCODERS = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.POINTER(ctypes.c_int32))
SENSORS = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.POINTER(ctypes.c_float))
CLOCK = ctypes.CFUNCTYPE(ctypes.c_uint32, ctypes.c_void_p)
READ = ctypes.CFUNCTYPE(ctypes.c_size_t, ctypes.c_void_p, ctypes.POINTER(ctypes.c_uint8),
                        ctypes.c_size_t)
WRITE = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.POINTER(ctypes.c_uint8), ctypes.c_size_t)


class _Command(ctypes.Structure):
    _fields_ = [("name", ctypes.c_char_p), ("type", ctypes.c_char), ("limit", ctypes.c_float)]


class _Reading(ctypes.Structure):
    _fields_ = [("name", ctypes.c_char_p), ("type", ctypes.c_char), ("count", ctypes.c_uint16),
                ("source", ctypes.c_uint8), ("index", ctypes.c_uint16)]


class _Config(ctypes.Structure):
    _fields_ = [("robot", ctypes.c_char_p), ("commands", ctypes.POINTER(_Command)),
                ("command_count", ctypes.c_uint8), ("readings", ctypes.POINTER(_Reading)),
                ("reading_count", ctypes.c_uint8), ("sensor_count", ctypes.c_uint16),
                ("encoder_count", ctypes.c_uint8)]


class _Hal(ctypes.Structure):
    _fields_ = [("context", ctypes.c_void_p), ("motors", MOTORS), ("encoders", ENCODERS),
                ("sensors", SENSORS), ("clock_ms", CLOCK), ("serial_read", READ),
                ("serial_write", WRITE)]


class Counters(ctypes.Structure):
    """The firmware's `ib2c_counters` (see `firmware/ib2c_firmware.h`)."""

    _fields_ = [(name, ctypes.c_uint32) for name in (
        "frames", "framing", "crc", "malformed", "duplicates", "late", "stale")] + [
        ("lost", ctypes.c_int32)] + [(name, ctypes.c_uint32) for name in (
            "applied", "non_finite", "deadman", "sent")]


def build_library(directory: Path | str) -> Path:
    """Compile the firmware into `directory` (reused while the sources are unchanged).

    Raises:
        FirmwareError: when no C compiler is found or the build fails.
    """
    sources = [SOURCE / "ib2c_firmware.c", SOURCE / "ib2c_firmware.h"]
    if not all(path.is_file() for path in sources):
        raise FirmwareError(f"the firmware sources are not in {SOURCE}")
    compiler = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
    if compiler is None:
        raise FirmwareError("no C compiler (cc, gcc) found to build the firmware")
    digest = hashlib.sha256(b"".join(path.read_bytes() for path in sources)
                            + repr(DEFINES).encode()).hexdigest()[:16]
    target = Path(directory) / f"libib2c_firmware_{digest}.so"
    if target.is_file():
        return target
    target.parent.mkdir(parents=True, exist_ok=True)
    partial = target.with_suffix(f".{os.getpid()}.tmp")
    command = [compiler, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-shared", "-fPIC",
               *(f"-D{name}={value}" for name, value in DEFINES.items()),
               str(sources[0]), "-lm", "-o", str(partial)]
    built = subprocess.run(command, capture_output=True, text=True, check=False)
    if built.returncode != 0:
        raise FirmwareError(f"building the firmware failed: {built.stderr.strip()[:400]}")
    os.replace(partial, target)
    return target


@dataclass(frozen=True)
class Table:
    """A firmware name table: commands (name, limit [rad/s or rad]) and readings.

    `readings` are (name, type, count, source, index); `sensor_names` and `encoder_names` say
    what each sensor value and encoder count is.
    """

    commands: tuple[tuple[str, float], ...]
    readings: tuple[tuple[str, str, int, int, int], ...]
    sensor_names: tuple[str, ...]
    encoder_names: tuple[str, ...]


def firmware_table(robot: RobotSpec) -> Table:
    """The table a firmware for `robot` announces: what `ib2c run` expects of it.

    Encoder counts are `i` from the encoder source, bumpers `B`, a laser an `f` array, every
    other reading an `f`; wheel spin commands are limited to `max_wheel_rate`.
    """
    drive = robot.kinematics()
    spin = [k for k, port in enumerate(drive.commands) if port.unit == "rad/s"]
    suite = SensorSuite(robot, spin, [drive.commands[k].name for k in spin], 0.02)
    commands, counts = expected_fields(robot, suite)
    encoder_prefixes = tuple(f"{name}." for name, spec in robot.sensors.items()
                             if isinstance(spec, EncodersSpec))
    bumpers = {name for name, spec in robot.sensors.items() if isinstance(spec, BumperSpec)}
    readings: list[tuple[str, str, int, int, int]] = []
    sensors: list[str] = []
    encoders: list[str] = []
    for name, count in counts.items():
        if name.startswith(encoder_prefixes):
            readings.append((name, "i", 1, 1, len(encoders)))
            encoders.append(name)
            continue
        readings.append((name, "B" if name in bumpers else "f", count, 0, len(sensors)))
        sensors += [name] * count if isinstance(robot.sensors.get(name), LaserSpec) else [name]
    limits = [robot.limits.max_wheel_rate if k in spin else 0.0
              for k in range(len(drive.commands))]
    return Table(tuple(zip(commands, limits, strict=True)), tuple(readings), tuple(sensors),
                 tuple(encoders))


class Firmware:
    """One firmware instance with Python HAL callbacks.

    Args:
        library: the shared library from `build_library`.
        robot: the robot's name in the identity.
        table: its name table.
        motors: receives the actuator commands (a list) whenever the firmware sets them.
        encoders: returns the cumulative encoder counts (`table.encoder_names` order).
        sensors: returns the sensor values (`table.sensor_names` order).
        clock_ms: the firmware's millisecond clock.
        read: returns up to n received bytes (b"" when none).
        write: sends bytes.

    Raises:
        FirmwareError: when the firmware refuses the table.
    """

    def __init__(self, library: Path, robot: str, table: Table, *,
                 motors: Callable[[list[float]], None], encoders: Callable[[], list[int]],
                 sensors: Callable[[], list[float]], clock_ms: Callable[[], int],
                 read: Callable[[int], bytes], write: Callable[[bytes], None]) -> None:
        self.lib = ctypes.CDLL(str(library))
        self.lib.ib2c_firmware_size.restype = ctypes.c_size_t
        self.lib.ib2c_firmware_counters.restype = ctypes.POINTER(Counters)
        self.lib.ib2c_firmware_counters.argtypes = [ctypes.c_void_p]
        self.lib.ib2c_firmware_init.argtypes = [ctypes.c_void_p, ctypes.POINTER(_Config),
                                                ctypes.POINTER(_Hal)]
        self.lib.ib2c_firmware_poll.argtypes = [ctypes.c_void_p]
        self.lib.ib2c_firmware_estop.argtypes = [ctypes.c_void_p, ctypes.c_uint8]
        self.state = ctypes.create_string_buffer(self.lib.ib2c_firmware_size())
        self.names = [robot.encode("ascii")] + [name.encode("ascii") for name, *_ in
                                                table.commands + table.readings]
        commands = (_Command * max(len(table.commands), 1))(*[
            _Command(name.encode("ascii"), b"f", limit) for name, limit in table.commands])
        readings = (_Reading * max(len(table.readings), 1))(*[
            _Reading(name.encode("ascii"), kind.encode("ascii"), count, source, index)
            for name, kind, count, source, index in table.readings])
        self.config = _Config(robot.encode("ascii"), commands, len(table.commands), readings,
                              len(table.readings), len(table.sensor_names),
                              len(table.encoder_names))
        self.keep = [commands, readings]

        def on_motors(_: int, values: ctypes.Array, count: int) -> None:
            motors([values[k] for k in range(count)])

        def on_encoders(_: int, out: ctypes.Array) -> None:
            for k, value in enumerate(encoders()):
                out[k] = int(value)

        def on_sensors(_: int, out: ctypes.Array) -> None:
            for k, value in enumerate(sensors()):
                out[k] = value

        def on_read(_: int, buffer: ctypes.Array, capacity: int) -> int:
            data = read(capacity)
            ctypes.memmove(buffer, data, len(data))
            return len(data)

        def on_write(_: int, data: ctypes.Array, length: int) -> None:
            write(ctypes.string_at(data, length))

        self.hal = _Hal(None, MOTORS(on_motors), ENCODERS(on_encoders), SENSORS(on_sensors),
                        CLOCK(lambda _: clock_ms() % (1 << 32)), READ(on_read), WRITE(on_write))
        code = self.lib.ib2c_firmware_init(self.state, ctypes.byref(self.config),
                                           ctypes.byref(self.hal))
        if code != 0:
            raise FirmwareError(f"the firmware refused its table (error {code})")

    def poll(self) -> None:
        """One pass of the firmware's main loop."""
        self.lib.ib2c_firmware_poll(self.state)

    def estop(self, reason: int) -> None:
        """Latch an e-stop from the robot's side (an e-stop button)."""
        self.lib.ib2c_firmware_estop(self.state, reason)

    @property
    def counters(self) -> Counters:
        """The firmware's counters (a live view)."""
        return self.lib.ib2c_firmware_counters(self.state).contents

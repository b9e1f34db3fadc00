"""The C reference firmware compiled with the host's compiler and driven through its HAL."""

import ctypes
import math
import shutil
import struct
import subprocess

import pytest
from cobs import cobs
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.designer.robot_description import load_robot
from ib2c.runtime import serial_messages as messages
from ib2c.runtime import serial_protocol as protocol
from ib2c.runtime.firmware_binding import SOURCE, Firmware, build_library, firmware_table

ROBOT = "examples/hardware/robot.yaml"


@pytest.fixture(scope="session")
def library(tmp_path_factory):
    return build_library(tmp_path_factory.mktemp("firmware"))


@pytest.mark.parametrize("compiler", ["gcc", "clang"])
def test_firmware_is_strict_c99_on_every_compiler(compiler, tmp_path):
    if shutil.which(compiler) is None:
        pytest.skip(f"{compiler} is not installed")
    for size in ("250", "1019"):
        built = subprocess.run([compiler, "-std=c99", "-Wall", "-Wextra", "-Wpedantic",
                                "-Wconversion", "-Wshadow", "-Werror", f"-DIB2C_MAX_PAYLOAD={size}",
                                "-c", str(SOURCE / "ib2c_firmware.c"), "-o",
                                str(tmp_path / "fw.o")], capture_output=True, text=True)
        assert built.returncode == 0, built.stderr


class Bench:
    """The firmware on a hand-made clock: bytes in, frames out, motor commands recorded."""

    def __init__(self, library, table=None):
        robot = load_robot(ROBOT)
        self.table = table or firmware_table(robot)
        self.now = 1000
        self.inbox = bytearray()
        self.decoder = protocol.FrameDecoder()
        self.frames = []
        self.motors = []  # (time [ms], commands)
        self.sensor_values = [1.5, 0.0]
        self.ticks = [10, -20]
        self.sequence = 0
        self.firmware = Firmware(library, "diff_serial", self.table,
                                 motors=lambda c: self.motors.append((self.now, c)),
                                 encoders=lambda: self.ticks, sensors=lambda: self.sensor_values,
                                 clock_ms=lambda: self.now, read=self._read,
                                 write=lambda data: self.frames.extend(self.decoder.feed(data)))

    def _read(self, capacity):
        data = bytes(self.inbox[:capacity])
        del self.inbox[:capacity]
        return data

    def send(self, kind, payload, sequence=None):
        number = self.sequence if sequence is None else sequence
        self.inbox += protocol.encode_frame(kind, number, payload)
        if sequence is None:
            self.sequence += 1

    def command(self, left, right, sequence=None):
        self.send(protocol.COMMAND, struct.pack("<ff", left, right), sequence)

    def hello(self, deadman_ms=250, period_ms=20, version=protocol.VERSION):
        self.sequence = 0
        hello = messages.Hello(version, period_ms, deadman_ms)
        self.send(protocol.HELLO, messages.encode_hello(hello))

    def run(self, milliseconds):
        for _ in range(milliseconds):
            self.firmware.poll()
            self.now += 1

    def of(self, kind):
        return [f for f in self.frames if f.kind == kind]

    def last_motors(self):
        return self.motors[-1][1]


def test_crc_and_cobs_match_the_host(library):
    lib = ctypes.CDLL(str(library))
    lib.ib2c_crc32.restype = ctypes.c_uint32
    lib.ib2c_cobs_encode.restype = ctypes.c_size_t
    lib.ib2c_cobs_decode.restype = ctypes.c_long
    assert lib.ib2c_crc32(b"123456789", 9) == 0xCBF43926  # the catalogued check value
    assert lib.ib2c_crc32(b"", 0) == 0

    @settings(max_examples=300, deadline=None)
    @given(st.binary(max_size=700))
    def check(data):
        assert lib.ib2c_crc32(data, len(data)) == protocol.crc32(data)
        out = ctypes.create_string_buffer(len(data) + len(data) // 254 + 2)
        size = lib.ib2c_cobs_encode(data, len(data), out)
        assert out.raw[:size] == cobs.encode(data)
        back = ctypes.create_string_buffer(len(data) + 1)
        assert lib.ib2c_cobs_decode(out, size, back, len(back)) == len(data)
        assert back.raw[:len(data)] == data

    check()


def test_hello_gets_the_identity_then_readings_and_heartbeats(library):
    bench = Bench(library)
    bench.run(50)
    assert bench.frames == []  # silent until greeted
    bench.hello()
    bench.run(1000)
    identity = messages.decode_identity(bench.of(protocol.IDENTITY)[0].payload)
    assert identity.robot == "diff_serial" and identity.max_payload == 1019
    assert [(f.name, f.type) for f in identity.commands] == [("left", "f"), ("right", "f")]
    assert [(f.name, f.type) for f in identity.readings] == [
        ("sonar", "f"), ("bumper", "B"), ("wheels.left", "i"), ("wheels.right", "i")]
    layout = messages.Layout(identity.readings, stamped=True)
    readings = bench.of(protocol.READINGS)
    assert 49 <= len(readings) <= 51  # every 20 ms
    _, sonar, bumper, left, right = layout.unpack(readings[-1].payload)
    assert (sonar, bumper, left, right) == (1.5, 0, 10, -20)
    assert 4 <= len(bench.of(protocol.HEARTBEAT)) <= 6  # every 200 ms
    numbers = [f.sequence for f in bench.frames]
    assert numbers == list(range(len(numbers)))  # numbered from 0 after the hello


def test_a_hello_of_another_version_gets_the_identity_and_nothing_more(library):
    from ib2c.runtime.serial_backend import HandshakeError, check_identity

    bench = Bench(library)
    bench.hello(version=2)  # a host of the CRC-16 protocol
    bench.run(500)
    identity = messages.decode_identity(bench.of(protocol.IDENTITY)[0].payload)
    assert identity.version == protocol.VERSION == 3
    assert bench.of(protocol.READINGS) == []
    older = messages.Identity(2, 250, "diff_serial", (), ())
    with pytest.raises(HandshakeError, match="speaks protocol version 2, this host 3"):
        check_identity(older, load_robot(ROBOT), ["left", "right"], {})


def motion_stop_delay(bench):
    """Time from the last applied command to the motors' stop [ms]."""
    moving = [t for t, c in bench.motors if any(c)]
    stops = [t for t, c in bench.motors if not any(c) and t > moving[-1]]
    return stops[0] - moving[-1]


@pytest.mark.parametrize("requested, expected", [(250, 250), (0, 250), (1000, 250), (100, 100)])
def test_deadman_stops_the_motors_in_time_and_never_resumes(library, requested, expected):
    bench = Bench(library)
    bench.hello(deadman_ms=requested)
    bench.run(5)
    for _ in range(10):
        bench.command(3.0, 3.0)
        bench.run(20)
    bench.run(1000)
    assert motion_stop_delay(bench) == expected
    assert bench.last_motors() == [0.0, 0.0]
    assert bench.firmware.counters.deadman == 1
    heartbeat = messages.decode_heartbeat(bench.of(protocol.HEARTBEAT)[-1].payload)
    assert heartbeat.flags & messages.FLAG_DEADMAN


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_commands_are_refused_and_the_deadman_still_stops(library, bad):
    bench = Bench(library)
    bench.hello()
    bench.run(5)
    bench.command(2.0, 2.0)
    bench.run(10)
    for _ in range(30):
        bench.command(bad, 1.0)
        bench.run(20)
    assert all(all(math.isfinite(v) for v in c) for _, c in bench.motors)
    assert bench.firmware.counters.non_finite == 30
    assert motion_stop_delay(bench) == 250 and bench.last_motors() == [0.0, 0.0]


def test_commands_are_clamped_to_the_wheel_limit(library):
    bench = Bench(library)
    bench.hello()
    bench.run(5)
    bench.command(1e9, -1e9)
    bench.run(5)
    assert bench.last_motors() == [12.0, -12.0]  # max_wheel_rate of the robot


def test_duplicated_and_reordered_commands_are_never_applied(library):
    bench = Bench(library)
    bench.hello()
    bench.run(5)
    bench.command(1.0, 1.0, sequence=5)
    bench.command(3.0, 3.0, sequence=7)
    bench.command(2.0, 2.0, sequence=6)  # overtaken: older than the applied one
    bench.command(3.0, 3.0, sequence=7)  # doubled
    bench.run(5)
    applied = [c for _, c in bench.motors if any(c)]
    assert applied == [[1.0, 1.0], [3.0, 3.0]]
    counters = bench.firmware.counters
    assert (counters.late, counters.duplicates, counters.lost) == (1, 1, 4)  # 1–4 never came


def test_no_damaged_command_is_ever_applied(library):
    bench = Bench(library)
    bench.hello()
    bench.run(5)
    wire = protocol.encode_frame(protocol.COMMAND, 1, struct.pack("<ff", 5.0, 5.0))
    for position in range(len(wire) - 1):
        for value in range(0, 256, 7):
            if value != wire[position]:
                bench.inbox += b"\x00" + wire[:position] + bytes([value]) + wire[position + 1:]
                bench.run(1)
    bench.inbox += b"\xff" * 5000 + b"\x00"  # an overlong run of junk
    bench.run(200)
    assert not any(any(c) for _, c in bench.motors)
    counters = bench.firmware.counters
    assert counters.applied == 0 and counters.framing + counters.crc + counters.malformed > 300


def test_estop_latches_until_the_next_hello(library):
    bench = Bench(library)
    bench.hello()
    bench.run(5)
    bench.command(2.0, 2.0)
    bench.run(5)
    bench.send(protocol.ESTOP, bytes([messages.Reason.END_OF_RUN]))
    bench.run(5)
    assert bench.last_motors() == [0.0, 0.0]
    bench.command(2.0, 2.0)
    bench.run(5)
    assert bench.last_motors() == [0.0, 0.0]  # latched
    flags = messages.decode_heartbeat(bench.of(protocol.HEARTBEAT)[-1].payload).flags
    assert flags & messages.FLAG_ESTOP
    bench.hello()
    bench.run(5)
    bench.command(2.0, 2.0)
    bench.run(5)
    assert bench.last_motors() == [2.0, 2.0]


def test_robot_side_estop_tells_the_host(library):
    bench = Bench(library)
    bench.hello()
    bench.run(5)
    bench.command(2.0, 2.0)
    bench.run(5)
    bench.firmware.estop(messages.Reason.OPERATOR)
    assert bench.last_motors() == [0.0, 0.0]
    assert messages.decode_estop(bench.of(protocol.ESTOP)[-1].payload) == 3


def test_commands_before_any_hello_are_ignored(library):
    bench = Bench(library)
    bench.command(2.0, 2.0)
    bench.run(10)
    assert not any(any(c) for _, c in bench.motors)

"""The iRobot Create 2 Open Interface on the wire: opcodes, sensor packets and the stream frame.

Every multi-byte value is big-endian (high byte first), two's complement where signed. Commands
are an opcode and a fixed number of data bytes (`COMMAND_DATA_BYTES`; Song, Stream and Query
List carry their own count), with no framing: a lost byte shifts everything after it, which is
why the host resends whole commands every cycle. Sensor data come as raw packet bytes (Sensors
142, Query List 149) or, every 15 ms, as stream frames (Stream 148):

    [19][n][id₁][data₁ …][id₂][data₂ …] … [checksum]     sum of every byte, 19 … checksum ≡ 0

where n counts the ids and data between itself and the checksum. `StreamParser` finds frames in
a byte stream, checks header, length, the packet ids it asked for and the checksum, and
resynchronises on the next 19 after anything else.

>>> drive_direct(-200.4, 500.0).hex(" ")  # right wheel first
'91 ff 38 01 f4'
>>> decode_packet(ENCODER_LEFT, bytes([0xFF, 0xFE])), decode_packet(DISTANCE, bytes([0xFF, 0xFE]))
(65534, -2)
"""

from __future__ import annotations

import math
import struct
from collections.abc import Callable, Iterable, Sequence

# Opcodes (OI spec p. 8–22).
RESET = 7
START = 128
BAUD = 129
CONTROL = 130
SAFE = 131
FULL = 132
POWER = 133
SPOT = 134
CLEAN = 135
MAX_CLEAN = 136
DRIVE = 137
MOTORS = 138
LEDS = 139
SONG = 140
PLAY = 141
SENSORS = 142
SEEK_DOCK = 143
PWM_MOTORS = 144
DRIVE_DIRECT = 145
DRIVE_PWM = 146
STREAM = 148
QUERY_LIST = 149
PAUSE_RESUME_STREAM = 150
SCHEDULING_LEDS = 162
DIGIT_LEDS_RAW = 163
DIGIT_LEDS_ASCII = 164
BUTTONS = 165
SCHEDULE = 167
SET_DAY_TIME = 168
STOP = 173

# Data bytes after each opcode; None: the count follows from the first data byte(s).
COMMAND_DATA_BYTES: dict[int, int | None] = {
    RESET: 0, START: 0, BAUD: 1, CONTROL: 0, SAFE: 0, FULL: 0, POWER: 0, SPOT: 0, CLEAN: 0,
    MAX_CLEAN: 0, DRIVE: 4, MOTORS: 1, LEDS: 3, SONG: None, PLAY: 1, SENSORS: 1, SEEK_DOCK: 0,
    PWM_MOTORS: 3, DRIVE_DIRECT: 4, DRIVE_PWM: 4, STREAM: None, QUERY_LIST: None,
    PAUSE_RESUME_STREAM: 1, SCHEDULING_LEDS: 2, DIGIT_LEDS_RAW: 4, DIGIT_LEDS_ASCII: 4,
    BUTTONS: 1, SCHEDULE: 15, SET_DAY_TIME: 3, STOP: 0,
}

# OI modes, as packet 35 reports them.
MODE_OFF, MODE_PASSIVE, MODE_SAFE, MODE_FULL = 0, 1, 2, 3
MODE_NAMES = {MODE_OFF: "Off", MODE_PASSIVE: "Passive", MODE_SAFE: "Safe", MODE_FULL: "Full"}

# Sensor packet ids the host reads.
BUMPS_WHEEL_DROPS = 7
CLIFF_LEFT, CLIFF_FRONT_LEFT, CLIFF_FRONT_RIGHT, CLIFF_RIGHT = 9, 10, 11, 12
DISTANCE, ANGLE = 19, 20
VOLTAGE = 22
OI_MODE = 35
REQUESTED_RIGHT_VELOCITY, REQUESTED_LEFT_VELOCITY = 41, 42
ENCODER_LEFT, ENCODER_RIGHT = 43, 44
CLIFFS = (CLIFF_LEFT, CLIFF_FRONT_LEFT, CLIFF_FRONT_RIGHT, CLIFF_RIGHT)

# Bits of packet 7.
BUMP_RIGHT, BUMP_LEFT, WHEEL_DROP_RIGHT, WHEEL_DROP_LEFT = 0x01, 0x02, 0x04, 0x08

# Packet id → (name, size [bytes], signed), packets 7–58 (OI spec p. 23–31).
PACKETS: dict[int, tuple[str, int, bool]] = {
    7: ("bumps_wheel_drops", 1, False), 8: ("wall", 1, False), 9: ("cliff_left", 1, False),
    10: ("cliff_front_left", 1, False), 11: ("cliff_front_right", 1, False),
    12: ("cliff_right", 1, False), 13: ("virtual_wall", 1, False),
    14: ("wheel_overcurrents", 1, False), 15: ("dirt_detect", 1, False),
    16: ("unused_16", 1, False), 17: ("infrared_omni", 1, False), 18: ("buttons", 1, False),
    19: ("distance", 2, True), 20: ("angle", 2, True), 21: ("charging_state", 1, False),
    22: ("voltage", 2, False), 23: ("current", 2, True), 24: ("temperature", 1, True),
    25: ("battery_charge", 2, False), 26: ("battery_capacity", 2, False),
    27: ("wall_signal", 2, False), 28: ("cliff_left_signal", 2, False),
    29: ("cliff_front_left_signal", 2, False), 30: ("cliff_front_right_signal", 2, False),
    31: ("cliff_right_signal", 2, False), 32: ("unused_32", 1, False),
    33: ("unused_33", 2, False), 34: ("charging_sources", 1, False), 35: ("oi_mode", 1, False),
    36: ("song_number", 1, False), 37: ("song_playing", 1, False),
    38: ("stream_packets", 1, False), 39: ("requested_velocity", 2, True),
    40: ("requested_radius", 2, True), 41: ("requested_right_velocity", 2, True),
    42: ("requested_left_velocity", 2, True),
    # A wrapping 16-bit counter: read unsigned, differences taken modulo 2¹⁶ (encoder_delta).
    43: ("left_encoder_counts", 2, False), 44: ("right_encoder_counts", 2, False),
    45: ("light_bumper", 1, False), 46: ("light_bump_left_signal", 2, False),
    47: ("light_bump_front_left_signal", 2, False),
    48: ("light_bump_center_left_signal", 2, False),
    49: ("light_bump_center_right_signal", 2, False),
    50: ("light_bump_front_right_signal", 2, False), 51: ("light_bump_right_signal", 2, False),
    52: ("infrared_left", 1, False), 53: ("infrared_right", 1, False),
    54: ("left_motor_current", 2, True), 55: ("right_motor_current", 2, True),
    56: ("main_brush_motor_current", 2, True), 57: ("side_brush_motor_current", 2, True),
    58: ("stasis", 1, False),
}

# Group packet id → the packets it concatenates, in order.
GROUPS: dict[int, tuple[int, ...]] = {
    0: tuple(range(7, 27)), 1: tuple(range(7, 17)), 2: tuple(range(17, 21)),
    3: tuple(range(21, 27)), 4: tuple(range(27, 35)), 5: tuple(range(35, 43)),
    6: tuple(range(7, 43)), 100: tuple(range(7, 59)), 101: tuple(range(43, 59)),
    106: tuple(range(46, 52)), 107: tuple(range(54, 59)),
}

_FORMATS = {(1, False): ">B", (1, True): ">b", (2, False): ">H", (2, True): ">h"}

STREAM_HEADER = 19
SENSOR_PERIOD = 0.015  # the OI updates its sensors and sends a stream frame this often [s]
STREAM_BYTE_BUDGET = 172  # most frame bytes that fit one 15 ms slot at 115200 baud [bytes]
BAUD_RATE = 115200  # the OI's default [bit/s]
MAX_WHEEL_SPEED = 500  # Drive Direct's limit per wheel [mm/s]
COUNTS_PER_REVOLUTION = 508.8  # encoder counts per wheel turn [1]
WHEEL_DIAMETER = 0.072  # [m]
WHEEL_BASE = 0.235  # distance between the wheels [m]


class OIError(ValueError):
    """A packet id, a value or a command the Open Interface does not have."""


def is_packet(packet_id: int) -> bool:
    """Whether `packet_id` is a sensor packet or a group the Create 2 answers."""
    return packet_id in PACKETS or packet_id in GROUPS


def packet_size(packet_id: int) -> int:
    """Data bytes of a packet or a group.

    >>> packet_size(100), packet_size(43)
    (80, 2)
    """
    if packet_id in GROUPS:
        return sum(PACKETS[member][1] for member in GROUPS[packet_id])
    if packet_id not in PACKETS:
        raise OIError(f"the Create 2 has no sensor packet {packet_id}")
    return PACKETS[packet_id][1]


def expand(packet_ids: Iterable[int]) -> list[int]:
    """The single packets a list of packets and groups delivers, in order.

    >>> expand([7, 2])
    [7, 17, 18, 19, 20]
    """
    packets: list[int] = []
    for packet_id in packet_ids:
        packet_size(packet_id)
        packets.extend(GROUPS.get(packet_id, (packet_id,)))
    return packets


def decode_packet(packet_id: int, data: bytes) -> int:
    """The value of a single packet from its data bytes."""
    _, size, signed = PACKETS[packet_id]
    if len(data) != size:
        raise OIError(f"packet {packet_id} has {size} data bytes, not {len(data)}")
    return struct.unpack(_FORMATS[size, signed], data)[0]


def encode_packet(packet_id: int, value: int) -> bytes:
    """The data bytes of a single packet holding `value` (which must fit its size and sign)."""
    _, size, signed = PACKETS[packet_id]
    try:
        return struct.pack(_FORMATS[size, signed], value)
    except struct.error:
        raise OIError(f"packet {packet_id} cannot hold {value}") from None


def decode_into(packet_id: int, data: bytes | bytearray | memoryview, offset: int,
                values: dict[int, int]) -> int:
    """Decode a packet or group at `data[offset:]` into `values` by packet id; the end offset."""
    for member in GROUPS.get(packet_id, (packet_id,)):
        _, size, signed = PACKETS[member]
        values[member] = struct.unpack_from(_FORMATS[size, signed], data, offset)[0]
        offset += size
    return offset


def encoder_delta(new: int, old: int) -> int:
    """Counts between two readings of a wrapping 16-bit encoder counter (|Δ| < 2¹⁵).

    >>> encoder_delta(5, 65530), encoder_delta(65530, 5)
    (11, -11)
    """
    return ((new - old + 0x8000) & 0xFFFF) - 0x8000


def wheel_speed(speed: float) -> int:
    """A wheel speed as Drive Direct takes it: whole mm/s within ±500 (NaN is refused)."""
    if math.isnan(speed):
        raise OIError("a wheel speed is NaN")
    return int(round(min(max(speed, -MAX_WHEEL_SPEED), MAX_WHEEL_SPEED)))


def drive_direct(right: float, left: float) -> bytes:
    """Drive Direct 145: the right wheel's speed first, then the left's [mm/s]."""
    return struct.pack(">Bhh", DRIVE_DIRECT, wheel_speed(right), wheel_speed(left))


def drive(velocity: int, radius: int) -> bytes:
    """Drive 137: velocity [mm/s] and turning radius [mm] (32768: straight, ±1: in place)."""
    return struct.pack(">BhH", DRIVE, velocity, radius & 0xFFFF)


def packet_list(opcode: int, packet_ids: Sequence[int]) -> bytes:
    """Stream 148 or Query List 149 of `packet_ids` (an empty Stream ends the stream)."""
    for packet_id in packet_ids:
        packet_size(packet_id)
    return bytes([opcode, len(packet_ids), *packet_ids])


def pause_resume(running: bool) -> bytes:
    """Pause/Resume Stream 150: stop (the list is kept) or restart the stream."""
    return bytes([PAUSE_RESUME_STREAM, 1 if running else 0])


def stream_length(packet_ids: Sequence[int]) -> int:
    """The n-bytes field of a stream frame of `packet_ids`: ids plus data [bytes]."""
    return sum(1 + packet_size(packet_id) for packet_id in packet_ids)


def stream_frame(payload: bytes) -> bytes:
    """A stream frame around `payload` (ids and data): header, length and checksum."""
    head = bytes([STREAM_HEADER, len(payload)])
    return head + payload + bytes([-(sum(head) + sum(payload)) & 0xFF])


class StreamParser:
    """Finds the stream frames of a known packet list in a byte stream and decodes them.

    A candidate frame starts at a 19; it is taken when its length, its packet ids and its
    checksum are the expected ones. Otherwise only that 19 is dropped and the search goes on
    from the next byte, so a frame that starts inside rejected bytes is still found.

    Args:
        packet_ids: the packets (and groups) the stream was started with, in order.
        on_frame: called with the decoded values (packet id → value; a group's members) of
            every valid frame; the same dict each time.

    Attributes:
        frames: valid frames decoded.
        junk: bytes skipped while looking for a header.
        bad_length: candidate frames with another length than the packet list's.
        bad_checksum: candidate frames whose bytes do not sum to 0 mod 256.
        bad_layout: candidate frames with the right sum but other packet ids.
    """

    def __init__(self, packet_ids: Sequence[int], on_frame: Callable[[dict[int, int]], None]
                 ) -> None:
        self.packet_ids = tuple(packet_ids)
        self.length = stream_length(self.packet_ids)
        if self.length > 255:
            raise OIError(f"a stream of packets {list(self.packet_ids)} needs {self.length} "
                          f"bytes per frame; at most 255 fit its length byte")
        self.size = self.length + 3
        self.id_offsets: list[tuple[int, int]] = []
        offset = 2
        for packet_id in self.packet_ids:
            self.id_offsets.append((offset, packet_id))
            offset += 1 + packet_size(packet_id)
        self.on_frame = on_frame
        self.values: dict[int, int] = {}
        self.buffer = bytearray()
        self.frames = self.junk = self.bad_length = self.bad_checksum = self.bad_layout = 0

    def rejected(self) -> int:
        """Candidate frames rejected so far."""
        return self.bad_length + self.bad_checksum + self.bad_layout

    def feed(self, data: bytes) -> int:
        """Take received bytes; decode every complete frame; return how many were valid."""
        buffer = self.buffer
        buffer += data
        found = 0
        while True:
            start = buffer.find(STREAM_HEADER)
            if start < 0:
                self.junk += len(buffer)
                buffer.clear()
                return found
            if start:
                self.junk += start
                del buffer[:start]
            if len(buffer) < 2:
                return found
            if buffer[1] != self.length:
                self.bad_length += 1
            elif len(buffer) < self.size:
                return found
            elif _byte_sum(buffer, self.size) & 0xFF:
                self.bad_checksum += 1
            elif all(buffer[offset] == packet_id for offset, packet_id in self.id_offsets):
                for offset, packet_id in self.id_offsets:
                    decode_into(packet_id, buffer, offset + 1, self.values)
                found += 1
                self.frames += 1
                del buffer[:self.size]
                self.on_frame(self.values)
                continue
            else:
                self.bad_layout += 1
            del buffer[:1]
            self.junk += 1


def _byte_sum(buffer: bytearray, count: int) -> int:
    with memoryview(buffer) as view:
        return sum(view[:count])

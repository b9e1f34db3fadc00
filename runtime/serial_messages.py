"""Payloads of the serial link protocol's frames (version 3, `docs/serial-protocol.md`).

HELLO, HEARTBEAT and ESTOP have fixed layouts; IDENTITY carries the robot's name table of typed
fields, from which `Layout` packs COMMAND and unpacks READINGS payloads. Every multi-byte field
is little-endian.

>>> table = (Field("sonar", "f"), Field("bumper", "B"), Field("wheels.left", "i"))
>>> identity = Identity(3, 250, "bot", (Field("left", "f"), Field("right", "f")), table)
>>> decode_identity(encode_identity(identity)) == identity
True
>>> readings = Layout(table, stamped=True)
>>> readings.size, readings.unpack(readings.pack([1200, 1.5, 1, -7]))
(13, (1200, 1.5, 1, -7))
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass
from enum import IntEnum

from ib2c.runtime.serial_protocol import MAX_PAYLOAD, VERSION

HELLO = struct.Struct("<BHH")
HEARTBEAT = struct.Struct("<IBH")
ESTOP = struct.Struct("<B")
STAMP = "I"
TYPES = {"B": "u8", "b": "i8", "H": "u16", "h": "i16", "I": "u32", "i": "i32", "f": "f32",
         "d": "f64"}
FLOAT_TYPES = ("f", "d")
FLAG_ESTOP, FLAG_DEADMAN, FLAG_STREAMING = 1, 2, 4


class Reason(IntEnum):
    """Why an ESTOP frame was sent."""

    END_OF_RUN = 1
    HOST_FAULT = 2
    OPERATOR = 3
    LINK_LOST = 4
    ROBOT_FAULT = 5


class MessageError(ValueError):
    """A payload that does not have its type's layout; the message says why."""


@dataclass(frozen=True)
class Field:
    """One entry of the name table.

    Attributes:
        name: the command or reading.
        type: its `struct` letter (`TYPES`).
        count: 1 for a scalar, the length of an array.
    """

    name: str
    type: str
    count: int = 1


@dataclass(frozen=True)
class Identity:
    """What the robot announces in reply to a HELLO."""

    version: int
    max_payload: int
    robot: str
    commands: tuple[Field, ...]
    readings: tuple[Field, ...]


@dataclass(frozen=True)
class Hello:
    """The host's greeting: protocol version, reading period [ms], motor deadman [ms]."""

    version: int
    period_ms: int
    deadman_ms: int


@dataclass(frozen=True)
class Heartbeat:
    """A sender's clock [ms], its flags and how many frames it rejected (both modulo 2^k)."""

    uptime_ms: int
    flags: int
    rejected: int


def encode_hello(hello: Hello) -> bytes:
    """The HELLO payload."""
    return HELLO.pack(hello.version, hello.period_ms, hello.deadman_ms)


def decode_hello(payload: bytes) -> Hello:
    """A HELLO payload's content.

    Raises:
        MessageError: on a wrong length.
    """
    return Hello(*_unpack(HELLO, payload, "HELLO"))


def encode_heartbeat(heartbeat: Heartbeat) -> bytes:
    """The HEARTBEAT payload (fields wrapped to their widths)."""
    return HEARTBEAT.pack(heartbeat.uptime_ms % (1 << 32), heartbeat.flags & 0xFF,
                          heartbeat.rejected % (1 << 16))


def decode_heartbeat(payload: bytes) -> Heartbeat:
    """A HEARTBEAT payload's content.

    Raises:
        MessageError: on a wrong length.
    """
    return Heartbeat(*_unpack(HEARTBEAT, payload, "HEARTBEAT"))


def decode_estop(payload: bytes) -> int:
    """The reason code of an ESTOP payload.

    Raises:
        MessageError: on a wrong length.
    """
    return int(_unpack(ESTOP, payload, "ESTOP")[0])


def _unpack(layout: struct.Struct, payload: bytes, what: str) -> tuple:
    if len(payload) != layout.size:
        raise MessageError(f"{what} of {len(payload)} bytes, expected {layout.size}")
    return layout.unpack(payload)


def _name(text: str) -> bytes:
    data = text.encode("ascii")
    if not 0 < len(data) < 256:
        raise ValueError(f"name {text!r} must have 1 to 255 characters")
    return bytes([len(data)]) + data


def encode_identity(identity: Identity) -> bytes:
    """The IDENTITY payload.

    Raises:
        ValueError: when a name is not ASCII, a table has more than 255 entries or the
            payload does not fit a frame.
    """
    if len(identity.commands) > 255 or len(identity.readings) > 255:
        raise ValueError("at most 255 commands and 255 readings")
    parts = [struct.pack("<BH", identity.version, identity.max_payload), _name(identity.robot),
             bytes([len(identity.commands), len(identity.readings)])]
    for entry in identity.commands + identity.readings:
        parts.append(struct.pack("<cH", entry.type.encode("ascii"), entry.count))
        parts.append(_name(entry.name))
    payload = b"".join(parts)
    if len(payload) > MAX_PAYLOAD:
        raise ValueError(f"identity of {len(payload)} bytes does not fit a frame")
    return payload


class _Reader:
    def __init__(self, payload: bytes) -> None:
        self.payload, self.offset = payload, 0

    def take(self, count: int) -> bytes:
        if self.offset + count > len(self.payload):
            raise MessageError("IDENTITY ends early")
        chunk = self.payload[self.offset:self.offset + count]
        self.offset += count
        return chunk

    def name(self) -> str:
        data = self.take(self.take(1)[0])
        if not data or not all(33 <= byte < 127 for byte in data):
            raise MessageError("IDENTITY has an empty or non-printable name")
        return data.decode("ascii")


def decode_identity(payload: bytes) -> Identity:
    """An IDENTITY payload's content (a robot of another version decodes up to its version).

    Raises:
        MessageError: when the payload is cut short, has trailing bytes, an unknown type, a
            zero count or a name that is empty or not printable ASCII.
    """
    reader = _Reader(payload)
    version, max_payload = struct.unpack("<BH", reader.take(3))
    if version != VERSION:
        return Identity(version, max_payload, "?", (), ())
    robot = reader.name()
    command_count, reading_count = reader.take(2)
    entries = []
    for _ in range(command_count + reading_count):
        kind, count = struct.unpack("<cH", reader.take(3))
        letter = kind.decode("latin-1")
        if letter not in TYPES or count == 0:
            raise MessageError(f"IDENTITY has a field of type {letter!r} and count {count}")
        entries.append(Field(reader.name(), letter, count))
    if reader.offset != len(payload):
        raise MessageError(f"IDENTITY has {len(payload) - reader.offset} bytes too many")
    return Identity(version, max_payload, robot, tuple(entries[:command_count]),
                    tuple(entries[command_count:]))


class Layout:
    """Packs and unpacks the values of a name table, flattened (an array element by element).

    Args:
        fields: the table.
        stamped: a READINGS payload: a `t_ms u32` precedes the values.
    """

    def __init__(self, fields: tuple[Field, ...], *, stamped: bool = False) -> None:
        self.fields = fields
        letters = "".join(f"{entry.count}{entry.type}" if entry.count > 1 else entry.type
                          for entry in fields)
        self.struct = struct.Struct("<" + (STAMP if stamped else "") + letters)
        self.size = self.struct.size

    def pack(self, values: list[float] | tuple[float, ...]) -> bytes:
        """The payload of `values` (integers fields get integers)."""
        return self.struct.pack(*values)

    def unpack(self, payload: bytes) -> tuple:
        """The values of a payload.

        Raises:
            MessageError: on a wrong length.
        """
        return _unpack(self.struct, payload, "frame")


def first_non_finite(fields: tuple[Field, ...], values: tuple, offset: int = 0) -> str | None:
    """The name of the first field with a NaN or infinite value among `values[offset:]`."""
    index = offset
    for entry in fields:
        for k in range(entry.count):
            value = values[index]
            index += 1
            if isinstance(value, float) and not math.isfinite(value):
                return entry.name if entry.count == 1 else f"{entry.name}[{k}]"
    return None

r"""Framing and parsing of the serial line protocol between a host and a robot (version 1).

Every message is one line of printable ASCII ending in `\n` (a `\r` before it is ignored),
at most `MAX_LINE` bytes, with a CRC-8 checksum after the last ` *`::

    TYPE FIELD FIELD ... *CC

`CC` is two hexadecimal digits (either case) of the CRC-8 (polynomial 0x07, initial value 0,
no reflection, no final xor: CRC-8/SMBUS, check value 0xF4 for `123456789`) over every byte
before the ` *`. A line with a wrong or missing checksum is discarded and counted; so is one
that is too long or does not parse. Names are `[A-Za-z_][A-Za-z0-9_.]*`, values are decimal
numbers as C's `strtod` reads them (`nan` and `inf` allowed). Messages:

- host → robot `H <version> <period_ms>`: hello; asks the robot to stop its motors, answer
  with `I` and then send readings every `period_ms` milliseconds.
- robot → host `I <version> <robot> commands=<name>,<name>,... readings=<name>,...`: identity,
  the actuator commands it accepts and the readings it sends (lists may be empty: `readings=`).
- host → robot `C <seq> <name>=<value> ...`: actuator commands [rad/s for wheel spin, rad for
  steering], every command the robot announced; `seq` counts up from 0. The *stop command* is a
  `C` line with every wheel-spin command 0.
- robot → host `S <seq> <t_ms> <name>=<value> ...`: readings, every announced one; `seq` counts
  up from 0 modulo 2^16 (a gap counts lost lines), `t_ms` is the robot's clock modulo 2^32 [ms].

>>> line = encode("C", [3], {"left": 1.5, "right": -0.25})
>>> line
b'C 3 left=1.5 right=-0.25 *F3\n'
>>> message = parse(line)
>>> message.kind, message.fields, message.values
('C', ('3',), {'left': 1.5, 'right': -0.25})
>>> parse(b'C 3 left=1.5 right=-0.25 *F4\n')
Traceback (most recent call last):
...
ib2c.runtime.serial_protocol.ChecksumError: checksum F4, expected F3
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

VERSION = 1
MAX_LINE = 1024
SEQUENCE_MODULUS = 1 << 16
CLOCK_MODULUS = 1 << 32
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.]*\Z")


class ProtocolError(ValueError):
    """A line that is not a valid message; the message says why."""


class ChecksumError(ProtocolError):
    """A line whose checksum does not match its content."""


def crc8(data: bytes) -> int:
    """CRC-8/SMBUS (polynomial 0x07, initial 0, unreflected) of `data`.

    >>> hex(crc8(b"123456789"))
    '0xf4'
    """
    crc = 0
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x07) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


def format_value(value: float) -> str:
    """A number as the protocol writes it: shortest round-trip decimal, `nan`, `inf`, `-inf`.

    >>> format_value(2.0), format_value(0.1), format_value(float("-inf"))
    ('2', '0.1', '-inf')
    """
    value = float(value)
    if math.isnan(value):
        return "nan"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    if value == int(value) and abs(value) < 1e15:
        return str(int(value))
    return repr(value)


def encode(kind: str, fields: Iterable[object], values: Mapping[str, float] | None = None
           ) -> bytes:
    r"""One framed line: `kind`, the plain `fields`, then `name=value` pairs and the checksum.

    >>> encode("H", [1, 20])
    b'H 1 20 *E2\n'
    """
    parts = [kind, *(str(f) for f in fields)]
    parts += [f"{name}={format_value(v)}" for name, v in (values or {}).items()]
    payload = " ".join(parts).encode("ascii")
    return payload + b" *%02X\n" % crc8(payload)


@dataclass
class Message:
    """A parsed line.

    Attributes:
        kind: the message type (`H`, `I`, `C`, `S`).
        fields: the plain fields after the type, as text.
        values: the `name=value` pairs, numbers parsed, in line order.
        lists: the `name=a,b,c` pairs of an `I` line.
    """

    kind: str
    fields: tuple[str, ...]
    values: dict[str, float] = field(default_factory=dict)
    lists: dict[str, tuple[str, ...]] = field(default_factory=dict)


def parse(line: bytes) -> Message:
    """Check and split one line (with or without its line end).

    Raises:
        ChecksumError: when the checksum is missing or wrong.
        ProtocolError: when the line is too long, not ASCII, or a field does not parse.
    """
    line = line.rstrip(b"\r\n")
    if len(line) > MAX_LINE:
        raise ProtocolError(f"line of {len(line)} bytes (at most {MAX_LINE})")
    payload, star, checksum = line.rpartition(b" *")
    if not star or len(checksum) != 2:
        raise ChecksumError("no checksum (` *CC` at the end)")
    try:
        expected = int(checksum, 16)
    except ValueError:
        raise ChecksumError(f"checksum {checksum!r} is not two hex digits") from None
    if expected != crc8(payload):
        raise ChecksumError(f"checksum {checksum.decode('ascii', 'replace')}, expected "
                            f"{crc8(payload):02X}")
    try:
        text = payload.decode("ascii")
    except UnicodeDecodeError:
        raise ProtocolError("line is not ASCII") from None
    tokens = text.split()
    if not tokens:
        raise ProtocolError("empty message")
    kind, plain = tokens[0], []
    values: dict[str, float] = {}
    lists: dict[str, tuple[str, ...]] = {}
    for token in tokens[1:]:
        name, equals, value = token.partition("=")
        if not equals:
            if values or lists:
                raise ProtocolError(f"plain field {token!r} after name=value pairs")
            plain.append(token)
            continue
        if not _NAME.match(name):
            raise ProtocolError(f"{name!r} is not a name")
        if name in values or name in lists:
            raise ProtocolError(f"`{name}` twice")
        if kind == "I":
            items = tuple(item for item in value.split(",") if item)
            for item in items:
                if not _NAME.match(item):
                    raise ProtocolError(f"{item!r} in `{name}` is not a name")
            lists[name] = items
            continue
        try:
            values[name] = float(value)
        except ValueError:
            raise ProtocolError(f"`{name}={value}`: not a number") from None
    return Message(kind, tuple(plain), values, lists)


def integer_field(message: Message, index: int, what: str) -> int:
    """The plain field at `index` as a non-negative integer.

    Raises:
        ProtocolError: when it is missing or not a non-negative integer.

    >>> integer_field(parse(encode("S", [7, 1200])), 1, "t_ms")
    1200
    """
    if index >= len(message.fields) or not message.fields[index].isdigit():
        raise ProtocolError(f"`{message.kind}` line without a valid {what}")
    return int(message.fields[index])


class LineSplitter:
    r"""Cuts a byte stream into lines; an overlong line is dropped up to its end and counted.

    >>> splitter = LineSplitter()
    >>> splitter.feed(b"S 1 2 *AB\nS 2"), splitter.feed(b" 3 *CD\n")
    ([b'S 1 2 *AB'], [b'S 2 3 *CD'])
    """

    def __init__(self, limit: int = MAX_LINE) -> None:
        self.limit = limit
        self.buffer = bytearray()
        self.skipping = False
        self.overlong = 0

    def feed(self, data: bytes) -> list[bytes]:
        """Add received bytes; return the lines they complete (without line ends)."""
        lines = []
        self.buffer += data
        while True:
            end = self.buffer.find(b"\n")
            if end < 0:
                break
            line = bytes(self.buffer[:end]).rstrip(b"\r")
            del self.buffer[:end + 1]
            if self.skipping:
                self.skipping = False
            elif line:
                lines.append(line)
        if len(self.buffer) > self.limit:
            if not self.skipping:
                self.overlong += 1
            self.buffer.clear()
            self.skipping = True
        return lines

r"""Frames of the serial link protocol (version 3): COBS, CRC-32, sequence numbers.

A frame is `type u8 | seq u16 | payload | crc u32` (little-endian), the CRC being
CRC-32/ISO-HDLC (`zlib.crc32`) over everything before it; on the wire it is COBS-encoded and
ended by a `0x00` (`docs/serial-protocol.md`). The payloads of each type are in
`ib2c.runtime.serial_messages`.

>>> wire = encode_frame(COMMAND, 7, b"\x00\x00\x80\x3f")
>>> wire.count(0), wire[-1]
(1, 0)
>>> decoder = FrameDecoder()
>>> [(f.kind, f.sequence, f.payload) for f in decoder.feed(wire[:5]) + decoder.feed(wire[5:])]
[(16, 7, b'\x00\x00\x80?')]
>>> decoder.feed(wire[:-4] + bytes([wire[-4] ^ 0x40]) + wire[-3:]), decoder.counters.crc
([], 1)
"""

from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass, field
from enum import Enum

from cobs import cobs

VERSION = 3
HELLO, IDENTITY, COMMAND, READINGS, HEARTBEAT, ESTOP = 0x01, 0x02, 0x10, 0x20, 0x30, 0x31
FRAME_TYPES = (HELLO, IDENTITY, COMMAND, READINGS, HEARTBEAT, ESTOP)
HEADER = struct.Struct("<BH")
CRC = struct.Struct("<I")
MAX_PAYLOAD = 1019
MAX_RAW = HEADER.size + MAX_PAYLOAD + CRC.size
# COBS adds one byte per 254 and never more; past this a receiver drops bytes up to a 0x00.
MAX_WIRE = MAX_RAW + MAX_RAW // 254 + 1
SEQUENCE_MODULUS = 1 << 16
WINDOW = 64


def crc32(data: bytes) -> int:
    """CRC-32/ISO-HDLC (reflected polynomial 0xEDB88320, initial and final xor 0xFFFFFFFF).

    >>> hex(crc32(b"123456789"))
    '0xcbf43926'
    """
    return zlib.crc32(data)


def encode_frame(kind: int, sequence: int, payload: bytes) -> bytes:
    """One frame on the wire: COBS of header, payload and CRC, then the `0x00` delimiter.

    Raises:
        ValueError: when the payload is longer than `MAX_PAYLOAD`.
    """
    if len(payload) > MAX_PAYLOAD:
        raise ValueError(f"payload of {len(payload)} bytes (at most {MAX_PAYLOAD})")
    raw = HEADER.pack(kind, sequence % SEQUENCE_MODULUS) + payload
    return cobs.encode(raw + CRC.pack(crc32(raw))) + b"\x00"


@dataclass(frozen=True)
class Frame:
    """A frame whose COBS coding and CRC were valid (its payload is not checked yet)."""

    kind: int
    sequence: int
    payload: bytes


@dataclass
class RejectCounters:
    """Frames a receiver dropped, by reason.

    Attributes:
        framing: COBS errors, frames too short to hold a header and CRC, overlong frames.
        crc: frames whose CRC did not match.
        malformed: frames of an unknown type or of a wrong length for their type.
    """

    framing: int = 0
    crc: int = 0
    malformed: int = 0

    @property
    def total(self) -> int:
        """Every rejected frame."""
        return self.framing + self.crc + self.malformed


class FrameDecoder:
    """Cuts a byte stream at `0x00` delimiters into checked frames; counts what it rejects.

    Args:
        limit: the longest encoded frame accepted [bytes]; longer ones are dropped up to their
            delimiter and counted as framing errors, so memory never grows.
    """

    def __init__(self, limit: int = MAX_WIRE) -> None:
        self.limit = limit
        self.buffer = bytearray()
        self.skipping = False
        self.counters = RejectCounters()

    def feed(self, data: bytes) -> list[Frame]:
        """Add received bytes; return the frames they complete, in order."""
        frames: list[Frame] = []
        start = 0
        while True:
            end = data.find(b"\x00", start)
            if end < 0:
                break
            self._append(data[start:end])
            if self.skipping:
                self.skipping = False
            elif self.buffer:
                frame = self._check(bytes(self.buffer))
                if frame is not None:
                    frames.append(frame)
            self.buffer.clear()
            start = end + 1
        self._append(data[start:])
        return frames

    def _append(self, chunk: bytes) -> None:
        if self.skipping or not chunk:
            return
        if len(self.buffer) + len(chunk) > self.limit:
            self.counters.framing += 1
            self.buffer.clear()
            self.skipping = True
            return
        self.buffer += chunk

    def _check(self, encoded: bytes) -> Frame | None:
        try:
            raw = cobs.decode(encoded)
        except cobs.DecodeError:
            self.counters.framing += 1
            return None
        if len(raw) < HEADER.size + CRC.size:
            self.counters.framing += 1
            return None
        body, (received,) = raw[:-CRC.size], CRC.unpack(raw[-CRC.size:])
        if crc32(body) != received:
            self.counters.crc += 1
            return None
        kind, sequence = HEADER.unpack_from(body)
        return Frame(kind, sequence, body[HEADER.size:])


class Verdict(Enum):
    """What a receiver does with a frame, by its sequence number."""

    NEW = "new"
    DUPLICATE = "duplicate"
    LATE = "late"
    STALE = "stale"


@dataclass
class SequenceWindow:
    """Classifies the sequence numbers of one sender (see `docs/serial-protocol.md`).

    Only NEW frames are acted on. `lost` counts frames that never arrived: a gap adds to it and
    a late frame filling the gap takes it back. A frame older than the window, or numbered
    before the first one after a reset, is stale.

    >>> window = SequenceWindow()
    >>> [window.classify(s).value for s in (5, 6, 6, 9, 8, 7, 2)]
    ['new', 'new', 'duplicate', 'new', 'late', 'late', 'stale']
    >>> window.lost, window.duplicates, window.reordered, window.stale
    (0, 1, 2, 1)
    """

    highest: int | None = None
    seen: int = 0  # bit k: highest − k arrived
    span: int = 0  # numbers from the first frame after a reset to `highest`, at most WINDOW
    lost: int = 0
    duplicates: int = 0
    reordered: int = 0
    stale: int = 0
    accepted: int = 0
    _mask: int = field(default=(1 << WINDOW) - 1, repr=False)

    def reset(self) -> None:
        """Forget the sender's numbering (it restarted); keep the counters."""
        self.highest = None
        self.seen = self.span = 0

    def classify(self, sequence: int) -> Verdict:
        """The verdict on a frame numbered `sequence`; updates the counters."""
        if self.highest is None:
            self.highest, self.seen, self.span = sequence, 1, 1
            self.accepted += 1
            return Verdict.NEW
        ahead = (sequence - self.highest) % SEQUENCE_MODULUS
        if 0 < ahead < SEQUENCE_MODULUS // 2:
            self.lost += ahead - 1
            self.seen = ((self.seen << ahead) | 1) & self._mask
            self.highest = sequence
            self.span = min(self.span + ahead, WINDOW)
            self.accepted += 1
            return Verdict.NEW
        behind = (SEQUENCE_MODULUS - ahead) % SEQUENCE_MODULUS
        if behind >= self.span:  # older than the window, or than the sender's restart
            self.stale += 1
            return Verdict.STALE
        if self.seen >> behind & 1:
            self.duplicates += 1
            return Verdict.DUPLICATE
        self.seen |= 1 << behind
        self.lost -= 1
        self.reordered += 1
        return Verdict.LATE

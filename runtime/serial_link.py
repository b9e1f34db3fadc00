"""One end of a serial link: frames out with sequence numbers, checked new frames in.

`SerialLink` wraps an open pyserial port (anything with `read`, `write`, `flush`,
`in_waiting`, `close`): `send` numbers and encodes a frame, `receive` returns the valid, new
frames that have arrived (`ib2c.runtime.serial_protocol`), counting every rejected, duplicated,
reordered and lost one in `LinkStatistics`. Serial I/O failures raise `LinkError`.
"""

from __future__ import annotations

import errno
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ib2c.runtime import serial_protocol as protocol


class SerialFault(RuntimeError):
    """Running on the robot failed; the message is one line saying why."""


class LinkError(SerialFault):
    """Reading from or writing to the serial port failed."""


@dataclass
class LinkStatistics:
    """Counters of one connection.

    Attributes:
        readings: READINGS frames accepted.
        commands: COMMAND frames sent.
        framing: frames rejected for COBS errors, shortness or overlength.
        crc: frames rejected for a wrong CRC.
        malformed: frames of an unknown type or a wrong length.
        lost: frames from the robot that never arrived.
        duplicates: frames from the robot that arrived twice (ignored).
        reordered: frames from the robot that arrived after a newer one (ignored).
        stale: frames too old to classify (ignored).
        invalid: READINGS frames rejected for a NaN or infinite value.
        robot_rejected: frames the robot reported rejecting (its last HEARTBEAT).
        deadman: HEARTBEATs in which the robot reported its motors stopped by its deadman.
        stale_cycles: control cycles in which no new reading arrived.
        late_cycles: control cycles that ended more than a period after their deadline.
    """

    readings: int = 0
    commands: int = 0
    framing: int = 0
    crc: int = 0
    malformed: int = 0
    lost: int = 0
    duplicates: int = 0
    reordered: int = 0
    stale: int = 0
    invalid: int = 0
    robot_rejected: int = 0
    deadman: int = 0
    stale_cycles: int = 0
    late_cycles: int = 0

    def summary(self) -> str:
        """One line of the counters."""
        return (f"{self.readings} readings, {self.commands} commands, {self.crc} bad CRCs, "
                f"{self.framing} framing errors, {self.malformed} malformed, {self.lost} lost, "
                f"{self.duplicates} duplicates, {self.reordered} reordered, {self.invalid} "
                f"invalid readings, {self.robot_rejected} rejected by the robot, "
                f"{self.stale_cycles} stale and {self.late_cycles} late cycles")


def open_port(url: str, baud: int) -> Any:
    """Open a serial port (a device path or a pyserial URL such as `loop://`).

    Raises:
        LinkError: when the port cannot be opened.
    """
    import serial

    try:
        return serial.serial_for_url(url, baudrate=baud, timeout=0.004, write_timeout=0.1)
    except (serial.SerialException, OSError, ValueError) as error:
        if "://" not in url and not Path(url).exists():
            raise LinkError(f"cannot open {url}: no such port; {port_hint()}") from None
        # pyserial words ENOTTY (a file or /dev/null as the port) in its own message
        if getattr(error, "errno", None) == errno.ENOTTY or os.strerror(errno.ENOTTY) in str(error):
            raise LinkError(f"cannot open {url}: not a serial port; {port_hint()}") from None
        raise LinkError(f"cannot open {url}: {error}") from None


def port_hint() -> str:
    """Where a robot's port may be: the serial ports this machine has, or an emulated robot."""
    from serial.tools.list_ports import comports

    found = sorted(port.device for port in comports())
    return (f"serial ports here: {', '.join(found) if found else 'none'} (`ib2c emulate "
            "ROBOT.yaml` prints the port of a simulated robot)")


class SerialLink:
    """Frames over a port.

    Args:
        port: an open pyserial port.
    """

    def __init__(self, port: Any) -> None:
        self.port = port
        self.decoder = protocol.FrameDecoder()
        self.window = protocol.SequenceWindow()
        self.stats = LinkStatistics()
        self.sequence = 0

    def send(self, kind: int, payload: bytes, *, resync: bool = False) -> None:
        """Send one frame (after a lone `0x00` that ends any partial frame when `resync`).

        Raises:
            LinkError: when the write fails.
        """
        wire = protocol.encode_frame(kind, self.sequence, payload)
        self.sequence = (self.sequence + 1) % protocol.SEQUENCE_MODULUS
        try:
            self.port.write(b"\x00" + wire if resync else wire)
            self.port.flush()
        except Exception as error:  # noqa: BLE001 - pyserial raises several types
            raise LinkError(f"writing to the robot failed: {error}") from None

    def receive(self) -> list[protocol.Frame]:
        """The new valid frames received now (waits at most the port's read timeout).

        An IDENTITY restarts the robot's numbering (it answers a HELLO). Duplicated, late and
        stale frames are counted and left out.

        Raises:
            LinkError: when the read fails.
        """
        try:
            data = self.port.read(max(1, self.port.in_waiting))
        except Exception as error:  # noqa: BLE001 - pyserial raises several types
            raise LinkError(f"reading from the robot failed: {error}") from None
        frames = []
        for frame in self.decoder.feed(data):
            if frame.kind not in protocol.FRAME_TYPES:
                self.decoder.counters.malformed += 1
                continue
            if frame.kind == protocol.IDENTITY:
                self.window.reset()
            if self.window.classify(frame.sequence) is protocol.Verdict.NEW:
                frames.append(frame)
        self._count()
        return frames

    def malformed(self) -> None:
        """Count a valid frame whose payload did not fit its type."""
        self.decoder.counters.malformed += 1
        self._count()

    def _count(self) -> None:
        counters, window, stats = self.decoder.counters, self.window, self.stats
        stats.framing, stats.crc, stats.malformed = (counters.framing, counters.crc,
                                                     counters.malformed)
        stats.lost, stats.duplicates = window.lost, window.duplicates
        stats.reordered, stats.stale = window.reordered, window.stale

    def close(self) -> None:
        """Close the port; a failure to close is ignored (nothing more can be done)."""
        try:
            self.port.close()
        except Exception:  # noqa: BLE001 - closing a failed port must not mask the fault
            pass

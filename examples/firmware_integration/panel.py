"""The host's side of the on-chip controller: start, stop, e-stop, params, telemetry.

The controller runs on the microcontroller (onboard.h); the serial link, protocol version 3
of docs/serial-protocol.md, carries only this panel and the telemetry. A COMMAND is the panel
(`run`, `param` = k + 1 to set param k, `value`), sent every `COMMAND_PERIOD` so the
firmware's deadman (200 ms asked here) keeps the robot moving only while the host is there;
the READINGS are the telemetry of the controller's last cycle, decoded by the identity.

    python panel.py --tcp 127.0.0.1:5555 --seconds 4            # QEMU's UART on a socket
    python panel.py --port /dev/pts/7 --seconds 4 --set 0=3      # the host build's pty

prints the telemetry as CSV, one row a READINGS frame, and sends the stop and an ESTOP at
the end.
"""

from __future__ import annotations

import argparse
import os
import select
import socket
import sys
import termios
import time
import tty
from collections.abc import Callable
from dataclasses import dataclass

from ib2c.runtime.serial_messages import (
    FLAG_ESTOP,
    Field,
    Hello,
    Layout,
    Reason,
    decode_heartbeat,
    decode_identity,
    encode_hello,
)
from ib2c.runtime.serial_protocol import (
    COMMAND,
    ESTOP,
    HEARTBEAT,
    HELLO,
    IDENTITY,
    READINGS,
    VERSION,
    FrameDecoder,
    encode_frame,
)

PANEL = ("run", "param", "value")
"""The command table the on-chip firmware announces."""
PANEL_LAYOUT = Layout(tuple(Field(name, "f") for name in PANEL))
COMMAND_PERIOD = 0.1
"""Seconds between panel COMMANDs: two inside the 200 ms deadman."""
RUNNING, ESTOPPED, FAULT, DRIVING = 1, 2, 4, 8
"""The bits of the telemetry's `state` (onboard.h)."""


@dataclass
class Link:
    """A byte stream to the robot: `read(timeout)` returns what arrived, `write` sends."""

    read: Callable[[float], bytes]
    write: Callable[[bytes], None]
    close: Callable[[], None]


def tcp_link(address: str) -> Link:
    """A link over TCP, e.g. QEMU's `-serial tcp:HOST:PORT,server=on`."""
    host, port = address.rsplit(":", 1)
    connection = socket.create_connection((host, int(port)), timeout=10)
    return socket_link(connection)


def socket_link(connection: socket.socket) -> Link:
    """A link over a connected socket."""
    def read(timeout: float) -> bytes:
        ready, _, _ = select.select([connection], [], [], timeout)
        return connection.recv(4096) if ready else b""

    return Link(read, connection.sendall, connection.close)


def terminal_link(path: str) -> Link:
    """A link over a serial port or pseudo-terminal, raw."""
    descriptor = os.open(path, os.O_RDWR | os.O_NOCTTY)
    tty.setraw(descriptor, termios.TCSANOW)

    def read(timeout: float) -> bytes:
        ready, _, _ = select.select([descriptor], [], [], timeout)
        return os.read(descriptor, 4096) if ready else b""

    def write(data: bytes) -> None:
        while data:
            data = data[os.write(descriptor, data):]

    return Link(read, write, lambda: os.close(descriptor))


class Panel:
    """The host's panel of an on-chip controller.

    Args:
        link: the byte stream to the robot.
    """

    def __init__(self, link: Link) -> None:
        self.link = link
        self.decoder = FrameDecoder()
        self.sequence = 0
        self.names: tuple[str, ...] = ()
        self.layout: Layout | None = None
        self.rows: list[dict[str, float]] = []
        self.robot_estops: list[int] = []
        self.heartbeat_flags = 0
        self.run = False
        self.param = 0
        self.value = 0.0

    def send(self, kind: int, payload: bytes) -> None:
        """One frame, numbered."""
        self.link.write(encode_frame(kind, self.sequence, payload))
        self.sequence += 1

    def connect(self, period_ms: int, timeout: float = 10.0) -> tuple[str, ...]:
        """HELLO every second until the IDENTITY; the telemetry's names.

        Raises:
            TimeoutError: no identity within `timeout` [s].
            ValueError: another protocol version or not the on-chip panel.
        """
        self.link.write(b"\x00")  # end whatever a reboot left on the line
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            self.sequence = 0
            self.send(HELLO, encode_hello(Hello(VERSION, period_ms, 200)))
            answer = time.monotonic() + 1.0
            while time.monotonic() < answer:
                for frame in self.decoder.feed(self.link.read(0.05)):
                    if frame.kind != IDENTITY:
                        continue
                    identity = decode_identity(frame.payload)
                    if identity.version != VERSION:
                        raise ValueError(f"the robot speaks version {identity.version}")
                    if tuple(c.name for c in identity.commands) != PANEL:
                        raise ValueError(f"robot {identity.robot} has no on-chip panel")
                    self.layout = Layout(identity.readings, stamped=True)
                    self.names = ("t_ms", *(r.name for r in identity.readings))
                    return self.names
        raise TimeoutError("no identity from the robot")

    def command(self) -> None:
        """The panel as it stands, once."""
        values = (1.0 if self.run else 0.0, float(self.param), self.value)
        self.send(COMMAND, PANEL_LAYOUT.pack(values))

    def set_param(self, index: int, value: float) -> None:
        """Set param `index` of the controller's C ABI from the next COMMAND on."""
        self.param, self.value = index + 1, value

    def estop(self) -> None:
        """The host's e-stop: latched on the robot until the next HELLO."""
        self.run = False
        self.send(ESTOP, bytes([Reason.OPERATOR]))

    def serve(self, seconds: float, commands: bool = True) -> None:
        """Send the panel every COMMAND_PERIOD (unless `commands` is false: the host falls
        silent) and collect telemetry for `seconds`."""
        end = time.monotonic() + seconds
        due = time.monotonic()
        while (now := time.monotonic()) < end:
            if commands and now >= due:
                self.command()
                due = now + COMMAND_PERIOD
            self.receive(min(end, due) - now if commands else end - now)

    def receive(self, timeout: float) -> None:
        """Decode what arrives within `timeout` [s]."""
        for frame in self.decoder.feed(self.link.read(max(timeout, 0.0))):
            if frame.kind == READINGS and self.layout is not None:
                self.rows.append(dict(zip(self.names, self.layout.unpack(frame.payload),
                                          strict=True)))
            elif frame.kind == HEARTBEAT:
                self.heartbeat_flags = decode_heartbeat(frame.payload).flags
            elif frame.kind == ESTOP:
                self.robot_estops.append(frame.payload[0])

    def finish(self) -> None:
        """The stop, then an ESTOP (reason end of run), as every host of the link ends."""
        self.run = False
        self.command()
        self.send(ESTOP, bytes([Reason.END_OF_RUN]))


def main(argv: list[str] | None = None) -> int:
    """Connect, run for --seconds with the given params, print the telemetry as CSV."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--tcp", help="HOST:PORT of a TCP serial link (QEMU)")
    where.add_argument("--port", help="a serial port or pseudo-terminal")
    parser.add_argument("--seconds", type=float, default=4.0)
    parser.add_argument("--period-ms", type=int, default=20, help="telemetry period [ms]")
    parser.add_argument("--set", action="append", default=[], metavar="K=VALUE",
                        help="set param K (index of the C ABI) to VALUE at the start")
    arguments = parser.parse_args(argv)
    link = tcp_link(arguments.tcp) if arguments.tcp else terminal_link(arguments.port)
    panel = Panel(link)
    try:
        names = panel.connect(arguments.period_ms)
        for assignment in arguments.set:
            index, value = assignment.split("=", 1)
            panel.set_param(int(index), float(value))
        panel.run = True
        panel.serve(arguments.seconds)
    finally:
        panel.finish()
        link.close()
    print(",".join(names))
    for row in panel.rows:
        print(",".join(f"{row[name]:.9g}" for name in names))
    if panel.heartbeat_flags & FLAG_ESTOP:
        print("robot e-stopped", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Fault injection on the serial link: wrong values accepted, and how fast the robot stops.

`python -m bench.bench_link_faults [--frames 1000000] [--rate 0.01] [--seed 1]` (from the
project root) measures three things and prints them:

1. **Wrong values accepted.** READINGS frames of the `examples/hardware/robot.yaml` table
   (26 bytes on the wire) go from pty A through a fault proxy to pty B, where a receiver
   decodes them as `ib2c run` does (COBS, CRC-32, exact length, sequence window). The proxy
   either drops, corrupts (a random other value) or duplicates each *byte* with probability
   `--rate`, or drops or duplicates each *frame* with that probability. Every value is a
   function of the frame's index, so each accepted frame is checked; one that differs from
   what was sent is a wrong value accepted (target 0 in 10⁶ frames per fault kind). Also
   printed: frames accepted and rejected, and whether the lost and duplicate counters match
   what the proxy did to whole frames.
2. **Host: link loss → stop command** (target ≤ 100 ms at 50 Hz): `SerialBackend` against the
   firmware emulator; the emulator falls silent and the time from its last reading to the
   stop command the host sends is measured, over several trials.
3. **Firmware: last command → motors stopped** (target ≤ 250 ms): after a HELLO asking for
   the 200 ms deadman `ib2c run` asks for, the host stops sending COMMAND frames and the
   firmware's deadman stops the motors, on the wall clock.
"""

from __future__ import annotations

import argparse
import os
import random
import select
import struct
import tempfile
import threading
import time
import tty
from dataclasses import dataclass

from ib2c.runtime import serial_messages as messages
from ib2c.runtime import serial_protocol as protocol

TABLE = (messages.Field("sonar", "f"), messages.Field("bumper", "B"),
         messages.Field("wheels.left", "i"), messages.Field("wheels.right", "i"))
LAYOUT = messages.Layout(TABLE, stamped=True)
KINDS = ("drop-bytes", "corrupt-bytes", "duplicate-bytes", "drop-frames", "duplicate-frames")


def values(index: int) -> list:
    """The readings of frame `index` (exact in f32)."""
    return [index, (index % 4096) / 1024.0, index % 2, 3 * index - 2**30, -index]


def inject(frame: bytes, kind: str, rate: float, rng: random.Random) -> bytes:
    """One encoded frame after the proxy's faults of `kind`."""
    if kind == "drop-frames":
        return b"" if rng.random() < rate else frame
    if kind == "duplicate-frames":
        return frame + frame if rng.random() < rate else frame
    out = bytearray()
    for byte in frame:
        if rng.random() >= rate:
            out.append(byte)
        elif kind == "corrupt-bytes":
            out.append((byte + rng.randrange(1, 256)) % 256)
        elif kind == "duplicate-bytes":
            out += bytes([byte, byte])
    return bytes(out)


@dataclass
class FaultResult:
    """What the receiver made of one fault kind."""

    kind: str
    frames: int
    accepted: int = 0
    wrong: int = 0
    rejected: int = 0
    lost: int = 0
    duplicates: int = 0
    dropped_frames: int = 0
    doubled_frames: int = 0


def _pty() -> tuple[int, int]:
    master, slave = os.openpty()
    tty.setraw(slave)
    for fd in (master, slave):
        os.set_blocking(fd, False)
    return master, slave


def wrong_values(frames: int, kind: str, rate: float = 0.01, seed: int = 1) -> FaultResult:
    """Send `frames` READINGS frames through a fault proxy between two ptys; check each."""
    rng = random.Random(seed)
    result = FaultResult(kind, frames)
    a_master, a_slave = _pty()
    b_master, b_slave = _pty()
    decoder, window = protocol.FrameDecoder(), protocol.SequenceWindow()
    outgoing = bytearray()
    forwarded = bytearray()
    sent = 0
    tail = bytearray()  # bytes of a frame the proxy has not seen the end of
    idle = 0
    try:
        while idle < 50:
            while sent < frames and len(outgoing) < 4096:
                wire = protocol.encode_frame(protocol.READINGS, sent, LAYOUT.pack(values(sent)))
                outgoing += wire
                sent += 1
            writable = [a_master] if outgoing else []
            writable += [b_master] if forwarded else []
            ready, can_write, _ = select.select([a_slave, b_slave], writable, [], 0.01)
            moved = bool(ready or can_write)
            if a_master in can_write:
                outgoing = outgoing[os.write(a_master, bytes(outgoing[:4096])):]
            if a_slave in ready:
                tail += os.read(a_slave, 65536)
                *complete, rest = bytes(tail).split(b"\x00")
                tail = bytearray(rest)
                for encoded in complete:
                    damaged = inject(encoded + b"\x00", kind, rate, rng)
                    result.dropped_frames += damaged == b""
                    result.doubled_frames += len(damaged) == 2 * (len(encoded) + 1)
                    forwarded += damaged
            if b_master in can_write:
                forwarded = forwarded[os.write(b_master, bytes(forwarded[:4096])):]
            if b_slave in ready:
                for frame in decoder.feed(os.read(b_slave, 65536)):
                    _check(frame, window, result)
            idle = 0 if moved or outgoing or forwarded or sent < frames else idle + 1
    finally:
        for fd in (a_master, a_slave, b_master, b_slave):
            os.close(fd)
    result.rejected = decoder.counters.total
    result.lost, result.duplicates = window.lost, window.duplicates
    return result


def _check(frame: protocol.Frame, window: protocol.SequenceWindow, result: FaultResult) -> None:
    """Accept a frame as `ib2c run` does; count it wrong when its values were not sent."""
    if frame.kind != protocol.READINGS or len(frame.payload) != LAYOUT.size:
        return
    if window.classify(frame.sequence) is not protocol.Verdict.NEW:
        return
    result.accepted += 1
    received = list(LAYOUT.unpack(frame.payload))
    index = received[0]
    if index % protocol.SEQUENCE_MODULUS != frame.sequence or received != values(index):
        result.wrong += 1


def link_loss_to_stop(trials: int = 5) -> list[float]:
    """Seconds from the emulator's last reading to the host's stop command, per trial."""
    import numpy as np

    from ib2c.designer.robot_description import load_robot
    from ib2c.runtime.firmware_binding import build_library
    from ib2c.runtime.firmware_emulator import Emulator
    from ib2c.runtime.serial_backend import SerialBackend, WatchdogError
    from ib2c.runtime.serial_link import open_port
    from ib2c.runtime.world_description import WorldSpec

    robot = load_robot("examples/hardware/robot.yaml")
    delays = []
    with tempfile.TemporaryDirectory() as folder:
        library = build_library(folder)
        for _ in range(trials):
            emulator = Emulator(library, robot, WorldSpec(world="empty"))
            last_reading: list[float] = []
            write = emulator._write

            def tapped(data: bytes, write=write, last=last_reading) -> None:
                if data[1] == protocol.READINGS:  # after the COBS code byte: the type
                    last.append(time.monotonic())
                write(data)

            emulator._write = tapped  # type: ignore[method-assign]
            silent = threading.Event()
            thread = threading.Thread(target=emulator.run, kwargs={"stop": silent.is_set})
            thread.start()
            backend = SerialBackend(open_port(emulator.port, 115200), robot, 0.02)
            stop_sent: list[float] = []
            send = backend.link.send

            def timed(kind: int, payload: bytes, resync: bool = False, send=send,
                      sent=stop_sent) -> None:
                if kind == protocol.COMMAND:
                    sent.append(time.monotonic())
                send(kind, payload, resync=resync)

            backend.link.send = timed  # type: ignore[method-assign]
            command = np.array([2.0, 2.0])
            try:
                backend.reset()
                for cycle in range(10_000):
                    if cycle == 50:
                        silent.set()  # the MCU and its cable are gone
                        thread.join()
                    backend.step(command)
            except WatchdogError:
                delays.append(stop_sent[-1] - last_reading[-1])
            finally:
                silent.set()  # the emulator's thread ends before its pty closes
                thread.join()
                backend.link.close()
                emulator.close()
    return delays


def deadman_delay(trials: int = 5) -> list[float]:
    """Seconds from the host's last command to the firmware stopping the motors, per trial."""
    from ib2c.designer.robot_description import load_robot
    from ib2c.runtime.firmware_binding import build_library
    from ib2c.runtime.firmware_emulator import Emulator
    from ib2c.runtime.serial_backend import DEADMAN_MS
    from ib2c.runtime.serial_link import SerialLink, open_port
    from ib2c.runtime.world_description import WorldSpec

    robot = load_robot("examples/hardware/robot.yaml")
    delays = []
    with tempfile.TemporaryDirectory() as folder:
        library = build_library(folder)
        for _ in range(trials):
            emulator = Emulator(library, robot, WorldSpec(world="empty"))
            stopped: list[float] = []
            original = emulator._motors

            def motors(commands: list[float], original=original, stopped=stopped) -> None:
                if not any(commands):
                    stopped.append(time.monotonic())
                original(commands)

            emulator._motors = motors  # type: ignore[method-assign]
            done = threading.Event()
            thread = threading.Thread(target=emulator.run, kwargs={"stop": done.is_set})
            thread.start()
            link = SerialLink(open_port(emulator.port, 115200))
            hello = messages.Hello(protocol.VERSION, 20, DEADMAN_MS)  # as `ib2c run` asks
            link.send(protocol.HELLO, messages.encode_hello(hello), resync=True)
            time.sleep(0.1)
            last = 0.0
            for _ in range(25):
                link.send(protocol.COMMAND, struct.pack("<ff", 2.0, 2.0))
                last = time.monotonic()
                time.sleep(0.02)
            time.sleep(0.5)
            done.set()
            thread.join()
            link.close()
            emulator.close()
            after = [t for t in stopped if t > last]
            delays.append(after[0] - last if after else float("inf"))
    return delays


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--frames", type=int, default=1_000_000)
    parser.add_argument("--rate", type=float, default=0.01)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--trials", type=int, default=5)
    args = parser.parse_args()
    print(f"wrong values accepted, {args.frames} frames per fault kind at {args.rate:.1%}:")
    for kind in KINDS:
        start = time.perf_counter()
        r = wrong_values(args.frames, kind, args.rate, args.seed)
        print(f"  {kind:17s} wrong {r.wrong}  accepted {r.accepted}  rejected {r.rejected}  "
              f"lost {r.lost} (frames dropped {r.dropped_frames})  duplicates {r.duplicates} "
              f"(frames doubled {r.doubled_frames})  [{time.perf_counter() - start:.0f} s]")
    delays = link_loss_to_stop(args.trials)
    print(f"host, link loss -> stop command at 50 Hz (target <= 100 ms): "
          f"max {1e3 * max(delays):.1f} ms, mean {1e3 * sum(delays) / len(delays):.1f} ms "
          f"over {len(delays)} trials")
    delays = deadman_delay(args.trials)
    print(f"firmware, last command -> motors stopped (target <= 250 ms): "
          f"max {1e3 * max(delays):.1f} ms, mean {1e3 * sum(delays) / len(delays):.1f} ms "
          f"over {len(delays)} trials")


if __name__ == "__main__":
    main()

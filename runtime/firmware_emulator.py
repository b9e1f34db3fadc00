"""Hardware in the loop without hardware: the C reference firmware on a pty, bridged to pymunk.

`python -m ib2c.runtime.firmware_emulator ROBOT.yaml [--world WORLD.yaml] [--period S]
[--seconds T] [--report FILE] [--build DIR]` compiles `firmware/ib2c_firmware.c` with the host's
C compiler, opens a pseudo-terminal and prints `port /dev/pts/N`; `ib2c run NET.yaml --port
/dev/pts/N` then drives a simulated robot through the real protocol and the real firmware code.
The firmware's HAL is bridged to a `PymunkBackend`: its motor commands are the backend's
actuator commands, its sensor values and encoder counts the backend's raw readings, its clock
the wall clock. The simulation advances one `--period` (default 0.02 s) per period of wall time
with the commands the firmware holds, so the firmware's deadman stops the simulated robot as it
would stop a real one. On SIGTERM, SIGINT or after T seconds it writes `--report` (JSON: true
collisions, goals reached on the true pose, distance travelled, final pose) and exits 0.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import select
import signal
import sys
import time
import tty
from pathlib import Path
from typing import Any

import numpy as np

from ib2c.designer.robot_description import RobotSpec
from ib2c.runtime.backends.pymunk_backend import PymunkBackend
from ib2c.runtime.firmware_binding import Firmware, build_library, firmware_table
from ib2c.runtime.world_description import WorldSpec


class Emulator:
    """A simulated robot whose microcontroller runs the reference firmware on a pty.

    Args:
        library: the compiled firmware (`build_library`).
        robot: the robot description.
        world: the world it drives in.
        period: simulation step [s].
        seed: sensor noise seed.
    """

    def __init__(self, library: Path, robot: RobotSpec, world: WorldSpec, *,
                 period: float = 0.02, seed: int = 0) -> None:
        self.backend = PymunkBackend(robot, world, period)
        self.period = period
        self.table = firmware_table(robot)
        self.master, self.slave = os.openpty()
        tty.setraw(self.slave)
        os.set_blocking(self.master, False)
        self.port = os.ttyname(self.slave)
        self.commands = np.zeros(len(self.backend.drive.commands))
        self.readings = self.backend.reset(seed)
        self.sensor_values: list[float] = []
        self.encoder_counts: list[int] = []
        self._sample()
        self.travelled = 0.0
        self.started = time.monotonic()
        # Through lambdas, so a test or bench may wrap `_motors` and `_write` afterwards.
        self.firmware = Firmware(library, robot.robot, self.table,
                                 motors=lambda commands: self._motors(commands),
                                 encoders=lambda: self.encoder_counts,
                                 sensors=lambda: self.sensor_values,
                                 clock_ms=lambda: int((time.monotonic() - self.started) * 1e3),
                                 read=self._read, write=lambda data: self._write(data))

    def _motors(self, commands: list[float]) -> None:
        self.commands[:] = commands

    def _read(self, capacity: int) -> bytes:
        try:
            return os.read(self.master, capacity)
        except (BlockingIOError, OSError):
            return b""

    def _write(self, data: bytes) -> None:
        try:
            os.write(self.master, data)
        except (BlockingIOError, OSError):
            pass  # nobody reads the port: a real UART drops the bytes as well

    def _sample(self) -> None:
        """Copy the backend's raw readings into the firmware's sensor and encoder arrays."""
        suite = self.backend.suite
        values: list[float] = []
        for name in dict.fromkeys(self.table.sensor_names):
            if name in suite.values:
                values.append(float(suite.values[name]))
            else:  # a laser: its whole scan
                values += suite.vectors[name].tolist()
        self.sensor_values = values
        self.encoder_counts = [int(suite.values[name]) for name in self.table.encoder_names]

    def run(self, seconds: float = math.inf, stop: Any = None) -> None:
        """Poll the firmware and step the simulation in real time for `seconds`."""
        next_step = time.monotonic() + self.period
        end = time.monotonic() + seconds
        while (stop is None or not stop()) and time.monotonic() < end:
            self.firmware.poll()
            now = time.monotonic()
            if now >= next_step:
                before = self.backend.pose()
                self.readings = self.backend.step(self.commands.copy())
                after = self.backend.pose()
                self.travelled += math.hypot(after[0] - before[0], after[1] - before[1])
                self._sample()
                # After a stall, restart the schedule rather than race.
                next_step = next_step + self.period if now - next_step < self.period \
                    else now + self.period
            timeout = max(0.0, min(next_step - time.monotonic(), 0.001))
            select.select([self.master], [], [], timeout)

    def report(self) -> dict:
        """What happened to the simulated robot, judged on the true pose."""
        x, y, heading = self.backend.pose()
        return {"collisions": self.backend.collisions,
                "goals_reached": self.backend.readings.goal_index,
                "goals": len(self.backend.world.goals), "travelled": self.travelled,
                "time": self.backend.time, "pose": [x, y, heading],
                "deadman": self.firmware.counters.deadman,
                "applied": self.firmware.counters.applied}

    def close(self) -> None:
        """Close the pty and the physics."""
        for fd in (self.master, self.slave):
            try:
                os.close(fd)
            except OSError:
                pass
        self.backend.close()


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The emulator's arguments (for `python -m` and `ib2c emulate`)."""
    parser.add_argument("robot", metavar="ROBOT.yaml", help="the robot the firmware drives")
    parser.add_argument("--world", metavar="WORLD.yaml",
                        help="world description (default: an empty plane)")
    parser.add_argument("--period", type=float, default=0.02, help="simulation step [s]")
    parser.add_argument("--seconds", type=float, default=math.inf,
                        help="stop after this simulated time [s] (default: until a signal)")
    parser.add_argument("--seed", type=int, default=0, help="seed of every sensor's noise")
    parser.add_argument("--report", metavar="FILE", help="write the JSON report here")
    parser.add_argument("--build", metavar="DIR", default=str(Path(".build") / "firmware"),
                        help="where the firmware is compiled (default .build/firmware)")


def serve(args: argparse.Namespace, program: str = "ib2c-emulator") -> int:
    """Run the emulator until a signal or `--seconds`; the exit code (0, 1 or 2)."""
    from ib2c.designer.diagnostics import DiagnosticError
    from ib2c.designer.robot_description import load_robot
    from ib2c.runtime.firmware_binding import FirmwareError
    from ib2c.runtime.world_description import load_world

    if not (0.0 < args.period <= 1.0 and args.seconds > 0.0):
        print(f"{program}: --period must be in (0, 1] and --seconds positive", file=sys.stderr)
        return 2
    try:
        robot = load_robot(args.robot)
        world = load_world(args.world) if args.world else WorldSpec(world="empty")
        emulator = Emulator(build_library(args.build), robot, world, period=args.period,
                            seed=args.seed)
    except (DiagnosticError, FirmwareError, OSError) as error:
        print(f"{program}: {error}", file=sys.stderr)
        return 1
    stopping: list[int] = []
    for number in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(number, lambda n, _: stopping.append(n))
    print(f"port {emulator.port}", flush=True)
    try:
        emulator.run(args.seconds, stop=lambda: bool(stopping))
    finally:
        report = emulator.report()
        emulator.close()
    if args.report:
        Path(args.report).write_text(json.dumps(report, indent=1) + "\n", encoding="utf-8")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Run the emulator until a signal or `--seconds`."""
    parser = argparse.ArgumentParser(prog="python -m ib2c.runtime.firmware_emulator",
                                     description=__doc__.split("\n\n")[0])
    add_arguments(parser)
    return serve(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())

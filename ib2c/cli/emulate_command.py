"""Run the reference firmware as a robot on a pseudo-terminal, bridged to the simulator.

`ib2c emulate ROBOT.yaml [--world WORLD.yaml] [--seconds T] [--report FILE]` compiles the C
reference firmware (shipped with ib2c) with the host's C compiler, runs it on a pty and prints
`port /dev/pts/N`; `ib2c run NET.yaml --port /dev/pts/N` (or a generated `NETWORK_serial`)
then drives a simulated robot through the real protocol and the real firmware code. It runs
until SIGINT, SIGTERM or `--seconds` and then writes `--report` (collisions, goals reached,
distance travelled, as JSON). See `docs/serial-protocol.md`.
"""

from __future__ import annotations

from ib2c.runtime.firmware_emulator import add_arguments, serve


def configure(parser) -> None:
    """Arguments of `ib2c emulate`."""
    add_arguments(parser)


def run(args) -> int:
    """Serve the emulated robot until stopped."""
    return serve(args, "ib2c")

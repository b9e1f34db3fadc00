"""Time what `--monitor` costs the control loop: the flagship with and without the live page.

`python -m bench.bench_monitor` (from the project root) runs the flagship
(`examples/05_flagship_explorer`) in `examples/worlds/two_rooms.yaml` until its goals are
reached (at most `--seconds`, 120 s by default), as `ib2c sim` runs it, in three ways whose
passes alternate:

- **loop** — `Simulation.run` with the reference interpreter, no observer;
- **monitor, no page** — the same with a `MonitorSession` as `on_cycle` and its server running,
  no page connected (frames are kept for the history only);
- **monitor, one page** — the same with one websocket client connected, reading every frame
  (what a browser tab does), in a process of its own.

It prints the best pass of each, the ratio to **loop** and the frames the page received.
Options: `--seconds S`, `--passes N`.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time

from bench.bench_sim import WORLD, _flagship
from ib2c.cli.sim_command import _estimate, pose_modules
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.execution.monitors import Monitor
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.monitor_description import network_description, world_description
from ib2c.runtime.monitor_server import MonitorServer
from ib2c.runtime.monitor_session import MonitorSession
from ib2c.runtime.simulation import Simulation
from ib2c.runtime.world_description import load_world

PAGE = """
import asyncio, sys
import aiohttp

async def read(url):
    frames = 0
    async with aiohttp.ClientSession() as client, client.ws_connect(url) as socket:
        print("ready", flush=True)
        async for message in socket:
            if message.type != aiohttp.WSMsgType.TEXT:
                break
            frames += message.data.startswith('{"type": "frame"')
    print(frames, flush=True)

asyncio.run(read(sys.argv[1]))
"""


class Page:
    """A websocket client in a process of its own, as a browser is, counting the frames read."""

    def __init__(self, url: str) -> None:
        self.process = subprocess.Popen([sys.executable, "-c", PAGE,
                                         url.replace("http://", "ws://") + "live"],
                                        stdout=subprocess.PIPE, text=True)
        assert self.process.stdout is not None
        self.process.stdout.readline()  # connected

    def close(self) -> int:
        """Wait for the page to see the server close; the frames it read."""
        assert self.process.stdout is not None
        frames = int(self.process.stdout.readline() or 0)
        self.process.wait(10)
        return frames


def run(seconds: float, mode: str) -> tuple[float, int, int]:
    """Wall time [s] of one run, its cycles and the frames a page read (`mode`: see above)."""
    ir, robot = _flagship()
    world = load_world(WORLD)
    estimate, _ = _estimate(ir, None)
    assert estimate is not None
    compared = [name for name in pose_modules(ir) if name != estimate[0].rsplit(".", 1)[0]]
    backend = make_backend("pymunk", robot, world, ir.dt)
    controller = Interpreter(ir, Monitor())
    session = server = page = None
    if mode != "loop":
        session = MonitorSession(ir, controller)
        server = MonitorServer(session, network_description(ir, world_description(world)))
        session.publish = server.publish
        url = server.start()
        if mode == "monitor, one page":
            page = Page(url)
    try:
        simulation = Simulation(controller, backend, trace_columns=ir.trace_columns(),
                                network=ir.name, estimate=estimate, compared=compared)
        start = time.perf_counter()
        result = simulation.run(seconds, stop_when_done=True, on_cycle=session)
        elapsed = time.perf_counter() - start
    finally:
        backend.close()
        if server is not None:
            server.stop()
        frames = page.close() if page is not None else 0
    return elapsed, len(result.pose), frames


MODES = ("loop", "monitor, no page", "monitor, one page")


def main(argv: list[str] | None = None) -> int:
    """Run the three modes `--passes` times, alternating; print the best pass of each."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=120.0)
    parser.add_argument("--passes", type=int, default=3)
    args = parser.parse_args(argv)
    best = {mode: float("inf") for mode in MODES}
    cycles = frames = 0
    for _ in range(args.passes):
        for mode in MODES:
            elapsed, cycles, read = run(args.seconds, mode)
            best[mode] = min(best[mode], elapsed)
            frames = max(frames, read)
    print(f"flagship, {cycles} cycles; the page read {frames} frames")
    print("| contender | wall s | µs per cycle | × loop |")
    print("|---|---:|---:|---:|")
    for mode in MODES:
        print(f"| {mode} | {best[mode]:.3f} | {best[mode] / cycles * 1e6:.0f} | "
              f"{best[mode] / best['loop']:.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

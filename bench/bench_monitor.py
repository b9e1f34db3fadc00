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

It prints the best pass of each: wall time, CPU time of this process (loop and server threads),
their ratios to **loop**, the monitor's own share of the run's wall time (time in the session's
calls plus the server thread's CPU time: what the monitor adds, whatever the machine's load)
and the frames the page received.
Options: `--seconds S`, `--passes N`.
"""

from __future__ import annotations

import argparse
import asyncio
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


class Timed:
    """An observer that adds up the wall time [s] spent in the observer it wraps."""

    def __init__(self, observer) -> None:
        self.observer = observer
        self.spent = 0.0

    def __call__(self, result) -> None:
        start = time.perf_counter()
        self.observer(result)
        self.spent += time.perf_counter() - start


async def _thread_time() -> float:
    return time.thread_time()


def run(seconds: float, mode: str) -> tuple[float, float, float, int, int]:
    """One run: wall time [s], the monitor's own time [s], CPU time [s], cycles, frames read.

    The monitor's own time is the time spent in the session's calls plus the CPU time of the
    server's thread; the CPU time is that of every thread of this process, not the page's.
    """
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
        observer = Timed(session) if session is not None else None
        start, cpu = time.perf_counter(), time.process_time()
        result = simulation.run(seconds, stop_when_done=True, on_cycle=observer)
        if observer is not None and session is not None:
            # The last frame and the status, as `ib2c sim` sends them: the monitor's time too.
            began = time.perf_counter()
            session.finish()
            observer.spent += time.perf_counter() - began
        elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu
        own = 0.0
        if observer is not None and server is not None and server.loop is not None:
            own = observer.spent + asyncio.run_coroutine_threadsafe(
                _thread_time(), server.loop).result(10)
    finally:
        backend.close()
        if server is not None:
            server.stop()
        frames = page.close() if page is not None else 0
    return elapsed, own, cpu, len(result.pose), frames


MODES = ("loop", "monitor, no page", "monitor, one page")


def main(argv: list[str] | None = None) -> int:
    """Run the three modes `--passes` times, alternating; print the best pass of each."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=120.0)
    parser.add_argument("--passes", type=int, default=3)
    args = parser.parse_args(argv)
    wall = {mode: float("inf") for mode in MODES}
    cpu, own = dict(wall), dict(wall)
    cycles = frames = 0
    for _ in range(args.passes):
        for mode in MODES:
            elapsed, spent, used, cycles, read = run(args.seconds, mode)
            wall[mode], cpu[mode] = min(wall[mode], elapsed), min(cpu[mode], used)
            own[mode] = min(own[mode], spent / elapsed)
            frames = max(frames, read)
    print(f"flagship, {cycles} cycles; the page read {frames} frames")
    print("| contender | wall s | × loop | CPU s | × loop | monitor's own share |")
    print("|---|---:|---:|---:|---:|---:|")
    for mode in MODES:
        share = "—" if mode == "loop" else f"{100 * own[mode]:.1f} %"
        print(f"| {mode} | {wall[mode]:.3f} | {wall[mode] / wall['loop']:.3f} | "
              f"{cpu[mode]:.3f} | {cpu[mode] / cpu['loop']:.3f} | {share} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

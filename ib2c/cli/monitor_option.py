"""`--monitor [PORT]`, `--host` and `--start-paused` of `ib2c sim` and `ib2c run`.

With `--monitor` the command serves the live monitor page (`ib2c.runtime.monitor_server`) from
a background thread and prints its URL before the first cycle; the loop hands every cycle to a
`ib2c.runtime.monitor_session.MonitorSession`. Once the run is over the page goes on serving
the run's history until Ctrl-C.
"""

from __future__ import annotations

import argparse
import signal
import sys
import threading
from typing import Any

DEFAULT_PORT = 8765


def port_number(text: str) -> int:
    """An argparse type: a TCP port, 0 for any free one."""
    if not text.isdigit() or int(text) > 65535:
        raise argparse.ArgumentTypeError(f"{text!r} is not a port number in [0, 65535]")
    return int(text)


def add_monitor_arguments(parser) -> None:
    """The monitor's options."""
    parser.add_argument("--monitor", nargs="?", const=DEFAULT_PORT, type=port_number,
                        metavar="PORT", help="serve the live monitor page on PORT (default "
                        f"{DEFAULT_PORT}; 0 picks a free one) and print its URL")
    parser.add_argument("--host", default="127.0.0.1",
                        help="with --monitor: the address to serve on (default 127.0.0.1, "
                        "this machine only)")
    parser.add_argument("--start-paused", action="store_true",
                        help="with --monitor in a simulation: pause after the first cycle "
                        "until the page resumes or steps")


def open_monitor(args, ir, controller: Any, world=None, reach: float = 0.2,
                 pausable: bool = True):
    """Start the session and its server when `--monitor` is given; print the URL.

    Args:
        args: the command's arguments.
        ir: the network.
        controller: the running controller.
        world: the world drawn under the robot.
        reach: how far the robot's body reaches [m].
        pausable: whether the loop may be paused (not on hardware).

    Returns:
        (session, server), or (None, None) without `--monitor`.

    Raises:
        OSError: when the address cannot be bound.
    """
    if args.monitor is None:
        return None, None
    from ib2c.runtime.monitor_description import network_description, world_description
    from ib2c.runtime.monitor_server import MonitorServer
    from ib2c.runtime.monitor_session import MonitorSession

    session = MonitorSession(ir, controller, paused=args.start_paused, pausable=pausable)
    description = network_description(ir, world_description(world), reach)
    server = MonitorServer(session, description, args.host, args.monitor)
    session.publish = server.publish
    url = server.start()
    print(f"monitor: {url}", flush=True)
    return session, server


def linger(server) -> None:
    """Serve the finished run's history until Ctrl-C (or SIGTERM), then stop the server."""
    if server is None:
        return
    done = threading.Event()
    previous = signal.signal(signal.SIGTERM, lambda *_: done.set())
    try:
        # Printed inside the `try`: a Ctrl-C right after the line is the awaited one.
        print(f"monitor: {server.url} shows the run until Ctrl-C", flush=True)
        while not done.wait(0.2):
            pass
    except KeyboardInterrupt:
        pass
    finally:
        signal.signal(signal.SIGTERM, previous)
        server.stop()
        sys.stdout.flush()

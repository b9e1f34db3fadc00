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


def _port(text: str) -> int:
    """An argparse type: a TCP port, 0 for any free one."""
    if not text.isdigit() or int(text) > 65535:
        raise argparse.ArgumentTypeError(f"{text!r} is not a port number in [0, 65535]")
    return int(text)


def add_monitor_arguments(parser) -> None:
    """The monitor's options."""
    parser.add_argument("--monitor", nargs="?", const=DEFAULT_PORT, type=_port, metavar="PORT",
                        help="serve the live monitor page on PORT (default "
                        f"{DEFAULT_PORT}; 0 picks a free one) and print its URL")
    parser.add_argument("--host", default="127.0.0.1",
                        help="with --monitor: the address to serve on (default 127.0.0.1, "
                        "this machine only)")
    parser.add_argument("--start-paused", action="store_true",
                        help="with --monitor: pause after the first cycle until the page "
                        "resumes or steps")


def open_monitor(args, ir, controller: Any, world=None, reach: float = 0.2):
    """Start the session and its server when `--monitor` is given; print the URL.

    Returns:
        (session, server), or (None, None) without `--monitor`.

    Raises:
        OSError: when the address cannot be bound.
    """
    if args.monitor is None:
        return None, None
    from ib2c.runtime.monitor_description import network_description
    from ib2c.runtime.monitor_server import MonitorServer
    from ib2c.runtime.monitor_session import MonitorSession

    session = MonitorSession(ir, controller, paused=args.start_paused)
    server = MonitorServer(session, network_description(ir, world, reach), args.host,
                           args.monitor)
    session.publish = server.publish
    url = server.start()
    print(f"monitor: {url}", flush=True)
    return session, server


def linger(server) -> None:
    """Serve the finished run's history until Ctrl-C (or SIGTERM), then stop the server."""
    if server is None:
        return
    print(f"monitor: the run is over; {server.url} still shows it (Ctrl-C ends)", flush=True)
    done = threading.Event()
    previous = signal.signal(signal.SIGTERM, lambda *_: done.set())
    try:
        while not done.wait(0.2):
            pass
    except KeyboardInterrupt:
        pass
    finally:
        signal.signal(signal.SIGTERM, previous)
        server.stop()
        sys.stdout.flush()

"""Show a recorded run on the live monitor's page.

`ib2c replay TRACE.mcap [--monitor PORT] [--host HOST]` serves the page of `ib2c sim --monitor`
(`ib2c.runtime.monitor_server`) for a trace written by `ib2c sim` or `ib2c run`
(`ib2c.runtime.trace_replay`): the activity graph with its bars, the robot in its world and the
timeline over the run, without the controls. It prints the URL and serves until Ctrl-C.
Exit codes: 0 done, 2 a file that is not such a trace or an address that cannot be bound.
"""

from __future__ import annotations

import sys

from ib2c.cli.common import EXIT_OK, EXIT_USAGE
from ib2c.cli.monitor_option import DEFAULT_PORT, linger, port_number
from ib2c.designer.report import visible


def configure(parser) -> None:
    """Arguments of `ib2c replay`."""
    parser.add_argument("trace", metavar="TRACE.mcap", help="a trace of ib2c sim or ib2c run")
    parser.add_argument("--monitor", type=port_number, default=DEFAULT_PORT, metavar="PORT",
                        help=f"serve the page on PORT (default {DEFAULT_PORT}; 0 picks a free "
                        "one)")
    parser.add_argument("--host", default="127.0.0.1",
                        help="the address to serve on (default 127.0.0.1, this machine only)")


def run(args) -> int:
    """Serve the trace's page until Ctrl-C."""
    from ib2c.runtime.monitor_description import network_description
    from ib2c.runtime.monitor_server import MonitorServer
    from ib2c.runtime.trace_replay import ReplayError, ReplaySession, load_replay

    try:
        replay = load_replay(args.trace)
    except (ReplayError, OSError) as error:
        print(visible(f"ib2c: {args.trace}: {getattr(error, 'strerror', None) or error}"),
              file=sys.stderr)
        return EXIT_USAGE
    server = MonitorServer(ReplaySession(replay),
                           network_description(replay.ir, replay.world, replay.reach, "replay"),
                           args.host, args.monitor)
    try:
        url = server.start()
    except OSError as error:
        print(visible(f"ib2c: --monitor: {error.strerror or error}"), file=sys.stderr)
        return EXIT_USAGE
    print(f"monitor: {url} ({len(replay.frames)} frames of `{replay.ir.name}`)", flush=True)
    linger(server)
    return EXIT_OK

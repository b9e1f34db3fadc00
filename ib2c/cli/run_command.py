"""Run a network on a real robot over a serial link and write its trace as it goes.

`ib2c run NET.yaml --port /dev/ttyUSB0 [--baud 115200] [--robot ROBOT.yaml] [--seconds T]
[--bind NAME=SOURCE ...] [--watchdog S] [-o DIR] [--dry-run]`

The network is checked first (one with errors is refused). The host then greets the robot in the
line protocol of `docs/serial-protocol.md` (`ib2c.runtime.serial_backend`), checks that it
announces the robot description's commands and readings, and runs the control loop at the
network's `dt` on the wall clock, binding inputs and outputs exactly as `ib2c sim` does. Every
cycle is appended to `trace.mcap`, `trace.csv` (spec §5.1), `inputs.csv` and `trajectory.csv`
in DIR (default `out/NETWORK/`) and flushed. The run ends after T seconds, or on Ctrl-C, a
serial error, the watchdog (no valid reading for `--watchdog` seconds) or an exception in the
controller; in every case the stop command (every wheel-spin command 0) is sent before the port
closes. `--dry-run` only performs the handshake and prints what would be bound.

`--protocol create2` drives an iRobot Create 2 through its Open Interface instead
(`ib2c.runtime.create2`, `docs/create2.md`).

Exit codes: 0 done, 1 network, robot or binding errors, a handshake mismatch or a fault during
the run, 2 usage or I/O problems, 130 interrupted.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from ib2c.cli.common import (
    EXIT_ERRORS,
    EXIT_OK,
    EXIT_USAGE,
    add_network_argument,
    load_checked,
    print_error,
    robot_file,
)
from ib2c.designer.diagnostics import DiagnosticError

EXIT_INTERRUPTED = 130


def configure(parser) -> None:
    """Arguments of `ib2c run`."""
    add_network_argument(parser)
    parser.add_argument("--port", required=True, metavar="PORT",
                        help="serial device (`/dev/ttyUSB0`, `COM3`) or pyserial URL")
    parser.add_argument("--protocol", choices=("ib2c", "create2"), default="ib2c",
                        help="what the robot speaks: the ib2c serial protocol (default) or the "
                        "iRobot Create 2 Open Interface (docs/create2.md)")
    parser.add_argument("--baud", type=int, default=115200, help="baud rate (default 115200)")
    parser.add_argument("--robot", metavar="ROBOT.yaml",
                        help="robot description (default: the network's `robot:`)")
    parser.add_argument("--seconds", type=float, metavar="T",
                        help="run time [s] (default: until Ctrl-C)")
    parser.add_argument("--bind", action="append", default=[], metavar="NAME=SOURCE",
                        help="network input ← reading or body command ← output, as in "
                        "`ib2c sim`; repeatable")
    parser.add_argument("--watchdog", type=float, default=0.5, metavar="S",
                        help="stop when no valid reading arrives for S seconds (default 0.5)")
    parser.add_argument("--handshake-timeout", type=float, default=5.0, metavar="S",
                        help="wait at most S seconds for the robot to answer (default 5)")
    parser.add_argument("--dry-run", action="store_true",
                        help="only shake hands and print the bindings")
    parser.add_argument("-o", "--output", metavar="DIR", help="output directory "
                        "(default: out/NETWORK/)")


def _fail(message: str, code: int = EXIT_ERRORS) -> int:
    print(f"ib2c: {message}", file=sys.stderr)
    return code


def _bindings(simulation) -> list[str]:
    """What each network input reads and what drives each body command."""
    from ib2c.runtime.binding import BODY_COMMANDS

    lines = [f"  input {name} <- {source}" for name, source in
             zip(simulation.controller.input_names, simulation.sources, strict=True)]
    actuation = simulation.actuation
    if actuation.direct:
        lines += [f"  command {port} <- output {port}" for port in actuation.ports]
    else:
        for command, source in zip(BODY_COMMANDS, actuation.sources, strict=True):
            if source is not None:
                scale = f" * {source[1]:g}" if source[1] != 1.0 else ""
                lines.append(f"  body {command} <- output {source[0]}{scale}")
        lines.append(f"  commands {', '.join(actuation.ports)} <- inverse kinematics "
                     f"({actuation.drive.kind})")
    return lines


def run(args) -> int:
    """Run the network on the robot."""
    from ib2c.designer.robot_description import load_robot
    from ib2c.runtime.binding import BindingError, parse_bind_options
    from ib2c.runtime.create2.create2_backend import Create2Backend
    from ib2c.runtime.interpreter import Interpreter
    from ib2c.runtime.mcap_trace import LiveRunWriter
    from ib2c.runtime.monitors import Monitor
    from ib2c.runtime.serial_backend import SerialBackend, SerialFault, open_port
    from ib2c.runtime.simulation import Simulation

    result, code = load_checked(args.network, robot=args.robot)
    if result is None:
        return code
    ir = result.ir
    assert ir is not None
    robot_path, code = robot_file(args, ir, "run")
    if robot_path is None:
        return code
    if args.seconds is not None and not args.seconds > 0:
        return _fail("--seconds must be positive", EXIT_USAGE)
    try:
        robot = load_robot(robot_path)
    except DiagnosticError as error:
        print_error(error)
        return EXIT_ERRORS
    try:
        port = open_port(args.port, args.baud)
    except SerialFault as error:
        return _fail(str(error), EXIT_USAGE)
    backend = None
    writer = None
    monitor = Monitor()
    outcome = (EXIT_OK, "")
    try:
        backend_class = Create2Backend if args.protocol == "create2" else SerialBackend
        backend = backend_class(port, robot, ir.dt, watchdog=args.watchdog,
                                handshake_timeout=args.handshake_timeout)
        inputs, outputs = parse_bind_options(args.bind)
        simulation = Simulation(Interpreter(ir, monitor), backend,
                                trace_columns=ir.trace_columns(), network=ir.name,
                                input_bindings=inputs, output_bindings=outputs)
        identity = backend.handshake()
        if args.dry_run:
            print(f"{ir.name}: robot `{identity.robot}` on {args.port} matches `{robot.robot}`"
                  f" (commands {', '.join(identity.commands)}; readings "
                  f"{', '.join(identity.readings) or 'none'}); would bind:")
            print("\n".join(_bindings(simulation)))
        else:
            directory = Path(args.output) if args.output else Path("out") / ir.name
            writer = LiveRunWriter(directory)
            simulation.run(math.inf if args.seconds is None else args.seconds,
                           on_cycle=writer)
    except KeyboardInterrupt:
        outcome = (EXIT_INTERRUPTED, "interrupted")
    except (SerialFault, BindingError) as error:
        outcome = (EXIT_ERRORS, str(error))
    except OSError as error:
        outcome = (EXIT_USAGE, f"{error.filename or 'output'}: {error.strerror or error}")
    except Exception as error:  # noqa: BLE001 - a fault of the controller must stop the robot
        outcome = (EXIT_ERRORS, f"controller failed: {type(error).__name__}: {error}")
    finally:
        stopped = backend.close() if backend is not None else _close_unused(port)
        if writer is not None:
            writer.close()
    code, message = outcome
    cycles = writer.cycles if writer is not None else 0
    where = f" after {cycles} cycles" if writer is not None else ""
    stop_note = "sent the stop command" if stopped else "COULD NOT SEND THE STOP COMMAND"
    commanded = backend is not None and backend.identity is not None
    if code != EXIT_OK:
        if commanded and "sent the stop command" not in message:
            message = f"{message}; {stop_note}"
        return _fail(f"{ir.name}{where}: {message}", code)
    if writer is not None:
        assert backend is not None
        print(f"{ir.name}: {cycles} cycles on robot `{robot.robot}` ({args.port}), "
              f"{backend.stats.summary()}; {backend.collisions} bumper presses; "
              f"{stop_note}")
        if monitor.violations:
            print(f"monitors: {monitor.summary()}")
        print("wrote " + ", ".join(str(p) for p in writer.paths))
    if not stopped:
        return _fail(f"{ir.name}: {stop_note}")
    return EXIT_OK


def _close_unused(port) -> bool:
    """Close a port nothing was sent on; True, as the robot was never commanded."""
    try:
        port.close()
    except Exception:  # noqa: BLE001 - nothing more to do with a failed port
        pass
    return True

"""Run a network on a real robot over a serial link and write its trace as it goes.

`ib2c run NET.yaml --port /dev/ttyUSB0 [--baud 115200] [--robot ROBOT.yaml] [--world WORLD.yaml]
[--seconds T] [--until-goals] [--bind NAME=SOURCE ...] [--watchdog S] [--max-invalid N]
[-o DIR] [--dry-run]`

The network is checked first (one with errors is refused). The host then greets the robot in
protocol version 3 of `docs/serial-protocol.md` (`ib2c.runtime.serial_backend`), checks that
its name table has the robot description's commands and readings, and runs the control loop at
the network's `dt` on the wall clock, binding inputs and outputs exactly as `ib2c sim` does;
`--world` gives the goals and start pose the readings layer needs (goals are judged on
odometry). Every cycle is appended to `trace.mcap`, `trace.csv` (spec §5.1), `inputs.csv` and
`trajectory.csv` in DIR (default `out/NETWORK/`) and flushed. The run ends after T seconds, once
every goal is reached (`--until-goals`), or on SIGINT, SIGTERM, SIGHUP, a serial error, the
link watchdog (no valid reading for `--watchdog` seconds, default 3.5 cycles), more than
`--max-invalid` non-finite readings in a row, an e-stop from the robot or an exception in the
controller; in every case the stop command (every wheel-spin command 0) and an e-stop frame
are sent and the trace files closed readable. `--dry-run` only performs the handshake and
prints what would be bound. `--monitor [PORT]` also serves the live monitor page
(`docs/monitor.md`; no pausing on hardware).

`--protocol create2` drives an iRobot Create 2 through its Open Interface instead
(`ib2c.runtime.create2`, `docs/create2.md`).

Exit codes: 0 done, 1 network, robot or binding errors, a handshake mismatch or a fault during
the run, 2 usage or I/O problems, 128 + N after signal N (130 SIGINT, 143 SIGTERM, 129 SIGHUP).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

from ib2c.cli.common import (
    EXIT_ERRORS,
    EXIT_OK,
    EXIT_USAGE,
    add_network_argument,
    file_problem,
    load_checked,
    print_error,
    robot_file,
)
from ib2c.cli.console import warn
from ib2c.cli.monitor_option import add_monitor_arguments, linger, open_monitor
from ib2c.designer.diagnostics import DiagnosticError
from ib2c.designer.report import visible

MAX_WATCHDOG = 2.0
MAX_HANDSHAKE = 600.0
MAX_SECONDS = 1e6


def _bounded(high: float):
    """An argparse type: a finite number in (0, high]."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not 0.0 < value <= high:  # also false for NaN
            raise argparse.ArgumentTypeError(f"{text} is not a finite number in (0, {high:g}]")
        return value
    return parse


def _positive_count(text: str) -> int:
    """An argparse type: a whole number ≥ 0."""
    if not text.isdigit():
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number >= 0")
    return int(text)


def configure(parser) -> None:
    """Arguments of `ib2c run`."""
    add_network_argument(parser)
    parser.add_argument("--port", metavar="PORT",
                        help="serial device (`/dev/ttyUSB0`, `COM3`) or pyserial URL; required")
    parser.add_argument("--protocol", choices=("ib2c", "create2"), default="ib2c",
                        help="what the robot speaks: the ib2c serial protocol (default) or the "
                        "iRobot Create 2 Open Interface (docs/create2.md)")
    parser.add_argument("--baud", type=int, default=115200, help="baud rate (default 115200)")
    parser.add_argument("--robot", metavar="ROBOT.yaml",
                        help="robot description (default: the network's `robot:`)")
    parser.add_argument("--world", metavar="WORLD.yaml",
                        help="goals and start pose for the readings layer (default: none)")
    parser.add_argument("--seconds", type=_bounded(MAX_SECONDS), metavar="T",
                        help="run time [s] (default: until Ctrl-C)")
    parser.add_argument("--until-goals", action="store_true",
                        help="stop once every goal of the world is reached (by odometry)")
    parser.add_argument("--bind", action="append", default=[], metavar="NAME=SOURCE",
                        help="network input ← reading or body command ← output, as in "
                        "`ib2c sim`; repeatable")
    parser.add_argument("--watchdog", type=_bounded(MAX_WATCHDOG), metavar="S",
                        help="stop when no valid reading arrives for S seconds, at most "
                        f"{MAX_WATCHDOG:g} (default: 3.5 control cycles)")
    parser.add_argument("--handshake-timeout", type=_bounded(MAX_HANDSHAKE), default=5.0,
                        metavar="S", help="wait at most S seconds for the robot to answer "
                        "(default 5)")
    parser.add_argument("--max-invalid", type=_positive_count, default=5, metavar="N",
                        help="stop after more than N readings in a row with NaN or infinite "
                        "values (default 5)")
    parser.add_argument("--dry-run", action="store_true",
                        help="only shake hands and print the bindings")
    parser.add_argument("-o", "--output", metavar="DIR", help="output directory "
                        "(default: out/NETWORK/)")
    add_monitor_arguments(parser)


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
    from ib2c.cli.stop_signals import Stopped, StopSignals
    from ib2c.designer.execution.interpreter import Interpreter
    from ib2c.designer.execution.monitors import Monitor
    from ib2c.designer.robot_description import body_reach, load_robot
    from ib2c.runtime.binding import BindingError, parse_bind_options
    from ib2c.runtime.binding_warnings import binding_warnings
    from ib2c.runtime.create2.create2_backend import Create2Backend
    from ib2c.runtime.mcap_trace import LiveRunWriter
    from ib2c.runtime.run_description import RunDescription
    from ib2c.runtime.serial_backend import SerialBackend, SerialFault
    from ib2c.runtime.serial_link import open_port
    from ib2c.runtime.serial_messages import Reason
    from ib2c.runtime.simulation import Simulation
    from ib2c.runtime.world_description import WorldSpec, load_world

    if args.port is None:
        from ib2c.runtime.serial_link import port_hint

        return _fail(f"run needs --port, the robot's serial port; {port_hint()}", EXIT_USAGE)
    result, code = load_checked(args.network, robot=args.robot)
    if result is None:
        return code
    ir = result.ir
    assert ir is not None
    robot_path, code = robot_file(args, ir, "run")
    if robot_path is None:
        return code
    if args.world is not None and file_problem(args.world):
        return _fail(f"{args.world}: {file_problem(args.world)}", EXIT_USAGE)
    try:
        robot = load_robot(robot_path)
        world = load_world(args.world, allow_outside=args.allow_outside) if args.world \
            else WorldSpec(world="empty")
    except DiagnosticError as error:
        print_error(error)
        return EXIT_ERRORS
    signals = StopSignals()
    with signals:
        try:
            port = open_port(args.port, args.baud)
        except SerialFault as error:
            return _fail(str(error), EXIT_USAGE)
        backend = None
        writer = None
        server = None
        monitor = Monitor()
        outcome = (EXIT_OK, "")
        reason = Reason.END_OF_RUN
        try:
            if args.protocol == "create2":
                backend = Create2Backend(port, robot, ir.dt, world=world,
                                         watchdog=args.watchdog,
                                         handshake_timeout=args.handshake_timeout,
                                         interrupt=signals.check)
            else:
                backend = SerialBackend(port, robot, ir.dt, world=world, watchdog=args.watchdog,
                                        handshake_timeout=args.handshake_timeout,
                                        max_invalid=args.max_invalid, interrupt=signals.check)
            inputs, outputs = parse_bind_options(args.bind)
            for warning in binding_warnings(ir, robot, inputs, outputs):
                warn(visible(warning))
            controller = Interpreter(ir, monitor)
            simulation = Simulation(controller, backend,
                                    trace_columns=ir.trace_columns(), network=ir.name,
                                    input_bindings=inputs, output_bindings=outputs)
            identity = backend.handshake()
            if args.dry_run:
                print(f"{ir.name}: robot `{identity.robot}` on {args.port} matches "
                      f"`{robot.robot}` (commands {', '.join(f.name for f in identity.commands)}"
                      f"; readings {', '.join(f.name for f in identity.readings) or 'none'}); "
                      f"would bind:")
                print("\n".join(_bindings(simulation)))
            else:
                directory = Path(args.output) if args.output else Path("out") / ir.name
                reach = body_reach(robot.body)
                # The trace's clock is the wall clock: the start of the run plus each cycle's
                # time on the backend's monotonic clock.
                writer = LiveRunWriter(directory, RunDescription(
                    network=Path(args.network), robot=robot, world=world,
                    epoch=time.time_ns(), settings={
                        "protocol": args.protocol, "port": args.port, "network_name": ir.name,
                        "body_reach": f"{reach:g}"}))
                session, server = open_monitor(args, ir, controller, world, reach,
                                               pausable=False)
                simulation.run(math.inf if args.seconds is None else args.seconds,
                               on_cycle=writer if session is None else _both(session, writer),
                               stop_when_done=args.until_goals)
                if session is not None:
                    session.finish()
        except Stopped as stop:
            outcome, reason = (128 + stop.signal_number, str(stop)), Reason.OPERATOR
        except KeyboardInterrupt:
            outcome, reason = (128 + 2, "interrupted"), Reason.OPERATOR
        except (SerialFault, BindingError) as error:
            outcome, reason = (EXIT_ERRORS, str(error)), Reason.HOST_FAULT
        except OSError as error:
            outcome = (EXIT_USAGE, f"{error.filename or 'output'}: {error.strerror or error}")
            reason = Reason.HOST_FAULT
        except Exception as error:  # noqa: BLE001 - a fault of the controller must stop the robot
            outcome = (EXIT_ERRORS, f"controller failed: {type(error).__name__}: {error}")
            reason = Reason.HOST_FAULT
        finally:
            stopped = backend.close(reason) if backend is not None else _close_unused(port)
            if writer is not None:
                writer.close()
    code, message = outcome
    cycles = writer.cycles if writer is not None else 0
    where = f" after {cycles} cycles" if writer is not None else ""
    stop_note = "sent the stop command" if stopped else "COULD NOT SEND THE STOP COMMAND"
    commanded = backend is not None and backend.identity is not None
    if code != EXIT_OK:
        if commanded and "the stop command" not in message:
            message = f"{message}; {stop_note}"
        return _fail(f"{ir.name}{where}: {message}", code)
    if writer is not None:
        assert backend is not None
        goals = (f"; {backend.readings.goal_index}/{len(world.goals)} goals reached"
                 if world.goals else "")
        print(f"{ir.name}: {cycles} cycles on robot `{robot.robot}` ({args.port}), "
              f"{backend.stats.summary()}; {backend.collisions} bumper presses{goals}; "
              f"{stop_note}")
        if monitor.violations:
            print(f"monitors: {monitor.summary()}")
        print("wrote " + ", ".join(str(p) for p in writer.paths))
    if not stopped:
        return _fail(f"{ir.name}: {stop_note}")
    linger(server)
    return EXIT_OK


def _both(session, writer):
    """One cycle observer: the monitor first, as the writer clears the cycle's lists."""
    def observe(result) -> None:
        session(result)
        writer(result)
    return observe


def _close_unused(port) -> bool:
    """Close a port nothing was sent on; True, as the robot was never commanded."""
    try:
        port.close()
    except Exception:  # noqa: BLE001 - nothing more to do with a failed port
        pass
    return True

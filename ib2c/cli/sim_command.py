"""Run a network in simulation and write its trace and plots.

`ib2c sim NET.yaml --robot ROBOT.yaml --world WORLD.yaml [--backend pymunk|pybullet]
[--controller interpreter|python|cpp] [--seconds T] [--seed S] [--bind NAME=SOURCE ...]
[--param NAME=VALUE ...] [--start X,Y,THETA | --random-start] [--until OUTPUT] [-o DIR]`

The network's inputs read the robot's readings by name and its outputs drive the robot's
body velocity (see `ib2c.runtime.binding` and `ib2c.runtime.readings`); the robot defaults to the
network's `robot:` file, the world to an empty plane. The run writes `trace.mcap` (open it in
Foxglove), `trace.csv`, `inputs.csv` and `trajectory.csv` (`ib2c.runtime.mcap_trace`) and
`trajectory.png`, `behaviours.png` and, for every map the controller builds, `map_MODULE.png`
into DIR (default `out/NETWORK/`). The report compares every pose estimate of the controller
with the true pose and every map with the world (`ib2c.runtime.maps`); the trace files are
written and the plots drawn by child processes started before the check, which read the cycles
while the loop records them (`ib2c.runtime.run_feed`), so a fault or Ctrl-C during the run keeps
the trace up to it; a network proved before skips its proofs (`ib2c.designer.check_cache`). The
controller and how the default is chosen: `ib2c.runtime.controllers`. The same files and seed
give the same bytes. `--monitor [PORT]` also serves the live monitor page (`docs/monitor.md`).
Exit codes: 0 done, 1 network, robot, world or binding errors, no C++ compiler for
`--controller cpp` (or more collisions than `--max-collisions`), 2 usage or I/O problems.
"""

from __future__ import annotations

import gc
import math
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ib2c.cli.arguments import count, duration, pose, seed
from ib2c.cli.common import (
    EXIT_ERRORS,
    EXIT_OK,
    EXIT_USAGE,
    add_network_argument,
    load_checked,
    print_error,
    refuse_file,
    robot_file,
)
from ib2c.cli.console import detail, quiet, report, warn
from ib2c.cli.monitor_option import add_monitor_arguments, linger, open_monitor
from ib2c.cli.progress import ProgressBar
from ib2c.designer.diagnostics import DiagnosticError
from ib2c.designer.report import visible
from ib2c.runtime.backends.base import BACKENDS

if TYPE_CHECKING:
    from ib2c.runtime.background_plots import BackgroundPlots
    from ib2c.runtime.background_writer import BackgroundWriter
    from ib2c.runtime.run_feed import RunFeed

# The run keeps every cycle's inputs, trace row, pose and readings in memory for the files and
# plots written at its end, about 32 bytes a value: this bounds the run to about 640 MB.
MAX_RECORDED_VALUES = 20_000_000
VALUES_PER_CYCLE_BESIDES_TRACE = 16  # pose, body command, scalar readings


def _cycle_limit(ir) -> int:
    """The most cycles a run of `ir` may have."""
    per_cycle = (len(ir.input_columns()) + len(ir.trace_columns())
                 + VALUES_PER_CYCLE_BESIDES_TRACE)
    return MAX_RECORDED_VALUES // per_cycle


def _start_problem(robot, world, start) -> str | None:
    """Why the robot cannot start at `start` (default: the world's start), or None."""
    from ib2c.runtime.world_geometry import body_overlaps

    pose = start if start is not None else world.start
    where = "--start" if start is not None else f"the world's start {list(pose)}"
    if not all(math.isfinite(v) for v in pose):
        return f"{where}: the start pose must be finite"
    if body_overlaps(world.geometry(), robot.body, pose):
        return (f"{where}: the robot's body at ({pose[0]:g}, {pose[1]:g}, {pose[2]:g}) "
                "overlaps an obstacle of the world; choose a free start")
    return None


def _outside_walls(world, start) -> list[str]:
    """Warnings for a start or goal outside the walls that enclose the world's own start.

    A house whose start its walls enclose has its inside; a `--start` or a goal no ray from
    which meets a wall in every direction is outside it, most likely a typing mistake. A world
    whose start is not enclosed (a corridor open at its ends, a field of pillars) gets none.
    """
    from ib2c.runtime.free_starts import enclosed

    geometry = world.geometry()
    home = tuple(world.start[:2])
    if not enclosed(geometry, home):
        return []
    warnings = []
    if start is not None and not enclosed(geometry, tuple(start[:2])):
        warnings.append(f"--start ({start[0]:g}, {start[1]:g}) lies outside the walls around "
                        f"the world's start ({home[0]:g}, {home[1]:g}): the robot starts outside "
                        "the world")
    for number, goal in enumerate(world.goals, 1):
        if not enclosed(geometry, tuple(goal)):
            warnings.append(f"goal {number} ({goal[0]:g}, {goal[1]:g}) of world "
                            f"`{world.world}` lies outside the walls around its start: it "
                            "cannot be reached from inside")
    return warnings


def _random_start(robot, world, seed_value: int) -> tuple[tuple[float, float, float] | None,
                                                          str | None]:
    """The free start `--random-start` draws from the seed, or why there is none."""
    from ib2c.designer.robot_description import body_reach
    from ib2c.runtime.free_starts import NoFreeStart, random_start

    try:
        return random_start(world.geometry(), body_reach(robot.body), seed_value), None
    except NoFreeStart as error:
        return None, f"--random-start: {error}"


def configure(parser) -> None:
    """Arguments of `ib2c sim`."""
    add_network_argument(parser)
    parser.add_argument("--robot", metavar="ROBOT.yaml",
                        help="robot description (default: the network's `robot:`)")
    parser.add_argument("--world", metavar="WORLD.yaml", help="world description (default: "
                        "an empty plane)")
    parser.add_argument("--backend", choices=BACKENDS, default="pymunk",
                        help="physics engine: pymunk (2-D, fast) or pybullet (3-D bodies and "
                        "contacts); the same robot and world files (default pymunk)")
    parser.add_argument("--controller", choices=("interpreter", "python", "cpp"),
                        help="run the reference interpreter, the generated Python controller "
                        "or the generated C++ controller, compiled once into a cache folder "
                        "(the same trace, each faster than the one before; run-time monitors "
                        "only with the interpreter). Default: the interpreter with "
                        "--violations or --monitor, else cpp when a C++ compiler is on PATH "
                        "and the network shows no maps or plans, else python")
    parser.add_argument("--seconds", type=duration, default=30.0, help="simulated time [s]")
    parser.add_argument("--seed", type=seed, default=0, help="seed of every sensor's noise "
                        "(a whole number in [0, 2**63))")
    parser.add_argument("--violations", metavar="FILE",
                        help="write every run-time monitor violation (spec §7)")
    parser.add_argument("--bind", action="append", default=[], metavar="NAME=SOURCE",
                        help="network input ← reading (`distance=front`, `go=1`) or body "
                        "command ← output (`omega=rot*1.5`); repeatable")
    starts = parser.add_mutually_exclusive_group()
    starts.add_argument("--start", type=pose, metavar="X,Y,THETA", help="start pose [m, m, rad] "
                        "(default: the world's)")
    starts.add_argument("--random-start", action="store_true", help="start from a free pose "
                        "of the world drawn from --seed (clear of every obstacle by the body's "
                        "reach plus 0.1 m)")
    parser.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                        help="run with a param's value (`v_cruise=0.3`, `stop.d_stop=0.25`, by "
                        "its qualified name) inside its declared range; repeatable")
    parser.add_argument("--max-collisions", type=count, metavar="N",
                        help="exit 1 when the run has more than N collisions")
    parser.add_argument("--until-goals", action="store_true",
                        help="stop once every goal of the world is reached")
    parser.add_argument("--until", metavar="OUTPUT",
                        help="stop once the network's output OUTPUT reads 0.5 or more: a "
                        "mission that reports its own end (`explored` of an explorer)")
    parser.add_argument("--estimate", metavar="MODULE",
                        help="the sensing module whose x, y, theta the plots and the MCAP pose "
                        "show as the estimate (default: the last in schedule order that has "
                        "them, the most refined; `none` for none); the report compares every "
                        "such module with the true pose")
    parser.add_argument("--map-period", type=duration, default=1.0, metavar="SECONDS",
                        help="simulated time between two snapshots of the controller's maps "
                        "in the MCAP trace [s] (default 1)")
    parser.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    add_monitor_arguments(parser)
    parser.add_argument("-o", "--output", metavar="DIR", help="output directory "
                        "(default: out/NETWORK/)")


def pose_modules(ir) -> list[str]:
    """The sensing modules with outputs x, y and theta, in schedule order."""
    from ib2c.runtime.simulation import pose_modules as estimates

    return estimates(ir)


def _estimate(ir, choice: str | None) -> tuple[tuple[str, ...] | None, int]:
    """The signals of the pose estimate to report on: `MODULE.x`, `.y`, `.theta`, or none."""
    from ib2c.designer.ir import ModuleIR

    if choice == "none":
        return (), EXIT_OK
    candidates = [ir.node(name) for name in pose_modules(ir)]
    assert all(isinstance(n, ModuleIR) for n in candidates)
    if choice is None:
        found = candidates[-1] if candidates else None
        return ((f"{found.name}.x", f"{found.name}.y", f"{found.name}.theta") if found
                else ()), EXIT_OK
    if choice not in {n.name for n in candidates}:
        names = ", ".join(f"`{n.name}`" for n in candidates) or "none"
        print(visible(f"ib2c: --estimate {choice}: not a sensing module with outputs x, y, theta "
              f"(those of this network: {names})"), file=sys.stderr)
        return None, EXIT_USAGE
    return (f"{choice}.x", f"{choice}.y", f"{choice}.theta"), EXIT_OK


def _report_plans(result, robot, world, start, travelled: float) -> None:
    """Distance travelled against every planner's first plan and the world's shortest path."""
    from ib2c.designer.robot_description import body_reach
    from ib2c.runtime.plans import SHORTEST_RESOLUTION, plan_length, shortest_path_length

    origin = start if start is not None else world.start
    goals = list(world.goals)[:result.goals_reached]
    shortest = shortest_path_length(world.geometry(), body_reach(robot.body), origin, goals,
                                    world.goal_tolerance)
    for module, plans in result.plans.items():
        first = next(((time, points) for time, points in plans if len(points) > 1), None)
        planned = (f"first plan {plan_length(first[1]):.2f} m (at {first[0]:.1f} s)"
                   if first else "no plan")
        line = f"path (`{module}`): travelled {travelled:.2f} m; {planned}"
        if goals:
            line += (f"; shortest path clear of the body to within {world.goal_tolerance:g} m of "
                     f"the {len(goals)} goals reached "
                     f"{shortest:.2f} m (on {SHORTEST_RESOLUTION * 100:g} cm cells), travelled/"
                     f"shortest {travelled / shortest:.2f}")
        report(line)


def turned(pose) -> float:
    """The heading's total change over a run, unwrapped [rad]; pose rows (t, x, y, theta)."""
    if len(pose) < 2:
        return 0.0
    heading = np.unwrap(np.array([row[3] for row in pose], dtype=float))
    return float(np.abs(np.diff(heading)).sum())


def run_summary(network: str, seconds: float, backend: str, travelled: float, rotation: float,
                collisions: int, reached: int, goals: int) -> str:
    """The run's summary line; what does not apply (goals in a world without any) is left out.

    >>> run_summary("spin", 2.0, "pymunk", 0.0, 6.3, 0, 0, 0)[34:]
    '0.00 m travelled, turned 6.30 rad (1.00 turns), 0 collisions'
    >>> run_summary("tour", 9.5, "pymunk", 4.25, 0.0, 2, 1, 3)
    'tour: 9.50 s simulated on pymunk, 4.25 m travelled, 2 collisions, 1/3 goals reached'
    """
    parts = [f"{network}: {seconds:.2f} s simulated on {backend}", f"{travelled:.2f} m travelled"]
    if rotation >= 0.005:
        parts.append(f"turned {rotation:.2f} rad ({rotation / (2 * math.pi):.2f} turns)")
    parts.append(f"{collisions} collision{'s' if collisions != 1 else ''}")
    if goals:
        parts.append(f"{reached}/{goals} goals reached")
    return ", ".join(parts)


def _both(session, feed):
    """One `on_cycle` calling the monitor's session, then the run's feed."""
    def on_cycle(result) -> None:
        session(result)
        feed(result)

    return on_cycle


def run(args) -> int:
    """Simulate the network."""
    from ib2c.runtime.background_plots import BackgroundPlots
    from ib2c.runtime.background_writer import BackgroundWriter
    from ib2c.runtime.run_feed import RunFeed

    feed = RunFeed()
    # Started before the check, so that the children's imports overlap the check and the run
    # and the loop pays no copy-on-write of a large parent (`ib2c.runtime.run_feed`).
    plots = None if args.no_plots else BackgroundPlots(feed).start()
    writer = BackgroundWriter(feed).start()
    try:
        return _simulate(args, feed, writer, plots)
    finally:
        feed.abort()  # nothing when the run ended
        writer.cancel()
        if plots is not None:
            plots.cancel()
        feed.close()


def _simulate(args, feed: RunFeed, writer: BackgroundWriter, plots: BackgroundPlots | None
              ) -> int:
    """Simulate the network, its cycles into `feed`; `writer` writes them, `plots` draws them."""
    from ib2c.designer.execution.errors import CycleError
    from ib2c.designer.execution.monitors import Monitor
    from ib2c.designer.robot_description import body_reach, load_robot
    from ib2c.runtime.backends.base import make_backend
    from ib2c.runtime.binding import BindingError, parse_bind_options
    from ib2c.runtime.binding_warnings import binding_warnings
    from ib2c.runtime.compiled_controller import CompilerMissing, NotCompilable
    from ib2c.runtime.controllers import make_controller
    from ib2c.runtime.param_values import ParamValueError, apply_params, parse_param_options
    from ib2c.runtime.run_description import RunDescription, run_settings
    from ib2c.runtime.simulation import Simulation, network_units
    from ib2c.runtime.world_description import WorldSpec, load_world

    # A network proved before skips its proofs (`ib2c check` always proves).
    result, code = load_checked(args.network, robot=args.robot,
                                allow_outside=args.allow_outside, cached=True)
    if result is None:
        return code
    ir = result.ir
    assert ir is not None
    robot_path, code = robot_file(args, ir, "sim")
    if robot_path is None:
        return code
    if args.world is not None and refuse_file(args.world):
        return EXIT_USAGE
    start = args.start
    try:
        robot = load_robot(robot_path)
        world = load_world(args.world, allow_outside=args.allow_outside) if args.world \
            else WorldSpec(world="empty")
    except DiagnosticError as error:
        print_error(error)
        return EXIT_ERRORS
    if args.random_start:
        start, problem = _random_start(robot, world, args.seed)
    else:
        problem = _start_problem(robot, world, start)
    if problem:
        print(visible(f"ib2c: {problem}"), file=sys.stderr)
        return EXIT_ERRORS
    for warning in _outside_walls(world, start):
        warn(visible(warning))
    from ib2c.runtime.map_extent import map_extent_warnings

    for warning in map_extent_warnings(ir, world, tuple((start or world.start)[:2])):
        warn(visible(warning))
    cycles_allowed = _cycle_limit(ir)
    if args.seconds / ir.dt > cycles_allowed:
        print(visible(f"ib2c: --seconds {args.seconds:g} is {args.seconds / ir.dt:.3g} cycles of "
              f"{ir.dt:g} s; a run of `{ir.name}` keeps its trace in memory and may have at most "
              f"{cycles_allowed} cycles ({cycles_allowed * ir.dt:g} s): run shorter pieces"),
              file=sys.stderr)
        return EXIT_USAGE
    estimate, code = _estimate(ir, args.estimate)
    if estimate is None:
        return code
    if args.until is not None and args.until not in {o.name for o in ir.outputs}:
        names = ", ".join(f"`{o.name}`" for o in ir.outputs)
        print(visible(f"ib2c: --until {args.until}: not an output of `{ir.name}` (its outputs: "
                      f"{names})"), file=sys.stderr)
        return EXIT_USAGE
    try:
        params = parse_param_options(ir, args.param)
    except ParamValueError as error:
        print(visible(f"ib2c: {error}"), file=sys.stderr)
        return EXIT_USAGE
    compared = [name for name in pose_modules(ir)
                if estimate and name != estimate[0].rsplit(".", 1)[0]]
    monitor = Monitor()
    directory = Path(args.output) if args.output else Path("out") / ir.name
    description = RunDescription(
        network=Path(args.network), seed=args.seed, robot=robot, world=world,
        # not the controller: every controller writes the same bytes
        settings={"backend": args.backend, "network_name": ir.name,
                  "body_reach": f"{body_reach(robot.body):g}", **run_settings(start, params)})
    started = False  # the feed has begun: from then on a fault keeps the cycles before it
    backend = make_backend(args.backend, robot, world, ir.dt)
    try:
        inputs, outputs = parse_bind_options(args.bind)
        for warning in binding_warnings(ir, robot, inputs, outputs):
            warn(visible(warning))
        # Only the interpreter watches the run-time monitors and takes the live page's
        # stimulation modes and params: asking for violations or the page chooses it.
        watched = args.controller == "interpreter" or (
            args.controller is None and (args.violations is not None
                                         or args.monitor is not None))
        kind, controller = make_controller(args.controller, ir, monitor if watched else None)
        apply_params(controller, params)
        simulation = Simulation(controller, backend,
                                trace_columns=ir.trace_columns(), network=ir.name,
                                input_bindings=inputs, output_bindings=outputs,
                                estimate=estimate, compared=compared,
                                map_period=args.map_period, units=network_units(ir))
        session, server = open_monitor(args, ir, controller, world, body_reach(robot.body))
        bar = ProgressBar(f"{ir.name} ({args.backend})", enabled=False if quiet() else None)
        # The trace files are written and the plots drawn by children that follow the loop.
        feed.begin(directory=directory, description=description, robot=robot, world=world)
        started = True
        # What the start-up made outlives the loop: the collector's full passes in the loop
        # need not walk it (the loop's CPU 0.60-0.91 -> 0.55-0.82 s, nine pairs); after it,
        # collected as before (a caller that runs many commands in one process keeps none).
        gc.freeze()
        began = time.perf_counter()
        try:
            run_result = simulation.run(args.seconds, seed=args.seed, start=start,
                                        progress=bar, stop_when_done=args.until_goals,
                                        on_cycle=feed if session is None
                                        else _both(session, feed), until_output=args.until)
        finally:
            gc.unfreeze()
        bar.finish()
        detail(f"{len(run_result.pose)} cycles in {time.perf_counter() - began:.2f} s of wall "
               f"time on {args.backend} with the {kind} controller")
        if session is not None:
            session.finish()
    except (BindingError, CycleError, CompilerMissing, NotCompilable) as error:
        if started:  # the cycles before the fault are kept
            writer.abort()
        print(visible(f"ib2c: {error}"), file=sys.stderr)
        return EXIT_ERRORS
    except OSError as error:  # the monitor's address
        if started:
            writer.abort()
        print(visible(f"ib2c: --monitor: {error.strerror or error}"), file=sys.stderr)
        return EXIT_USAGE
    except BaseException:  # Ctrl-C: the cycles before it are kept
        if started:
            writer.abort()
        raise
    finally:
        backend.close()
    try:
        directory.mkdir(parents=True, exist_ok=True)
        feed.end(run_result)
        written = writer.finish(run_result)
        if plots is not None:
            written += plots.wait(run_result)
    except OSError as error:
        writer.abort()
        print(visible(f"ib2c: {directory}: {error.strerror}"), file=sys.stderr)
        return EXIT_USAGE
    trajectory = run_result.trajectory
    travelled = float(sum(((trajectory[1:, :2] - trajectory[:-1, :2]) ** 2).sum(axis=1) ** 0.5)) \
        if len(trajectory) > 1 else 0.0
    report(run_summary(ir.name, len(run_result.pose) * ir.dt, args.backend, travelled,
                       turned(run_result.pose), run_result.collisions,
                       run_result.goals_reached, len(world.goals)))
    for module in ([estimate[0].rsplit(".", 1)[0]] if estimate else []) + compared:
        position, heading = run_result.localization_errors(
            None if module == estimate[0].rsplit(".", 1)[0] else module)
        if len(position) and np.isnan(position).all():
            report(f"localization (`{module}` against the true pose): no estimate in "
                   f"{len(position)} cycles (every one NaN)")
        elif len(position):
            report(f"localization (`{module}` against the true pose): position error mean "
                  f"{np.nanmean(position):.3f} m, max {np.nanmax(position):.3f} m; heading "
                  f"error mean {math.degrees(np.nanmean(heading)):.2f}°, max "
                  f"{math.degrees(np.nanmax(heading)):.2f}°")
    if run_result.plans:
        _report_plans(run_result, robot, world, start, travelled)
    if run_result.maps and not world.goals and estimate:
        from ib2c.runtime.coverage import exploration_figures

        origin = start if start is not None else world.start
        report(exploration_figures(run_result, robot, world, origin[:2]).describe(
            estimate[0].rsplit(".", 1)[0]))
    if run_result.maps:
        from ib2c.runtime.maps import map_agreement

        geometry = world.geometry()
        for module, snapshots in run_result.maps.items():
            report(f"map (`{module}` against the world): "
                  f"{map_agreement(snapshots[-1][1], geometry).describe()}")
    if kind != "interpreter":
        report(f"monitors: not watched by the {kind} controller (`--violations FILE` or "
               "`--controller interpreter` watches them)")
    elif monitor.violations:
        report(f"monitors: {monitor.summary()}"
              + ("" if args.violations else " (--violations FILE lists each)"))
        if args.violations:
            try:
                with open(args.violations, "w", encoding="utf-8") as stream:
                    stream.writelines(v.describe() + "\n" for v in monitor.violations)
            except OSError as exc:
                print(visible(f"ib2c: {args.violations}: {exc.strerror}"), file=sys.stderr)
                return EXIT_USAGE
    report("wrote " + ", ".join(str(p) for p in written))
    linger(server)
    if args.max_collisions is not None and run_result.collisions > args.max_collisions:
        print(visible(f"ib2c: {run_result.collisions} collisions (allowed: {args.max_collisions})"),
              file=sys.stderr)
        return EXIT_ERRORS
    return EXIT_OK

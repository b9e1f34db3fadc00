"""One run of a sweep, as a worker does it: build the world, simulate, measure one row.

`simulate(task, traces, keep)` is what a Dask task calls: it takes only plain data
(`ib2c.runtime.sweep_plan.RunTask`) and builds the backend and the controller itself. The
checked network, the robot and the worlds are loaded once per worker process and kept
(`_loaded`); the backend and the controller are new for every run. The row's cells are text
formatted here (`repr` of every float), so every worker writes the same bytes for a run.

The metrics, per run:

- `exit`: why the run ended — `goals` (every goal reached, `stop: {goals: true}`),
  `collisions` (more than `stop: {collisions: N}`), `time` (its `seconds` ran out), `start`
  (no free start, or the world's start overlaps an obstacle), `error` (a node failed; the
  message is in `error`);
- `goals`, `goals_reached`, `goal_times`: the simulated time [s] at which each goal was
  reached, `;`-separated; `success`: 1 when every goal of the world was reached (in a world
  without goals: no collision and no error);
- `distance` travelled [m], `collisions` (contact episodes), `min_clearance`: the least gap
  between the body's outline (its reach around the robot's origin) and an obstacle over the
  run [m], 0 in contact;
- `violations`: run-time monitor violations (spec §7), with the interpreter; empty with a
  generated controller, which watches none;
- in a world without goals, for a network with a pose estimate (`ib2c.runtime.coverage`):
  `seen_free`, the world's free space its lasers have seen [%]; `map_right`, the observed cells
  of its first map that agree with the world [%] (empty with the C++ controller, which shows no
  maps); `final_position_error` [m] and `final_heading_error` [rad] of the estimate at the end;
  empty otherwise. `exit` is `output` when the network's `stop: {output: NAME}` ended the run.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from ib2c.runtime.sweep_plan import RunTask

METRICS = ("exit", "success", "simulated", "goals", "goals_reached", "goal_times", "distance",
           "collisions", "min_clearance", "violations", "seen_free", "map_right",
           "final_position_error", "final_heading_error", "error")


def columns(keys: tuple[str, ...]) -> tuple[str, ...]:
    """The table's columns for a sweep varying the params `keys`.

    >>> columns(("v_max",))[:8]
    ('run', 'world', 'seed', 'noise_seed', 'start_x', 'start_y', 'start_theta', 'param.v_max')
    """
    return ("run", "world", "seed", "noise_seed", "start_x", "start_y", "start_theta",
            *(f"param.{key}" for key in keys), *METRICS)


@dataclass(frozen=True)
class RunOutcome:
    """What a worker sends back: the row's cells and what stays out of the table.

    Attributes:
        row: the cells, in `columns` order.
        wall: the run's wall time [s] (the timing file's, not the table's).
        cpu: the run's CPU time in the worker [s].
        trace: the folder of the kept trace, or "".
    """

    row: tuple[str, ...]
    wall: float
    cpu: float
    trace: str


@cache
def _loaded(network: str, robot: str | None):
    """The checked network and its robot, once per worker process."""
    from ib2c.designer.check import check_network
    from ib2c.designer.robot_description import load_robot

    result = check_network(network, robot=robot)
    if result.errors or result.ir is None:
        raise ValueError(f"{network}: the network has errors (`ib2c check {network}`)")
    return result.ir, load_robot(robot or result.ir.robot)


@cache
def _world(path: str):
    from ib2c.runtime.world_description import load_world

    return load_world(path)


def _number(value: float) -> str:
    return repr(float(value))


def _time(value: float) -> str:
    """A simulated time [s], rid of the ticks' rounding (1.8499999999999999 → 1.85)."""
    return repr(round(float(value), 9))


def _goal_times(result, goals: int, dt: float) -> list[float]:
    """When each goal reached was reached [s]: the first recorded cycle with fewer left."""
    reached = result.goals_reached
    if not goals or not reached:
        return []
    left = np.array([row[result.readings.index("goals_left")] for row in result.reading_rows])
    times = np.array([pose[0] for pose in result.pose])
    found = []
    for k in range(reached):
        later = np.flatnonzero(left <= goals - k - 1)
        # The last goal of a run its stop condition ended is reached after the last record.
        found.append(float(times[later[0]]) if len(later) else len(result.pose) * dt)
    return found


def _not_run(reason: str, goals: int, message: str) -> tuple[str, ...]:
    """The metrics of a run that did not start (`start`) or stopped in a failure (`error`).

    >>> len(_not_run("start", 2, "no free pose")) == len(METRICS)
    True
    """
    return (reason, "0", "0.0", str(goals), "0", "", "0.0", "0", "", "", "", "", "", "",
            message)


def simulate(task: RunTask, traces: str, keep: str) -> RunOutcome:
    """Run `task`; keep its trace in `traces/run-NNNNN/` when `keep` asks (all, failures)."""
    began, began_cpu = time.perf_counter(), time.process_time()
    from ib2c.designer.execution.errors import CycleError
    from ib2c.designer.execution.monitors import Monitor
    from ib2c.designer.robot_description import body_reach
    from ib2c.runtime.backends.base import make_backend
    from ib2c.runtime.controllers import make_controller
    from ib2c.runtime.free_starts import NoFreeStart, random_start
    from ib2c.runtime.simulation import Simulation, network_units, pose_modules
    from ib2c.runtime.world_geometry import body_overlaps

    ir, robot = _loaded(task.network, task.robot)
    world = _world(task.world)
    reach = body_reach(robot.body)
    head = [str(task.index), Path(task.world).stem, str(task.seed), str(task.noise_seed)]
    params = [_number(value) for _, value in task.params]
    goals = len(world.goals)
    try:
        start = random_start(world.geometry(), reach, task.noise_seed) if task.random_start \
            else tuple(world.start)
        if body_overlaps(world.geometry(), robot.body, start):
            raise NoFreeStart("the world's start overlaps an obstacle")
    except NoFreeStart as refused:
        row = (*head, "", "", "", *params, *_not_run("start", goals, str(refused)))
        return RunOutcome(row, time.perf_counter() - began, time.process_time() - began_cpu, "")
    monitor = Monitor() if task.controller == "interpreter" else None
    _, controller = make_controller(task.controller, ir, monitor)
    for key, value in task.params:
        controller.set_param(key, value)
    backend = make_backend(task.backend, robot, world, ir.dt)
    message = ""
    try:
        estimates = pose_modules(ir)
        estimate = tuple(f"{estimates[-1]}.{axis}" for axis in ("x", "y", "theta")) \
            if estimates and not goals else ()
        simulation = Simulation(controller, backend, trace_columns=ir.trace_columns(),
                                network=ir.name, units=network_units(ir), estimate=estimate)
        result = simulation.run(task.seconds, seed=task.noise_seed, start=start,
                                stop_when_done=task.until_goals,
                                max_collisions=task.max_collisions,
                                until_output=task.until_output)
    except CycleError as failure:
        message, result = str(failure), None
    finally:
        backend.close()
    if result is None:
        row = (*head, *map(_number, start), *params, *_not_run("error", goals, message))
        return RunOutcome(row, time.perf_counter() - began, time.process_time() - began_cpu, "")
    simulated = len(result.pose) * ir.dt
    trajectory = result.trajectory
    steps = np.diff(trajectory[:, :2], axis=0)
    distance = float(np.hypot(steps[:, 0], steps[:, 1]).sum()) if len(steps) else 0.0
    gaps = world.geometry().clearances(trajectory[:, :2])
    clearance = max(float(gaps.min()) - reach, 0.0) if len(gaps) else math.inf
    reached = result.goals_reached
    if goals and reached == goals and task.until_goals:
        reason = "goals"
    elif result.output_reached:
        reason = "output"
    elif task.max_collisions is not None and result.collisions > task.max_collisions:
        reason = "collisions"
    else:
        reason = "time"
    success = reached == goals if goals else result.collisions == 0
    row = (*head, *map(_number, start), *params, reason, str(int(success)), _time(simulated),
           str(goals), str(reached),
           ";".join(_time(t) for t in _goal_times(result, goals, ir.dt)), _number(distance),
           str(result.collisions), _number(clearance),
           str(len(monitor.violations)) if monitor is not None else "",
           *_exploration(result, robot, world, start), "")
    kept = ""
    if keep == "all" or (keep == "failures" and not success):
        kept = _keep_trace(result, task, robot, world, start,
                           Path(traces) / f"run-{task.index:05d}")
    return RunOutcome(row, time.perf_counter() - began, time.process_time() - began_cpu, kept)


def _exploration(result, robot, world, start) -> tuple[str, str, str, str]:
    """The cells `seen_free`, `map_right`, `final_position_error`, `final_heading_error`."""
    if world.goals or not result.estimate:
        return "", "", "", ""
    from ib2c.runtime.coverage import exploration_figures

    figures = exploration_figures(result, robot, world, (start[0], start[1]))
    seen, right, position, heading = ("" if math.isnan(value) else _number(value) for value in (
        figures.seen_percent, figures.map_right_percent, figures.final_position_error,
        figures.final_heading_error))
    return seen, right, position, heading


def _keep_trace(result, task: RunTask, robot, world, start, folder: Path) -> str:
    """Write the run's trace files (`ib2c sim`'s, without plots) into `folder`."""
    from ib2c.runtime.mcap_trace import write_run
    from ib2c.runtime.run_description import RunDescription, run_settings

    description = RunDescription(
        network=Path(task.network), seed=task.noise_seed, robot=robot, world=world,
        settings={"backend": task.backend, "network_name": result.network,
                  **run_settings(start if task.random_start else None, dict(task.params))})
    write_run(result, folder, description)
    return str(folder)

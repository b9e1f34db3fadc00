"""The simulation loop: a controller, a robot and a world on one simulated clock.

Each control cycle k (period dt of the network) at simulated time t_k = k·dt:

1. the backend's readings at t_k (sensors sampled at their own rates, held in between);
2. network inputs from readings through the binding (`ib2c.runtime.binding`);
3. one controller step;
4. network outputs → body command → limits → inverse kinematics → actuator commands;
5. the backend integrates physics at its own rate up to t_{k+1}.

The controller is anything with `input_names`, `output_names` and `step(dict) -> dict`; one
with `input_shapes`, `step_values(flat)` and `outputs` (the interpreter, generated Python
controllers) takes vector inputs, fed element by element. Its `row()` (trace row in
`ir.trace_columns()[1:]` order) is recorded when it has one, so the reference interpreter, the
generated Python controller and the compiled C++ one (`ib2c.runtime.controllers`) plug in the
same way. No wall time is read anywhere: a run is a
pure function of its files and its seed.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ib2c.designer.robot_description import LaserSpec
from ib2c.runtime.binding import Actuation, input_sources


@dataclass
class SimulationResult:
    """Everything a run produced.

    Attributes:
        network: the network's name.
        dt: the control period [s].
        input_names: network inputs, in order.
        trace_columns: output trace columns (spec §5.1), `cycle` first.
        inputs: one row of input values per cycle, a vector input element by element.
        input_columns: the columns of those rows (`laser[0]`, …), an input trace's header.
        trace: one trace row per cycle (without the cycle column).
        pose: (time [s], x [m], y [m], heading [rad]) per cycle, before its command.
        commands: (vx [m/s], vy [m/s], omega [rad/s]) body command per cycle.
        readings: names of every reading recorded in `reading_rows`.
        reading_rows: every reading per cycle.
        scans: (time [s], sensor, ranges [m]) of every laser update.
        scan_angles: first and last beam direction of every laser [rad].
        collisions: contact episodes between chassis and obstacles.
        goals_reached: goals of the world reached, in order.
        estimate: the signals of the controller's pose estimate (`MODULE.x`, `.y`, `.theta`),
            or empty when it has none.
        estimates: (x [m], y [m], heading [rad]) of that estimate per cycle: the controller's
            belief of the pose at the cycle's readings, which `pose` holds.
        compared: the other pose estimates of the controller (odometry beside SLAM, say), by
            module name, each (x, y, heading) per cycle like `estimates`.
        maps: snapshots (time [s], image) of every map the controller builds, by module name
            (`ib2c.runtime.maps`), the last one taken after the last cycle.
        plans: snapshots (time [s], waypoints (n, 2) [m]) of every path the controller plans,
            by module name (`ib2c.runtime.plans`), taken with the maps.
        units: the declared unit of each network input and output that has one, by name.
        output_reached: whether the run ended on its `until_output`.
    """

    network: str
    dt: float
    input_names: tuple[str, ...]
    trace_columns: tuple[str, ...]
    inputs: list[list[float]] = field(default_factory=list)
    input_columns: tuple[str, ...] = ()
    trace: list[list[float]] = field(default_factory=list)
    pose: list[tuple[float, float, float, float]] = field(default_factory=list)
    commands: list[tuple[float, float, float]] = field(default_factory=list)
    readings: tuple[str, ...] = ()
    reading_rows: list[list[float]] = field(default_factory=list)
    scans: list[tuple[float, str, np.ndarray]] = field(default_factory=list)
    scan_angles: dict[str, tuple[float, float]] = field(default_factory=dict)
    collisions: int = 0
    goals_reached: int = 0
    estimate: tuple[str, ...] = ()
    estimates: list[tuple[float, float, float]] = field(default_factory=list)
    compared: dict[str, list[tuple[float, float, float]]] = field(default_factory=dict)
    maps: dict[str, list[tuple[float, Any]]] = field(default_factory=dict)
    plans: dict[str, list[tuple[float, np.ndarray]]] = field(default_factory=dict)
    units: dict[str, str] = field(default_factory=dict)
    output_reached: bool = False

    def localization_errors(self, module: str | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Per cycle, an estimate's position [m] and heading [rad] errors against the truth.

        Args:
            module: one of `compared`; None for the estimate (`estimates`).

        Returns:
            Both empty without that estimate.
        """
        estimates = self.estimates if module is None else self.compared.get(module, [])
        if not estimates:
            return np.zeros(0), np.zeros(0)
        estimate = np.array(estimates)
        truth = self.trajectory[:len(estimate)]
        position = np.hypot(*(estimate[:, :2] - truth[:, :2]).T)
        heading = np.abs(np.remainder(estimate[:, 2] - truth[:, 2] + np.pi, 2 * np.pi) - np.pi)
        return position, heading

    @property
    def trajectory(self) -> np.ndarray:
        """(n, 3) array of x [m], y [m], heading [rad]."""
        return np.array([p[1:] for p in self.pose]).reshape(-1, 3)


def pose_modules(ir) -> list[str]:
    """The sensing modules with outputs x, y and theta, in schedule order: pose estimates."""
    from ib2c.designer.ir import ModuleIR

    modules = {n.name for n in ir.nodes if isinstance(n, ModuleIR) and n.section == "sensing"
               and {"x", "y", "theta"} <= set(n.outputs)}
    return [name for name in ir.order if name in modules]


def network_units(ir) -> dict[str, str]:
    """The declared unit of every network input and output that has one, by name."""
    return {signal.name: signal.unit for signal in (*ir.inputs, *ir.outputs) if signal.unit}


class Simulation:
    """Runs a controller on a backend.

    Args:
        controller: the network controller (interpreter or generated).
        backend: the robot in its world: a simulator (`ib2c.runtime.backends.base.Backend`)
            or a robot on a serial link (`ib2c.runtime.serial_backend.SerialBackend`).
        input_bindings: network input → reading (overriding the robot file's).
        output_bindings: body command → (network output, scale).
        trace_columns: the controller's trace columns (`ir.trace_columns()`).
        network: the network's name.
        estimate: the signals of the pose estimate (`MODULE.x`, `.y`, `.theta`).
        compared: names of further modules with outputs x, y, theta to record beside it.
        map_period: simulated time between two snapshots of the controller's maps [s].
        units: the declared units of the network's inputs and outputs, by name, for the plots.

    Raises:
        BindingError: when an input has no reading or no output drives the robot.
    """

    def __init__(self, controller: Any, backend: Any, *, trace_columns: Sequence[str],
                 network: str, input_bindings: dict[str, str] | None = None,
                 output_bindings: dict[str, tuple[str, float]] | None = None,
                 estimate: Sequence[str] = (), compared: Sequence[str] = (),
                 map_period: float = 1.0, units: dict[str, str] | None = None) -> None:
        self.controller = controller
        self.units = dict(units or {})
        self.backend = backend
        self.network = network
        self.estimate = tuple(estimate)
        self.compared = {name: (f"{name}.x", f"{name}.y", f"{name}.theta") for name in compared}
        self.map_period = map_period
        self.trace_columns = tuple(trace_columns)
        self.actuation = Actuation(backend.robot, tuple(controller.output_names),
                                   output_bindings)
        available = backend.readings.names()
        self.shapes = tuple(getattr(controller, "input_shapes", ((),) * len(
            controller.input_names)))
        self.sources = input_sources(tuple(controller.input_names), available, backend.robot,
                                     input_bindings or {}, self.shapes,
                                     backend.readings.shapes())
        self.columns = tuple(name if not shape else f"{name}[{k}]"
                             for name, shape in zip(controller.input_names, self.shapes,
                                                    strict=True)
                             for k in range(shape[0] if shape else 1))

    def run(self, seconds: float, seed: int = 0,
            start: tuple[float, float, float] | None = None,
            progress: Callable[[int, int], None] | None = None,
            stop_when_done: bool = False,
            on_cycle: Callable[[SimulationResult], None] | None = None,
            max_collisions: int | None = None,
            until_output: str | None = None) -> SimulationResult:
        """Simulate `seconds` of simulated time from `start` (default: the world's).

        Args:
            seconds: duration [s]; rounded to whole control cycles; `math.inf` runs until the
                backend raises (a robot on hardware).
            seed: seeds every sensor's noise.
            start: start pose (x [m], y [m], heading [rad]).
            progress: called with (cycle, total) after every cycle (not for an endless run).
            stop_when_done: end early once every goal of the world is reached.
            on_cycle: called with the result once a cycle is recorded, before its commands are
                applied; a live recorder may write out and clear the per-cycle lists.
            max_collisions: end early once the run has more collisions than this.
            until_output: end early once this network output reads 0.5 or more (a mission
                that reports its own end, such as an explorer's `explored`); the cycle that
                reads it is the last one recorded.
        """
        backend = self.backend
        controller = self.controller
        if hasattr(controller, "reset"):
            controller.reset()
        readings = backend.reset(seed, start)
        # Vector readings (scans, rings, ticks) are recorded as inputs and scans, not here.
        names = tuple(n for n, v in readings.items() if not isinstance(v, np.ndarray))
        endless = math.isinf(seconds) and seconds > 0
        total = 0 if endless else max(int(round(seconds / backend.control_period)), 0)
        result = SimulationResult(self.network, backend.control_period,
                                  tuple(controller.input_names), self.trace_columns,
                                  readings=names, input_columns=self.columns,
                                  estimate=self.estimate, units=self.units)
        for name, spec in backend.robot.sensors.items():
            if isinstance(spec, LaserSpec):
                result.scan_angles[name] = (spec.pose[2] - 0.5 * spec.field_of_view,
                                            spec.pose[2] + 0.5 * spec.field_of_view)
        has_row = hasattr(controller, "row")
        input_names = tuple(controller.input_names)
        flat = hasattr(controller, "step_values")
        vector = [bool(shape) for shape in self.shapes]
        maps = getattr(controller, "map_images", None)
        plans = getattr(controller, "plans", None)
        every = max(1, int(round(self.map_period / backend.control_period)))
        result.compared = {name: [] for name in self.compared}
        # Per input, once: a constant, a vector reading (1) or a scalar reading (0).
        gather = [(source, 2 if isinstance(source, float) else int(is_vector))
                  for source, is_vector in zip(self.sources, vector, strict=True)]
        suite = backend.suite
        for cycle in itertools.count() if endless else range(total):
            values: list[float] = []
            for source, kind in gather:
                if kind == 0:
                    values.append(readings[source])
                elif kind == 1:
                    values += readings[source].tolist()
                else:
                    values.append(source)
            if flat:
                controller.step_values(values)
                outputs = controller.outputs
            else:
                outputs = controller.step(dict(zip(input_names, values, strict=True)))
            if self.actuation.direct:  # the network commands the actuators itself
                commands = self.actuation.commands(outputs)
                body = backend.drive.forward(commands)
            else:
                body = self.actuation.body_velocity(outputs)
                commands = self.actuation.commands(outputs, body)
            if self.estimate:
                result.estimates.append(tuple(controller.signal(key) for key in self.estimate))
            for name, keys in self.compared.items():
                result.compared[name].append(tuple(controller.signal(key) for key in keys))
            if cycle % every == 0 and cycle:
                _take_snapshots(result, maps, plans, backend.time)
            x, y, heading = backend.pose()
            now = backend.time
            result.inputs.append(values)
            result.trace.append(list(controller.row()) if has_row else
                                [outputs[n] for n in controller.output_names])
            result.pose.append((now, x, y, heading))
            result.commands.append(body)
            result.reading_rows.append([readings[n] for n in names])  # vectors as arrays
            for sensor, scan in suite.scans.items():
                if suite.last_update.get(sensor) == now:
                    result.scans.append((now, sensor, scan.copy()))
            if on_cycle is not None:
                on_cycle(result)
            readings = backend.step(commands)
            if progress is not None and not endless:
                progress(cycle + 1, total)
            if stop_when_done and backend.world.goals and readings["goals_left"] == 0.0:
                break
            if max_collisions is not None and backend.collisions > max_collisions:
                break
            if until_output is not None and outputs[until_output] >= 0.5:
                result.output_reached = True
                break
        _take_snapshots(result, maps, plans, backend.time)
        result.collisions = backend.collisions
        result.goals_reached = backend.readings.goal_index
        return result


def _take_snapshots(result: SimulationResult, maps: Callable[[], dict] | None,
                    plans: Callable[[], dict] | None, time: float) -> None:
    """Append a snapshot of every map and every plan of the controller to the result."""
    from ib2c.runtime.maps import snapshot

    for name, image in (maps() if maps is not None else {}).items():
        result.maps.setdefault(name, []).append((time, snapshot(image)))
    for name, points in (plans() if plans is not None else {}).items():
        result.plans.setdefault(name, []).append(
            (time, np.array(points, dtype=float, copy=True).reshape(-1, 2)))

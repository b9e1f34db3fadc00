"""Binding a network to a robot: inputs from readings, outputs to drive commands.

Inputs: a network input reads the reading of the same name (see `ib2c.runtime.readings`)
unless an explicit binding names another one. Bindings come from the robot file's
`bind: {inputs: {INPUT: READING}}` and, overriding them, from `--bind INPUT=READING` on the
command line; a binding may also be a number (`go=1`).

Outputs: the network commands the body velocity — `vx` (also accepted as `v`) forward [m/s],
`vy` leftward [m/s], `omega` counter-clockwise [rad/s] — which the drive's inverse kinematics
turns into actuator commands. `bind: {outputs: {omega: {from: rot, scale: 1.5}}}` (or
`--bind omega=rot*1.5`) takes a body command from a differently named output, scaled. A
network whose outputs are named exactly like every actuator command of the drive (`left`,
`right` for a differential drive) drives the actuators directly instead.

Limits, applied each cycle: |vx|, |vy| ≤ max_speed and |omega| ≤ max_omega; then every
wheel-spin command is scaled down together so none exceeds max_wheel_rate (keeping the path's
curvature), and car-like steering angles are clipped to ±max_steer.

>>> from ib2c.designer.robot_description import RobotSpec
>>> robot = RobotSpec.model_validate({"robot": "r", "drive": {"kind": "differential",
...     "track_width": 0.4, "wheel_radius": 0.1}, "body": {"radius": 0.25},
...     "limits": {"max_wheel_rate": 5.0}})
>>> actuation = Actuation(robot, ("v", "rot"), {"omega": ("rot", 2.0)})
>>> actuation.commands({"v": 1.0, "rot": 0.0}).tolist()
[5.0, 5.0]
>>> actuation.commands({"v": 0.0, "rot": 0.5}).tolist()
[-2.0, 2.0]
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping, Sequence

import numpy as np

from ib2c.designer.robot_description import RobotSpec
from ib2c.library.kinematics.limits import CAR_LIKE_KINDS, limit_commands

BODY_COMMANDS = ("vx", "vy", "omega")
MAX_CONSTANT = 1e6  # largest constant input or command scale a binding may give
DEFAULT_SOURCES = {"vx": ("vx", "v"), "vy": ("vy",), "omega": ("omega",)}


class BindingError(ValueError):
    """A network cannot be bound to the robot; the message says which name and what exists."""


def parse_bind_options(options: Sequence[str]) -> tuple[dict[str, str], dict[str, tuple]]:
    """Split `--bind` options into input bindings and body-command bindings.

    >>> parse_bind_options(["distance=front", "omega=rot*1.5", "go=1"])
    ({'distance': 'front', 'go': '1'}, {'omega': ('rot', 1.5)})
    """
    inputs: dict[str, str] = {}
    outputs: dict[str, tuple[str, float]] = {}
    for option in options:
        name, sep, source = option.partition("=")
        name, source = name.strip(), source.strip()
        if not sep or not name or not source:
            raise BindingError(f"--bind {option!r}: write NAME=SOURCE")
        name = "vx" if name == "v" else name  # the forward body command, as outputs name it
        if name in inputs or name in outputs:
            raise BindingError(f"--bind {option!r}: `{name}` is bound twice; give one --bind "
                               f"for `{name}`")
        if name in BODY_COMMANDS:
            output, star, scale = source.partition("*")
            try:
                factor = float(scale) if star else 1.0
            except ValueError:
                raise BindingError(f"--bind {option!r}: scale must be a number") from None
            if not abs(factor) <= MAX_CONSTANT:
                raise BindingError(f"--bind {option!r}: scale must be finite, at most "
                                   f"{MAX_CONSTANT:g} in size")
            outputs[name] = (output.strip(), factor)
        else:
            inputs[name] = source
    return inputs, outputs


def input_sources(input_names: Sequence[str], available: Sequence[str],
                  robot: RobotSpec, overrides: Mapping[str, str],
                  input_shapes: Sequence[tuple[int, ...]] | None = None,
                  available_shapes: Mapping[str, tuple[int, ...]] | None = None
                  ) -> list[str | float]:
    """For every network input, the reading it reads (or a constant).

    Args:
        input_names: the network's inputs.
        available: every reading the robot offers.
        robot: the robot description (its `bind:`).
        overrides: input → reading from the command line.
        input_shapes: the shape of every input (default: all scalars).
        available_shapes: the shape of every vector reading.

    Raises:
        BindingError: naming an input with no reading of that name, or a vector input bound
            to a reading of another shape.
    """
    unknown = [name for name in overrides if name not in input_names]
    if unknown:
        raise BindingError(f"--bind {unknown[0]}=...: `{unknown[0]}` is neither a network input "
                           f"({', '.join(input_names) or 'none'}) nor a body command "
                           f"({', '.join(BODY_COMMANDS)})")
    explicit = {**robot.bind.inputs, **overrides}
    shapes = list(input_shapes) if input_shapes is not None else [()] * len(input_names)
    vectors = dict(available_shapes or {})
    sources: list[str | float] = []
    for name, shape in zip(input_names, shapes, strict=True):
        source = explicit.get(name, name)
        try:
            constant = float(source)
        except ValueError:
            pass
        else:
            if shape:
                raise BindingError(f"network input `{name}` is a vector of {shape[0]}; it "
                                   f"cannot be bound to the number {source}")
            if not abs(constant) <= MAX_CONSTANT:
                raise BindingError(f"network input `{name}` is bound to {source}: a constant "
                                   f"input is finite, at most {MAX_CONSTANT:g} in size")
            sources.append(constant)
            continue
        if source not in available:
            how = f"is bound to `{source}`, which is" if source != name else "is"
            offered = [n for n in available if vectors.get(n, ()) == shape]
            close = difflib.get_close_matches(source, offered, n=1, cutoff=0.7)
            raise BindingError(
                f"network input `{name}` {how} not a reading of robot `{robot.robot}`; "
                + (f"did you mean `--bind {name}={close[0]}`? " if close else "")
                + f"bind it with `--bind {name}=READING` ("
                + (f"readings of shape [{shape[0]}]" if shape else "scalar readings")
                + f": {', '.join(offered) or 'none'})")
        found = vectors.get(source, ())
        if found != shape:
            what = f"a vector of {shape[0]}" if shape else "a scalar"
            have = f"a vector of {found[0]}" if found else "a scalar"
            raise BindingError(f"network input `{name}` is {what}, but reading `{source}` of "
                               f"robot `{robot.robot}` is {have}")
        sources.append(source)
    return sources


class Actuation:
    """Network outputs → limited actuator commands of the robot's drive.

    Args:
        robot: the robot description.
        output_names: the network's outputs.
        overrides: body command → (network output, scale) from the command line.

    Raises:
        BindingError: when no output reaches any command.
    """

    def __init__(self, robot: RobotSpec, output_names: Sequence[str],
                 overrides: Mapping[str, tuple[str, float]] | None = None) -> None:
        self.robot = robot
        self.drive = robot.kinematics()
        self.ports = [port.name for port in self.drive.commands]
        self.spin = [k for k, port in enumerate(self.drive.commands) if port.unit == "rad/s"]
        self.steer = [k for k, port in enumerate(self.drive.commands) if port.unit == "rad"]
        self.buffer = np.zeros(len(self.ports))
        self.direct = all(name in output_names for name in self.ports)
        explicit = {name: (b.source, b.scale) for name, b in robot.bind.outputs.items()}
        explicit.update(overrides or {})
        limits = robot.limits
        self.bounds = (limits.max_speed, limits.max_speed, limits.max_omega)
        self.sources: list[tuple[str, float] | None] = []
        for command in BODY_COMMANDS:
            if command in explicit:
                source, scale = explicit[command]
                if source not in output_names:
                    raise BindingError(f"body command `{command}` is bound to `{source}`, which "
                                       f"is not a network output ({', '.join(output_names)})")
                self.sources.append((source, scale))
            else:
                found = next((n for n in DEFAULT_SOURCES[command] if n in output_names), None)
                self.sources.append(None if found is None else (found, 1.0))
        if not self.direct and all(s is None for s in self.sources):
            raise BindingError(
                f"no network output drives robot `{robot.robot}`: name outputs `v`/`vx`, `vy`, "
                f"`omega` or {', '.join(f'`{p}`' for p in self.ports)}, or bind them with "
                f"`--bind omega=OUTPUT*SCALE`")

    def body_velocity(self, outputs: Mapping[str, float]) -> tuple[float, float, float]:
        """The limited body command (vx [m/s], vy [m/s], omega [rad/s]); NaN counts as 0."""
        vx, vy, omega = (self._limited(source, bound, outputs)
                         for source, bound in zip(self.sources, self.bounds, strict=True))
        return vx, vy, omega

    @staticmethod
    def _limited(source: tuple[str, float] | None, bound: float,
                 outputs: Mapping[str, float]) -> float:
        value = 0.0 if source is None else outputs[source[0]] * source[1]
        return min(max(value, -bound), bound) if math.isfinite(value) else 0.0

    def commands(self, outputs: Mapping[str, float],
                 body: tuple[float, float, float] | None = None) -> np.ndarray:
        """Actuator commands for this cycle (the same array every call).

        Args:
            outputs: the network outputs of the cycle.
            body: `body_velocity(outputs)` when the caller has it already (vx [m/s],
                vy [m/s], omega [rad/s]); computed here otherwise.
        """
        if self.direct:
            for k, name in enumerate(self.ports):
                value = outputs[name]
                self.buffer[k] = value if math.isfinite(value) else 0.0
        else:
            self.drive.inverse(*(body or self.body_velocity(outputs)), out=self.buffer)
        return self.limit(self.buffer)

    def limit(self, commands: np.ndarray) -> np.ndarray:
        """Scale spin rates to max_wheel_rate together; clip car-like steering angles."""
        limits = self.robot.limits
        steer = self.steer if self.drive.kind in CAR_LIKE_KINDS else ()
        return limit_commands(commands, self.spin, steer, limits.max_wheel_rate,
                              limits.max_steer)

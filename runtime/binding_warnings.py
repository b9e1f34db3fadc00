"""Bindings that run but most likely do not do what was meant: warnings before a run.

A run goes ahead with each of these, so they are warnings, not errors: a constant bound to an
input outside the range the proofs hold for, a body command taken from another output while
the network has an output of the command's own name (which is then left unused), and a sensor
updating faster than the control cycle, which reads it once a cycle.

>>> from ib2c.designer.robot_description import RobotSpec
>>> robot = RobotSpec.model_validate({"robot": "r", "drive": {"kind": "differential",
...     "track_width": 0.4, "wheel_radius": 0.1}, "body": {"radius": 0.25},
...     "sensors": {"laser": {"type": "laser", "rate": 100}}})
>>> (warning,) = sensor_rate_warnings(robot, 0.05)
>>> print(*warning.partition(": ")[::2], sep=chr(10))
sensor `laser` of robot `r` updates at 100 Hz, faster than the network runs (20 Hz, dt 0.05 s)
it is read once a cycle, at 20 Hz
"""

from __future__ import annotations

from collections.abc import Mapping

from ib2c.designer.ir import NetworkIR
from ib2c.designer.robot_description import RobotSpec
from ib2c.runtime.binding import BODY_COMMANDS, DEFAULT_SOURCES


def binding_warnings(ir: NetworkIR, robot: RobotSpec, inputs: Mapping[str, str],
                     outputs: Mapping[str, tuple[str, float]]) -> list[str]:
    """Warnings about how `ir` is bound to `robot` (`--bind` options over the robot file's).

    Args:
        ir: the network.
        robot: the robot description (its `bind:`).
        inputs: input → reading or constant from `--bind`.
        outputs: body command → (network output, scale) from `--bind`.
    """
    warnings = []
    given = {**robot.bind.inputs, **inputs}
    for port in ir.inputs:
        constant = _number(given.get(port.name))
        bounds = port.bounds
        if constant is not None and bounds and not bounds[0] <= constant <= bounds[1]:
            warnings.append(f"input `{port.name}` is bound to the constant {constant:g}, outside "
                            f"its declared range [{bounds[0]:g}, {bounds[1]:g}] "
                            f"({port.pos.file}:{port.pos.line}), where the proofs hold")
    names = {output.name for output in ir.outputs}
    taken = {name: b.source for name, b in robot.bind.outputs.items()}
    taken.update({name: source for name, (source, _) in outputs.items()})
    for command in BODY_COMMANDS:
        source = taken.get(command)
        own = [name for name in DEFAULT_SOURCES[command] if name in names and name != source]
        if source in names and own:
            warnings.append(f"body command `{command}` is bound to the output `{source}`, so the "
                            f"network's own output `{own[0]}` drives nothing; drop the "
                            f"binding, or rename one of the outputs")
    return warnings + sensor_rate_warnings(robot, ir.dt)


def sensor_rate_warnings(robot: RobotSpec, dt: float) -> list[str]:
    """Sensors whose `rate` [Hz] exceeds the control rate 1/`dt` [s]."""
    control = 1.0 / dt
    return [f"sensor `{name}` of robot `{robot.robot}` updates at {sensor.rate:g} Hz, faster "
            f"than the network runs ({control:g} Hz, dt {dt:g} s): it is read once a cycle, "
            f"at {control:g} Hz"
            for name, sensor in robot.sensors.items()
            if getattr(sensor, "rate", None) is not None and sensor.rate > control * (1 + 1e-9)]


def _number(text: str | None) -> float | None:
    try:
        return float(text) if text is not None else None
    except ValueError:
        return None

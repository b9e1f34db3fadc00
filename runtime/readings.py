"""Derived readings: sector clearances, the current goal, pose and clock, next to raw readings.

A network may read the raw readings of `ib2c.runtime.sensor_suite` — scalars, and vectors such
as a laser scan `laser`, a sonar ring `sonar`, the encoders' ticks `wheels` — and compute its
own perception, localization and kinematics with library skills (the way a controller on a
robot must). For small examples this layer also offers convenience readings, computed here from
the simulator's truth, as named scalars a network input can bind to:

- clearances [m], from every range beam (laser, sonars, infrared) whose axis points into the
  sector (bearings from the body x axis), measured from the body outline: the end point's
  distance from the body origin minus the body's extent along the beam, never below 0:
  `front` (|bearing| ≤ 25°), `front_left` (25°…70°), `left` (70°…110°), `front_right`,
  `right` (mirrored), `rear` (|bearing| ≥ 135°) and `clearance` (every beam); plus the
  robot file's own `readings:`
  sectors. A sector no beam covers is not offered, so binding to it fails loudly.
- `bump`: the maximum of every bumper (0 when the robot has none).
- `heading` (the first compass), `yaw_rate` (the first gyro).
- the current goal of the world (goals are visited in order; a goal counts as reached within
  `goal_tolerance`): `goal_distance` [m], `goal_bearing` (alias `bearing`) [rad] in
  (−π, π] relative to the heading, `goals_left`, and `go`, 1 while a goal remains and 1 in a
  world without goals (an activity, for networks started by an operator). Distance and bearing
  use the simulator's true pose: a perfect localisation.
- `x`, `y`, `theta`: the true pose [m, m, rad]; `time` [s].

What a mission gives a robot, without any oracle: `goal_x`, `goal_y`, the current goal in the
world frame [m] (the last goal once all are reached, the start in a world without goals), and
`start_x`, `start_y`, `start_theta`, the pose the run started from (the initial pose an
operator tells a localization filter) [m, m, rad].

>>> import math
>>> sectors = default_sectors()
>>> [name for name, _ in sectors][:3], round(math.degrees(sectors[0][1][1]), 6)
(['front', 'front_left', 'left'], 25.0)
"""

from __future__ import annotations

import math

import numpy as np

from ib2c.designer.robot_description import BumperSpec, CompassSpec, GyroSpec, RobotSpec
from ib2c.library.sensing.compass import wrap_angle
from ib2c.runtime.sensor_suite import SensorSuite, Truth
from ib2c.runtime.world_description import WorldSpec


def default_sectors() -> list[tuple[str, tuple[float, float]]]:
    """The built-in clearance sectors as (name, (from, to)) bearings [rad]."""
    d = math.radians
    return [("front", (d(-25.0), d(25.0))), ("front_left", (d(25.0), d(70.0))),
            ("left", (d(70.0), d(110.0))), ("front_right", (d(-70.0), d(-25.0))),
            ("right", (d(-110.0), d(-70.0))), ("rear", (d(135.0), d(225.0))),
            ("clearance", (-math.pi, math.pi))]


class Readings:
    """Computes every reading of one cycle from the sensor suite and the world.

    Args:
        robot: the robot description.
        world: the world (start, goals).
        suite: the robot's sensors.
    """

    def __init__(self, robot: RobotSpec, world: WorldSpec, suite: SensorSuite) -> None:
        self.robot = robot
        self.world = world
        self.suite = suite
        _, bearings = suite.points()
        self.extent = np.array([robot.body.extent(float(b)) for b in bearings])
        sectors = default_sectors() + [(n, s.sector) for n, s in robot.readings.items()]
        self.sectors = []
        for name, (low, high) in sectors:
            mask = _sector_mask(bearings, low, high)
            if mask.any():
                self.sectors.append((name, mask))
        self.bumpers = [n for n, s in robot.sensors.items() if isinstance(s, BumperSpec)]
        self.compass = next((n for n, s in robot.sensors.items() if isinstance(s, CompassSpec)),
                            None)
        self.gyro = next((n for n, s in robot.sensors.items() if isinstance(s, GyroSpec)), None)
        self.reset()

    def reset(self, start: tuple[float, float, float] | None = None) -> None:
        """Back to the first goal; `start` is the pose the run starts from (default: world's)."""
        self.goal_index = 0
        self.clearances: dict[str, float] | None = None
        self.start = tuple(float(v) for v in (start if start is not None else
                                              self.world.start))

    def names(self) -> list[str]:
        """Every reading offered, raw first (vectors among them, see `shapes`)."""
        derived = [name for name, _ in self.sectors] + ["bump"]
        derived += ["heading"] if self.compass else []
        derived += ["yaw_rate"] if self.gyro else []
        derived += ["goal_distance", "goal_bearing", "bearing", "goals_left", "go",
                    "goal_x", "goal_y", "start_x", "start_y", "start_theta",
                    "x", "y", "theta", "time"]
        return list(self.suite.values) + list(self.suite.vectors) + derived

    def shapes(self) -> dict[str, tuple[int, ...]]:
        """The shape of every vector reading, by name (scalars are not listed)."""
        return {name: (len(vector),) for name, vector in self.suite.vectors.items()}

    def compute(self, truth: Truth, ranges_changed: bool = True) -> dict:
        """Raw and derived readings after `suite.read(truth)`; a vector reading is an array.

        Args:
            truth: the robot's true state at this time.
            ranges_changed: False when no range reading changed since the last call, so the
                sector clearances of that call still hold (sensors slower than the cycle).
        """
        values: dict = dict(self.suite.values)
        values.update(self.suite.vectors)
        if ranges_changed or self.clearances is None:
            points, _ = self.suite.points()
            clearance = np.maximum(np.hypot(points[:, 0], points[:, 1]) - self.extent, 0.0)
            self.clearances = {name: float(clearance[mask].min()) for name, mask in self.sectors}
        values.update(self.clearances)
        values["bump"] = max((values[n] for n in self.bumpers), default=0.0)
        if self.compass:
            values["heading"] = values[self.compass]
        if self.gyro:
            values["yaw_rate"] = values[self.gyro]
        x, y, theta = truth.pose
        goals = self.world.goals
        while self.goal_index < len(goals) and math.hypot(
                goals[self.goal_index][0] - x, goals[self.goal_index][1] - y) \
                <= self.world.goal_tolerance:
            self.goal_index += 1
        if self.goal_index < len(goals):
            gx, gy = goals[self.goal_index]
            values["goal_distance"] = math.hypot(gx - x, gy - y)
            values["goal_bearing"] = wrap_angle(math.atan2(gy - y, gx - x) - theta)
        else:
            values["goal_distance"] = 0.0
            values["goal_bearing"] = 0.0
        current = goals[min(self.goal_index, len(goals) - 1)] if goals else self.start[:2]
        values["goal_x"], values["goal_y"] = float(current[0]), float(current[1])
        values["start_x"], values["start_y"], values["start_theta"] = self.start
        values["bearing"] = values["goal_bearing"]
        values["goals_left"] = float(len(goals) - self.goal_index)
        values["go"] = 1.0 if not goals or self.goal_index < len(goals) else 0.0
        values["x"], values["y"], values["theta"] = x, y, theta
        values["time"] = truth.time
        return values


def _sector_mask(bearings: np.ndarray, low: float, high: float) -> np.ndarray:
    if high - low >= 2.0 * math.pi - 1e-12:
        return np.ones(len(bearings), dtype=bool)
    # Closed at both borders with the same tolerance as `sensing.scan_clearances`: a beam a
    # rounding error below the lower border still counts.
    offset = np.mod(bearings - low, 2.0 * math.pi)
    return (offset <= np.mod(high - low, 2.0 * math.pi) + 1e-12) | \
        (offset >= 2.0 * math.pi - 1e-12)

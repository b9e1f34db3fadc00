"""The simulator interface every backend implements.

A backend owns a physics world with the robot in it and a simulated clock (never wall time):
`reset(seed)` puts the robot at the world's start pose, `step(commands)` applies one control
period of actuator commands (physics ticks at `physics_rate`, 240 Hz by default) and returns the
sensor readings, raw and derived. Control periods need not be whole numbers of ticks: cycle k
ends at the first tick at or after (k + 1)·dt, so time never drifts.

How commands move the robot is the same for every backend: the drive's forward kinematics of
the commands gives the body velocity the wheels ask for, and a force- and torque-limited
velocity servo (`max_force`, `max_torque`) drags the chassis towards it, so a blocked robot
pushes rather than teleports and a wheel command it cannot follow slips.

Collisions are counted as contact episodes between the chassis and any obstacle.
"""

from __future__ import annotations

import abc
import math

import numpy as np

from ib2c.designer.robot_description import RobotSpec
from ib2c.runtime.readings import Readings
from ib2c.runtime.sensor_suite import SensorSuite, Truth
from ib2c.runtime.world_description import WorldSpec

PHYSICS_RATE = 240.0


class Backend(abc.ABC):
    """A robot in a world with its sensors.

    Args:
        robot: the robot description.
        world: the world description.
        control_period: the network's cycle period dt [s].
        physics_rate: physics ticks per second [Hz].
    """

    name: str = "abstract"

    def __init__(self, robot: RobotSpec, world: WorldSpec, control_period: float,
                 physics_rate: float = PHYSICS_RATE) -> None:
        self.robot = robot
        self.world = world
        self.geometry = world.geometry()
        self.control_period = float(control_period)
        self.physics_rate = float(physics_rate)
        self.tick_period = 1.0 / self.physics_rate
        self.drive = robot.kinematics()
        spin = [k for k, p in enumerate(self.drive.commands) if p.unit == "rad/s"]
        steer = [k for k, p in enumerate(self.drive.commands) if p.unit == "rad"]
        cylinders = np.array([(c.center[0], c.center[1], c.radius) for c in world.cylinders])
        self.suite = SensorSuite(robot, spin, [self.drive.commands[k].name for k in spin],
                                 self.control_period, cylinders.reshape(-1, 3), steer,
                                 [self.drive.commands[k].name for k in steer])
        self.readings = Readings(robot, world, self.suite)
        self.ticks = 0
        self.cycle = 0
        self.collisions = 0

    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return self.ticks * self.tick_period

    def reset(self, seed: int = 0, start: tuple[float, float, float] | None = None
              ) -> dict[str, float]:
        """Put the robot at `start` (default: the world's start pose) at rest; return readings."""
        self.ticks = 0
        self.cycle = 0
        self.collisions = 0
        if hasattr(self.drive, "reset"):
            self.drive.reset()
        self.suite.reset(seed)
        self.readings.reset(start)
        self._place(start if start is not None else self.world.start)
        return self._sense()

    def step(self, commands: np.ndarray) -> dict[str, float]:
        """Apply actuator `commands` for one control period; return the readings after it."""
        vx, vy, omega = self.drive.forward(commands)
        if not (math.isfinite(vx) and math.isfinite(vy) and math.isfinite(omega)):
            vx = vy = omega = 0.0
        self.cycle += 1
        end = math.ceil(self.cycle * self.control_period * self.physics_rate - 1e-6)
        start = self.ticks
        while self.ticks < end:
            self._tick(vx, vy, omega)
            self.ticks += 1
        self.suite.advance_wheels(commands, (self.ticks - start) * self.tick_period)
        return self._sense()

    def _sense(self) -> dict[str, float]:
        truth = Truth(self.time, self.pose(), self.velocity(), self.contacts(), self.cast)
        self.suite.read(truth)
        return self.readings.compute(truth, self.suite.ranges_updated)

    @abc.abstractmethod
    def _place(self, pose: tuple[float, float, float]) -> None:
        """Move the robot to `pose` at rest."""

    @abc.abstractmethod
    def _tick(self, vx: float, vy: float, omega: float) -> None:
        """Advance the physics one tick with the drive asking for this body velocity."""

    @abc.abstractmethod
    def pose(self) -> tuple[float, float, float]:
        """(x [m], y [m], heading [rad]) of the kinematic centre."""

    @abc.abstractmethod
    def velocity(self) -> tuple[float, float, float]:
        """World-frame (vx [m/s], vy [m/s], omega [rad/s]) of the kinematic centre."""

    @abc.abstractmethod
    def contacts(self) -> list[float]:
        """Body-frame bearings of the chassis' current contact points [rad]."""

    @abc.abstractmethod
    def cast(self, origins: np.ndarray, directions: np.ndarray, max_range: float | np.ndarray
             ) -> tuple[np.ndarray, np.ndarray]:
        """Ranges [m] (inf on a miss) and incidence angles [rad] of world-frame rays.

        `max_range` [m] is one for all rays or one per ray (the rays of several sensors in
        one batch).
        """

    def close(self) -> None:  # noqa: B027 - optional hook
        """Release the physics engine (no-op unless a backend holds one)."""


def make_backend(name: str, robot: RobotSpec, world: WorldSpec, control_period: float
                 ) -> Backend:
    """The backend called `name` (`pymunk` or `pybullet`)."""
    if name == "pymunk":
        from ib2c.runtime.backends.pymunk_backend import PymunkBackend

        return PymunkBackend(robot, world, control_period)
    if name == "pybullet":
        from ib2c.runtime.backends.pybullet_backend import PybulletBackend

        return PybulletBackend(robot, world, control_period)
    raise ValueError(f"unknown backend {name!r}; choose pymunk or pybullet")


BACKENDS = ("pymunk", "pybullet")

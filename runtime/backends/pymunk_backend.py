"""The 2-D backend on pymunk: the embedded default.

The chassis is a dynamic body (circle or box footprint, the robot's mass) on a frictionless
floor (no gravity in the plane). It is driven the physical way pymunk's tank example drives its
tank: a kinematic control body carries the body velocity the wheels ask for, and a pivot joint
(linear) and a gear joint (angular) tie the chassis to it with their error correction switched
off (`max_bias = 0`) and their forces capped by `max_force` [N] and `max_torque` [N m] — traction
that a wall can overcome. Obstacles are static polygons and circles; range sensors cast rays
against the world's segments and circles in one vectorised numpy pass
(`ib2c.runtime.world_geometry`).

>>> from ib2c.designer.robot_description import RobotSpec
>>> from ib2c.runtime.world_description import WorldSpec
>>> robot = RobotSpec.model_validate({"robot": "r", "drive": {"kind": "differential",
...     "track_width": 0.3, "wheel_radius": 0.05}, "body": {"radius": 0.15}})
>>> sim = PymunkBackend(robot, WorldSpec(world="empty"), control_period=0.05)
>>> _ = sim.reset()
>>> for _ in range(40):
...     _ = sim.step(sim.drive.inverse(0.5, 0.0, 0.0))
>>> round(sim.time, 9), bool(abs(sim.pose()[0] - 1.0) < 0.01)
(2.0, True)
"""

from __future__ import annotations

import math

import numpy as np
import pymunk

from ib2c.designer.robot_description import RobotSpec
from ib2c.runtime.backends.base import PHYSICS_RATE, Backend
from ib2c.runtime.world_description import WorldSpec

ROBOT, OBSTACLE = 1, 2
FRICTION = 0.5
# The Chipmunk functions behind pymunk's body properties, called directly 240 times a simulated
# second (the properties' Python layers cost more than the calls); None: use the properties.
_CHIPMUNK = getattr(pymunk.body, "lib", None)


class PymunkBackend(Backend):
    """A robot in a pymunk space (see the module docstring)."""

    name = "pymunk"

    def __init__(self, robot: RobotSpec, world: WorldSpec, control_period: float,
                 physics_rate: float = PHYSICS_RATE) -> None:
        super().__init__(robot, world, control_period, physics_rate)
        self._contact_points: list[tuple[float, float]] = []
        self._pose: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self._pose_tick = -1

    def _build(self) -> None:
        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        space.iterations = 20
        for polygon in self.geometry.polygons:
            wall: pymunk.Shape = pymunk.Poly(space.static_body, [tuple(p) for p in polygon])
            wall.friction = FRICTION
            wall.collision_type = OBSTACLE
            space.add(wall)
        for x, y, radius in self.geometry.circles:
            wall = pymunk.Circle(space.static_body, float(radius), (float(x), float(y)))
            wall.friction = FRICTION
            wall.collision_type = OBSTACLE
            space.add(wall)
        body_spec = self.robot.body
        mass = body_spec.mass
        center = body_spec.center
        if body_spec.shape == "circle":
            radius = float(body_spec.radius)  # type: ignore[arg-type]
            moment = pymunk.moment_for_circle(mass, 0.0, radius, center)
            chassis = pymunk.Body(mass, moment)
            shape: pymunk.Shape = pymunk.Circle(chassis, radius, center)
        else:
            half_x = 0.5 * float(body_spec.length)  # type: ignore[arg-type]
            half_y = 0.5 * float(body_spec.width)  # type: ignore[arg-type]
            corners = [(center[0] + sx * half_x, center[1] + sy * half_y)
                       for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
            moment = pymunk.moment_for_poly(mass, corners)
            chassis = pymunk.Body(mass, moment)
            shape = pymunk.Poly(chassis, corners)
        chassis.center_of_gravity = center
        shape.friction = FRICTION
        shape.collision_type = ROBOT
        control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        pivot = pymunk.PivotJoint(control, chassis, (0.0, 0.0), (0.0, 0.0))
        pivot.max_bias = 0.0
        pivot.max_force = self.robot.limits.max_force
        gear = pymunk.GearJoint(control, chassis, 0.0, 1.0)
        gear.max_bias = 0.0
        gear.max_force = self.robot.limits.max_torque
        space.add(chassis, shape, control, pivot, gear)
        space.on_collision(ROBOT, OBSTACLE, begin=self._begin)
        self.space, self.chassis, self.control = space, chassis, control

    def _begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        self.collisions += 1

    def _place(self, pose: tuple[float, float, float]) -> None:
        # A fresh space per run: pymunk's caches would otherwise carry state between runs.
        self._build()
        x, y, heading = pose
        for body in (self.chassis, self.control):
            body.position = (x, y)
            body.angle = heading
            body.velocity = (0.0, 0.0)
            body.angular_velocity = 0.0
        self.space.reindex_shapes_for_body(self.chassis)
        self._contact_points = []
        self._pose_tick = -1

    def _tick(self, vx: float, vy: float, omega: float) -> None:
        if _CHIPMUNK is None:
            angle = self.chassis.angle
            c, s = math.cos(angle), math.sin(angle)
            self.control.velocity = (c * vx - s * vy, s * vx + c * vy)
            self.control.angular_velocity = omega
        else:
            angle = _CHIPMUNK.cpBodyGetAngle(self.chassis._body)
            c, s = math.cos(angle), math.sin(angle)
            control = self.control._body
            _CHIPMUNK.cpBodySetVelocity(control, (c * vx - s * vy, s * vx + c * vy))
            _CHIPMUNK.cpBodySetAngularVelocity(control, omega)
        self.space.step(self.tick_period)

    def pose(self) -> tuple[float, float, float]:
        """(x [m], y [m], heading [rad]) of the kinematic centre."""
        # The readings and the loop both ask after a control period: the physics has not moved.
        if self._pose_tick != self.ticks:
            x, y = self.chassis.position
            self._pose = (float(x), float(y),
                          float(math.remainder(self.chassis.angle, 2.0 * math.pi)))
            self._pose_tick = self.ticks
        return self._pose

    def velocity(self) -> tuple[float, float, float]:
        """World-frame (vx [m/s], vy [m/s], omega [rad/s]) of the kinematic centre."""
        vx, vy = self.chassis.velocity_at_local_point((0.0, 0.0))
        return float(vx), float(vy), float(self.chassis.angular_velocity)

    def contacts(self) -> list[float]:
        """Body-frame bearings of the chassis' current contact points [rad]."""
        bearings: list[float] = []
        chassis = self.chassis

        def collect(arbiter: pymunk.Arbiter) -> None:
            for point in arbiter.contact_point_set.points:
                local = chassis.world_to_local(point.point_a)
                bearings.append(math.atan2(local[1], local[0]))

        chassis.each_arbiter(collect)
        return bearings

    def cast(self, origins: np.ndarray, directions: np.ndarray, max_range: float | np.ndarray
             ) -> tuple[np.ndarray, np.ndarray]:
        """Ranges [m] (inf on a miss) and incidence angles [rad] of world-frame rays."""
        return self.geometry.cast(origins, directions, max_range)

"""The 3-D backend on pybullet: `DIRECT` mode, fixed 240 Hz physics, manual stepping.

The robot is loaded from a URDF generated from its description (`urdf.robot_urdf`), the world's
obstacles become 0.5 m high static prisms (every polygon in one triangle mesh) and cylinders
on a ground plane. The chassis glides on the frictionless ground under gravity and is driven
by the kinematic constraint: each tick a force- and torque-limited velocity servo (`max_force` [N],
`max_torque` [N m]) pushes the chassis towards the body velocity the drive's forward
kinematics gives for the commands — the 3-D counterpart of the pymunk backend's pivot and gear
joints. Wheels are not in contact with the ground; their joints are set to the commanded
angles, so Mecanum rollers and tyre slip are approximated by the drive's kinematic constraint
rather than modelled. A car's or a synchro drive's wheels outnumber its commands: each one
steers and spins as it would rolling with the body (`urdf.wheel_motion`), so an Ackermann car's
front wheels take their own angles φ_L, φ_R and its rear wheels their own speeds. Range
sensors use `rayTestBatch` (single-threaded, deterministic) at half the chassis height.
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import numpy as np

from ib2c.designer.robot_description import RobotSpec
from ib2c.runtime.backends.base import PHYSICS_RATE, Backend
from ib2c.runtime.backends.muted_output import muted_native_output
from ib2c.runtime.backends.urdf import RIGID_WHEEL_KINDS, robot_urdf, wheel_layout, wheel_motion
from ib2c.runtime.world_description import WorldSpec

with muted_native_output():  # pybullet prints its build time on import: not the run's output
    import pybullet

OBSTACLE_HEIGHT = 0.5
# Collision groups: two bodies collide when each one's group is in the other's mask. The
# ground and the obstacles collide with the robot only, not with each other: such a pair of
# fixed bodies (walls touching at a corner, every obstacle standing on the ground) moves
# nothing and cost a GJK penetration test every tick, three quarters of a step. A ray test's
# own group is Bullet's default filter, RAY_GROUP, which the obstacles' mask keeps.
RAY_GROUP, OBSTACLE_GROUP, ROBOT_GROUP, GROUND_GROUP = 1, 2, 4, 8


class PybulletBackend(Backend):
    """A robot in a pybullet world (see the module docstring)."""

    name = "pybullet"

    def __init__(self, robot: RobotSpec, world: WorldSpec, control_period: float,
                 physics_rate: float = PHYSICS_RATE) -> None:
        super().__init__(robot, world, control_period, physics_rate)
        self.client = pybullet.connect(pybullet.DIRECT)
        self._directory = tempfile.TemporaryDirectory(prefix="ib2c-urdf-")
        self._urdf = Path(self._directory.name) / f"{robot.robot}.urdf"
        self._urdf.write_text(robot_urdf(robot), encoding="utf-8")
        self.ray_height = self.robot.body.height * 0.5
        self._joints: list[tuple[int, int | None]] = []
        self._layout = wheel_layout(robot)
        # A car's or synchro drive's wheels outnumber its commands: they follow the body.
        self._rigid = robot.drive.kind in RIGID_WHEEL_KINDS
        self._wheel_radius = robot.drive_params().get("wheel_radius", 0.05)
        self._wheel_steer = [0.0] * len(self._layout)
        self._wheel_speed = [0.0] * len(self._layout)
        self._wheel_spin = [0.0] * len(self._layout)
        self._in_contact = False

    def _call(self, function, *args, **kwargs):
        return function(*args, physicsClientId=self.client, **kwargs)

    def _build(self) -> None:
        call = self._call
        call(pybullet.resetSimulation)
        call(pybullet.setGravity, 0.0, 0.0, -9.81)
        call(pybullet.setTimeStep, self.tick_period)
        call(pybullet.setPhysicsEngineParameter, deterministicOverlappingPairs=1)
        plane = call(pybullet.createCollisionShape, pybullet.GEOM_PLANE)
        self.ground = call(pybullet.createMultiBody, 0.0, plane)
        call(pybullet.changeDynamics, self.ground, -1, lateralFriction=0.0)
        call(pybullet.setCollisionFilterGroupMask, self.ground, -1, GROUND_GROUP, ROBOT_GROUP)
        half = 0.5 * OBSTACLE_HEIGHT
        if self.geometry.polygons:
            vertices, indices = prism_mesh(self.geometry.polygons, half)
            shape = call(pybullet.createCollisionShape, pybullet.GEOM_MESH, vertices=vertices,
                         indices=indices)
            body = call(pybullet.createMultiBody, 0.0, shape, -1, [0.0, 0.0, half])
            self._obstacle(body)
        for x, y, radius in self.geometry.circles:
            shape = call(pybullet.createCollisionShape, pybullet.GEOM_CYLINDER,
                         radius=float(radius), height=OBSTACLE_HEIGHT)
            body = call(pybullet.createMultiBody, 0.0, shape, -1, [float(x), float(y), half])
            self._obstacle(body)
        self.body = call(pybullet.loadURDF, str(self._urdf), [0.0, 0.0, 0.0],
                         flags=pybullet.URDF_USE_INERTIA_FROM_FILE)
        call(pybullet.changeDynamics, self.body, -1, linearDamping=0.0, angularDamping=0.0,
             lateralFriction=0.5)
        call(pybullet.setCollisionFilterGroupMask, self.body, -1, ROBOT_GROUP,
             GROUND_GROUP | OBSTACLE_GROUP)
        names = {call(pybullet.getJointInfo, self.body, j)[1].decode(): j
                 for j in range(call(pybullet.getNumJoints, self.body))}
        for j in names.values():
            call(pybullet.setJointMotorControl2, self.body, j, pybullet.VELOCITY_CONTROL,
                 force=0.0)
            call(pybullet.setCollisionFilterGroupMask, self.body, j, 0, 0)
        self._joints = [(names[f"{name}_wheel"], names.get(f"{name}_steer"))
                        for name, _, _ in self._layout]
        dynamics = call(pybullet.getDynamicsInfo, self.body, -1)
        self.mass = float(dynamics[0])
        self.inertia_z = float(dynamics[2][2])
        self.com_offset = self.robot.body.center

    def _obstacle(self, body: int) -> None:
        self._call(pybullet.changeDynamics, body, -1, lateralFriction=0.5)
        self._call(pybullet.setCollisionFilterGroupMask, body, -1, OBSTACLE_GROUP,
                   ROBOT_GROUP | RAY_GROUP)

    def _place(self, pose: tuple[float, float, float]) -> None:
        self._build()
        for k in range(len(self._layout)):
            self._wheel_steer[k] = self._wheel_spin[k] = 0.0
        x, y, heading = pose
        c, s = math.cos(heading), math.sin(heading)
        cx, cy = self.com_offset
        # The base position pybullet sets is the centre of mass, which the URDF puts at the
        # chassis centre: half the height puts the chassis on the ground.
        z = 0.5 * self.robot.body.height + 1e-4
        position = [x + c * cx - s * cy, y + s * cx + c * cy, z]
        self._call(pybullet.resetBasePositionAndOrientation, self.body, position,
                   pybullet.getQuaternionFromEuler([0.0, 0.0, heading]))
        self._call(pybullet.resetBaseVelocity, self.body, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
        self._in_contact = False

    def _com_state(self) -> tuple[list[float], float, list[float], list[float]]:
        client = self.client
        position, orientation = pybullet.getBasePositionAndOrientation(
            self.body, physicsClientId=client)
        linear, angular = pybullet.getBaseVelocity(self.body, physicsClientId=client)
        heading = pybullet.getEulerFromQuaternion(orientation)[2]
        return list(position), heading, list(linear), list(angular)

    def _tick(self, vx: float, vy: float, omega: float) -> None:
        # Called 240 times a simulated second: pybullet is called directly, not via `_call`.
        client = self.client
        position, heading, linear, angular = self._com_state()
        c, s = math.cos(heading), math.sin(heading)
        cx, cy = self.com_offset
        arm_x, arm_y = c * cx - s * cy, s * cx + c * cy
        want_x = c * vx - s * vy - omega * arm_y
        want_y = s * vx + c * vy + omega * arm_x
        force_x = self.mass * (want_x - linear[0]) / self.tick_period
        force_y = self.mass * (want_y - linear[1]) / self.tick_period
        size = math.hypot(force_x, force_y)
        cap = self.robot.limits.max_force
        if size > cap:
            force_x, force_y = force_x * cap / size, force_y * cap / size
        torque = self.inertia_z * (omega - angular[2]) / self.tick_period
        cap = self.robot.limits.max_torque
        torque = min(max(torque, -cap), cap)
        pybullet.applyExternalForce(self.body, -1, [force_x, force_y, 0.0], position,
                                    pybullet.WORLD_FRAME, physicsClientId=client)
        pybullet.applyExternalTorque(self.body, -1, [0.0, 0.0, torque], pybullet.WORLD_FRAME,
                                     physicsClientId=client)
        pybullet.stepSimulation(physicsClientId=client)
        touching = bool(self._obstacle_contacts())
        if touching and not self._in_contact:
            self.collisions += 1
        self._in_contact = touching

    def step(self, commands: np.ndarray) -> dict[str, float]:
        """Apply commands for one control period; pose the wheel joints as commanded."""
        readings = super().step(commands)
        if self._rigid:
            self._roll_wheels(commands)
            return readings
        angles = self.suite.wheel_angles
        steer = [k for k, p in enumerate(self.drive.commands) if p.unit == "rad"]
        for k, (wheel, steering) in enumerate(self._joints):
            if k < len(angles):
                self._call(pybullet.resetJointState, self.body, wheel, float(angles[k]))
            if steering is not None and steer:
                value = float(commands[steer[min(k, len(steer) - 1)]])
                self._call(pybullet.resetJointState, self.body, steering, value)
        return readings

    def _roll_wheels(self, commands: np.ndarray) -> None:
        """Steer and spin every wheel with the body velocity the commands ask for."""
        vx, vy, omega = self.drive.forward(commands)
        wheel_motion(self._layout, vx, vy, omega, self._wheel_steer, self._wheel_speed)
        for k, (wheel, steering) in enumerate(self._joints):
            self._wheel_spin[k] += self._wheel_speed[k] / self._wheel_radius \
                * self.control_period
            self._call(pybullet.resetJointState, self.body, wheel, self._wheel_spin[k])
            if steering is not None:
                self._call(pybullet.resetJointState, self.body, steering,
                           self._wheel_steer[k])

    def wheel_joints(self) -> list[tuple[str, float, float | None]]:
        """(wheel, spin angle [rad], steering angle [rad] or None) of every URDF wheel joint."""
        joints = []
        for (name, _, _), (wheel, steering) in zip(self._layout, self._joints, strict=True):
            spin = self._call(pybullet.getJointState, self.body, wheel)[0]
            turn = None if steering is None else \
                self._call(pybullet.getJointState, self.body, steering)[0]
            joints.append((name, float(spin), turn))
        return joints

    def _obstacle_contacts(self) -> list:
        points = pybullet.getContactPoints(bodyA=self.body, physicsClientId=self.client)
        ground = self.ground
        return [p for p in points if p[2] != ground]

    def pose(self) -> tuple[float, float, float]:
        """(x [m], y [m], heading [rad]) of the kinematic centre."""
        position, heading, _, _ = self._com_state()
        c, s = math.cos(heading), math.sin(heading)
        cx, cy = self.com_offset
        return position[0] - (c * cx - s * cy), position[1] - (s * cx + c * cy), heading

    def velocity(self) -> tuple[float, float, float]:
        """World-frame (vx [m/s], vy [m/s], omega [rad/s]) of the kinematic centre."""
        _, heading, linear, angular = self._com_state()
        c, s = math.cos(heading), math.sin(heading)
        cx, cy = self.com_offset
        arm_x, arm_y = c * cx - s * cy, s * cx + c * cy
        return linear[0] + angular[2] * arm_y, linear[1] - angular[2] * arm_x, angular[2]

    def contacts(self) -> list[float]:
        """Body-frame bearings of the chassis' current contact points [rad]."""
        x, y, heading = self.pose()
        bearings = []
        for point in self._obstacle_contacts():
            px, py = point[5][0] - x, point[5][1] - y
            bearings.append(math.remainder(math.atan2(py, px) - heading, 2.0 * math.pi))
        return bearings

    def cast(self, origins: np.ndarray, directions: np.ndarray, max_range: float | np.ndarray
             ) -> tuple[np.ndarray, np.ndarray]:
        """Ranges [m] (inf on a miss) and incidence angles [rad] via one `rayTestBatch`."""
        count = len(origins)
        if count == 0:
            return np.zeros(0), np.zeros(0)
        reach = np.broadcast_to(np.asarray(max_range, dtype=float), (count,))
        height = np.full((count, 1), self.ray_height)
        starts = np.hstack([origins, height]).tolist()
        ends = np.hstack([origins + reach[:, None] * directions, height]).tolist()
        ranges = np.full(count, np.inf)
        incidence = np.zeros(count)
        hits = pybullet.rayTestBatch(starts, ends, numThreads=1,
                                     collisionFilterMask=OBSTACLE_GROUP,
                                     physicsClientId=self.client)
        body = self.body
        index = [k for k, hit in enumerate(hits) if hit[0] >= 0 and hit[0] != body]
        if not index:
            return ranges, incidence
        # The arithmetic in arrays; hypot and acos stay the math module's, whose last bits
        # numpy's need not share.
        found = [hits[k] for k in index]
        ranges[index] = np.array([hit[2] for hit in found]) * reach[index]
        normal_x = [hit[4][0] for hit in found]
        normal_y = [hit[4][1] for hit in found]
        cosine = np.abs(np.array(normal_x) * directions[index, 0]
                        + np.array(normal_y) * directions[index, 1])
        length = np.array([math.hypot(x, y) for x, y in zip(normal_x, normal_y, strict=True)])
        length = np.where(1e-12 > length, 1e-12, length)  # max(length, 1e-12), NaN kept
        incidence[index] = [math.acos(v) for v in np.minimum(cosine / length, 1.0).tolist()]
        return ranges, incidence

    def close(self) -> None:
        """Disconnect from the physics server and remove the URDF."""
        if self.client >= 0:
            pybullet.disconnect(physicsClientId=self.client)
            self.client = -1
        self._directory.cleanup()


def prism_mesh(polygons: list[np.ndarray], half: float) -> tuple[list[list[float]], list[int]]:
    """One static triangle mesh of every polygon extruded from -`half` to `half` [m].

    A ray meets a triangle mesh exactly (Bullet's triangle ray test), where a convex hull per
    polygon is met by an iterative GJK cast that stops about a millimetre short and took
    twice the time.

    Args:
        polygons: convex polygons, each an (n, 2) array of corners in order [m].
        half: half the prisms' height [m].

    Returns:
        The vertices [m] and, three per triangle, their indices: the side faces and the caps.
    """
    vertices: list[list[float]] = []
    indices: list[int] = []
    for polygon in polygons:
        first = len(vertices)
        count = len(polygon)
        vertices += [[float(x), float(y), z] for x, y in polygon for z in (-half, half)]
        for k in range(count):  # corner k is vertex first + 2 k below, the next one above
            low, next_low = first + 2 * k, first + 2 * ((k + 1) % count)
            indices += [low, next_low, next_low + 1, low, next_low + 1, low + 1]
        for k in range(1, count - 1):  # the caps as fans from the first corner
            indices += [first, first + 2 * (k + 1), first + 2 * k,
                        first + 1, first + 2 * k + 1, first + 2 * (k + 1) + 1]
    return vertices, indices


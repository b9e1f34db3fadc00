"""The pybullet world's collision groups: fixed bodies never pair, the robot meets them all.

Walls that touch at a corner and obstacles standing on the ground are pairs of fixed bodies;
Bullet would test each such pair every tick (a GJK penetration test) for contacts that move
nothing, so the groups keep them apart. The robot must still stand on the ground, be stopped
by obstacles and see them with its rays.
"""

import math

import numpy as np
import pybullet
import pytest

from ib2c.designer.robot_description import RobotSpec
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.backends.pybullet_backend import prism_mesh
from ib2c.runtime.world_description import WorldSpec

# Two walls meeting at (3, 2): their thick segments overlap at the corner.
WORLD = WorldSpec.model_validate({"world": "w", "walls": [{"from": [3, -2], "to": [3, 2]},
                                                          {"from": [3, 2], "to": [0, 2]}],
                                  "boxes": [{"center": [1.5, -1.0], "size": [0.4, 0.4]}],
                                  "cylinders": [{"center": [-1.0, 0.0], "radius": 0.2}]})
ROBOT = RobotSpec.model_validate({"robot": "r", "drive": {"kind": "differential",
                                                          "track_width": 0.3,
                                                          "wheel_radius": 0.05},
                                  "body": {"radius": 0.18, "mass": 4.0},
                                  "sensors": {"laser": {"type": "laser", "sigma": 0.0,
                                                        "resolution": 0.0}}})


@pytest.fixture()
def backend():
    simulator = make_backend("pybullet", ROBOT, WORLD, 0.02)
    simulator.reset(0)
    yield simulator
    simulator.close()


def fixed_bodies(backend) -> list[int]:
    count = pybullet.getNumBodies(physicsClientId=backend.client)
    return [pybullet.getBodyUniqueId(k, physicsClientId=backend.client)
            for k in range(count) if pybullet.getBodyUniqueId(
                k, physicsClientId=backend.client) != backend.body]


def test_fixed_bodies_make_no_contacts_with_each_other(backend):
    for _ in range(10):
        backend.step(np.zeros(len(backend.drive.commands)))
    bodies = fixed_bodies(backend)
    assert len(bodies) == 1 + 1 + 1  # the ground, walls and box in one mesh, a cylinder
    for body in bodies:
        partners = {point[2] for point in pybullet.getContactPoints(
            bodyA=body, physicsClientId=backend.client)}
        assert partners <= {backend.body}


def test_the_robot_stands_on_the_ground_and_is_stopped_by_a_wall(backend):
    for _ in range(150):  # 3 s at 1 m/s towards the wall's face at x = 2.95 m
        backend.step(backend.drive.inverse(1.0, 0.0, 0.0))
    x, _, _ = backend.pose()
    position, _ = pybullet.getBasePositionAndOrientation(backend.body,
                                                         physicsClientId=backend.client)
    assert abs(position[2] - 0.5 * ROBOT.body.height) < 0.01  # neither sunk nor fallen
    assert x == pytest.approx(2.95 - ROBOT.body.radius, abs=0.01)
    assert backend.collisions == 1


def test_rays_hit_every_kind_of_obstacle(backend):
    origins = np.zeros((4, 2))
    bearings = np.array([0.0, 0.5 * math.pi, -math.atan2(1.0, 1.5), math.pi])
    directions = np.stack([np.cos(bearings), np.sin(bearings)], axis=1)
    ranges, incidence = backend.cast(origins, directions, 6.0)
    expected, expected_incidence = backend.geometry.cast(origins, directions, 6.0)
    assert np.all(np.isfinite(expected))
    # The prisms' faces are triangles, met exactly; the cylinder through Bullet's GJK cast.
    assert ranges[:3] == pytest.approx(expected[:3], abs=1e-9)
    assert incidence[:3] == pytest.approx(expected_incidence[:3], abs=1e-9)
    assert ranges[3] == pytest.approx(expected[3], abs=0.01)


def test_the_prism_mesh_is_closed_and_covers_each_polygon():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    triangle = np.array([[2.0, 0.0], [3.0, 0.0], [2.0, 1.0]])
    vertices, indices = prism_mesh([square, triangle], 0.25)
    assert len(vertices) == 2 * (4 + 3)
    faces = np.array(indices).reshape(-1, 3)
    assert len(faces) == 2 * 4 + 2 * 2 + 2 * 3 + 2 * 1  # two per side, n - 2 per cap
    edges: dict[tuple[int, int], int] = {}
    for face in faces.tolist():
        for a, b in zip(face, face[1:] + face[:1], strict=True):
            edges[(min(a, b), max(a, b))] = edges.get((min(a, b), max(a, b)), 0) + 1
    assert set(edges.values()) == {2}  # every edge between two triangles: a closed surface
    points = np.array(vertices)
    area = 0.0  # the caps' area, summed over the triangles, is the polygons' area twice
    for a, b, c in points[faces]:
        if a[2] == b[2] == c[2]:
            area += 0.5 * abs(np.cross(b - a, c - a)[2])
    assert area == pytest.approx(2 * (1.0 + 0.5))

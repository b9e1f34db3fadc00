"""A world as a `foxglove.SceneUpdate`: its obstacles as solids, its goals as numbered markers.

Every obstacle of a world is a rectangle (walls, boxes, closed doors, occupied map cells, see
`ib2c.runtime.world_geometry`) or a circle (cylinders); rectangles become cubes and circles
cylinders of `OBSTACLE_HEIGHT`, the goals flat discs of the goal tolerance's radius, numbered
in the order they are visited. Everything is in the `world` frame and lives for ever, so one
message at the start of a trace draws the world for the whole run.

>>> from ib2c.runtime.world_description import WorldSpec
>>> spec = WorldSpec(world="w", walls=[{"from": [0, 0], "to": [2, 0], "thickness": 0.2}],
...                  cylinders=[{"center": [1, 1], "radius": 0.5}], goals=[[1, 2]])
>>> update = scene_update(spec, 0)
>>> [e["id"] for e in update["entities"]]
['obstacles', 'goals']
>>> cube = update["entities"][0]["cubes"][0]
>>> cube["pose"]["position"]["x"], cube["size"]["x"], cube["size"]["y"]
(1.0, 2.0, 0.2)
"""

from __future__ import annotations

import math

import numpy as np

from ib2c.runtime.foxglove_messages import color, pose, scene_entity
from ib2c.runtime.world_description import WorldSpec

OBSTACLE_HEIGHT = 0.3
"""How tall obstacles are drawn [m] (the simulation is planar)."""

GOAL_HEIGHT = 0.01
"""Thickness of the goal discs [m]."""

OBSTACLE_COLOR = color(0.45, 0.45, 0.5)
GOAL_COLOR = color(0.1, 0.7, 0.2, 0.5)
TEXT_COLOR = color(1.0, 1.0, 1.0)


def _cube(corners: np.ndarray) -> dict:
    """A cube standing on a rectangle given by its four corners in order [m]."""
    center = corners.mean(axis=0)
    along, across = corners[1] - corners[0], corners[3] - corners[0]
    heading = math.atan2(along[1], along[0])
    return {"pose": pose(float(center[0]), float(center[1]), heading, 0.5 * OBSTACLE_HEIGHT),
            "size": {"x": float(np.hypot(*along)), "y": float(np.hypot(*across)),
                     "z": OBSTACLE_HEIGHT},
            "color": OBSTACLE_COLOR}


def _cylinder(x: float, y: float, radius: float, height: float, paint: dict) -> dict:
    return {"pose": pose(x, y, 0.0, 0.5 * height),
            "size": {"x": 2.0 * radius, "y": 2.0 * radius, "z": height},
            "bottom_scale": 1.0, "top_scale": 1.0, "color": paint}


def scene_update(world: WorldSpec, stamp: int) -> dict:
    """The world's obstacles and goals at log time `stamp` [ns] (see the module docstring)."""
    geometry = world.geometry()
    obstacles = scene_entity(
        stamp, "world", "obstacles", cubes=[_cube(p) for p in geometry.polygons],
        cylinders=[_cylinder(float(x), float(y), float(r), OBSTACLE_HEIGHT, OBSTACLE_COLOR)
                   for x, y, r in geometry.circles])
    radius = world.goal_tolerance
    goals = scene_entity(
        stamp, "world", "goals",
        cylinders=[_cylinder(x, y, radius, GOAL_HEIGHT, GOAL_COLOR) for x, y in world.goals],
        texts=[{"pose": pose(x, y, 0.0, 0.1), "billboard": True, "font_size": 14.0,
                "scale_invariant": True, "color": TEXT_COLOR, "text": str(number)}
               for number, (x, y) in enumerate(world.goals, start=1)])
    return {"deletions": [], "entities": [obstacles, goals]}

"""Random free start poses (`ib2c sim --random-start`, a sweep's `start: random`).

A pose is drawn uniformly over the bounding box of the world's obstacles, its heading uniformly
in [-π, π), and kept when the robot stands clear: no obstacle within the body's reach plus
`START_MARGIN` of its origin, and enclosed, every one of `ENCLOSING_RAYS` rays from it hitting an
obstacle (a pose in the box's corner outside an L-shaped house is not inside the world). The
draws come from a generator seeded by the run's seed alone, so a seed names one start.

>>> from ib2c.runtime.world_description import WorldSpec
>>> from ib2c.runtime.world_geometry import segment_polygon, WorldGeometry
>>> walls = [((-2, -2), (2, -2)), ((2, -2), (2, 2)), ((2, 2), (-2, 2)), ((-2, 2), (-2, -2))]
>>> geometry = WorldGeometry([segment_polygon(a, b, 0.1) for a, b in walls], [])
>>> x, y, theta = random_start(geometry, 0.2, 7)
>>> max(abs(x), abs(y)) <= 2 - 0.05 - 0.2 - START_MARGIN
True
>>> random_start(geometry, 0.2, 7) == (x, y, theta)
True
"""

from __future__ import annotations

import math

import numpy as np

from ib2c.runtime.world_geometry import WorldGeometry

START_MARGIN = 0.1  # clearance beyond the body's reach [m]
ENCLOSING_RAYS = 8
ATTEMPTS = 10_000
STREAM = 0x5_7A27  # mixed into the seed, so the start's draws are not the sensor noise's
_RAY_ANGLES = np.linspace(0.0, 2.0 * math.pi, ENCLOSING_RAYS, endpoint=False)
_RAY_DIRECTIONS = np.column_stack([np.cos(_RAY_ANGLES), np.sin(_RAY_ANGLES)])


def enclosed(geometry: WorldGeometry, point: tuple[float, float]) -> bool:
    """Whether every one of `ENCLOSING_RAYS` rays from `point` [m] hits an obstacle.

    >>> from ib2c.runtime.world_geometry import segment_polygon, WorldGeometry
    >>> walls = [((-2, -2), (2, -2)), ((2, -2), (2, 2)), ((2, 2), (-2, 2)), ((-2, 2), (-2, -2))]
    >>> box = WorldGeometry([segment_polygon(a, b, 0.1) for a, b in walls], [])
    >>> enclosed(box, (0.5, 1.0)), enclosed(box, (5.0, 0.0))
    (True, False)
    """
    x_min, y_min, x_max, y_max = geometry.bounds()
    # No obstacle lies farther than the bounding box's farthest corner.
    reach_limit = math.hypot(max(abs(point[0] - x_min), abs(point[0] - x_max)),
                             max(abs(point[1] - y_min), abs(point[1] - y_max)))
    if reach_limit <= 0.0:
        return False
    ranges, _ = geometry.cast(np.tile(point, (ENCLOSING_RAYS, 1)), _RAY_DIRECTIONS, reach_limit)
    return bool(np.isfinite(ranges).all())


class NoFreeStart(ValueError):
    """The world leaves no free pose for the body (or has no obstacles to bound it)."""


def random_start(geometry: WorldGeometry, reach: float, seed: int) -> tuple[float, float, float]:
    """A free, enclosed pose (x [m], y [m], heading [rad]) drawn from `seed`.

    Args:
        geometry: the world's obstacles.
        reach: how far the body reaches from the robot's origin [m].
        seed: the run's seed.

    Raises:
        NoFreeStart: an empty world, or no free pose within `ATTEMPTS` draws.
    """
    x_min, y_min, x_max, y_max = geometry.bounds()
    if not (x_max > x_min and y_max > y_min):
        raise NoFreeStart("a random start needs a world whose obstacles enclose an area; this "
                          "world has none")
    generator = np.random.default_rng([seed, STREAM])
    for _ in range(ATTEMPTS):
        x, y = generator.uniform((x_min, y_min), (x_max, y_max))
        theta = generator.uniform(-math.pi, math.pi)
        if geometry.overlaps_circle((x, y), reach + START_MARGIN):
            continue
        if enclosed(geometry, (x, y)):
            return (float(x), float(y), float(theta))
    raise NoFreeStart(f"no pose with {reach + START_MARGIN:g} m of clearance (the body's reach "
                      f"{reach:g} m plus {START_MARGIN:g} m) found in {ATTEMPTS} draws")

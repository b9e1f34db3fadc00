"""A simulated range–bearing landmark sensor: the world's cylinders it can see, nearest first.

A landmark is a cylinder of the world file, its id the cylinder's index there. It is seen when
its centre lies within `max_range` and the field of view of the mount and nothing stands in
between: a ray cast from the mount to the centre first hits within the cylinder's radius of
the centre distance (so the cylinder's own surface, not a wall in front of it). Range [m] and
bearing [rad] to the centre carry Gaussian noise; the `count` slots hold the nearest landmarks
seen, the rest NaN (id -1).

>>> import numpy as np
>>> sensor = LandmarkSensor(np.array([[2.0, 0.0, 0.1]]), 3, 4.0, 2.0 * np.pi, 0.0, 0.0)
>>> def nothing_else(origins, directions, max_range):  # only the cylinder's own surface
...     return np.full(len(origins), 1.9), np.zeros(len(origins))
>>> ranges, bearings, ids = sensor.measure((0.0, 0.0, 0.5 * np.pi), nothing_else,
...                                        np.random.default_rng(0))
>>> ranges.tolist()[0], round(float(bearings[0]), 6), ids.tolist()
(2.0, -1.570796, [0.0, -1.0, -1.0])
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

CastRays = Callable[[np.ndarray, np.ndarray, float], tuple[np.ndarray, np.ndarray]]

# A centre ray meets the cylinder's surface exactly at centre distance minus radius; rounding
# in the caster must not hide it.
_SURFACE_TOLERANCE = 1e-6


class LandmarkSensor:
    """Range and bearing to the cylinders in sight.

    Args:
        landmarks: (k, 3) cylinders as centre x [m], centre y [m], radius [m]; row = id.
        count: slots of a reading.
        max_range: farthest centre distance seen [m].
        field_of_view: full opening angle about the mount's x axis [rad].
        range_sigma: standard deviation of the range [m].
        bearing_sigma: standard deviation of the bearing [rad].
        mount: (x [m], y [m], yaw [rad]) of the sensor in the body frame.
    """

    def __init__(self, landmarks: np.ndarray, count: int, max_range: float,
                 field_of_view: float, range_sigma: float, bearing_sigma: float,
                 mount: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> None:
        self.landmarks = np.asarray(landmarks, dtype=float).reshape(-1, 3)
        self.count = int(count)
        self.max_range = float(max_range)
        self.field_of_view = float(field_of_view)
        self.range_sigma = float(range_sigma)
        self.bearing_sigma = float(bearing_sigma)
        self.mount = tuple(float(v) for v in mount)

    def empty(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A reading with no landmark: ranges, bearings NaN, ids -1."""
        return (np.full(self.count, np.nan), np.full(self.count, np.nan),
                np.full(self.count, -1.0))

    def measure(self, pose: tuple[float, float, float], cast: CastRays,
                rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One reading from the robot's true pose.

        Args:
            pose: (x [m], y [m], heading [rad]) of the kinematic centre in the world.
            cast: the world's ray caster (world origins, unit directions, max range).
            rng: the noise generator; one range and one bearing draw per landmark reported.

        Returns:
            (ranges [m], bearings [rad] in (-pi, pi] from the mount's x axis, ids), each of
            length `count`, nearest first.
        """
        ranges, bearings, ids = self.empty()
        if not len(self.landmarks):
            return ranges, bearings, ids
        x, y, heading = pose
        c, s = math.cos(heading), math.sin(heading)
        mx, my, myaw = self.mount
        origin = np.array([x + c * mx - s * my, y + s * mx + c * my])
        offset = self.landmarks[:, :2] - origin
        distance = np.hypot(offset[:, 0], offset[:, 1])
        bearing = np.angle(np.exp(1j * (np.arctan2(offset[:, 1], offset[:, 0])
                                        - heading - myaw)))
        inside = (distance <= self.max_range) & (distance > 0.0)
        if self.field_of_view < 2.0 * math.pi:
            inside &= np.abs(bearing) <= 0.5 * self.field_of_view
        candidates = np.flatnonzero(inside)
        if len(candidates):
            directions = offset[candidates] / distance[candidates, None]
            hits, _ = cast(np.tile(origin, (len(candidates), 1)), directions,
                           float(distance[candidates].max()))
            near_side = distance[candidates] - self.landmarks[candidates, 2]
            candidates = candidates[hits >= near_side - _SURFACE_TOLERANCE]
        seen = candidates[np.argsort(distance[candidates], kind="stable")][:self.count]
        # Drawn in slot order, so a seed fixes every reading.
        noise = rng.standard_normal((len(seen), 2))
        slots = len(seen)
        ranges[:slots] = distance[seen] + self.range_sigma * noise[:, 0]
        bearings[:slots] = np.angle(np.exp(1j * (bearing[seen]
                                                 + self.bearing_sigma * noise[:, 1])))
        ids[:slots] = seen
        return ranges, bearings, ids

"""Relocalization on known landmarks and incremental extension of a feature map (book §6.1).

The SLAM cycle of §6.1: measure known landmarks, predict the pose by odometry, correct it by
comparing predicted and measured landmarks (relocalization, Fig. 6.1), then add new landmarks.
Any pose error left places the new landmarks wrongly and the errors pile up (Fig. 6.2a); the
cure of Fig. 6.3, followed by `FeatureMap.update`:

- relocate on at least two old landmarks (one fixes no heading);
- the pose is the least-squares rigid motion of the measured landmarks onto the map's, so the
  displacement of the old landmarks aligns the new map segment;
- add only a few new landmarks, ideally one, per step; without two old landmarks in view
  nothing is added.

Landmarks are points measured in the vehicle frame (e.g. laser-detected posts).

>>> from ib2c.library.slam.poses import relative_pose
>>> landmarks = np.array([[2.0, 0.0], [0.0, 3.0], [-1.0, -1.0]])
>>> seen = transform_points(relative_pose((0.5, 0.2, 0.3), (0.0, 0.0, 0.0)), landmarks)
>>> [round(v, 9) for v in landmark_pose(seen, landmarks)]
[0.5, 0.2, 0.3]
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ib2c.library.slam.icp import planar_alignment
from ib2c.library.slam.poses import Pose, transform_points


def landmark_pose(observed: ArrayLike, known: ArrayLike) -> Pose:
    """Least-squares vehicle pose from ≥ 2 landmark correspondences.

    Args:
        observed: (n, 2) landmarks measured in the vehicle frame [m].
        known: (n, 2) the same landmarks in the map [m].

    Returns:
        (x [m], y [m], ψ [rad]) minimising Σ‖known − (R(ψ) observed + (x, y))‖².

    Raises:
        ValueError: with fewer than two correspondences.

    >>> landmark_pose([[1.0, 0.0], [0.0, 1.0]], [[2.0, 1.0], [1.0, 2.0]])
    (1.0, 1.0, 0.0)
    """
    seen = np.asarray(observed, dtype=float).reshape(-1, 2)
    mapped = np.asarray(known, dtype=float).reshape(-1, 2)
    if len(seen) < 2 or len(seen) != len(mapped):
        raise ValueError(f"need at least two correspondences, got {len(seen)}, {len(mapped)}")
    theta, x, y = planar_alignment(mapped[:, 0], mapped[:, 1], seen[:, 0], seen[:, 1])
    return x, y, theta


@dataclass(frozen=True)
class MapUpdate:
    """The outcome of one `FeatureMap.update`.

    Attributes:
        pose: the corrected pose, or the prediction when there was no relocalization.
        relocated: True when at least `min_old` old landmarks were matched.
        matched: map index of every observation, −1 for an unmatched one.
        added: map indices of the landmarks added in this step.
    """

    pose: Pose
    relocated: bool
    matched: tuple[int, ...]
    added: tuple[int, ...]


@dataclass
class FeatureMap:
    """A landmark map extended a few landmarks at a time (Fig. 6.3).

    Attributes:
        landmarks: (n, 2) landmark positions in the world [m].
        association_radius: an observation matches the nearest landmark within this [m].
        max_new: most landmarks added per step (the book: few, ideally one).
        min_old: old landmarks needed to relocate and extend (the book: at least two).
    """

    landmarks: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 2)))
    association_radius: float = 0.5
    max_new: int = 1
    min_old: int = 2

    def update(self, predicted: Pose, observed: ArrayLike) -> MapUpdate:
        """Relocate on the old landmarks in view, then add up to `max_new` new ones.

        Observations are matched by their position under the predicted pose; the new
        landmarks are placed with the corrected pose, nearest to the vehicle first (its range
        errors are smallest).

        Args:
            predicted: the odometry pose (x [m], y [m], ψ [rad]).
            observed: (n, 2) landmarks measured in the vehicle frame [m].

        Returns:
            the corrected pose, the matches and the landmarks added.

        >>> world = FeatureMap(np.array([[2.0, 0.0], [0.0, 2.0]]))
        >>> step = world.update((0.1, 0.0, 0.0), [[2.0, 0.0], [0.0, 2.0], [1.0, 1.0]])
        >>> [round(v, 12) for v in step.pose], step.added, world.landmarks[2].tolist()
        ([0.0, 0.0, 0.0], (2,), [1.0, 1.0])
        """
        seen = np.asarray(observed, dtype=float).reshape(-1, 2)
        matched = np.full(len(seen), -1)
        if len(self.landmarks) and len(seen):
            from scipy.spatial import cKDTree

            distance, index = cKDTree(self.landmarks).query(
                transform_points(predicted, seen), distance_upper_bound=self.association_radius)
            found = np.isfinite(distance)
            # one observation per landmark: the nearest claims it
            for k in np.argsort(distance, kind="stable"):
                if found[k] and index[k] not in matched:
                    matched[k] = index[k]
        old = matched >= 0
        if old.sum() < max(2, self.min_old):
            return MapUpdate(predicted, False, tuple(int(v) for v in matched), ())
        pose = landmark_pose(seen[old], self.landmarks[matched[old]])
        fresh = np.flatnonzero(~old)
        fresh = fresh[np.argsort(np.hypot(*seen[fresh].T), kind="stable")][:self.max_new]
        start = len(self.landmarks)
        self.landmarks = np.vstack([self.landmarks, transform_points(pose, seen[fresh])])
        return MapUpdate(pose, True, tuple(int(v) for v in matched),
                         tuple(range(start, start + len(fresh))))

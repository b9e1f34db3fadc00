"""Plane maps from 3-D point clouds: per-cell RANSAC, PCA refit and region growing (§5.1.2).

Algorithm 5.2: the cloud is binned into cubic cells; in every cell with enough points RANSAC
picks three non-collinear points per iteration, keeps the plane ⟨n, x⟩ = d (5.22) with the
most inliers, drops the outliers and refits the inliers by PCA: n is the eigenvector of the
smallest eigenvalue of the scatter matrix A = Σ wᵢ xᵢxᵢᵀ of the centred points (5.23, wᵢ = 1)
and d = ⟨cog, n⟩ (5.24). Neighbouring cells (the 26 around a cell) join one region when
their normals differ by less than the angular threshold and the neighbour's centre of
gravity lies within the distance threshold of the cell's plane; each region is refitted as
one plane, and regions of too few cells are discarded. Defaults are the book's (Fig. 5.13),
converted to metres.

Randomness comes only from the `numpy.random.Generator` passed in; the RANSAC draws of a
cell are vectorised over the iterations.

>>> rng = np.random.default_rng(1)
>>> xy = rng.uniform(0.0, 1.0, (4000, 2))
>>> floor = np.c_[xy, 0.002 * rng.standard_normal(4000)]
>>> planes = extract_planes(floor, rng)
>>> len(planes), np.abs(planes[0].normal).round(3).tolist(), round(abs(planes[0].offset), 3)
(1, [0.0, 0.0, 1.0], 0.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray


@dataclass(frozen=True)
class Plane:
    """A plane ⟨n, x⟩ = d and its support.

    Attributes:
        normal: unit normal n.
        offset: d = ⟨cog, n⟩ [m].
        members: indices of the supporting points.
        cells: number of grid cells in the plane's region.
        lower: lower corner of the supporters' bounding box [m].
        upper: upper corner of the supporters' bounding box [m].
    """

    normal: NDArray[np.float64]
    offset: float
    members: NDArray[np.int64]
    cells: int
    lower: NDArray[np.float64]
    upper: NDArray[np.float64]

    def distances(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed distances ⟨n, x⟩ − d of points from the plane [m].

        Args:
            points: (n, 3) points [m].

        Returns:
            (n,) distances [m].

        >>> p = Plane(np.array([0, 0, 1.0]), 1.0, np.array([0]), 1, np.zeros(3), np.zeros(3))
        >>> p.distances([(5, 5, 3.0)]).tolist()
        [2.0]
        """
        return np.asarray(points, dtype=float).reshape(-1, 3) @ self.normal - self.offset


def fit_plane(points: ArrayLike) -> tuple[NDArray[np.float64], float]:
    """Least-squares plane by PCA (5.23–5.24): (unit normal n, offset d = ⟨cog, n⟩ [m]).

    Args:
        points: (n, 3) points, n ≥ 3, not all on one line [m].

    Returns:
        (n, d).

    >>> n, d = fit_plane([(0, 0, 2), (1, 0, 2), (0, 1, 2), (1, 1, 2.0)])
    >>> np.abs(n).tolist(), round(abs(d), 12)
    ([0.0, 0.0, 1.0], 2.0)
    """
    array = np.asarray(points, dtype=float)
    centre = array.mean(axis=0)
    centred = array - centre
    _, vectors = np.linalg.eigh(centred.T @ centred)
    normal = vectors[:, 0]
    return normal, float(centre @ normal)


def _ransac_cell(points: NDArray[np.float64], rng: np.random.Generator, iterations: int,
                 threshold: float) -> NDArray[np.bool_] | None:
    """Inlier mask of the best of `iterations` three-point planes, None if all collinear."""
    n = len(points)
    # three distinct indices per iteration: draw from n, n − 1, n − 2 and skip those taken
    first = rng.integers(0, n, iterations)
    second = rng.integers(0, n - 1, iterations)
    second += second >= first
    low, high = np.minimum(first, second), np.maximum(first, second)
    third = rng.integers(0, n - 2, iterations)
    third += third >= low
    third += third >= high
    a, b, c = points[first], points[second], points[third]
    normals = np.cross(b - a, c - a)
    length = np.linalg.norm(normals, axis=1)
    valid = length > 1e-12 * max(1.0, float(np.ptp(points)) ** 2)
    if not valid.any():
        return None
    normals = normals[valid] / length[valid, None]
    offsets = np.einsum("ij,ij->i", normals, a[valid])
    inliers = np.abs(points @ normals.T - offsets) <= threshold  # (n, iterations)
    return inliers[:, int(np.argmax(inliers.sum(axis=0)))]


def extract_planes(points: ArrayLike, rng: np.random.Generator, cell_size: float = 0.2,
                   min_points: int = 10, iterations: int = 50, inlier_distance: float = 0.05,
                   max_angle: float = math.radians(15.0), merge_distance: float = 0.05,
                   min_cells: int = 10) -> list[Plane]:
    """Planes of a point cloud (Algorithm 5.2), largest support first.

    Args:
        points: (n, 3) points [m].
        rng: source of the RANSAC draws.
        cell_size: edge of the cubic cells (book: 200 mm) [m].
        min_points: fewest points in a cell before RANSAC starts (book: 10).
        iterations: RANSAC iterations per cell (book: 50).
        inlier_distance: largest distance of an inlier (book: 50 mm) [m].
        max_angle: largest angle between neighbouring normals (book: 15°) [rad].
        merge_distance: largest distance of a neighbour's centre of gravity from the plane
            (book: 50 mm) [m].
        min_cells: fewest cells supporting a plane (book: 10).

    Returns:
        the planes.

    Raises:
        ValueError: if the points are not an (n, 3) array or a size is not positive.
    """
    cloud = np.asarray(points, dtype=float)
    if cloud.ndim != 2 or cloud.shape[1] != 3:
        raise ValueError(f"need an (n, 3) point cloud, got shape {cloud.shape}")
    if not (cell_size > 0.0 and inlier_distance > 0.0 and iterations > 0):
        raise ValueError("cell size, inlier distance and iterations must be positive")
    keys = np.floor(cloud / cell_size).astype(np.int64)
    unique, inverse, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    order = np.argsort(inverse, kind="stable")
    starts = np.concatenate([[0], np.cumsum(counts)])
    cells: dict[tuple[int, ...], tuple[NDArray[np.int64], NDArray[np.float64], float,
                                       NDArray[np.float64]]] = {}
    for cell in np.flatnonzero(counts >= max(min_points, 3)):
        members = order[starts[cell]:starts[cell + 1]]
        mask = _ransac_cell(cloud[members], rng, iterations, inlier_distance)
        if mask is None or mask.sum() < 3:
            continue
        members = members[mask]
        normal, offset = fit_plane(cloud[members])
        cells[tuple(int(v) for v in unique[cell])] = (members, normal, offset,
                                                      cloud[members].mean(axis=0))
    parent = {key: key for key in cells}

    def root(key: tuple[int, ...]) -> tuple[int, ...]:
        while parent[key] != key:
            parent[key] = parent[parent[key]]
            key = parent[key]
        return key

    cos_limit = math.cos(max_angle)
    neighbours = [(dx, dy, dz) for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)
                  if (dx, dy, dz) > (0, 0, 0)]
    for key, (_, normal, offset, _) in cells.items():
        for step in neighbours:
            other = (key[0] + step[0], key[1] + step[1], key[2] + step[2])
            if other not in cells:
                continue
            _, other_normal, _, other_centre = cells[other]
            if (abs(float(normal @ other_normal)) >= cos_limit
                    and abs(float(other_centre @ normal) - offset) <= merge_distance):
                parent[root(other)] = root(key)
    regions: dict[tuple[int, ...], list[tuple[int, ...]]] = {}
    for key in cells:
        regions.setdefault(root(key), []).append(key)
    planes = []
    for region in regions.values():
        if len(region) < min_cells:
            continue
        members = np.sort(np.concatenate([cells[key][0] for key in region]))
        normal, offset = fit_plane(cloud[members])
        planes.append(Plane(normal, offset, members, len(region), cloud[members].min(axis=0),
                            cloud[members].max(axis=0)))
    planes.sort(key=lambda plane: len(plane.members), reverse=True)
    return planes


def sampling_limit(spacing: float, resolution: float) -> float:
    """Range d = e/tan α up to which beams α apart are at most e apart (§5.1.2) [m].

    Args:
        spacing: e, the largest spacing of neighbouring samples [m].
        resolution: α, the angular resolution [rad].

    Returns:
        the range [m].

    >>> round(sampling_limit(0.10, math.radians(0.5)), 4)
    11.4589
    """
    return spacing / math.tan(resolution)

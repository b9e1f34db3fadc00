"""Iterative closest point with the closed-form alignment (book §6.2.2, eqs. 6.16–6.30).

A data set D (the new scan) is registered on a model set M (the reference scan) by the rigid
motion m ≈ R d + T that minimises the mean squared distance of paired points (6.16–6.18):

1. pair every point of D, moved by the current estimate, with its nearest neighbour in M (a
   k-d tree, `scipy.spatial.cKDTree`; pairs farther than `max_distance` are dropped);
2. solve the closed form for R and T from the pairs (6.19–6.30);
3. repeat until the MSE of the pairs falls to `mse_threshold` or `max_iterations` alignments
   have been made.

Each alignment is solved from the original data points, so the estimate is the whole motion
from D to M, not a product of small steps that would gather rounding.

The closed form (6.24–6.30) centres both sets, forms H = Σ d̃ m̃ᵀ, and with H = U S Vᵀ takes
R = V Uᵀ, T = m̄ − R d̄. The book stops there; with noisy or degenerate pairs V Uᵀ can be a
reflection (det = −1), so the sign of V's last column is flipped then (the reflection guard).
In 2-D the optimum has the closed form θ = atan2(Σ(x̃ỹ' − ỹx̃'), Σ(x̃x̃' + ỹỹ')), d̃ = (x̃, ỹ),
m̃ = (x̃', ỹ'), which the loop-side skill uses because it needs no SVD.

>>> angle = np.radians(np.arange(0, 360, 5))
>>> model = np.c_[np.cos(angle) * 2.0, np.sin(angle)]          # an ellipse
>>> c, s = math.cos(0.02), math.sin(0.02)
>>> data = (model - [0.03, -0.01]) @ np.array([[c, -s], [s, c]])  # Rᵀ(m − T) per row
>>> result = icp(model, data)
>>> round(rotation_angle(result.rotation), 9), result.translation.round(9) + 0.0
(0.02, array([ 0.03, -0.01]))
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    from scipy.spatial import cKDTree


def rigid_alignment(model: ArrayLike, data: ArrayLike
                    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The rotation R and translation T minimising Σ‖mᵢ − (R dᵢ + T)‖² (6.19–6.30, SVD).

    Args:
        model: (n, k) points mᵢ paired with the data points, k = 2 or 3 [m].
        data: (n, k) points dᵢ [m].

    Returns:
        (R, T): a proper rotation (k, k) [1] (det = +1 by the reflection guard) and the
        translation (k,) [m].

    Raises:
        ValueError: when there are fewer than two pairs or the shapes differ.

    >>> R, T = rigid_alignment([[1.0, 0.0], [0.0, 1.0]], [[0.0, 0.0], [1.0, 1.0]])
    >>> R.round(12) + 0.0, T.round(12)
    (array([[ 0., -1.],
           [ 1.,  0.]]), array([1., 0.]))
    """
    m = np.asarray(model, dtype=float)
    d = np.asarray(data, dtype=float)
    if m.shape != d.shape or m.ndim != 2 or len(m) < 2:
        raise ValueError(f"need two equal (n, k) point sets with n ≥ 2, got {m.shape}, {d.shape}")
    model_centre = m.mean(axis=0)
    data_centre = d.mean(axis=0)
    h = (d - data_centre).T @ (m - model_centre)  # H = Σ d̃ m̃ᵀ (6.23)
    u, _, vt = np.linalg.svd(h)
    v = vt.T
    rotation = v @ u.T  # (6.29)
    if np.linalg.det(rotation) < 0.0:
        v[:, -1] = -v[:, -1]  # reflection guard: the nearest proper rotation
        rotation = v @ u.T
    return rotation, model_centre - rotation @ data_centre  # (6.30)


def planar_alignment(model_x: NDArray[np.float64], model_y: NDArray[np.float64],
                     data_x: NDArray[np.float64], data_y: NDArray[np.float64]
                     ) -> tuple[float, float, float]:
    """The 2-D closed form without SVD: θ = atan2(Σ(x̃ỹ' − ỹx̃'), Σ(x̃x̃' + ỹỹ')).

    It is the same optimum as `rigid_alignment` in the plane, and never a reflection.

    Args:
        model_x: x′ of the model points paired with the data [m].
        model_y: y′ of those model points [m].
        data_x: x of the data points [m].
        data_y: y of the data points [m].

    Returns:
        (θ [rad], Tx [m], Ty [m]) with m ≈ R(θ) d + T.

    >>> planar_alignment(np.array([1.0, 0.0]), np.array([0.0, 1.0]),
    ...                  np.array([0.0, 1.0]), np.array([0.0, 1.0]))
    (1.5707963267948966, 1.0, 0.0)
    """
    count = len(data_x)
    mx, my = float(model_x.sum()) / count, float(model_y.sum()) / count
    dx, dy = float(data_x.sum()) / count, float(data_y.sum()) / count
    # Σ x̃x̃' = Σ x x' − n x̄ x̄', so the centred sums need no temporary arrays
    sxx = float(np.dot(data_x, model_x)) - count * dx * mx
    syy = float(np.dot(data_y, model_y)) - count * dy * my
    sxy = float(np.dot(data_x, model_y)) - count * dx * my
    syx = float(np.dot(data_y, model_x)) - count * dy * mx
    theta = math.atan2(sxy - syx, sxx + syy)
    c, s = math.cos(theta), math.sin(theta)
    return theta, mx - (c * dx - s * dy), my - (s * dx + c * dy)


def rotation_angle(rotation: NDArray[np.float64]) -> float:
    """The angle of a 2-D rotation matrix [rad], in (−π, π].

    >>> round(rotation_angle(np.array([[0.0, -1.0], [1.0, 0.0]])), 12)
    1.570796326795
    """
    return math.atan2(float(rotation[1, 0]), float(rotation[0, 0]))


@dataclass
class IcpResult:
    """The outcome of `icp`.

    Attributes:
        rotation: R mapping data onto the model (k, k) [1].
        translation: T (k,) [m].
        mse: mean squared distance of the final pairs [m²]; NaN without pairs.
        iterations: alignments made.
        pairs: number of final pairs.
        converged: True when the MSE reached the threshold.
    """

    rotation: NDArray[np.float64]
    translation: NDArray[np.float64]
    mse: float
    iterations: int
    pairs: int
    converged: bool

    def transform(self, points: ArrayLike) -> NDArray[np.float64]:
        """The points moved by the estimate, R p + T [m]."""
        return np.asarray(points, dtype=float) @ self.rotation.T + self.translation


def nearest_pairs(tree: cKDTree, points: NDArray[np.float64], max_distance: float
                  ) -> tuple[NDArray[np.bool_], NDArray[np.intp], NDArray[np.float64]]:
    """Nearest model point of every point, pairs farther than `max_distance` dropped.

    Args:
        tree: k-d tree of the model points.
        points: (n, k) points to pair [m].
        max_distance: largest pair distance kept, inclusive [m]; inf keeps all.

    Returns:
        (kept mask (n,), model index (n,), squared distance (n,) [m²]); the indices and
        distances of dropped points are meaningless.

    >>> from scipy.spatial import cKDTree
    >>> kept, index, squared = nearest_pairs(cKDTree([[0.0, 0.0], [1.0, 0.0]]),
    ...                                      np.array([[0.9, 0.0], [5.0, 0.0]]), 1.0)
    >>> kept.tolist(), int(index[0]), round(float(squared[0]), 12)
    ([True, False], 1, 0.01)
    """
    bound = np.nextafter(max_distance, math.inf) if math.isfinite(max_distance) else math.inf
    distance, index = tree.query(points, k=1, distance_upper_bound=bound)
    kept = distance <= max_distance
    return kept, np.where(kept, index, 0), distance * distance


def icp(model: ArrayLike, data: ArrayLike, *, initial: tuple[ArrayLike, ArrayLike] | None = None,
        max_distance: float = math.inf, mse_threshold: float = 1e-20,
        max_iterations: int = 50, min_pairs: int = 3) -> IcpResult:
    """Register `data` on `model` by point-to-point ICP (book §6.2.2).

    Args:
        model: (M, k) reference points [m].
        data: (N, k) points to align [m].
        initial: starting (R, T), e.g. from odometry; identity when None.
        max_distance: pairs farther apart are outliers and dropped [m].
        mse_threshold: stop when the MSE of the pairs is at most this [m²].
        max_iterations: most alignments made.
        min_pairs: fewer pairs than this stop the loop (the estimate is kept).

    Returns:
        the estimate, the final pairs' MSE and how the loop ended.

    >>> model = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 2.0]])
    >>> result = icp(model, model + [0.05, 0.0])
    >>> result.translation.round(12), result.converged
    (array([-0.05,  0.  ]), True)
    """
    m = np.asarray(model, dtype=float)
    d = np.asarray(data, dtype=float)
    dimension = m.shape[1]
    if initial is None:
        rotation, translation = np.eye(dimension), np.zeros(dimension)
    else:
        rotation = np.array(initial[0], dtype=float)
        translation = np.array(initial[1], dtype=float)
    from scipy.spatial import cKDTree

    tree = cKDTree(m)
    moved = d @ rotation.T + translation
    kept, index, squared = nearest_pairs(tree, moved, max_distance)
    pairs = int(kept.sum())
    mse = float(squared[kept].mean()) if pairs else math.nan
    iterations = 0
    while pairs >= min_pairs and not mse <= mse_threshold and iterations < max_iterations:
        rotation, translation = rigid_alignment(m[index[kept]], d[kept])
        iterations += 1
        np.matmul(d, rotation.T, out=moved)
        moved += translation
        kept, index, squared = nearest_pairs(tree, moved, max_distance)
        pairs = int(kept.sum())
        mse = float(squared[kept].mean()) if pairs else math.nan
    return IcpResult(rotation, translation, mse, iterations, pairs, bool(mse <= mse_threshold))

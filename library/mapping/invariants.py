"""Geometric invariants of a scan: centre of gravity, moments, inertia ellipse (§5.1.3).

Descriptors that change little under small translations and under rotation in place; they
seed the partial matching of a scan against a map. The second moment about an axis through
the centre of gravity at angle ψ is f(ψ) = Σdᵢ² with dᵢ = ((yᵢ − y_s) − tan ψ (xᵢ − x_s)) cos ψ
(5.27–5.36); the printed (5.35) has "− y_s − tan ψ·x_s" where "− y_s + tan ψ·x_s" follows from
(5.28). In centred sums, f(ψ) = Syy cos²ψ − 2 Sxy sin ψ cos ψ + Sxx sin²ψ, whose extremes
are the eigenvalues of [[Sxx, Sxy], [Sxy, Syy]]; f is smallest along ψ_min = ½ atan2(2Sxy,
Sxx − Syy). The book does not say whether the ellipse's axis length is f or √f: both ratios
are given.

>>> pts = np.array([(2, 0), (-2, 0), (0, 1), (0, -1), (1, 0.5), (-1, -0.5)])
>>> e = inertia_ellipse(pts)
>>> round(e.f_min, 6), round(math.degrees(e.direction), 6), round(e.f_max, 6)
(2.368956, 7.465709, 10.131044)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray


def _points(points: ArrayLike) -> NDArray[np.float64]:
    array = np.asarray(points, dtype=float)
    if array.ndim != 2 or array.shape[1] != 2 or len(array) == 0:
        raise ValueError(f"need a non-empty (n, 2) array of points, got shape {array.shape}")
    return array


def centre_of_gravity(points: ArrayLike) -> tuple[float, float]:
    """(x_s, y_s) = (1/N)(Σxᵢ, Σyᵢ) (5.25–5.26) [m].

    Args:
        points: (n, 2) points [m].

    Returns:
        the centre of gravity [m].

    >>> centre_of_gravity([(0, 0), (2, 0), (1, 3)])
    (1.0, 1.0)
    """
    centre = _points(points).mean(axis=0)
    return float(centre[0]), float(centre[1])


def moment(points: ArrayLike, p: int, q: int) -> float:
    """Generalised moment M_pq = (1/N) Σ xᵢᵖ yᵢ^q [m^(p+q)].

    Args:
        points: (n, 2) points [m].
        p: power of x.
        q: power of y.

    Returns:
        the moment.

    >>> moment([(1, 2), (3, 4)], 1, 1)
    7.0
    """
    array = _points(points)
    return float(np.mean(array[:, 0] ** p * array[:, 1] ** q))


def axis_distances(points: ArrayLike, angle: float) -> NDArray[np.float64]:
    """dᵢ = ((yᵢ − y_s) − tan ψ (xᵢ − x_s)) cos ψ, the distances from the axis at ψ (5.28).

    Written as (yᵢ − y_s) cos ψ − (xᵢ − x_s) sin ψ, which also holds for ψ = 90°.

    Args:
        points: (n, 2) points [m].
        angle: ψ, the axis direction through the centre of gravity [rad].

    Returns:
        (n,) signed distances [m].

    >>> axis_distances([(0, 1), (0, -1)], 0.0).tolist()
    [1.0, -1.0]
    """
    array = _points(points)
    centre = array.mean(axis=0)
    return ((array[:, 1] - centre[1]) * math.cos(angle)
            - (array[:, 0] - centre[0]) * math.sin(angle))


def second_moment(points: ArrayLike, angle: float) -> float:
    """f(ψ) = Σdᵢ², the second moment about the axis at ψ through the centre (5.27) [m²].

    Args:
        points: (n, 2) points [m].
        angle: ψ [rad].

    Returns:
        f(ψ) [m²].

    >>> pts = [(2, 0), (-2, 0), (0, 1), (0, -1), (1, 0.5), (-1, -0.5)]
    >>> [round(second_moment(pts, math.radians(a)), 6) for a in (0, 45, 90, 135)]
    [2.5, 5.25, 10.0, 7.25]
    """
    return float(np.sum(axis_distances(points, angle) ** 2))


@dataclass(frozen=True)
class InertiaEllipse:
    """Extremes of the second moment f(ψ).

    Attributes:
        f_min: smallest f, along the main axis [m²].
        f_max: largest f, across it [m²].
        direction: ψ_min in (−π/2, π/2], the main axis [rad].
    """

    f_min: float
    f_max: float
    direction: float

    @property
    def ratio(self) -> float:
        """f_min/f_max (1 for a round cloud) [1]."""
        return self.f_min / self.f_max if self.f_max > 0.0 else 1.0

    @property
    def axis_ratio(self) -> float:
        """√(f_min/f_max), the ratio if the axis length is read as √f [1]."""
        return math.sqrt(self.ratio)


def inertia_ellipse(points: ArrayLike) -> InertiaEllipse:
    """The extremes of f(ψ): eigenvalues of the centred scatter matrix, and the main axis.

    Args:
        points: (n, 2) points [m].

    Returns:
        the ellipse.

    >>> e = inertia_ellipse([(2, 0), (-2, 0), (0, 1), (0, -1), (1, 0.5), (-1, -0.5)])
    >>> round(e.ratio, 6), round(e.axis_ratio, 6)
    (0.233831, 0.483561)
    """
    array = _points(points)
    centred = array - array.mean(axis=0)
    sxx, syy = float(centred[:, 0] @ centred[:, 0]), float(centred[:, 1] @ centred[:, 1])
    sxy = float(centred[:, 0] @ centred[:, 1])
    mean, half = 0.5 * (sxx + syy), math.hypot(0.5 * (sxx - syy), sxy)
    direction = 0.5 * math.atan2(2.0 * sxy, sxx - syy)
    if direction <= -math.pi / 2:
        direction += math.pi
    return InertiaEllipse(mean - half, mean + half, direction)


def smoothed_distances(points: ArrayLike, angle: float, steepness: float) -> NDArray[np.float64]:
    """Robust distances dᵢ / (1 + exp(α(|dᵢ| − d₀)/d₀)) that damp far points (5.37–5.38).

    d₀ is the mean distance of the points from the centre of gravity; the book's exponent
    uses dᵢ, here |dᵢ| so that points on either side are damped alike, the sign kept.

    Args:
        points: (n, 2) points [m].
        angle: ψ of the axis [rad].
        steepness: α of the sigmoid [1].

    Returns:
        (n,) smoothed signed distances [m].

    >>> pts = [(2, 0), (-2, 0), (0, 1), (0, -1), (1, 0.5), (-1, -0.5)]
    >>> smoothed_distances(pts, 0.0, 4.0).round(6).tolist()
    [0.0, 0.0, 0.747626, -0.747626, 0.463551, -0.463551]
    """
    array = _points(points)
    centred = array - array.mean(axis=0)
    mean_distance = float(np.mean(np.hypot(centred[:, 0], centred[:, 1])))
    d = axis_distances(array, angle)
    if mean_distance == 0.0:
        return d
    return d / (1.0 + np.exp(steepness * (np.abs(d) - mean_distance) / mean_distance))

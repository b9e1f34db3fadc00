"""Uncertainty of poses and landmarks: covariance ellipses and the range–bearing model (§6.3.1).

An odometry pose d̂ with error d̃ has the mean error μ = E[d − d̂] (6.33) and the covariance
σ² = E[(d − d̂)(d − d̂)ᵀ] (6.34); its position part is drawn as an ellipse whose semi-axes are
the square roots of the covariance's eigenvalues along their eigenvectors (Fig. 6.14). A range
sensor with a small bearing error σ_b and a range error σ_r puts a landmark at
μ = s + r·(cos(ψ + b), sin(ψ + b)) with Σ = G R Gᵀ, G = ∂μ/∂(r, b), R = diag(σ_r², σ_b²)
(6.47): an ellipse of semi-axes σ_r along the line of sight and r·σ_b across it (Fig. 6.15).

>>> cov = range_bearing_covariance(29.34, 0.75, 0.1, math.radians(1.0))
>>> [round(v, 5) for v in covariance_ellipse(cov)[:2]]
[0.51208, 0.1]
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray


def range_bearing_jacobian(distance: float, direction: float) -> NDArray[np.float64]:
    """G = ∂(r cos a, r sin a)/∂(r, a), a the world direction of the line of sight (6.47).

    Args:
        distance: range r [m].
        direction: a = heading + bearing [rad].

    Returns:
        (2, 2) [[cos a, −r sin a], [sin a, r cos a]] (column 1 [1], column 2 [m/rad]).

    >>> range_bearing_jacobian(2.0, 0.0).tolist()
    [[1.0, -0.0], [0.0, 2.0]]
    """
    c, s = math.cos(direction), math.sin(direction)
    return np.array([[c, -distance * s], [s, distance * c]])


def range_bearing_covariance(distance: float, direction: float, range_sigma: float,
                             bearing_sigma: float) -> NDArray[np.float64]:
    """Σ = G R Gᵀ of a point seen at (r, a), R = diag(σ_r², σ_b²) (6.47).

    Args:
        distance: range r [m].
        direction: world direction a of the line of sight [rad].
        range_sigma: σ_r [m].
        bearing_sigma: σ_b [rad].

    Returns:
        (2, 2) covariance [m²].

    >>> range_bearing_covariance(1.0, 0.0, 0.1, 0.2).round(12).tolist()
    [[0.01, 0.0], [0.0, 0.04]]
    """
    g = range_bearing_jacobian(distance, direction)
    return g @ np.diag([range_sigma ** 2, bearing_sigma ** 2]) @ g.T


def covariance_ellipse(covariance: ArrayLike, scale: float = 1.0) -> tuple[float, float, float]:
    """Semi-axes and orientation of the ellipse xᵀ Σ⁻¹ x = scale² of a 2-D covariance.

    Args:
        covariance: (2, 2) symmetric positive semi-definite Σ [m²].
        scale: how many standard deviations the ellipse spans [1].

    Returns:
        (major semi-axis [m], minor semi-axis [m], direction of the major axis in (−π/2, π/2]
        [rad]).

    >>> major, minor, angle = covariance_ellipse([[0.13, -0.13], [-0.13, 0.14]])
    >>> round(major ** 2, 6), round(minor ** 2, 6), round(math.degrees(angle) % 180, 1)
    (0.265096, 0.004904, 133.9)
    """
    sigma = np.asarray(covariance, dtype=float)
    values, vectors = np.linalg.eigh(0.5 * (sigma + sigma.T))
    values = np.clip(values, 0.0, None)
    angle = math.atan2(float(vectors[1, 1]), float(vectors[0, 1]))
    if angle <= -math.pi / 2:
        angle += math.pi
    elif angle > math.pi / 2:
        angle -= math.pi
    return (scale * math.sqrt(float(values[1])), scale * math.sqrt(float(values[0])), angle)


def covariance_eigenvalues(covariance: ArrayLike) -> tuple[float, float]:
    """The eigenvalues of a 2-D covariance, smaller first [m²].

    >>> covariance_eigenvalues([[2.0, 0.0], [0.0, 1.0]])
    (1.0, 2.0)
    """
    values = np.linalg.eigvalsh(np.asarray(covariance, dtype=float))
    return float(values[0]), float(values[1])

"""Edges and discontinuities in a laser scan: landmark candidates (§4.4.2, L11).

The book asks for range jumps (r_{i−1} − rᵢ) ≫ (rᵢ − r_{i+1}) and sudden changes of the
pairwise line angle, without quantifying "≫". Here a range edge is a second difference
|r_{i−1} − 2rᵢ + r_{i+1}| above a threshold, and a corner is a change of the line direction
(through points k beams apart) above an angle threshold.

>>> range_edges(np.array([2, 2, 2, 2, 1, 1, 1, 2, 2, 2.0]), 0.5)
array([3, 4, 6, 7])
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray


def range_edges(ranges: NDArray[np.float64], threshold: float) -> NDArray[np.int_]:
    """Indices i with |r_{i−1} − 2rᵢ + r_{i+1}| > threshold (both sides of each jump).

    Args:
        ranges: ranges rᵢ in beam order [m].
        threshold: τ_r [m].

    Returns:
        sorted indices of the flagged beams.

    >>> range_edges(np.array([1.0, 1.0, 1.1, 1.2]), 0.5)
    array([], dtype=int64)
    """
    second = np.abs(ranges[:-2] - 2.0 * ranges[1:-1] + ranges[2:])
    return np.flatnonzero(second > threshold) + 1


def angle_edges(points: NDArray[np.float64], step: int,
                threshold: float) -> NDArray[np.int_]:
    """Indices i where the line direction turns by more than `threshold` (corners).

    The incoming direction is that of P_{i−k}→Pᵢ and the outgoing one of Pᵢ→P_{i+k}; the
    turn is compared modulo π, as lines have no orientation here.

    Args:
        points: (n, 2) scan points in beam order [m].
        step: pair distance k in beams.
        threshold: τ_α [rad].

    Returns:
        sorted indices of the corner points.

    >>> corner = np.array([[0, 0], [1, 0], [2, 0], [2, 1], [2, 2.0]])
    >>> angle_edges(corner, 1, np.radians(30.0))
    array([2])
    """
    incoming = points[step:-step] - points[:-2 * step]
    outgoing = points[2 * step:] - points[step:-step]
    turn = (np.arctan2(outgoing[:, 1], outgoing[:, 0])
            - np.arctan2(incoming[:, 1], incoming[:, 0]))
    turn = np.abs(np.remainder(turn + math.pi / 2, math.pi) - math.pi / 2)
    return np.flatnonzero(turn > threshold) + step

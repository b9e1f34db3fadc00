"""Wall direction by angle histogram, room alignment and the box feature (§4.4.2, L9–L10).

Pairs of scan points k beams apart vote, weighted by their mean range, for the direction of
the line through them (modulo π). Walls produce peaks; a rectangular room gives two peaks
π/2 apart. The histogram is circular: a wall along the x-axis votes near 0 and near π.

The book's peak estimate (4.38) weights bin *lower edges* j·δα, which biases Φ by −δα/2;
bin centres (j + ½)·δα are used here.

>>> normal = np.radians(-29.5)                # a wall 2 m away, running at 60.5°
>>> angles = np.linspace(normal - 1.2, normal + 1.2, 121)
>>> ranges = 2.0 / np.cos(angles - normal)
>>> hist = angle_histogram(ranges, angles, step=3, bin_width=np.radians(1.0))
>>> round(float(np.degrees(wall_direction(hist, np.radians(1.0)))), 6)
60.5
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray


def scan_to_points(ranges: NDArray[np.float64], angles: NDArray[np.float64],
                   out: NDArray[np.float64] | None = None) -> NDArray[np.float64]:
    """Polar scan to Cartesian points, xᵢ = rᵢ cos φᵢ, yᵢ = rᵢ sin φᵢ (4.34–4.35).

    Args:
        ranges: ranges rᵢ [m].
        angles: beam angles φᵢ, CCW positive from the x-axis [rad].
        out: optional preallocated (n, 2) array.

    Returns:
        (n, 2) points [m].

    >>> scan_to_points(np.array([2.0]), np.array([np.pi / 2])).round(12)
    array([[0., 2.]])
    """
    if out is None:
        out = np.empty((len(ranges), 2))
    np.multiply(ranges, np.cos(angles), out=out[:, 0])
    np.multiply(ranges, np.sin(angles), out=out[:, 1])
    return out


def angle_histogram(ranges: NDArray[np.float64], angles: NDArray[np.float64], step: int,
                    bin_width: float) -> NDArray[np.float64]:
    """Range-weighted histogram of pairwise line angles modulo π (4.36–4.39).

    Args:
        ranges: ranges rᵢ [m]; non-finite ranges (no echo) are skipped.
        angles: beam angles φᵢ [rad].
        step: pair distance k in beams (3…5 smooths range noise).
        bin_width: δα, preferably the scanner's angular resolution [rad]; π/δα is rounded
            to a whole number of bins.

    Returns:
        the votes nⱼ of the bins [jδα, (j+1)δα), j = 0 … round(π/δα) − 1 [m].

    >>> h = angle_histogram(np.array([1.0, 1.0]), np.array([0.0, np.pi / 2]), 1, np.pi / 4)
    >>> h
    array([0., 0., 0., 1.])
    """
    bins = max(1, round(math.pi / bin_width))
    points = scan_to_points(ranges, angles)
    dx = points[:-step, 0] - points[step:, 0]
    dy = points[:-step, 1] - points[step:, 1]
    weights = 0.5 * (ranges[:-step] + ranges[step:])
    valid = np.isfinite(dx) & np.isfinite(dy) & ((dx != 0.0) | (dy != 0.0))
    line_angles = np.mod(np.arctan2(dy[valid], dx[valid]), math.pi)
    index = np.floor(line_angles / (math.pi / bins)).astype(int) % bins
    return np.bincount(index, weights=weights[valid], minlength=bins).astype(float)


def wall_direction(histogram: NDArray[np.float64], bin_width: float,
                   half_window: int = 2) -> float:
    """Direction Φ of the strongest peak, weighted mean of bin centres around it (4.38).

    The window wraps around the circular histogram, so a peak at 0 ≡ π is not split.

    Args:
        histogram: votes nⱼ from `angle_histogram`.
        bin_width: δα used to build it [rad] (the exact width is π / len(histogram)).
        half_window: bins taken on each side of the peak.

    Returns:
        Φ in [0, π) [rad].

    >>> h = np.zeros(180); h[[179, 0]] = 1.0
    >>> round(float(np.degrees(wall_direction(h, np.radians(1.0)))), 6)
    0.0
    """
    bins = len(histogram)
    width = math.pi / bins
    peak = int(np.argmax(histogram))
    offsets = np.arange(-half_window, half_window + 1)
    votes = histogram[(peak + offsets) % bins]
    centre = (peak + offsets + 0.5) * width
    return float(np.mod(np.dot(votes, centre) / votes.sum(), math.pi))


def heading_in_room(direction: float) -> float:
    """Vehicle heading relative to the room axes, (−Φ) mod π/2 [rad] (ambiguous by π/2).

    Args:
        direction: a wall direction Φ in the vehicle frame [rad].

    Returns:
        the heading in [0, π/2) [rad].

    >>> round(float(np.degrees(heading_in_room(np.radians(154.5)))), 6)
    25.5
    """
    return float(np.mod(-direction, math.pi / 2))


def box_feature(points: NDArray[np.float64], direction: float, bin_width: float,
                min_separation: float = 0.5) -> tuple[float, float]:
    """Room dimensions from the aligned point cloud (the rotation-invariant "box", L10).

    The points are rotated by −Φ so walls are axis-parallel; each axis' projection
    histogram then peaks at the two opposite walls.

    Args:
        points: (n, 2) scan points in the vehicle frame [m].
        direction: wall direction Φ [rad].
        bin_width: projection bin width [m].
        min_separation: smallest distance between the two walls of one axis [m].

    Returns:
        (extent along the aligned x-axis, extent along the aligned y-axis) [m].

    >>> s = np.linspace(-1.0, 1.0, 41)
    >>> walls = np.concatenate([np.c_[s * 3, s * 0 - 2], np.c_[s * 3, s * 0 + 2],
    ...                         np.c_[s * 0 - 3, s * 2], np.c_[s * 0 + 3, s * 2]])
    >>> tuple(round(v, 6) for v in box_feature(walls, 0.0, 0.05))
    (6.0, 4.0)
    """
    finite = points[np.all(np.isfinite(points), axis=1)]
    c, s = math.cos(direction), math.sin(direction)
    aligned_x = c * finite[:, 0] + s * finite[:, 1]
    aligned_y = -s * finite[:, 0] + c * finite[:, 1]
    return (_two_peak_distance(aligned_x, bin_width, min_separation),
            _two_peak_distance(aligned_y, bin_width, min_separation))


def _two_peak_distance(values: NDArray[np.float64], bin_width: float,
                       min_separation: float) -> float:
    # bins are centred on multiples of bin_width, so symmetric walls fall into bin centres
    index = np.floor(values / bin_width + 0.5).astype(int)
    low = int(index.min())
    counts = np.bincount(index - low)
    first = int(np.argmax(counts))
    far = np.abs(np.arange(len(counts)) - first) * bin_width >= min_separation
    if not far.any():
        return 0.0
    second = int(np.argmax(np.where(far, counts, -1)))
    return abs(second - first) * bin_width

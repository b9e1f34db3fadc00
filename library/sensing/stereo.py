"""Stereo triangulation in canonical (rectified, parallel) geometry (book §3.5.3, eqs. 3.13–3.21).

Head frame: origin midway between the cameras, x forward along the optical axes, y left, z up;
the left camera sits at y = +b/2, the right one at y = −b/2. Image coordinates have their origin
at the image centre, x to the right and y up, in the units of the focal length f (usually
pixels). With disparity d = x_l − x_r (left image as reference):
x = b·f/d, y = −(b/2)(x_l + x_r)/d, z = y_l·b/d.
"""

from __future__ import annotations

import numpy as np


def depth_from_disparity(disparity: float | np.ndarray, baseline: float,
                         focal_length: float) -> float | np.ndarray:
    """Depth along the optical axis, x = b·f/d (eq. 3.17).

    Args:
        disparity: d = x_l − x_r [px]; 0 is a point at infinity, negative is invalid.
        baseline: b, camera separation [m].
        focal_length: f [px].

    Returns:
        Depth [m]; +inf for d = 0 and NaN for d < 0.

    >>> depth_from_disparity(10.0, 0.12, 500.0)
    6.0
    """
    d = np.asarray(disparity, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        depth = np.where(d >= 0.0, baseline * focal_length / d, np.nan)
    return float(depth) if depth.ndim == 0 else depth


def triangulate(left_x: float, right_x: float, left_y: float, baseline: float,
                focal_length: float) -> tuple[float, float, float]:
    """3D point in the head frame from a matched pair (eqs. 3.17, 3.20, 3.21).

    Args:
        left_x: x_l, horizontal image coordinate in the left image (centre origin, right) [px].
        right_x: x_r, the same in the right image [px].
        left_y: y_l, vertical image coordinate in the left image (centre origin, up) [px].
        baseline: b [m].
        focal_length: f [px].

    Returns:
        (x, y, z) [m].

    >>> [round(v, 12) for v in triangulate(0.0, -10.0, -10.0, 0.2, 100.0)]
    [2.0, 0.1, -0.2]
    """
    disparity = left_x - right_x
    if disparity <= 0.0:
        raise ValueError("disparity must be positive for a finite point")
    x = baseline * focal_length / disparity
    y = -0.5 * baseline * (left_x + right_x) / disparity
    z = left_y * baseline / disparity
    return x, y, z


def project(point: tuple[float, float, float], baseline: float,
            focal_length: float) -> tuple[float, float, float]:
    """Image coordinates of a head-frame point in both cameras (eqs. 3.13, 3.14, 3.18).

    Args:
        point: (x, y, z) in the head frame, x > 0 [m].
        baseline: b [m].
        focal_length: f [px].

    Returns:
        (x_l, x_r, y_l) [px]; y_r equals y_l.

    >>> [round(v, 12) for v in project((1.0, 0.0, 0.05), 0.2, 100.0)]
    [10.0, -10.0, 5.0]
    """
    x, y, z = point
    left_x = focal_length * (0.5 * baseline - y) / x
    right_x = -focal_length * (0.5 * baseline + y) / x
    return left_x, right_x, focal_length * z / x


def depth_error(depth: float, disparity_error: float, baseline: float,
                focal_length: float) -> float:
    """First-order depth uncertainty, Δx ≈ x²·Δd/(b·f).

    Args:
        depth: x [m].
        disparity_error: Δd [px].
        baseline: b [m].
        focal_length: f [px].

    Returns:
        Δx [m].

    >>> round(depth_error(6.0, 1.0, 0.12, 500.0), 12)
    0.6
    """
    return depth * depth * disparity_error / (baseline * focal_length)


def pixel_to_centred(column: float, row: float, width: int,
                     height: int) -> tuple[float, float]:
    """Convert pixel indices (row grows downward) to the book's centred, y-up coordinates.

    Args:
        column: pixel column, 0 at the left edge [px].
        row: pixel row, 0 at the top edge [px].
        width: image width [px].
        height: image height [px].

    Returns:
        (x, y) with origin at the image centre, x right, y up [px].

    >>> pixel_to_centred(0.0, 0.0, 640, 480)
    (-319.5, 239.5)
    """
    return column - 0.5 * (width - 1), 0.5 * (height - 1) - row

"""Window-based dense stereo matching along rectified rows (book §3.5.3).

For each pixel of the left (reference) image, windows of the right image shifted left by each
candidate disparity d are compared with the left window; the disparity with the smallest SAD
(or SSD) wins. Pixels whose windows leave the image read as invalid (−1).
"""

from __future__ import annotations

import numpy as np


def matching_costs(left: np.ndarray, right: np.ndarray, max_disparity: int,
                   half_width: int, half_height: int = 0, measure: str = "sad") -> np.ndarray:
    """Window costs for every pixel and candidate disparity.

    Args:
        left: reference image, shape (rows, columns) [grey value].
        right: right image of the same shape [grey value].
        max_disparity: largest disparity tried; candidates are 0 … max_disparity [px].
        half_width: horizontal half size of the window (width 2·half_width + 1) [px].
        half_height: vertical half size of the window [px].
        measure: "sad" (sum of absolute differences) or "ssd" (sum of squared differences).

    Returns:
        Costs of shape (max_disparity + 1, rows, columns); inf where the window or its
        shifted counterpart leaves the image.

    >>> left = np.array([[5, 9, 2, 7, 3, 8, 1, 6, 4, 0, 9, 3, 7, 2, 8, 5]], dtype=float)
    >>> right = np.concatenate([left[:, 2:], np.zeros((1, 2))], axis=1)
    >>> matching_costs(left, right, 4, 1)[:, 0, 6].tolist()
    [11.0, 14.0, 0.0, 17.0, 5.0]
    """
    if measure not in ("sad", "ssd"):
        raise ValueError("measure must be 'sad' or 'ssd'")
    left = np.asarray(left, dtype=float)
    right = np.asarray(right, dtype=float)
    rows, columns = left.shape
    size = (2 * half_height + 1, 2 * half_width + 1)
    area = size[0] * size[1]
    from scipy.ndimage import uniform_filter

    costs = np.full((max_disparity + 1, rows, columns), np.inf)
    difference = np.zeros_like(left)
    for d in range(max_disparity + 1):
        difference[:, d:] = left[:, d:] - right[:, : columns - d]
        difference[:, :d] = 0.0
        pointwise = np.abs(difference) if measure == "sad" else difference * difference
        summed = uniform_filter(pointwise, size=size, mode="constant") * area
        first = d + half_width
        top, bottom = half_height, rows - half_height
        if first < columns - half_width and top < bottom:
            costs[d, top:bottom, first: columns - half_width] = \
                np.round(summed[top:bottom, first: columns - half_width], 9)
    return costs


def disparity_map(left: np.ndarray, right: np.ndarray, max_disparity: int, half_width: int,
                  half_height: int = 0, measure: str = "sad") -> np.ndarray:
    """Winner-takes-all disparity for every pixel.

    Args:
        left: reference image, shape (rows, columns) [grey value].
        right: right image [grey value].
        max_disparity: largest disparity tried [px].
        half_width: horizontal window half size [px].
        half_height: vertical window half size [px].
        measure: "sad" or "ssd".

    Returns:
        Integer disparities [px], −1 where no candidate window fits.

    >>> left = np.array([[5, 9, 2, 7, 3, 8, 1, 6, 4, 0, 9, 3, 7, 2, 8, 5]], dtype=float)
    >>> right = np.concatenate([left[:, 2:], np.zeros((1, 2))], axis=1)
    >>> disparity_map(left, right, 4, 1)[0, 5:14].tolist()
    [2, 2, 2, 2, 2, 2, 2, 2, 2]
    """
    costs = matching_costs(left, right, max_disparity, half_width, half_height, measure)
    best = np.argmin(costs, axis=0)
    best[~np.isfinite(costs.min(axis=0))] = -1
    return best

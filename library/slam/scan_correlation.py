"""Correlation of laser scans: rotation by angle, translation by point histograms (§6.2.1).

The book's eqs. 6.1–6.15.

Two scans, one from P0 = (x0, y0, ψ0) and one from a nearby unknown pose P1:

1. **rotation**: the angle histograms N_{k,0}, N_{k,1} of both scans (K bins of δα), less their
   means (6.1–6.2, the book says "median" but means the mean), are cross-correlated circularly,
   R(m) = 1/(2K) Σₖ (N_{k,0} − N̄₀)(N_{(k−m) mod K,1} − N̄₁) (6.3). The dominant peak, bounded by
   its zero crossings m_l, m_r, is refined by its centre of gravity
   m_a = Σ R(m)·m / Σ R(m) (6.4): Δα = m_a·δα, ψ1 = ψ0 + Δα;
2. **main direction**: both scans are turned into the frame of scan 0: x = r cos(φ − γ0),
   y = r sin(φ − γ0) for scan 0 (6.5–6.6) and, for scan 1, the angle **φ − γ0 + Δα**. The book
   prints φ − (γ0 + Δα) in (6.7–6.8), which with (6.3) and ψ1 = ψ0 + Δα turns scan 1 the wrong
   way (it would need Δα as the scene's apparent turn, the opposite of the robot's);
3. **translation**: histograms of the x and of the y coordinates (bins nδx ≤ v < (n+1)δx,
   n = −N … N−1), less their means, are correlated, Q(m) = 1/(2P) Σₙ (h_{0,n} − h̄₀)(h_{1,n−m} −
   h̄₁) (6.9–6.14); their maxima m_x, m_y give Δx = m_x δx, Δy = m_y δx in the frame of P0 (6.15).

A rectangular room's angle histogram (taken modulo π) also peaks a quarter turn away, so the
rotation search is limited to |m|·δα below `max_rotation`. Point histograms work when the
walls are parallel to the axes after step 2; bin aliasing can shift a result by one bin.

>>> h0 = np.array([0.0, 4.0, 1.0, 0.0, 0.0, 0.0])
>>> lags, values = circular_correlation(h0, np.roll(h0, -2))
>>> int(lags[np.argmax(values)])
2
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ib2c.library.localization.angle_histogram import scan_to_points


def cyclic_angle_histogram(ranges: NDArray[np.float64], angles: NDArray[np.float64], step: int,
                           bin_width: float, period: float = math.pi) -> NDArray[np.float64]:
    """Angle histogram of a full scan, pairs k beams apart with a cyclic index (§4.4.2, A9).

    The line through points i and (i + k) mod n votes, weighted by (rᵢ + r_{i+k})/2, for its
    direction modulo `period`; beams without a finite range do not vote.

    Args:
        ranges: ranges rᵢ of a 360° scan [m].
        angles: beam angles φᵢ [rad].
        step: pair distance k [beams].
        bin_width: δα [rad]; period/δα is rounded to a whole number of bins.
        period: π (a line's direction) or 2π [rad].

    Returns:
        votes of the bins [jδα, (j+1)δα) [m].

    >>> cyclic_angle_histogram(np.ones(4), np.radians([0.0, 90.0, 180.0, 270.0]), 1,
    ...                        math.pi / 3).tolist()
    [2.0, 0.0, 2.0]
    """
    bins = max(1, round(period / bin_width))
    points = scan_to_points(ranges, angles)
    partner = np.roll(points, -step, axis=0)
    delta = partner - points
    weights = 0.5 * (ranges + np.roll(ranges, -step))
    valid = np.all(np.isfinite(delta), axis=1) & np.any(delta != 0.0, axis=1)
    line = np.mod(np.arctan2(delta[valid, 1], delta[valid, 0]), period)
    index = np.floor(line / (period / bins)).astype(int) % bins
    return np.bincount(index, weights=weights[valid], minlength=bins).astype(float)


def circular_correlation(first: NDArray[np.float64], second: NDArray[np.float64]
                         ) -> tuple[NDArray[np.int_], NDArray[np.float64]]:
    """R(m) = 1/(2K) Σₖ (aₖ − ā)(b_{(k−m) mod K} − b̄) for the signed lags −K/2 ≤ m < K/2 (6.3).

    Args:
        first: histogram a of K bins.
        second: histogram b of K bins.

    Returns:
        (lags m, R(m)).

    >>> lags, values = circular_correlation(np.array([1.0, 0, 0, 0]), np.array([0, 1.0, 0, 0]))
    >>> lags.tolist(), values.round(4).tolist()
    ([-2, -1, 0, 1], [-0.0312, 0.0938, -0.0312, -0.0312])
    """
    count = len(first)
    a = first - first.mean()
    b = second - second.mean()
    lags = np.arange(-(count // 2), count - count // 2)
    # row m holds b_{(k−m) mod K}
    index = (np.arange(count)[None, :] - lags[:, None]) % count
    return lags, (b[index] @ a) / (2.0 * count)


def peak_centre(lags: NDArray[np.int_], values: NDArray[np.float64], max_lag: float = math.inf,
                circular: bool = True) -> float:
    """Centre of gravity of the dominant peak between its zero crossings (6.4).

    Args:
        lags: signed lags m, consecutive.
        values: R(m).
        max_lag: only peaks with |m| < max_lag are searched.
        circular: the lags wrap round (an angle histogram); else the peak stops at the ends.

    Returns:
        m_a = Σ_{m_l}^{m_r} R(m)·m / Σ R(m), the positive run of R around its maximum; NaN
        when the maximum is not positive.

    >>> peak_centre(np.arange(-3, 3), np.array([-1.0, -1.0, 1.0, 3.0, 0.0, -2.0]))
    -0.25
    """
    inside = np.abs(lags) < max_lag
    peak = int(np.flatnonzero(inside)[np.argmax(values[inside])])
    count = len(values)
    run = [peak]
    for direction in (-1, 1):
        at = peak
        for _ in range(count - 1):
            nxt = at + direction
            if not circular and not 0 <= nxt < count:
                break
            nxt %= count
            if values[nxt] <= 0.0 or nxt == peak:
                break
            run.append(nxt)
            at = nxt
    # lags continue past the wrap, so a peak at ±K/2 keeps its sign
    unwrapped = np.array([lags[peak] + ((k - peak + count // 2) % count - count // 2)
                          for k in run])
    weights = values[np.array(run)]
    total = float(weights.sum())
    if not total > 0.0:  # no positive peak: the histograms are flat or empty
        return math.nan
    return float(np.dot(weights, unwrapped)) / total


def main_direction_points(ranges: NDArray[np.float64], angles: NDArray[np.float64],
                          reference_heading: float, rotation: float = 0.0
                          ) -> NDArray[np.float64]:
    """Scan points turned into the main direction: angle φ − γ0 + Δα (6.5–6.8 corrected).

    Args:
        ranges: ranges r [m].
        angles: beam angles φ [rad].
        reference_heading: γ0 = ψ0 [rad].
        rotation: Δα of this scan relative to scan 0 (0 for scan 0) [rad].

    Returns:
        (n, 2) points [m].

    >>> main_direction_points(np.array([1.0]), np.array([0.0]), 0.0, math.pi / 2).round(12)
    array([[0., 1.]])
    """
    return scan_to_points(ranges, angles - reference_heading + rotation)


def point_histogram(values: NDArray[np.float64], bin_width: float, half_bins: int
                    ) -> NDArray[np.float64]:
    """Counts of the bins nδx ≤ v < (n+1)δx, n = −N … N−1 (6.9–6.12); others are dropped.

    Args:
        values: coordinates v [m]; non-finite ones are dropped.
        bin_width: δx [m].
        half_bins: N.

    Returns:
        (2N,) counts, bin n at index n + N.

    >>> point_histogram(np.array([-0.1, 0.05, 0.07, 9.0]), 0.06, 2).tolist()
    [1.0, 0.0, 1.0, 1.0]
    """
    finite = values[np.isfinite(values)]
    index = np.floor(finite / bin_width).astype(int) + half_bins
    index = index[(index >= 0) & (index < 2 * half_bins)]
    return np.bincount(index, minlength=2 * half_bins).astype(float)


def shift_correlation(first: NDArray[np.float64], second: NDArray[np.float64], max_shift: int,
                      half_range: int) -> tuple[NDArray[np.int_], NDArray[np.float64]]:
    """Q(m) = 1/(2P) Σₙ (aₙ − ā)(b_{n−m} − b̄), −max_shift ≤ m ≤ max_shift (6.13–6.14).

    The sum runs over the bins where both histograms are defined; with 2N bins and data within
    ±P of the centre, shifts |m| < N − P stay inside.

    Args:
        first: histogram a of 2N bins.
        second: histogram b of 2N bins.
        max_shift: largest |m|.
        half_range: P, the maximum range in bins.

    Returns:
        (shifts m, Q(m)).

    >>> lags, values = shift_correlation(np.array([0, 0, 1.0, 0]), np.array([0, 1.0, 0, 0]), 1, 1)
    >>> int(lags[np.argmax(values)])
    1
    """
    a = first - first.mean()
    b = second - second.mean()
    count = len(a)
    shifts = np.arange(-max_shift, max_shift + 1)
    values = np.empty(len(shifts))
    for k, shift in enumerate(shifts):
        m = int(shift)
        low, high = max(0, m), min(count, count + m)
        values[k] = float(np.dot(a[low:high], b[low - m:high - m])) / (2.0 * half_range)
    return shifts, values


@dataclass(frozen=True)
class ScanCorrelation:
    """The outcome of `correlate_scans`.

    Attributes:
        rotation: Δα, the turn of P1 relative to P0 [rad].
        rotation_lag: the refined lag m_a [bins].
        peak_lag: the lag of R's maximum [bins].
        shift_x: m_x [bins].
        shift_y: m_y [bins].
        x: Δx in the frame of P0 [m].
        y: Δy in the frame of P0 [m].
    """

    rotation: float
    rotation_lag: float
    peak_lag: int
    shift_x: int
    shift_y: int
    x: float
    y: float


def correlate_scans(ranges_0: NDArray[np.float64], angles_0: NDArray[np.float64],
                    ranges_1: NDArray[np.float64], angles_1: NDArray[np.float64], *,
                    reference_heading: float = 0.0, step: int = 4,
                    angle_bin: float = math.radians(1.0),
                    max_rotation: float = math.radians(45.0), point_bin: float = 0.06,
                    half_range: int = 100, max_shift: int = 30) -> ScanCorrelation:
    """Rotation and translation of scan 1 against scan 0 by the book's correlations (§6.2.1).

    Args:
        ranges_0: ranges of the scan at P0 [m].
        angles_0: its beam angles [rad].
        ranges_1: ranges of the scan at P1 [m].
        angles_1: its beam angles [rad].
        reference_heading: γ0 = ψ0 [rad].
        step: pair distance k of the angle histograms [beams].
        angle_bin: δα [rad].
        max_rotation: the rotation searched, |Δα| < this [rad].
        point_bin: δx, best the scanner's range resolution [m].
        half_range: P, the maximum range in bins; the histograms have N = 2P.
        max_shift: largest |m| of the point histograms [bins].

    Returns:
        Δα, Δx, Δy and the lags found.
    """
    period = math.pi
    h0 = cyclic_angle_histogram(ranges_0, angles_0, step, angle_bin, period)
    h1 = cyclic_angle_histogram(ranges_1, angles_1, step, angle_bin, period)
    width = period / len(h0)
    lags, values = circular_correlation(h0, h1)
    inside = np.abs(lags) * width < max_rotation
    peak = int(lags[inside][np.argmax(values[inside])])
    centre = peak_centre(lags, values, max_rotation / width)
    rotation = centre * width
    points_0 = main_direction_points(ranges_0, angles_0, reference_heading)
    points_1 = main_direction_points(ranges_1, angles_1, reference_heading, rotation)
    shifts = []
    for axis in (0, 1):
        a = point_histogram(points_0[:, axis], point_bin, 2 * half_range)
        b = point_histogram(points_1[:, axis], point_bin, 2 * half_range)
        lag, q = shift_correlation(a, b, max_shift, half_range)
        shifts.append(int(lag[np.argmax(q)]))
    return ScanCorrelation(rotation, centre, peak, shifts[0], shifts[1],
                           shifts[0] * point_bin, shifts[1] * point_bin)

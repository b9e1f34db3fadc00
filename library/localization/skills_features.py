"""Scan feature modules for networks: wall direction, box feature, wall line and edges.

Laser features of the book (§4.4.2, catalogue L9–L11) and the split-and-merge line fit
(§5.1.1, catalogue Appendix A, with the corrected orthogonal regression) as sensing modules
that take a range scan. The scan conventions are those of `ib2c.library.sensing.skills_scan`
(beam directions from first_angle, angle_increment and the mount pose); here a beam is a point
only when its range is measured and finite (≥ 0, not +inf): pᵢ = mount + rᵢ·(cos φᵢ, sin φᵢ)
in the body frame. A range at or beyond the param max_range (default +inf: none) is "no echo"
too: scanners that report a miss as their maximum range would otherwise put a false arc of
points there. Every feature is NaN when the scan holds too little to find it.

Each module works in buffers preallocated from the number of beams (the same capacities as the
C++ classes of `ib2c/skills/feature_modules.hpp`) and repeats the C++ loops operation for
operation, sums in the same order. Whole-number params (step, half_window, min_points) drop
their fractional part.

>>> beams = 61
>>> angles = [-0.6 + 0.02 * i for i in range(beams)]
>>> scan = np.array([2.0 / math.cos(a) for a in angles])   # a wall 2 m ahead
>>> wall = WallLine({"beams": beams, "first_angle": -0.6, "angle_increment": 0.02})
>>> out = [0.0] * 4
>>> wall.step([scan], 0.02, out); [round(v, 9) for v in out]
[2.0, 1.570796327, 2.736547233, 1.0]
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

import numpy as np
from numpy.typing import NDArray

from ib2c.library.localization.angle_histogram import heading_in_room
from ib2c.library.localization.scan_points import FEATURE_SCAN_PARAMS as FEATURE_SCAN_PARAMS
from ib2c.library.localization.scan_points import ScanPoints as ScanPoints
from ib2c.library.localization.scan_points import _whole
from ib2c.library.registry import register
from ib2c.library.sensing.skills_scan import (
    BEAMS,
    RANGES_DOC,
    floor_mod,
)
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import Module

_MODULE = "ib2c.library.localization.skills_features"
_HEADER = "ib2c/skills/feature_modules.hpp"
_NAN = math.nan
HALF_PI = 0.5 * math.pi
MAX_BINS = 720
"""Capacity of the angle histogram: bins of at least π/720 (0.25°)."""

_RANGES = Port("ranges", unit="m", range=(0.0, math.inf), shape=("beams",), doc=RANGES_DOC)
HISTOGRAM_PARAMS: tuple[Param, ...] = (
    Param("step", 3.0, range=(1.0, 64.0), unit="1",
          doc="k: the beams paired are k apart (3…5 smooths range noise)"),
    Param("bin_width", math.pi / 180.0, range=(math.pi / MAX_BINS, HALF_PI), unit="rad",
          doc="δα, preferably the scanner's resolution; π/δα is rounded to whole bins"),
    Param("half_window", 2.0, range=(0.0, 32.0), unit="1",
          doc="bins on each side of the peak that the direction averages over"),
)


class WallHistogram:
    """Range-weighted angle histogram (4.36–4.39) and its peak direction (4.38, bin centres).

    Pairs of points k beams apart vote with their mean range for the direction of the line
    through them, modulo π, into round(π/δα) bins (at most 720); the direction is the
    vote-weighted mean of the bin centres (j + ½)·π/bins within half_window bins of the
    strongest bin (the first of equal ones), around the circular histogram, modulo π.

    >>> points = ScanPoints(3)
    >>> points.update(np.array([1.0, 1.0, 1.0]), 0.0, math.pi / 2, 0.0, 0.0, 0.0)
    >>> direction, support = WallHistogram().direction(points, 1, math.pi / 4, 0)
    >>> round(direction, 12), support
    (1.178097245096, 0.5)
    """

    def __init__(self) -> None:
        self.votes: list[float] = [0.0] * MAX_BINS

    def direction(self, points: ScanPoints, step: float, bin_width: float,
                  half_window: float) -> tuple[float, float]:
        """The wall direction Φ in [0, π) [rad] and the share of the votes near the peak [1].

        Args:
            points: the scan's points.
            step: k, pair distance in beams.
            bin_width: δα [rad].
            half_window: bins averaged on each side of the peak.

        Returns:
            (Φ, support); (NaN, NaN) when no pair votes.
        """
        count = points.count
        pair = _whole(step, 1, count)
        quotient = math.pi / bin_width
        if not quotient >= 1.0:
            bins = 1
        elif quotient > MAX_BINS:
            bins = MAX_BINS
        else:
            bins = round(quotient)
        width = math.pi / bins
        window = _whole(half_window, 0, (bins - 1) // 2)
        votes = self.votes
        for index in range(bins):
            votes[index] = 0.0
        total = 0.0
        x, y, ranges, valid = points.x, points.y, points.range, points.valid
        for first in range(count - pair):
            second = first + pair
            if not (valid[first] and valid[second]):
                continue
            dx = x[first] - x[second]
            dy = y[first] - y[second]
            if dx == 0.0 and dy == 0.0:
                continue
            angle = math.atan2(dy, dx) % math.pi
            index = int(math.floor(angle / width)) % bins
            weight = 0.5 * (ranges[first] + ranges[second])
            votes[index] += weight
            total += weight
        if not total > 0.0:
            return _NAN, _NAN
        peak = 0
        for index in range(1, bins):
            if votes[index] > votes[peak]:
                peak = index
        near = 0.0
        weighted = 0.0
        for offset in range(-window, window + 1):
            vote = votes[(peak + offset) % bins]
            near += vote
            weighted += vote * ((peak + offset + 0.5) * width)
        return floor_mod(weighted / near, math.pi), near / total


class _FeatureModule(Module):
    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})
        self._points = ScanPoints(int(self.params["beams"]))


@register
class WallDirection(_FeatureModule):
    """Wall direction by angle histogram and the heading in a rectangular room (L9, L10).

    >>> beams, normal = 121, math.radians(-29.5)  # a wall 2 m away, running at 60.5°
    >>> scan = np.array([2.0 / math.cos(0.02 * i - 1.2) for i in range(beams)])
    >>> module = WallDirection({"beams": beams, "first_angle": normal - 1.2,
    ...                         "angle_increment": 0.02})
    >>> out = [0.0] * 3
    >>> module.step([scan], 0.02, out); [round(math.degrees(v), 6) for v in out[:2]], out[2]
    ([60.5, 29.5], 1.0)
    """

    signature = Signature(
        name="sensing.wall_direction",
        kind=SkillKind.SENSING,
        doc="Direction of the dominant wall from the range-weighted angle histogram of "
            "point pairs k beams apart (book §4.4.2, catalogue L9, eqs. 4.34–4.39 with bin "
            "centres in 4.38) and the vehicle's heading relative to the room axes, "
            "(−Φ) mod π/2 (L10); NaN when no pair of points votes.",
        inputs=(_RANGES,),
        outputs=(
            Port("direction", unit="rad", range=(0.0, math.pi),
                 doc="Φ, direction of the dominant wall line in the body frame, modulo π"),
            Port("room_heading", unit="rad", range=(0.0, HALF_PI),
                 doc="heading relative to the room axes, (−Φ) mod π/2 (ambiguous by π/2)"),
            Port("support", unit="1", range=(0.0, 1.0),
                 doc="share of all votes within half_window bins of the peak"),
        ),
        params=FEATURE_SCAN_PARAMS + HISTOGRAM_PARAMS,
        sizes=(BEAMS,),
        python=f"{_MODULE}:WallDirection",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::WallDirectionModule",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        super().__init__(params)
        self._histogram = WallHistogram()

    def step(self, inputs: Sequence[NDArray[np.float64]], dt: float,
             outputs: MutableSequence[float]) -> None:
        """Write (direction [rad], room_heading [rad], support [1]) for input (ranges [m])."""
        p = self.params
        self._points.update_from(inputs[0], p)
        direction, support = self._histogram.direction(self._points, p["step"], p["bin_width"],
                                                       p["half_window"])
        outputs[0] = direction
        outputs[1] = heading_in_room(direction) if direction == direction else _NAN
        outputs[2] = support


def two_peak_distance(indices: NDArray[np.float64], bin_width: float,
                      min_separation: float) -> float:
    """Distance between the two strongest bins of a projection histogram, given sorted bins.

    The strongest bin is the most frequent index (the lowest of equal ones); the second is the
    most frequent among the others at least `min_separation` away (the lowest of equal ones).

    Args:
        indices: sorted bin indices ⌊v/bin_width + ½⌋ of the projected points.
        bin_width: projection bin width [m].
        min_separation: smallest distance between the two walls [m].

    Returns:
        |second − first|·bin_width [m]; NaN without points or without a second peak.

    >>> two_peak_distance(np.array([-40.0, -40.0, 0.0, 39.0, 40.0, 40.0]), 0.05, 0.5)
    4.0
    """
    count = len(indices)
    first = _NAN
    best = 0
    start = 0
    while start < count:
        end = start
        while end < count and indices[end] == indices[start]:
            end += 1
        if end - start > best:
            best = end - start
            first = float(indices[start])
        start = end
    second = _NAN
    best = 0
    start = 0
    while start < count:
        end = start
        while end < count and indices[end] == indices[start]:
            end += 1
        value = float(indices[start])
        if abs(value - first) * bin_width >= min_separation and end - start > best:
            best = end - start
            second = value
        start = end
    return abs(second - first) * bin_width if best > 0 else _NAN


@register
class BoxFeature(_FeatureModule):
    """Room extents from the scan aligned with the wall direction (L10, the "box feature").

    >>> beams = 360
    >>> def wall(a):  # a 6 m × 4 m room, the vehicle at its centre, heading along x
    ...     c, s = abs(math.cos(a)), abs(math.sin(a))
    ...     return min(3.0 / c if c > 1e-12 else math.inf, 2.0 / s if s > 1e-12 else math.inf)
    >>> angles = [-math.pi + (i + 0.5) * math.pi / 180 for i in range(beams)]
    >>> module = BoxFeature({"beams": beams, "first_angle": angles[0],
    ...                      "angle_increment": math.pi / 180})
    >>> out = [0.0] * 3
    >>> module.step([np.array([wall(a) for a in angles])], 0.02, out)
    >>> min(out[0], math.pi - out[0]) < 0.01, [round(v, 9) for v in out[1:]]
    (True, [6.0, 4.0])
    """

    signature = Signature(
        name="sensing.box_feature",
        kind=SkillKind.SENSING,
        doc="The rotation-invariant box feature (book §4.4.2, catalogue L10): the scan points "
            "rotated by −Φ (Φ from the angle histogram as in sensing.wall_direction) are "
            "projected on the aligned axes into bins of projection_bin; the distance between "
            "the two strongest bins at least min_separation apart is the room's extent along "
            "and across Φ; NaN without a second peak.",
        inputs=(_RANGES,),
        outputs=(
            Port("direction", unit="rad", range=(0.0, math.pi),
                 doc="Φ, the wall direction the box is aligned with, body frame, modulo π"),
            Port("extent_along", unit="m", range=(0.0, math.inf),
                 doc="distance between the two walls across the direction Φ"),
            Port("extent_across", unit="m", range=(0.0, math.inf),
                 doc="distance between the two walls along the direction Φ"),
        ),
        params=FEATURE_SCAN_PARAMS + HISTOGRAM_PARAMS + (
            Param("projection_bin", 0.05, range=(1e-3, 10.0), unit="m",
                  doc="bin width of the projection histograms"),
            Param("min_separation", 0.5, range=(0.0, 100.0), unit="m",
                  doc="smallest distance between the two walls of one axis"),
        ),
        sizes=(BEAMS,),
        python=f"{_MODULE}:BoxFeature",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::BoxFeatureModule",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        super().__init__(params)
        self._histogram = WallHistogram()
        count = int(self.params["beams"])
        self._along = np.zeros(count)
        self._across = np.zeros(count)

    def step(self, inputs: Sequence[NDArray[np.float64]], dt: float,
             outputs: MutableSequence[float]) -> None:
        """Write (direction [rad], extent_along [m], extent_across [m]) for (ranges [m])."""
        p = self.params
        points = self._points
        points.update_from(inputs[0], p)
        direction, _ = self._histogram.direction(points, p["step"], p["bin_width"],
                                                 p["half_window"])
        outputs[0] = direction
        if direction != direction:
            outputs[1] = outputs[2] = _NAN
            return
        cosine, sine = math.cos(direction), math.sin(direction)
        bin_width = p["projection_bin"]
        count = 0
        for index in range(points.count):
            if not points.valid[index]:
                continue
            x, y = points.x[index], points.y[index]
            self._along[count] = math.floor((cosine * x + sine * y) / bin_width + 0.5)
            self._across[count] = math.floor((-sine * x + cosine * y) / bin_width + 0.5)
            count += 1
        along, across = self._along[:count], self._across[:count]
        along.sort()
        across.sort()
        outputs[1] = two_peak_distance(along, bin_width, p["min_separation"])
        outputs[2] = two_peak_distance(across, bin_width, p["min_separation"])


@register
class ScanEdges(_FeatureModule):
    """Range discontinuities of a scan and its nearest edge point (L11).

    >>> module = ScanEdges({"beams": 10, "first_angle": -0.45, "angle_increment": 0.1,
    ...                     "threshold": 0.5})
    >>> out = [0.0] * 3
    >>> module.step([np.array([2, 2, 2, 2, 1, 1.1, 1.2, 3, 3, 3])], 0.02, out)
    >>> [round(v, 12) for v in out]
    [2.0, 1.0, -0.05]
    """

    signature = Signature(
        name="sensing.scan_edges",
        kind=SkillKind.SENSING,
        doc="Range discontinuities of a scan (book §4.4.2, catalogue L11): beam i is an "
            "edge point when |r_{i−1} − 2r_i + r_{i+1}| > threshold, its neighbours finite "
            "points; a discontinuity is a run of consecutive edge points (a jump flags the "
            "beams on both sides); the nearest edge point is a landmark candidate. NaN and "
            "+inf beams are never edge points nor their neighbours.",
        inputs=(_RANGES,),
        outputs=(
            Port("discontinuities", unit="1", range=(0.0, 4096.0),
                 doc="number of runs of consecutive edge points"),
            Port("nearest_range", unit="m", range=(0.0, math.inf),
                 doc="distance of the nearest edge point from the body origin (NaN: none)"),
            Port("nearest_bearing", unit="rad", range=(-math.pi, math.pi),
                 doc="bearing of the nearest edge point in the body frame (NaN: none)"),
        ),
        params=FEATURE_SCAN_PARAMS + (
            Param("threshold", 0.3, range=(0.0, 100.0), unit="m",
                  doc="τ_r, the second range difference that marks an edge"),
        ),
        sizes=(BEAMS,),
        python=f"{_MODULE}:ScanEdges",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::ScanEdgesModule",
    )

    def step(self, inputs: Sequence[NDArray[np.float64]], dt: float,
             outputs: MutableSequence[float]) -> None:
        """Write (discontinuities [1], nearest_range [m], nearest_bearing [rad])."""
        p = self.params
        points = self._points
        points.update_from(inputs[0], p)
        threshold = p["threshold"]
        ranges, valid, x, y = points.range, points.valid, points.x, points.y
        runs = 0
        previous = False
        nearest = bearing = _NAN
        for index in range(1, points.count - 1):
            flagged = False
            if valid[index - 1] and valid[index] and valid[index + 1]:
                second = abs(ranges[index - 1] - 2.0 * ranges[index] + ranges[index + 1])
                flagged = second > threshold
            if flagged:
                if not previous:
                    runs += 1
                distance = math.sqrt(x[index] * x[index] + y[index] * y[index])
                if not nearest <= distance:
                    nearest = distance
                    bearing = math.atan2(y[index], x[index])
            previous = flagged
        outputs[0] = float(runs)
        outputs[1] = nearest
        outputs[2] = bearing


@register
class WallLine(_FeatureModule):
    """The nearest wall line by split-and-merge and orthogonal regression (Appendix A).

    >>> beams = 19
    >>> angles = [math.radians(10.0 * i) for i in range(beams)]
    >>> scan = np.array([1.0 / math.sin(a) if math.sin(a) > 1e-9 else 8.0 for a in angles])
    >>> module = WallLine({"beams": beams, "first_angle": 0.0,
    ...                    "angle_increment": math.radians(10.0), "max_gap": 2.0})
    >>> out = [0.0] * 4
    >>> module.step([scan], 0.02, out); [round(v, 9) for v in out]
    [1.0, 0.0, 5.494954839, 1.0]
    """

    signature = Signature(
        name="sensing.wall_line",
        kind=SkillKind.SENSING,
        doc="The nearest wall line of a scan (book §5.1.1, catalogue Appendix A): points are "
            "clustered by gaps below max_gap (Algorithm 5.1, loop bugs fixed, a single outlier "
            "bridged), each cluster of min_points or more split at the point farthest from "
            "its chord until every point lies within tolerance (iterative end-point fit), "
            "neighbouring pieces merged while one line fits them within tolerance, and every "
            "piece fitted by orthogonal regression γ = ½·atan2(2a, b), b = Σ(dx² − dy²) "
            "(5.15 corrected), its end points projected onto the line. Of the segments at "
            "least min_length long (and on the side asked for), the one passing nearest the "
            "body origin gives the perpendicular distance of its line from the origin, its "
            "direction relative to the heading and its length (the inputs of "
            "behaviour.keep_wall_distance); NaN when there is none.",
        inputs=(_RANGES,),
        outputs=(
            Port("distance", unit="m", range=(0.0, math.inf),
                 doc="perpendicular distance of the wall line from the body origin"),
            Port("angle", unit="rad", range=(-HALF_PI, HALF_PI),
                 doc="direction of the wall line relative to the heading, in (−π/2, π/2]"),
            Port("length", unit="m", range=(0.0, math.inf),
                 doc="length of the wall segment between its projected end points"),
            Port("segments", unit="1", range=(0.0, 4096.0),
                 doc="number of wall segments found (long enough, on the side asked for)"),
        ),
        params=FEATURE_SCAN_PARAMS + (
            Param("max_gap", 0.3, range=(1e-3, 10.0), unit="m",
                  doc="d: the largest distance between neighbouring points of a cluster"),
            Param("tolerance", 0.05, range=(1e-4, 10.0), unit="m",
                  doc="ε of split and merge: the largest distance of a point from its line"),
            Param("min_points", 5.0, range=(2.0, 4096.0), unit="1",
                  doc="fewest points of a cluster that is fitted with lines"),
            Param("min_length", 0.3, range=(0.0, 100.0), unit="m",
                  doc="shortest segment that counts as a wall"),
            Param("side", 0.0, range=(-1.0, 1.0), unit="1",
                  doc="1: walls whose nearest point lies left (y > 0), -1: right, 0: either"),
        ),
        sizes=(BEAMS,),
        python=f"{_MODULE}:WallLine",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::WallLineModule",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        super().__init__(params)
        count = int(self.params["beams"])
        self._members = [0] * count
        self._cluster_x = [0.0] * count
        self._cluster_y = [0.0] * count
        self._stack_first = [0] * count
        self._stack_last = [0] * count
        self._piece_first = [0] * count
        self._piece_last = [0] * count

    # --- line fitting on the current cluster -------------------------------------------
    def _fit(self, first: int, last: int) -> tuple[float, float, float]:
        """Centroid (x_s, y_s) [m] and direction γ [rad] of points first…last (5.8–5.16)."""
        xs, ys = self._cluster_x, self._cluster_y
        count = last - first + 1
        sum_x = sum_y = 0.0
        for k in range(first, last + 1):
            sum_x += xs[k]
            sum_y += ys[k]
        mean_x = sum_x / count
        mean_y = sum_y / count
        product = square_x = square_y = 0.0
        for k in range(first, last + 1):
            dx = xs[k] - mean_x
            dy = ys[k] - mean_y
            product += dx * dy
            square_x += dx * dx
            square_y += dy * dy
        return mean_x, mean_y, 0.5 * math.atan2(2.0 * product, square_x - square_y)

    def _line_deviation(self, first: int, last: int) -> float:
        """Largest distance of points first…last from their regression line [m]."""
        mean_x, mean_y, gamma = self._fit(first, last)
        cosine, sine = math.cos(gamma), math.sin(gamma)
        worst = 0.0
        for k in range(first, last + 1):
            distance = abs((self._cluster_y[k] - mean_y) * cosine
                           - (self._cluster_x[k] - mean_x) * sine)
            if distance > worst:
                worst = distance
        return worst

    def _split(self, last: int, tolerance: float) -> int:
        """Iterative end-point fit of cluster points 0…last into pieces; their number."""
        xs, ys = self._cluster_x, self._cluster_y
        stack_first, stack_last = self._stack_first, self._stack_last
        pieces = 0
        stack_first[0], stack_last[0] = 0, last
        top = 1
        while top:
            top -= 1
            q, r = stack_first[top], stack_last[top]
            if r - q < 2:
                self._piece_first[pieces], self._piece_last[pieces] = q, r
                pieces += 1
                continue
            psi = math.atan2(ys[r] - ys[q], xs[r] - xs[q])
            cosine, sine = math.cos(psi), math.sin(psi)
            worst, worst_distance = q + 1, -1.0
            for k in range(q + 1, r):
                distance = abs((ys[k] - ys[q]) * cosine - (xs[k] - xs[q]) * sine)
                if distance > worst_distance:
                    worst, worst_distance = k, distance
            if worst_distance > tolerance:
                stack_first[top], stack_last[top] = worst, r
                stack_first[top + 1], stack_last[top + 1] = q, worst
                top += 2
            else:
                self._piece_first[pieces], self._piece_last[pieces] = q, r
                pieces += 1
        return pieces

    def _merge(self, pieces: int, tolerance: float) -> int:
        """Join neighbouring pieces in place while one line fits them; the merged number."""
        firsts, lasts = self._piece_first, self._piece_last
        merged = 0
        for k in range(pieces):
            q, r = firsts[k], lasts[k]
            if merged and lasts[merged - 1] >= q - 1 \
                    and self._line_deviation(firsts[merged - 1], r) <= tolerance:
                lasts[merged - 1] = r
                continue
            firsts[merged], lasts[merged] = q, r
            merged += 1
        return merged

    def step(self, inputs: Sequence[NDArray[np.float64]], dt: float,
             outputs: MutableSequence[float]) -> None:
        """Write (distance [m], angle [rad], length [m], segments [1]) for (ranges [m])."""
        p = self.params
        points = self._points
        points.update_from(inputs[0], p)
        count = points.count
        x, y, valid = points.x, points.y, points.valid
        max_gap, tolerance = p["max_gap"], p["tolerance"]
        min_points = _whole(p["min_points"], 1, count)
        min_length, side = p["min_length"], p["side"]
        members = self._members
        segments = 0
        best_reach = best_distance = best_angle = best_length = _NAN

        def near(i: int, j: int) -> bool:
            if not (valid[i] and valid[j]):
                return False
            dx, dy = x[i] - x[j], y[i] - y[j]
            return math.sqrt(dx * dx + dy * dy) < max_gap

        index = 0
        while index < count:
            size = 1
            members[0] = index
            while index + 1 < count:
                if near(index, index + 1):
                    index += 1
                elif index + 2 < count and near(index, index + 2):
                    index += 2  # index + 1 is a bridged outlier (a corner), not a member
                else:
                    break
                members[size] = index
                size += 1
            index += 1
            if not valid[members[0]] or size < min_points:
                continue
            for k in range(size):
                self._cluster_x[k] = x[members[k]]
                self._cluster_y[k] = y[members[k]]
            pieces = self._merge(self._split(size - 1, tolerance), tolerance)
            for k in range(pieces):
                q, r = self._piece_first[k], self._piece_last[k]
                if r == q:
                    continue
                mean_x, mean_y, gamma = self._fit(q, r)
                normal_x, normal_y = -math.sin(gamma), math.cos(gamma)
                offset = ((self._cluster_x[q] - mean_x) * normal_x
                          + (self._cluster_y[q] - mean_y) * normal_y)
                start_x = self._cluster_x[q] - offset * normal_x
                start_y = self._cluster_y[q] - offset * normal_y
                offset = ((self._cluster_x[r] - mean_x) * normal_x
                          + (self._cluster_y[r] - mean_y) * normal_y)
                along_x = self._cluster_x[r] - offset * normal_x - start_x
                along_y = self._cluster_y[r] - offset * normal_y - start_y
                squared = along_x * along_x + along_y * along_y
                length = math.sqrt(squared)
                if not length >= min_length:
                    continue
                share = 0.0
                if squared > 0.0:
                    share = -(start_x * along_x + start_y * along_y) / squared
                    if share < 0.0:
                        share = 0.0
                    elif share > 1.0:
                        share = 1.0
                closest_x = start_x + share * along_x
                closest_y = start_y + share * along_y
                if (side > 0.5 and not closest_y > 0.0) or (side < -0.5 and not closest_y < 0.0):
                    continue
                segments += 1
                reach = math.sqrt(closest_x * closest_x + closest_y * closest_y)
                if not best_reach <= reach:
                    best_reach = reach
                    best_distance = abs(mean_x * math.sin(gamma) - mean_y * math.cos(gamma))
                    best_angle = gamma + math.pi if gamma <= -HALF_PI else gamma
                    best_length = length
        outputs[0] = best_distance
        outputs[1] = best_angle
        outputs[2] = best_length
        outputs[3] = float(segments)

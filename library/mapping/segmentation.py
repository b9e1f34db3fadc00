"""Scan segmentation, anchor points and their graph, scene recognition, feature distances.

Range-based segmentation (Algorithm 5.3, §5.1.3) walks the ranges with Δrᵢ = rᵢ₊₁ − rᵢ and a
threshold s; the printed δr in its branches 3–4 is read as Δrᵢ₊₁ and its last `else` cannot
be reached. Anchor-point types (book): 1 false edge (a range jump without a real edge; here the
singular points), 2 wall end / round edge, 3 edge between two walls, 4 real jump edge.

Typing along a segment follows the line angle α(φᵢ) of points k beams apart (as in the angle
histogram, §4.4.2): a run of constant α is a wall; a short bend between two walls is a type-3
edge; a long run where α keeps turning is a curved surface, and its ends are type-2 points; at
a range jump the nearer of the two end points is a type-4 edge (the farther one is the start
of the shadow). How long a bend may be before it counts as curved is not given in the book;
here it is 2k + 1 samples.

Anchor points form a complete graph whose edge lengths (5.39) do not depend on the pose.
Scene recognition matches such graphs from the longest distances down, tolerating missing
points and ghosts (§5.1.3); feature vectors of continuous, ordered and unordered values are
compared by (5.40–5.43).

>>> r = np.array([2.0, 2.0, 2.0, 5.0, 2.0, 2.0, 4.0, 4.0, 4.0])
>>> s = segment_ranges(r, 0.5)
>>> s.segments, s.singular, s.jumps
([[0, 1, 2, 4, 5], [6, 7, 8]], [3], [5])
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

FALSE_EDGE, WALL_END, WALL_CORNER, JUMP_EDGE = 1, 2, 3, 4
"""Anchor-point types of the book (type 1 is not used as an anchor)."""


@dataclass(frozen=True)
class RangeSegmentation:
    """Result of Algorithm 5.3.

    Attributes:
        segments: lists of beam indices of the segments, in scan order.
        singular: beams that are singular points (outliers and false edges).
        jumps: beams i after which a jump edge starts a new segment at i + 1.
    """

    segments: list[list[int]]
    singular: list[int]
    jumps: list[int]


def segment_ranges(ranges: ArrayLike, threshold: float) -> RangeSegmentation:
    """Split a scan at range discontinuities (Algorithm 5.3 as interpreted by the catalogue).

    1. |Δrᵢ| ≤ s: i + 1 joins the segment.
    2. else |rᵢ₊₂ − rᵢ| ≤ s: i + 1 is singular, i + 2 joins the segment.
    3. else |Δrᵢ₊₁| < s: jump edge at i, a new segment starts at i + 1.
    4. else (two jumps in a row): i + 1 is singular, a new segment starts at i + 2.

    Args:
        ranges: ranges rᵢ in beam order [m].
        threshold: s [m].

    Returns:
        the segments, singular points and jumps.

    >>> segment_ranges([1.0, 1.1, 3.0, 5.0, 5.1], 0.5).segments
    [[0, 1], [3, 4]]
    """
    r = np.asarray(ranges, dtype=float)
    if r.ndim != 1:
        raise ValueError("ranges must be one-dimensional")
    if not threshold > 0.0:
        raise ValueError(f"threshold must be positive, got {threshold}")
    n = len(r)
    if n == 0:
        return RangeSegmentation([], [], [])
    segments: list[list[int]] = [[0]]
    singular: list[int] = []
    jumps: list[int] = []
    i = 0
    while i < n - 1:
        if abs(r[i + 1] - r[i]) <= threshold:
            segments[-1].append(i + 1)
            i += 1
        elif i + 2 < n and abs(r[i + 2] - r[i]) <= threshold:
            singular.append(i + 1)
            segments[-1].append(i + 2)
            i += 2
        elif i + 2 >= n or abs(r[i + 2] - r[i + 1]) < threshold:
            jumps.append(i)
            segments.append([i + 1])
            i += 1
        else:
            singular.append(i + 1)
            jumps.append(i)
            segments.append([i + 2])
            i += 2
    return RangeSegmentation(segments, singular, jumps)


@dataclass(frozen=True)
class AnchorPoint:
    """A landmark point of a scan.

    Attributes:
        index: beam index.
        kind: WALL_END (2), WALL_CORNER (3) or JUMP_EDGE (4).
        range: r [m].
        angle: φ [rad].
    """

    index: int
    kind: int
    range: float
    angle: float


def _line_angles(points: NDArray[np.float64], step: int) -> NDArray[np.float64]:
    d = points[step:] - points[:-step]
    return np.mod(np.arctan2(d[:, 1], d[:, 0]), math.pi)


def anchor_points(ranges: ArrayLike, angles: ArrayLike, threshold: float, step: int = 3,
                  angle_tolerance: float = math.radians(10.0)) -> list[AnchorPoint]:
    """Anchor points of a scan: jump edges, wall corners and ends of curved runs.

    Args:
        ranges: ranges rᵢ [m].
        angles: beam angles φᵢ [rad].
        threshold: s of the range segmentation [m].
        step: k, the beam distance of the line angle α (3…5 smooths noise).
        angle_tolerance: largest change of α between neighbours on a straight wall [rad].

    Returns:
        the anchor points in beam order.

    >>> phi = np.radians(np.arange(-40.0, 60.5, 1.0))     # walls x = 2 and y = 1.5
    >>> r = np.minimum(2 / np.cos(phi), 1.5 / np.maximum(np.sin(phi), 0.1))
    >>> r[10:20] = 1.0                                      # a box in front of the wall
    >>> [(a.index, a.kind, round(float(np.degrees(a.angle)))) for a in anchor_points(r, phi, 0.3)]
    [(10, 4, -30), (19, 4, -21), (77, 3, 37)]
    """
    r = np.asarray(ranges, dtype=float)
    phi = np.asarray(angles, dtype=float)
    result: list[AnchorPoint] = []
    seg = segment_ranges(r, threshold)
    for i in seg.jumps:
        following = next(s for s in seg.segments if s[0] > i)
        near = i if r[i] < r[following[0]] else following[0]
        result.append(AnchorPoint(near, JUMP_EDGE, float(r[near]), float(phi[near])))
    points = np.c_[r * np.cos(phi), r * np.sin(phi)]
    for members in seg.segments:
        if len(members) < 2 * step + 2:
            continue
        index = np.asarray(members)
        alpha = _line_angles(points[index], step)
        turn = np.abs(np.remainder(np.diff(alpha) + math.pi / 2, math.pi) - math.pi / 2)
        bending = turn > angle_tolerance
        # runs of bending: short ones are corners, long ones curved surfaces
        edges = np.diff(np.concatenate([[0], bending.astype(np.int8), [0]]))
        for start, stop in zip(np.flatnonzero(edges == 1).tolist(),
                               np.flatnonzero(edges == -1).tolist(), strict=True):
            # α of the pieces p…p+k turns while the piece straddles a bend: a bend at beam c
            # turns the differences start = c − k … stop − 1 = c − 1
            if stop - start <= 2 * step + 1:
                beam = int(index[min((start + stop + step) // 2, len(index) - 1)])
                result.append(AnchorPoint(beam, WALL_CORNER, float(r[beam]), float(phi[beam])))
            else:
                for end in (start + step, stop):
                    beam = int(index[min(end, len(index) - 1)])
                    result.append(AnchorPoint(beam, WALL_END, float(r[beam]), float(phi[beam])))
    result.sort(key=lambda a: a.index)
    return result


def anchor_distances(ranges: ArrayLike, angles: ArrayLike) -> NDArray[np.float64]:
    """Pose-invariant distances dᵢⱼ = √(rᵢ² + rⱼ² − 2 rᵢ rⱼ cos(φⱼ − φᵢ)) (5.39) [m].

    Args:
        ranges: (n,) ranges of the anchor points [m].
        angles: (n,) their bearings [rad].

    Returns:
        (n, n) symmetric distance matrix [m].

    >>> anchor_distances([3.0, 4.0], [0.0, np.pi / 2]).tolist()
    [[0.0, 5.0], [5.0, 0.0]]
    """
    r = np.asarray(ranges, dtype=float)
    phi = np.asarray(angles, dtype=float)
    squared = r[:, None] ** 2 + r[None, :] ** 2 - 2.0 * np.outer(r, r) * np.cos(
        phi[None, :] - phi[:, None])
    return np.sqrt(np.maximum(squared, 0.0))


@dataclass(frozen=True)
class GraphMatch:
    """Best correspondence between a stored and a current anchor graph.

    Attributes:
        mapping: stored vertex → current vertex.
        score: number of consistent edges between mapped vertices.
    """

    mapping: dict[int, int]
    score: int


def match_graphs(stored: ArrayLike, current: ArrayLike, tolerance: float,
                 stored_kinds: Sequence[int] | None = None,
                 current_kinds: Sequence[int] | None = None) -> GraphMatch:
    """Subgraph matching of two complete anchor graphs, longest stored distances first.

    Each stored edge (a, b) whose length agrees with a current edge (a*, b*) within the
    tolerance, with matching vertex types, seeds the hypotheses a→a*, b→b* and a→b*, b→a*;
    each grows greedily by vertex pairs whose distances to all mapped vertices agree. The
    hypothesis with most consistent edges wins; ghosts and hidden points stay unmapped.

    Args:
        stored: (n, n) distance matrix of the stored graph G [m].
        current: (m, m) distance matrix of the current graph G* [m].
        tolerance: largest difference of matching distances [m].
        stored_kinds: anchor types of G's vertices (None: all alike).
        current_kinds: anchor types of G*'s vertices.

    Returns:
        the best match (empty with score 0 when nothing agrees).

    >>> g = anchor_distances([1.0, 1.0, 1.0], [0.0, 2.0, 4.0])
    >>> match_graphs(g, g[[2, 0, 1]][:, [2, 0, 1]], 0.01).score
    3
    """
    g = np.asarray(stored, dtype=float)
    h = np.asarray(current, dtype=float)
    n, m = len(g), len(h)
    kinds_g = list(stored_kinds) if stored_kinds is not None else [0] * n
    kinds_h = list(current_kinds) if current_kinds is not None else [0] * m
    best = GraphMatch({}, 0)
    stored_edges = sorted(itertools.combinations(range(n), 2), key=lambda e: -g[e])
    current_edges = list(itertools.combinations(range(m), 2))
    for a, b in stored_edges:
        for c, d in current_edges:
            if abs(g[a, b] - h[c, d]) > tolerance:
                continue
            for first, second in ((c, d), (d, c)):
                if kinds_g[a] != kinds_h[first] or kinds_g[b] != kinds_h[second]:
                    continue
                mapping = {a: first, b: second}
                for vertex in range(n):
                    if vertex in mapping:
                        continue
                    for candidate in range(m):
                        if candidate in mapping.values() or kinds_g[vertex] != kinds_h[candidate]:
                            continue
                        if all(abs(g[vertex, u] - h[candidate, v]) <= tolerance
                               for u, v in mapping.items()):
                            mapping[vertex] = candidate
                            break
                score = len(mapping) * (len(mapping) - 1) // 2
                if score > best.score:
                    best = GraphMatch(dict(sorted(mapping.items())), score)
    return best


def normalise_continuous(value: ArrayLike, low: ArrayLike, high: ArrayLike) -> NDArray[np.float64]:
    """Mᵢ → (Mᵢ − m_ia)/(m_ie − m_ia), a continuous feature on [0, 1] (5.40).

    Args:
        value: feature values.
        low: m_ia, the lower ends of their ranges.
        high: m_ie, the upper ends.

    Returns:
        normalised values.

    >>> normalise_continuous([2.0, 5.0], [0.0, 0.0], [4.0, 10.0]).tolist()
    [0.5, 0.5]
    """
    low_values = np.asarray(low, dtype=float)
    return (np.asarray(value, dtype=float) - low_values) / (np.asarray(high, dtype=float)
                                                             - low_values)


def normalise_ordered(rank: int, levels: int) -> float:
    """Ordered discrete value m_ir → (r − 1)/(n − 1) on [0, 1] (r = 1 … n).

    Args:
        rank: r, the position of the value in its ordered list (1-based).
        levels: n, the number of values.

    Returns:
        the normalised value.

    >>> normalise_ordered(3, 5)
    0.5
    """
    if not 1 <= rank <= levels or levels < 2:
        raise ValueError(f"need 1 ≤ rank ≤ levels and levels ≥ 2, got {rank}, {levels}")
    return (rank - 1) / (levels - 1)


def feature_distance(first: ArrayLike, second: ArrayLike,
                     mandatory: Sequence[tuple[object, object]] = ()) -> float:
    """Distance √Σ(Mᵢ − Mᵢ*)² of normalised features (5.41), with mandatory equalities (5.43).

    An unordered discrete feature that must be equal (sine qua non) gives d = √k whenever
    the two values differ, k the number of features; otherwise d is that of the others.

    Args:
        first: k normalised continuous or ordered features of one scene.
        second: those of the other scene.
        mandatory: (value, value*) pairs of unordered features that must be equal.

    Returns:
        d in [0, √k].

    >>> feature_distance([0.0, 0.5], [0.3, 0.1])
    0.5
    >>> round(feature_distance([0.0, 0.5], [0.3, 0.1], [("kitchen", "hall")]), 6)
    1.732051
    """
    a = np.asarray(first, dtype=float)
    b = np.asarray(second, dtype=float)
    count = len(a) + len(mandatory)
    if any(x != y for x, y in mandatory):
        return math.sqrt(count)
    return float(np.sqrt(np.sum((a - b) ** 2)))

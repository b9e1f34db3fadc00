"""Fusion of competing behaviours by their activities (spec §2.1, pinned to Finroc's numbers).

Channels c = 0..p−1 in declared order with activity a_c, target rating r_c and output vector
u_c of n values. Buffers are flat and preallocated: `values[c * n + j]` is u_c[j], and the
result is written to `out`: `out[0]` the fused activity, `out[1]` the fused target rating,
`out[2 + j]` the fused u[j]. ι, the fusion behaviour's own activation, scales only the
activity. Nothing is allocated per call.

>>> out = [0.0] * 3
>>> fuse_maximum([0.2, 0.8, 0.8], [0.1, 0.5, 0.9], [10.0, 20.0, 30.0], 1, 1.0, out); out
[0.8, 0.5, 20.0]
>>> fuse_weighted_average([0.2, 0.8], [0.1, 0.5], [10.0, 20.0], 1, 1.0, out)
>>> [round(v, 12) for v in out]
[0.68, 0.42, 18.0]
"""

from __future__ import annotations

from collections.abc import Callable, MutableSequence, Sequence

FusionFunction = Callable[
    [Sequence[float], Sequence[float], Sequence[float], int, float, MutableSequence[float]], None
]


def meta_value(value: float) -> float:
    """A meta signal as the framework uses it: NaN or a value outside [0, 1] becomes 0.

    >>> meta_value(0.5), meta_value(float("nan")), meta_value(1.5)
    (0.5, 0.0, 0.0)
    """
    return value if 0.0 <= value <= 1.0 else 0.0


def strongest(activities: Sequence[float]) -> int:
    """The first index with the largest activity (ties → lowest index; all zero → 0).

    >>> strongest([0.2, 0.8, 0.8]), strongest([0.0, 0.0])
    (1, 0)
    """
    k = 0
    best = activities[0]
    for c in range(1, len(activities)):
        if activities[c] > best:
            k = c
            best = activities[c]
    return k


def fuse_maximum(activities: Sequence[float], ratings: Sequence[float], values: Sequence[float],
                 n: int, iota: float, out: MutableSequence[float]) -> None:
    """Winner takes all: u = u_k, a = ι·a_k, r = r_k for the strongest channel k.

    Args:
        activities: channel activities a_c, each in [0, 1].
        ratings: channel target ratings r_c.
        values: channel outputs, channel-major (`values[c * n + j]`).
        n: number of fused outputs.
        iota: the fusion behaviour's activation ι.
        out: receives activity, rating, then the n fused outputs.

    >>> out = [0.0] * 3
    >>> fuse_maximum([0.0, 0.0], [0.3, 0.7], [1.0, 2.0], 1, 1.0, out); out
    [0.0, 0.3, 1.0]
    """
    k = strongest(activities)
    out[0] = iota * activities[k]
    out[1] = ratings[k]
    base = k * n
    for j in range(n):
        out[2 + j] = values[base + j]


def fuse_weighted_average(activities: Sequence[float], ratings: Sequence[float],
                          values: Sequence[float], n: int, iota: float,
                          out: MutableSequence[float]) -> None:
    """Weighted average: u = Σa_c·u_c / Σa_c, a = ι·Σa_c² / Σa_c, r = Σa_c·r_c / Σa_c.

    Computed with the normalised weights w_c = a_c / Σa_c: u = Σw_c·u_c, a = ι·Σw_c·a_c,
    r = Σw_c·r_c. When every a_c is 0 the weights are equal (plain mean of u and r) and a = 0.

    Args:
        activities: channel activities a_c, each in [0, 1].
        ratings: channel target ratings r_c.
        values: channel outputs, channel-major (`values[c * n + j]`).
        n: number of fused outputs.
        iota: the fusion behaviour's activation ι.
        out: receives activity, rating, then the n fused outputs.

    >>> out = [0.0] * 3
    >>> fuse_weighted_average([0.0, 0.0], [0.2, 0.6], [1.0, 2.0], 1, 1.0, out); out
    [0.0, 0.4, 1.5]
    >>> fuse_weighted_average([5e-324], [0.5], [3.0], 1, 1.0, out); out
    [5e-324, 0.5, 3.0]
    """
    p = len(activities)
    total = _total(activities)
    if total == 0.0:
        out[0] = iota * 0.0
        out[1] = _total(ratings) / p
        for j in range(n):
            out[2 + j] = _column_total(values, n, j, p) / p
        return
    # Normalise before multiplying: a_c·r_c underflows to 0 for a subnormal a_c, which would
    # take r out of [min r_c, max r_c]; a_c / Σa_c is in [0, 1] and never underflows that way.
    out[0] = iota * _weighted(activities, total, activities)
    out[1] = _weighted(activities, total, ratings)
    for j in range(n):
        out[2 + j] = _weighted_column(activities, total, values, n, j)


def fuse_weighted_sum(activities: Sequence[float], ratings: Sequence[float],
                      values: Sequence[float], n: int, iota: float,
                      out: MutableSequence[float]) -> None:
    """Weighted sum: u = Σa_c·u_c / max a_c (unclipped), a = ι·min(1, Σa_c²/max a_c).

    The rating is r = Σa_c·r_c / Σa_c. Computed with q_c = a_c / max a_c: u = Σq_c·u_c,
    a = ι·min(1, Σq_c·a_c), r = Σ(a_c / Σa_c)·r_c. When every a_c is 0: u = 0, r = the plain
    mean of r_c, a = 0.

    Args:
        activities: channel activities a_c, each in [0, 1].
        ratings: channel target ratings r_c.
        values: channel outputs, channel-major (`values[c * n + j]`).
        n: number of fused outputs.
        iota: the fusion behaviour's activation ι.
        out: receives activity, rating, then the n fused outputs.

    >>> out = [0.0] * 3
    >>> fuse_weighted_sum([0.5, 0.5], [0.2, 0.6], [1.0, 2.0], 1, 1.0, out); out
    [1.0, 0.4, 3.0]
    >>> fuse_weighted_sum([5e-324], [0.5], [3.0], 1, 1.0, out); out
    [5e-324, 0.5, 3.0]
    """
    p = len(activities)
    largest = activities[strongest(activities)]
    if largest == 0.0:
        out[0] = iota * 0.0
        out[1] = _total(ratings) / p
        for j in range(n):
            out[2 + j] = 0.0
        return
    # Normalised weights, as in the weighted average: a_c·x_c would underflow for a
    # subnormal a_c, a_c / max a_c does not.
    ratio = _weighted(activities, largest, activities)
    out[0] = iota * (ratio if ratio < 1.0 else 1.0)
    out[1] = _weighted(activities, _total(activities), ratings)
    for j in range(n):
        out[2 + j] = _weighted_column(activities, largest, values, n, j)


# The sums run in channel order, starting from 0.0, so every implementation adds in the same
# order and agrees to the last bit.
def _total(xs: Sequence[float]) -> float:
    total = 0.0
    for x in xs:
        total += x
    return total


def _weighted(activities: Sequence[float], norm: float, xs: Sequence[float]) -> float:
    # Σ (a_c / norm)·x_c; the weight is recomputed per sum rather than stored so the
    # per-cycle path allocates nothing, and a division gives the same bits every time.
    total = 0.0
    for c in range(len(activities)):
        total += (activities[c] / norm) * xs[c]
    return total


def _column_total(values: Sequence[float], n: int, j: int, p: int) -> float:
    total = 0.0
    for c in range(p):
        total += values[c * n + j]
    return total


def _weighted_column(activities: Sequence[float], norm: float, values: Sequence[float], n: int,
                     j: int) -> float:
    total = 0.0
    for c in range(len(activities)):
        total += (activities[c] / norm) * values[c * n + j]
    return total


FUSION_MODES: dict[str, FusionFunction] = {
    "maximum": fuse_maximum,
    "weighted_average": fuse_weighted_average,
    "weighted_sum": fuse_weighted_sum,
}
"""The built-in fusion modes by their YAML names."""

"""ICP's pairing and alignment on lists against a brute-force search and the numpy closed form.

`slam.point_hash.PointHash` looks a scan point's nearest keyframe point up in one cell of a
hash; a search over every point must find the same one whenever it lies within the reach (of
equally near points the lowest index). `slam.paired_alignment` sums left to right; the numpy
`icp.planar_alignment` sums pairwise, so the two agree to rounding.
"""

from __future__ import annotations

import math
import random

import numpy as np
import pytest

from ib2c.library.slam.icp import planar_alignment
from ib2c.library.slam.paired_alignment import paired_alignment
from ib2c.library.slam.point_hash import PointHash


def _brute_nearest(xs: list[float], ys: list[float], x: float, y: float) -> tuple[int, float]:
    squared = [(xs[k] - x) * (xs[k] - x) + (ys[k] - y) * (ys[k] - y) for k in range(len(xs))]
    best = min(squared)
    return squared.index(best), best


@pytest.mark.parametrize("seed", range(6))
def test_the_hash_finds_the_nearest_point_within_the_reach(seed) -> None:
    rng = random.Random(seed)
    reach = rng.choice([0.05, 0.1, 0.3])
    # points along walls, some repeated (ties), on cell borders, negative coordinates
    xs, ys = [], []
    for _ in range(150):
        kind = rng.random()
        if kind < 0.4:
            xs.append(rng.uniform(-3, 3))
            ys.append(round(rng.uniform(-2, 2) / reach) * reach)
        elif kind < 0.5 and xs:
            xs.append(xs[-1])
            ys.append(ys[-1])
        else:
            xs.append(rng.uniform(-3, 3))
            ys.append(rng.uniform(-2, 2))
    points = PointHash()
    points.build(xs, ys, len(xs), reach)
    within = 0
    for _ in range(2000):
        k = rng.randrange(len(xs))
        x = xs[k] + rng.gauss(0.0, reach)
        y = ys[k] + rng.choice([0.0, rng.gauss(0.0, reach)])
        want, squared = _brute_nearest(xs, ys, x, y)
        got = points.nearest(x, y)
        if squared <= reach * reach:
            assert got == want, (x, y)
            within += 1
        elif got >= 0:  # a farther nearest point is the caller's to drop by its distance
            assert (xs[got] - x) ** 2 + (ys[got] - y) ** 2 > reach * reach
    assert within > 500
    assert points.nearest(math.nan, 0.0) == -1 and points.nearest(1e300, 0.0) == -1


@pytest.mark.parametrize("seed", range(6))
def test_the_list_alignment_is_the_numpy_closed_form(seed) -> None:
    rng = random.Random(seed)
    count = rng.randint(3, 181)
    model_x = [rng.uniform(-4, 4) for _ in range(count)]
    model_y = [rng.uniform(-4, 4) for _ in range(count)]
    angle, tx, ty = rng.uniform(-0.2, 0.2), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)
    c, s = math.cos(angle), math.sin(angle)
    data_x = [c * (x - tx) + s * (y - ty) + rng.gauss(0, 0.01) for x, y in zip(model_x, model_y,
                                                                               strict=True)]
    data_y = [-s * (x - tx) + c * (y - ty) + rng.gauss(0, 0.01) for x, y in zip(model_x, model_y,
                                                                                strict=True)]
    nearest = list(range(count))
    rng.shuffle(nearest)
    paired = [rng.random() < 0.8 for _ in range(count)]
    paired[:3] = [True, True, True]
    got = paired_alignment(model_x, model_y, data_x, data_y, nearest, paired, count)
    chosen = np.array([nearest[i] for i in range(count) if paired[i]])
    mask = np.array(paired)
    want = planar_alignment(np.array(model_x)[chosen], np.array(model_y)[chosen],
                            np.array(data_x)[mask], np.array(data_y)[mask])
    assert got == pytest.approx(want, rel=1e-12, abs=1e-12)

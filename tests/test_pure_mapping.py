"""The list-based map skills against the numpy forms of their library: the same cells, bit for bit.

`mapping.occupancy_grid` walks every beam in plain Python (`mapping.beam_walk`); the library's
`grid.trace_rays` traces all beams at once with numpy and `OccupancyGrid.add_cells` counts them
with `numpy.bincount`. Random scans from random poses, with beams through lattice corners,
along grid lines, without echo and without measurement, must give the same log-odds. The
sector map's window update is compared with the vectorised numpy form it replaced.
"""

from __future__ import annotations

import math
import random

import numpy as np
import pytest

from ib2c.library.mapping.beam_walk import ScanCounts
from ib2c.library.mapping.grid import GridGeometry, trace_rays
from ib2c.library.mapping.occupancy import OccupancyGrid, ray_cells
from ib2c.library.mapping.skills_occupancy import OccupancyGridSkill
from ib2c.library.mapping.skills_sector_map import SectorMapSkill

COLUMNS, ROWS, BEAMS = 23, 17, 37


def _scan(rng: random.Random, beams: int, max_range: float) -> list[float]:
    ranges = [rng.uniform(0.0, 1.3 * max_range) for _ in range(beams)]
    for j in rng.sample(range(beams), 6):
        ranges[j] = rng.choice([math.nan, math.inf, -1.0, max_range, 0.0, 0.5])
    return ranges


def _rays(rng: random.Random) -> list[tuple[float, float, float, float]]:
    """Rays in grid units: random, through lattice corners, along lines, and just off them."""
    rays = []
    for _ in range(300):
        u0x, u0y = rng.choice([(rng.uniform(0, 9), rng.uniform(0, 7)),
                               (float(rng.randrange(9)), float(rng.randrange(7)))])
        dx = rng.choice([rng.uniform(-6, 6), 0.0, float(rng.randint(-5, 5))])
        dy = rng.choice([rng.uniform(-6, 6), 0.0, dx, -dx, dx * (1.0 + 1e-13), dx + 3e-13])
        rays.append((u0x, u0y, dx, dy))
    return rays


@pytest.mark.parametrize("seed", range(4))
def test_the_walk_of_a_ray_gives_the_cells_of_trace_rays_in_order(seed) -> None:
    columns, rows = 9, 7
    rng = random.Random(seed)
    for ray, (u0x, u0y, dx, dy) in enumerate(_rays(rng)):
        counts = ScanCounts(columns * rows)
        counts.add_ray(ray, u0x, u0y, dx, dy, columns, rows, True)
        got = [(cell % columns, cell // columns) for cell in
               counts.touched[:counts.touched_count]]
        # the same ray as the ray-th of a batch, so that its sort key has the same base
        ends = np.tile([[u0x + dx, u0y + dy]], (ray + 1, 1))
        number, i, k, last = trace_rays(GridGeometry((columns, rows), 1.0),
                                        np.array([u0x, u0y]), ends)
        mine = number == ray
        want = list(zip(i[mine].tolist(), k[mine].tolist(), strict=True))
        assert got == list(dict.fromkeys(want)), (u0x, u0y, dx, dy)
        hit_cells = [(c % columns, c // columns) for c in range(columns * rows)
                     if counts.hits[c]]
        assert hit_cells == [want[-1]] if want and last[mine][-1] else hit_cells == []
        assert sum(counts.hits) + sum(counts.misses) == len(want)


def _numpy_occupancy(params: dict, scans: list[tuple[list[float], tuple]]) -> np.ndarray:
    """Log-odds of the scans by the numpy library: one trace of all beams, bincount, clamp."""
    geometry = GridGeometry((COLUMNS, ROWS), params["resolution"],
                            (params["origin_x"], params["origin_y"]))
    grid = OccupancyGrid(geometry, params["hit_log_odds"], params["miss_log_odds"],
                         (params["lowest_log_odds"], params["highest_log_odds"]))
    first = params["mount_yaw"] + params["first_angle"]
    angles = np.array([first + j * params["angle_increment"] for j in range(BEAMS)])
    cos_phi, sin_phi = np.cos(angles), np.sin(angles)
    for ranges, (x, y, theta) in scans:
        r = np.array(ranges)
        with np.errstate(invalid="ignore"):
            measured = r >= 0.0
            echo = (r < params["max_range"]) & measured
        reach = np.where(echo, r, params["max_range"])
        c, s = math.cos(theta), math.sin(theta)
        start = np.array([x + (c * params["mount_x"] - s * params["mount_y"]),
                          y + (s * params["mount_x"] + c * params["mount_y"])])
        ends = np.stack(((cos_phi * c - sin_phi * s) * reach + start[0],
                         (cos_phi * s + sin_phi * c) * reach + start[1]), axis=1)
        grid.add_cells(*ray_cells(geometry, start, ends[measured], echo[measured]))
    return grid.log_odds.T


@pytest.mark.parametrize("seed", range(6))
def test_occupancy_grid_on_lists_equals_the_numpy_traversal(seed) -> None:
    rng = random.Random(seed)
    params = {"beams": BEAMS, "columns": COLUMNS, "rows": ROWS,
              "resolution": rng.choice([0.05, 0.1, 0.25, 1.0 / 3.0]),
              "origin_x": rng.uniform(-0.5, 0.0), "origin_y": rng.uniform(-0.5, 0.0),
              "first_angle": -math.pi * rng.uniform(0.3, 1.0),
              "angle_increment": rng.choice([math.pi / 36, math.pi / 4, 0.0123]),
              "mount_x": rng.uniform(-0.1, 0.2), "mount_y": rng.uniform(-0.05, 0.05),
              "mount_yaw": rng.choice([0.0, math.pi / 2, 0.1]),
              "max_range": rng.uniform(0.5, 3.0), "hit_log_odds": 0.85,
              "miss_log_odds": -0.4, "lowest_log_odds": -2.0, "highest_log_odds": 3.0}
    module = OccupancyGridSkill(params)
    out = [[0.0] * (COLUMNS * ROWS), 0.0]
    scans = []
    d = params["resolution"]
    for n in range(25):
        if n % 5 == 0:  # on a lattice corner, axis-aligned: crossings tie and pieces vanish
            pose = (params["origin_x"] + rng.randrange(COLUMNS) * d,
                    params["origin_y"] + rng.randrange(ROWS) * d, rng.choice([0.0, math.pi]))
        else:
            pose = (rng.uniform(-0.5, COLUMNS * d), rng.uniform(-0.5, ROWS * d),
                    rng.uniform(-4.0, 4.0))
        ranges = _scan(rng, BEAMS, params["max_range"])
        scans.append((ranges, pose))
        module.step([ranges, *pose], 0.1, out)
    want = _numpy_occupancy(params, scans)
    got = module.log_odds()
    assert np.array_equal(got, want)
    probability = np.array(out[0]).reshape(ROWS, COLUMNS)
    assert np.array_equal(probability, np.vectorize(lambda v: 1.0 - 1.0 / (1.0 + math.exp(v)))(
        want))
    assert out[1] == np.count_nonzero(~np.isnan(module.map_image().values)) / (COLUMNS * ROWS)


def _numpy_window(module: SectorMapSkill, x: float, y: float, theta: float) -> np.ndarray:
    """The misses step 2 adds, by the vectorised numpy form the list form replaced."""
    p = module.params
    rows, columns, count = module._frame.rows, module._frame.columns, module._count
    start, width = -0.5 * p["span"], p["span"] / count
    limit = np.array([(p["max_range"] if r == math.inf else r) ** 2 if measured else math.nan
                      for r, measured in zip(module._nearest, module._measured, strict=True)]
                     + [math.nan])
    d = p["resolution"]
    dx = (p["origin_x"] + (np.arange(columns) + 0.5) * d)[None, :] - x
    dy = (p["origin_y"] + (np.arange(rows) + 0.5) * d)[:, None] - y
    dx, dy = np.broadcast_arrays(dx, dy)
    inside = (np.abs(dx) <= p["window_x"]) & (np.abs(dy) <= p["window_y"])
    sector = np.minimum(np.floor(np.mod(np.arctan2(dy, dx) - theta - start, 2.0 * math.pi)
                                 / width), count).astype(np.int64)
    with np.errstate(invalid="ignore"):
        return (inside & (dx * dx + dy * dy < limit[sector])).astype(np.int64).reshape(-1)


@pytest.mark.parametrize("seed", range(4))
def test_sector_map_window_on_lists_equals_the_numpy_form(seed) -> None:
    rng = random.Random(seed)
    sectors = rng.choice([5, 36])
    module = SectorMapSkill({"beams": BEAMS, "sectors": sectors, "columns": COLUMNS,
                             "rows": ROWS, "resolution": 0.1, "origin_x": -0.2,
                             "origin_y": -0.3, "span": math.radians(rng.choice([90, 240, 360])),
                             "first_angle": -math.pi / 2, "angle_increment": math.pi / 36,
                             "window_x": 0.8, "window_y": 0.6, "max_range": 1.5})
    out = [[0.0] * sectors, [0.0] * sectors, 0.0, 0.0, [0.0] * (COLUMNS * ROWS)]
    for _ in range(20):
        pose = (rng.uniform(0.0, 2.2), rng.uniform(0.0, 1.6), rng.uniform(-4.0, 4.0))
        before_hits, before_misses = module._hits[:], module._misses[:]
        module.step([_scan(rng, BEAMS, 1.5), *pose], 0.1, out)
        added = np.array(module._misses) - np.array(before_misses)
        assert np.array_equal(added, _numpy_window(module, *pose))
        assert out[4] == [float(h - m) for h, m in zip(module._hits, module._misses,
                                                       strict=True)]
        assert sum(module._hits) >= sum(before_hits)

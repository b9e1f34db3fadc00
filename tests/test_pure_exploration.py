"""The list-based frontier choice against the numpy forms of `frontiers`: the same POI.

`frontier_cells.FrontierChoice` floods cell by cell and stops at the first frontier; the numpy
pieces (`classify`, `unknown_cells`, `footprint`, `flood_order`, `first_frontier`) flood wave
by wave over the whole grid and then pick the first frontier of the order. On random maps,
from random cells, with random marks, both must choose the same cell.
"""

from __future__ import annotations

import math
import random

import numpy as np
import pytest

from ib2c.library.navigation.frontier_cells import FrontierChoice
from ib2c.library.navigation.frontiers import (
    classify,
    first_frontier,
    flood_order,
    footprint,
    unknown_cells,
)


def _numpy_choice(probability: np.ndarray, cell: tuple[int, int], params: dict,
                  placement: tuple[float, float, float],
                  marks: list[tuple[float, float]]) -> tuple[int, int] | None:
    """The choice as the skill made it with numpy."""
    resolution = placement[2]
    thresholds = (params["free_threshold"], params["occupied_threshold"])
    free, passable = classify(probability, *thresholds, params["robot_radius"], resolution)
    clear = classify(probability, *thresholds, params["clearance"], resolution)[1]
    unknown = unknown_cells(probability, *thresholds)
    body = footprint(probability.shape, cell, params["robot_radius"], resolution) & (
        ~(probability > params["occupied_threshold"]))
    free |= body
    unknown &= ~body
    return first_frontier(unknown, clear, flood_order(free, passable, cell),
                          params["min_unknown"], marks, params["visited_radius"], resolution,
                          placement[:2])


@pytest.mark.parametrize("seed", range(10))
def test_the_choice_on_lists_is_the_numpy_choice(seed) -> None:
    rng = random.Random(seed)
    columns, rows = rng.randint(3, 40), rng.randint(3, 30)
    # known free rooms with walls, unknown beyond a random column, some NaN
    split = rng.randint(1, columns - 1)
    probability = [[rng.choice([0.1, 0.2, 0.9]) if rng.random() < 0.15 else 0.2
                    if column < split else rng.choice([0.5, 0.5, 0.47, math.nan])
                    for column in range(columns)] for _ in range(rows)]
    grid = np.array(probability)
    flat = grid.ravel().tolist()
    choice = FrontierChoice(columns, rows)
    placement = (rng.uniform(-1.0, 0.0), rng.uniform(-1.0, 0.0), rng.choice([0.05, 0.1]))
    chosen = 0
    for _ in range(15):
        params = {"free_threshold": 0.45, "occupied_threshold": 0.65,
                  "robot_radius": rng.choice([0.0, 0.1, 0.24]),
                  "clearance": rng.choice([0.0, 0.1, 0.3]),
                  "min_unknown": float(rng.randint(1, 5)),
                  "visited_radius": rng.choice([0.0, 0.2, 0.5])}
        cell = (rng.randrange(rows), rng.randrange(split))  # mostly on known ground
        marks = [(placement[0] + rng.uniform(0, columns * placement[2]),
                  placement[1] + rng.uniform(0, rows * placement[2]))
                 for _ in range(rng.randint(0, 4))]
        want = _numpy_choice(grid, cell, params, placement, marks)
        assert choice.choose(flat, cell, params, placement, marks) == want
        chosen += want is not None
    assert chosen >= 2

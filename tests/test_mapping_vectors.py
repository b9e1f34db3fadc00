"""The mapping library reproduces the shared vectors of `tests/vectors/mapping/`.

The vectors come from `tests/vectors/make_mapping_vectors.py`, which computes every expected
value by another route than the library (see its docstring).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ib2c.library.mapping.grid import GridGeometry
from ib2c.library.mapping.lines import regression_line, segment_scan, shift_end_points
from ib2c.library.mapping.occupancy import OccupancyGrid
from ib2c.library.mapping.sector_map import (
    PolarSectorMap,
    SectorLayout,
    artos_update,
    sector_tiles,
)

HERE = Path(__file__).parent / "vectors"


def load(name: str) -> list[dict]:
    return json.loads((HERE / "mapping" / f"{name}.json").read_text())["cases"]


def number(value) -> float:
    """JSON null → NaN, "inf" → inf."""
    if value is None:
        return math.nan
    return float(value)


def test_vectors_are_up_to_date():
    result = subprocess.run([sys.executable, str(HERE / "make_mapping_vectors.py"), "--check"],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


@pytest.mark.parametrize("case", load("occupancy.update"), ids=lambda c: str(c["shape"]))
def test_occupancy_update(case):
    grid = OccupancyGrid(GridGeometry(tuple(case["shape"]), case["resolution"],
                                      tuple(case["origin"])))
    for scan in case["scans"]:
        grid.update(scan["pose"], np.array(scan["angles"]),
                    np.array([number(r) for r in scan["ranges"]]), case["max_range"])
    assert grid.hits.tolist() == case["hits"]
    assert grid.misses.tolist() == case["misses"]
    assert grid.log_odds == pytest.approx(np.array(case["log_odds"]), abs=1e-12)


@pytest.mark.parametrize("case", load("sector_map.artos_update"), ids=lambda c: str(c["count"]))
def test_artos_update(case):
    geometry = GridGeometry(tuple(case["shape"]), case["resolution"], tuple(case["origin"]))
    sectors = PolarSectorMap(SectorLayout(case["start"], case["width"], case["count"]),
                             np.array([number(r) for r in case["ranges"]]),
                             np.array(case["bearings"]))
    counters = np.zeros(geometry.shape, dtype=np.int64)
    artos_update(counters, geometry, case["pose"], sectors, case["max_range"])
    assert counters.tolist() == case["counters"]


@pytest.mark.parametrize("case", load("sector_map.tiles"))
def test_sector_tiles(case):
    tiles = sector_tiles(case["pose"], [case["bearing"]], [case["range"]], case["width"],
                         case["resolution"])
    assert tiles[0].tolist() == case["tiles"]


@pytest.mark.parametrize("case", load("lines.regression"))
def test_regression_line_and_shift(case):
    line = regression_line(case["points"])
    assert line.centroid == pytest.approx(case["centroid"], abs=1e-12)
    assert line.direction == pytest.approx(case["direction"], abs=1e-12)
    assert line.residual == pytest.approx(case["residual"], abs=1e-12)
    q, r = shift_end_points(case["points"])
    assert q == pytest.approx(case["shifted_start"], abs=1e-12)
    assert r == pytest.approx(case["shifted_end"], abs=1e-12)


@pytest.mark.parametrize("case", load("lines.segmentation"), ids=lambda c: str(len(c["points"])))
def test_segmentation(case):
    result = segment_scan(case["points"], case["gap"], case["compact"])
    assert result.clusters == case["clusters"]
    assert result.corners == case["corners"]
    assert result.segments == case["segments"]

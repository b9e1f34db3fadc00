"""Maps in simulation runs: the world raster, agreement figures, Foxglove grids in the MCAP."""

from __future__ import annotations

import base64
import json

import numpy as np
from mcap.reader import make_reader

from ib2c.library.mapping.grid import GridImage
from ib2c.runtime.foxglove_messages import SIM_EPOCH_NS
from ib2c.runtime.maps import grid_message, map_agreement, world_raster
from ib2c.runtime.mcap_trace import write_mcap
from ib2c.runtime.simulation import SimulationResult
from ib2c.runtime.world_geometry import WorldGeometry, box_polygon


def _empty(rows: int, columns: int, resolution: float = 0.5, origin=(0.0, 0.0)) -> GridImage:
    return GridImage(np.full((rows, columns), np.nan), resolution, *origin)


def test_raster_marks_exactly_the_cells_an_obstacle_covers():
    # A box on cell borders covers its cells only: the neighbours it touches stay free.
    world = WorldGeometry([box_polygon((1.5, 0.5), (1.0, 1.0), 0.0)], [])
    raster = world_raster(_empty(4, 6), world)
    expected = np.zeros((4, 6), dtype=bool)
    expected[0:2, 2:4] = True
    assert (raster == expected).all()


def test_raster_marks_partly_covered_cells_and_circles():
    # A thin wall along y = 1.05 lies inside row 2 (y in [1.0, 1.5)) of a 0.5 m grid; a circle
    # of radius 0.4 about (0.25, 0.25) covers cell (0, 0) and reaches the nearest sample points
    # (1/8 cell in) of (0, 1) and (1, 0), not those of (1, 1), 0.442 m away.
    wall = box_polygon((1.5, 1.05), (3.0, 0.1), 0.0)
    world = WorldGeometry([wall], [(0.25, 0.25, 0.4)])
    raster = world_raster(_empty(4, 6), world)
    assert raster[2, 0:6].all() and not raster[3].any()
    assert raster[0, 0] and raster[0, 1] and raster[1, 0] and not raster[1, 1]


def test_agreement_counts_occupied_and_free_apart():
    world = WorldGeometry([box_polygon((1.5, 0.5), (1.0, 1.0), 0.0)], [])
    values = np.full((4, 6), np.nan)
    values[0, 2] = 0.9   # occupied, right
    values[0, 0] = 0.8   # occupied, wrong
    values[3, 5] = 0.1   # free, right
    values[1, 3] = 0.2   # free, wrong
    values[2, 2] = 0.5   # unknown: not observed
    agreement = map_agreement(GridImage(values, 0.5, 0.0, 0.0), world)
    assert (agreement.cells, agreement.observed, agreement.right) == (24, 4, 2)
    assert (agreement.occupied, agreement.occupied_right) == (2, 1)
    assert (agreement.free, agreement.free_right) == (2, 1)
    assert agreement.right_percent == 50.0
    assert abs(agreement.observed_percent - 100.0 * 4 / 24) < 1e-12
    assert "50.0 % of 4 observed cells right" in agreement.describe()


def test_grid_message_is_row_major_float32_with_the_origin_as_pose():
    values = np.arange(6, dtype=float).reshape(2, 3) / 10.0
    values[1, 2] = np.nan
    message = grid_message(GridImage(values, 0.05, -1.0, 2.5), 12.25)
    assert message["timestamp"] == {"sec": 12, "nsec": 250_000_000}
    assert message["column_count"] == 3 and message["cell_stride"] == 4
    assert message["row_stride"] == 12
    assert message["cell_size"] == {"x": 0.05, "y": 0.05}
    assert message["pose"]["position"] == {"x": -1.0, "y": 2.5, "z": 0.0}
    data = np.frombuffer(base64.b64decode(message["data"]), dtype="<f4").reshape(2, 3)
    assert np.allclose(data[0], values[0]) and np.isnan(data[1, 2])
    assert abs(data[1, 0] - 0.3) < 1e-7


def test_mcap_carries_every_snapshot_on_the_map_channel(tmp_path):
    result = SimulationResult("net", 0.02, (), ("cycle",))
    early = GridImage(np.full((2, 2), 0.5), 0.1, 0.0, 0.0)
    late = GridImage(np.array([[0.1, 0.9], [np.nan, 0.5]]), 0.1, 0.0, 0.0)
    result.maps["grid"] = [(1.0, early), (2.0, late)]
    path = tmp_path / "trace.mcap"
    write_mcap(result, path)
    with open(path, "rb") as stream:
        messages = [(schema.name, channel.topic, json.loads(message.data))
                    for schema, channel, message in make_reader(stream).iter_messages()]
    grids = [m for schema, topic, m in messages if topic == "/ib2c/map/grid"]
    assert [schema for schema, topic, _ in messages if topic == "/ib2c/map/grid"] == \
        ["foxglove.Grid"] * 2
    # simulated seconds after the fixed epoch of simulated traces
    assert [g["timestamp"]["sec"] for g in grids] == [SIM_EPOCH_NS // 10**9 + 1,
                                                      SIM_EPOCH_NS // 10**9 + 2]
    last = np.frombuffer(base64.b64decode(grids[-1]["data"]), dtype="<f4")
    assert np.allclose(last[:2], [0.1, 0.9]) and np.isnan(last[2])

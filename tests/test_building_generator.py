"""Seeded buildings (`ib2c world generate`): deterministic, connected for the robot, start free.

Reachability is checked here on its own terms, not by the generator's raster: the exact
distance of a 5 cm lattice of points to the obstacles, and 4-connected flooding of the points
farther than the robot's grown radius.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage

from ib2c.cli.main import main
from ib2c.runtime.building_generator import building, validate_world, world_text
from ib2c.runtime.free_starts import enclosed
from ib2c.runtime.world_description import load_world

SEEDS = range(12)
GROWN = 0.30   # the explorer's planner grows obstacles by it [m]
OPEN = 0.45    # a point this far from everything is open floor the robot must reach [m]
STEP = 0.05


def _lattice_clearance(geometry):
    low_x, low_y, high_x, high_y = geometry.bounds()
    xs = np.arange(low_x + STEP / 2, high_x, STEP)
    ys = np.arange(low_y + STEP / 2, high_y, STEP)
    px, py = np.meshgrid(xs, ys)
    points = np.column_stack((px.ravel(), py.ravel()))
    return xs, ys, geometry.clearances(points).reshape(px.shape)


@pytest.mark.parametrize("seed", SEEDS)
def test_every_open_spot_is_reachable_from_a_free_start(seed):
    spec = validate_world(building(seed))
    geometry = spec.geometry()
    x, y, _ = spec.start
    assert geometry.clearances(np.array([[x, y]]))[0] >= 0.5
    assert enclosed(geometry, (x, y))
    xs, ys, clearance = _lattice_clearance(geometry)
    inside = np.zeros_like(clearance, dtype=bool)
    inside[1:-1, 1:-1] = True   # the outer wall's own band holds no floor
    labels, _ = ndimage.label((clearance > GROWN) & inside)
    start_label = labels[np.searchsorted(ys, y) - 1, np.searchsorted(xs, x) - 1]
    assert start_label
    open_floor = (clearance > OPEN) & inside
    assert open_floor.sum() > 100
    assert (labels[open_floor] == start_label).all()


def test_the_explorers_map_holds_every_building():
    for seed in SEEDS:
        low_x, low_y, high_x, high_y = validate_world(building(seed)).geometry().bounds()
        assert low_x >= -0.25 and low_y >= -0.25 and high_x <= 9.75 and high_y <= 7.25


def test_a_seed_names_one_building():
    assert building(5) == building(5)
    assert len({world_text(building(seed)) for seed in SEEDS}) == len(SEEDS)


def test_buildings_hold_rooms_doorways_and_furniture():
    for seed in SEEDS:
        world = building(seed)
        assert len(world["doors"]) >= 3          # a spanning tree of 4 or 6 rooms
        assert world["cylinders"] or world["boxes"]
    legs = [c for seed in SEEDS for c in building(seed)["cylinders"] if c["radius"] < 0.05]
    assert len(legs) >= 8 and len(legs) % 4 == 0  # tables stand on four legs


def test_the_command_writes_a_world_file(tmp_path, capsys):
    target = tmp_path / "building.yaml"
    assert main(["world", "generate", "--seed", "7", "-o", str(target)]) == 0
    world = load_world(target)
    assert world.start == tuple(building(7)["start"])
    assert len(world.walls) == len(building(7)["walls"])
    assert main(["world", "generate", "--seed", "7"]) == 0
    assert capsys.readouterr().out == target.read_text(encoding="utf-8")
    assert main(["world", "generate", "--seed", "-1"]) == 2

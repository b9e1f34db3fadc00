"""Grids too small for the world: `ib2c sim` warns before the run, naming the modules."""

from __future__ import annotations

from ib2c.cli.main import main
from ib2c.designer.check import check_network
from ib2c.runtime.map_extent import map_extent_warnings, network_grids
from ib2c.runtime.world_description import load_world

EXPLORER = "examples/19_explorer/network.yaml"


def _explorer_ir():
    return check_network(EXPLORER).ir


def test_the_explorers_modules_share_one_grid():
    (grid,) = network_grids(_explorer_ir())
    assert set(grid.modules) == {"scan_fix", "occupancy", "explore", "plan"}
    assert (grid.low_x, grid.low_y) == (-0.25, -0.25)
    assert abs(grid.high_x - 9.75) < 1e-9 and abs(grid.high_y - 7.25) < 1e-9


def test_buildings_the_grid_holds_get_no_warning():
    ir = _explorer_ir()
    for name in ("office", "apartment", "buildings/building_3"):
        world = load_world(f"examples/worlds/{name}.yaml")
        assert map_extent_warnings(ir, world, world.start[:2]) == []


def test_a_start_outside_the_grid_and_a_world_beyond_it_are_named():
    ir = _explorer_ir()
    pillars = load_world("examples/worlds/twin_pillars.yaml")
    (warning,) = map_extent_warnings(ir, pillars, pillars.start[:2])
    assert warning.startswith("the robot starts at (-2, 0), outside the map of `scan_fix`")
    box = load_world("examples/worlds/open_box.yaml")
    (warning,) = map_extent_warnings(ir, box, box.start[:2])
    assert "reaches x -3.05…3.05 m, y -3.05…3.05 m, beyond the map" in warning
    assert "origin_x, origin_y, columns, rows" in warning


def test_a_network_without_grids_gets_none():
    ir = check_network("examples/01_turn_and_stop/network.yaml").ir
    assert network_grids(ir) == []


def test_sim_warns_before_the_run_and_reports_an_estimate_that_never_came(tmp_path, capsys):
    assert main(["sim", EXPLORER, "--world", "examples/worlds/twin_pillars.yaml", "--seconds",
                 "0.2", "--no-plots", "-o", str(tmp_path)]) == 0
    captured = capsys.readouterr()
    assert "warning: the robot starts at (-2, 0), outside the map of" in captured.err
    assert "RuntimeWarning" not in captured.err
    assert "localization (`scan_fix` against the true pose): no estimate in 10 cycles" \
        in captured.out

"""The free space an explorer's laser has seen, measured from the simulator's truth."""

from __future__ import annotations

import math

import numpy as np

from ib2c.runtime.coverage import ExplorationFigures, free_space, seen_cells
from ib2c.runtime.world_geometry import WorldGeometry, box_polygon

WALLS = [((2.0, -0.05), (4.2, 0.1)), ((2.0, 2.05), (4.2, 0.1)), ((-0.05, 1.0), (0.1, 2.2)),
         ((4.05, 1.0), (0.1, 2.2)), ((2.0, 1.0), (0.1, 2.0))]
"""Two rooms of 2 m × 2 m, the wall between them closed: only the start's room is free space."""


def room() -> WorldGeometry:
    return WorldGeometry([box_polygon(centre, size, 0.0) for centre, size in WALLS], [])


def test_the_free_space_is_the_start_rooms_inside():
    space = free_space(room(), (1.0, 1.0), resolution=0.1)
    xs = space.origin_x + (np.arange(space.cells.shape[1]) + 0.5) * 0.1
    ys = space.origin_y + (np.arange(space.cells.shape[0]) + 0.5) * 0.1
    # cells clear of the walls' 5 cm inner half; those a wall covers partly are not free
    possible = np.outer((ys > 0.0) & (ys < 2.0), (xs > 0.0) & (xs < 1.95))
    sure = np.outer((ys > 0.1) & (ys < 1.9), (xs > 0.1) & (xs < 1.85))
    assert (space.cells <= possible).all() and (sure <= space.cells).all()


def test_a_beam_sees_the_cells_it_crosses_up_to_its_range():
    space = free_space(room(), (1.0, 1.0), resolution=0.25)
    origin_x, origin_y = space.origin_x, space.origin_y
    scans = [np.array([1.0, math.inf, math.nan])]
    # beams at 0, π/2 and π from a laser 0.1 m ahead of a robot at (0.2, 0.5) heading along +x
    seen = seen_cells(space, scans, np.array([[0.2, 0.5, 0.0]]), (0.1, 0.0, 0.0), 0.0,
                      math.pi / 2, 1.2)
    row = math.floor((0.5 - origin_y) / 0.25)
    column = math.floor((0.3 - origin_x) / 0.25)
    east = {(row, c) for c in range(column, math.floor((1.3 - origin_x) / 0.25) + 1)}
    north = {(r, column) for r in range(row, math.floor((0.5 + 1.2 - origin_y) / 0.25) + 1)}
    assert {tuple(cell) for cell in np.argwhere(seen)} == east | north  # the NaN one: nothing


def test_the_report_line_names_every_figure():
    line = ExplorationFigures(91.04, 88.0, 0.0312, math.radians(1.5)).describe("pose")
    assert "91.0 % of the free space" in line and "map 88.0 % right" in line
    assert "(`pose`) 0.031 m, 1.50°" in line

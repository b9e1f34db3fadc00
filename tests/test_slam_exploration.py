"""Exploration with the current sensor map (book §6.4, B7) on synthetic scans and a small maze."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.slam.exploration import (
    Exploration,
    current_sensor_map,
    find_passages,
    sector_centres,
)

MAZE = ["#########",
        "#...#...#",
        "#.#.#.#.#",
        "#.#...#.#",
        "#.#####.#",
        "#.......#",
        "#########"]
"""A maze of 2 m cells with a loop round the middle block and two dead ends."""
CELL = 2.0


def blocked(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """True where a point [m] lies in a wall cell of MAZE (row 0 at the top)."""
    rows, cols = len(MAZE), len(MAZE[0])
    col = np.floor(x / CELL).astype(int)
    row = rows - 1 - np.floor(y / CELL).astype(int)
    outside = (col < 0) | (col >= cols) | (row < 0) | (row >= rows)
    grid = np.array([[c == "#" for c in line] for line in MAZE])
    return outside | grid[np.clip(row, 0, rows - 1), np.clip(col, 0, cols - 1)]


def cast(position, bearings, max_range=8.0, step=0.01):
    """Ranges [m] from `position` along world bearings [rad] into MAZE, sampled finely."""
    distances = np.arange(step, max_range, step)
    x = position[0] + np.cos(bearings)[:, None] * distances
    y = position[1] + np.sin(bearings)[:, None] * distances
    hit = blocked(x, y)
    first = np.where(hit.any(axis=1), hit.argmax(axis=1), len(distances) - 1)
    return distances[first]


def box_scan(bearings, half=3.0, door=(2.5, 3.5)):
    """Ranges from the centre of a square room of half side `half` [m] with a door in the wall
    ahead (x = half) between the given y values [m]; the door opens onto free space."""
    ranges = []
    for b in bearings:
        c, s = math.cos(b), math.sin(b)
        t = min(half / c if c > 1e-12 else math.inf, -half / c if c < -1e-12 else math.inf,
                half / s if s > 1e-12 else math.inf, -half / s if s < -1e-12 else math.inf)
        if c > 1e-12 and t == half / c and door[0] - half <= t * s <= door[1] - half:
            t = math.inf
        ranges.append(t)
    return np.array(ranges)


def test_csm_takes_the_nearer_of_laser_and_sonar_per_sector():
    laser_bearings = np.radians(np.arange(-90.0, 90.5, 1.0))
    laser = np.full(laser_bearings.shape, 4.0)
    laser[100] = math.nan
    sonar_bearings = np.radians(np.arange(0.0, 360.0, 22.5) + 0.5)
    sonar = np.full(16, 3.0)
    sonar[0] = 5.0
    csm = current_sensor_map(laser, laser_bearings, sonar, sonar_bearings, max_range=9.0)
    assert csm.shape == (60,)
    centres = sector_centres()
    width = math.radians(6.0)

    def inside(bearings, low):
        wrapped = np.mod(bearings, 2 * math.pi)
        return (wrapped >= low) & (wrapped < low + width)

    for j in range(60):
        readings = list(laser[inside(laser_bearings, j * width) & ~np.isnan(laser)]) + list(
            sonar[inside(sonar_bearings, j * width)])
        assert csm[j] == (min(readings) if readings else 9.0), (j, math.degrees(centres[j]))
    assert csm[0] == 4.0  # the laser is nearer than sonar 0


def test_a_door_wide_enough_is_a_passage_with_its_midpoint():
    bearings = np.radians(np.arange(0.0, 360.0, 0.5))
    csm = current_sensor_map(box_scan(bearings), bearings, [], [], max_range=20.0)
    passages = find_passages(csm, vehicle_width=0.5, open_distance=5.0)
    assert len(passages) == 1
    door = passages[0]
    # the flanking sector centres lie within one 6° sector of the door posts (3, −0.5), (3, 0.5)
    assert door.midpoint[0] == pytest.approx(3.0, abs=0.35)
    assert door.midpoint[1] == pytest.approx(0.0, abs=0.35)
    assert 0.5 <= door.width <= 1.0 + 2 * 3.2 * math.radians(6.0)
    narrow = current_sensor_map(box_scan(bearings, door=(2.9, 3.1)), bearings, [], [],
                                max_range=20.0)
    assert find_passages(narrow, vehicle_width=0.5, open_distance=5.0) == []


def test_open_runs_over_half_the_circle_and_all_open():
    csm = np.full(60, 10.0)
    (whole,) = find_passages(csm, 0.5, 2.0)
    assert whole.width == math.inf and whole.midpoint == (2.0, 0.0)
    csm[40:50] = 1.0  # closed behind-right: the open run covers 300°
    (run,) = find_passages(csm, 0.5, 2.0)
    middle = (50 + 0.5 * 49 + 0.5) * math.radians(6.0)
    assert run.first == 50 and run.last == 39 and run.width == math.inf
    assert run.midpoint == pytest.approx((2.0 * math.cos(middle), 2.0 * math.sin(middle)))


def explore_maze(start=(3.0, 3.0), limit=200):
    explore = Exploration(same_place=1.2)
    bearings = np.radians(np.arange(0.0, 360.0, 1.0))
    sonar_bearings = np.radians(np.arange(0.0, 360.0, 22.5))

    def pois(position):
        laser, sonar = cast(position, bearings), cast(position, sonar_bearings)
        csm = current_sensor_map(laser, bearings, sonar, sonar_bearings)
        return [(position[0] + p.midpoint[0], position[1] + p.midpoint[1])
                for p in find_passages(csm, vehicle_width=0.6, open_distance=2.2)]

    target = explore.start(start, pois(start))
    for _ in range(limit):
        if target is None:
            return explore
        target = explore.arrive(pois(explore.graph.positions[target]))
    raise AssertionError("exploration did not terminate")


def test_exploring_the_maze_visits_every_corridor_and_ends_with_an_empty_stack():
    explore = explore_maze()
    graph = explore.graph
    assert explore.stack == []
    nodes = np.array(graph.positions)
    assert not blocked(nodes[:, 0], nodes[:, 1]).any(), "a POI lies in a wall"
    assert graph.visited == set(range(len(nodes)))
    # every free cell centre lies near a visited node
    for r, line in enumerate(MAZE):
        for c, ch in enumerate(line):
            if ch == ".":
                centre = np.array([(c + 0.5) * CELL, (len(MAZE) - 1 - r + 0.5) * CELL])
                assert np.min(np.hypot(*(nodes - centre).T)) < 2.0, (r, c)
    # the graph is connected, and the loop round the middle block closes with an extra edge
    for node in range(len(nodes)):
        assert graph.route(0, node) is not None
    assert len(graph.edges) >= len(nodes)

"""Plans in simulation runs: lengths, the world's shortest path, the plan channel in the MCAP."""

from __future__ import annotations

import json
import math

import numpy as np
from mcap.reader import make_reader

from ib2c.runtime.mcap_trace import write_mcap
from ib2c.runtime.plans import plan_length, shortest_path_length
from ib2c.runtime.simulation import SimulationResult
from ib2c.runtime.world_geometry import WorldGeometry, box_polygon, segment_polygon


def test_an_open_world_gives_the_straight_line():
    world = WorldGeometry([box_polygon((10.0, 10.0), (0.2, 0.2), 0.0)], [])
    # lengths on the lattice: each leg within two cells (0.1 m) of the true one
    assert abs(shortest_path_length(world, 0.2, (0.0, 0.0), [(3.0, 0.0)]) - 3.0) <= 0.1
    length = shortest_path_length(world, 0.2, (0.0, 0.0), [(3.0, 0.0), (3.0, 2.0)])
    assert abs(length - 5.0) <= 0.2
    # a goal reached within a tolerance shortens each leg by about that much
    near = shortest_path_length(world, 0.2, (0.0, 0.0), [(3.0, 0.0)], tolerance=0.5)
    assert abs(near - 2.5) <= 0.1


def test_the_shortest_path_goes_round_a_wall_clear_of_the_body():
    wall = segment_polygon((2.0, -3.0), (2.0, 1.0), 0.1)
    world = WorldGeometry([wall], [])
    radius = 0.2
    length = shortest_path_length(world, radius, (0.0, 0.0), [(4.0, 0.0)])
    # round the wall's end at (2, 1): at least the two legs to a point `radius` above it,
    # at most 8 % more (the lattice) plus the arc round the end
    lower = 2 * math.hypot(2.0, 1.0 + radius)
    assert lower - 0.05 < length < 1.08 * lower + 0.2
    assert shortest_path_length(world, 0.5, (0.0, 0.0), [(4.0, 0.0)]) > length + 0.2


def test_an_enclosed_goal_has_no_shortest_path():
    walls = [segment_polygon(a, b, 0.1) for a, b in (((3, -1), (5, -1)), ((5, -1), (5, 1)),
                                                    ((5, 1), (3, 1)), ((3, 1), (3, -1)))]
    world = WorldGeometry(walls, [])
    assert math.isnan(shortest_path_length(world, 0.2, (0.0, 0.0), [(4.0, 0.0)]))


def test_plans_reach_the_mcap_with_their_length(tmp_path):
    result = SimulationResult("net", 0.02, (), ("cycle",))
    result.plans["planner"] = [(1.0, np.array([[0.0, 0.0], [3.0, 4.0]])), (2.0, np.zeros((0, 2)))]
    assert plan_length(result.plans["planner"][0][1]) == 5.0
    path = tmp_path / "trace.mcap"
    write_mcap(result, path)
    with open(path, "rb") as stream:
        plans = [json.loads(message.data) for _, channel, message in
                 make_reader(stream).iter_messages() if channel.topic == "/ib2c/plan/planner"]
    assert [p["length"] for p in plans] == [5.0, 0.0]
    assert plans[0]["points"] == [[0.0, 0.0], [3.0, 4.0]] and plans[1]["points"] == []

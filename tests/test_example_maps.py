"""Rungs 06–09: maps built while the flagship's tour runs, scan-matched odometry, planning,
FastSLAM on landmarks."""

from __future__ import annotations

import base64
import json

import numpy as np
from mcap.reader import make_reader

from ib2c.cli.main import main
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.resolve import build
from ib2c.designer.robot_description import load_robot
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.maps import map_agreement
from ib2c.runtime.simulation import Simulation
from ib2c.runtime.world_description import load_world

MAPPING = "examples/06_mapping_explorer/network.yaml"
SCAN_MATCHING = "examples/07_scan_matching/network.yaml"
PLANNED = "examples/08_planned_explorer/network.yaml"
FASTSLAM = "examples/09_fastslam/network.yaml"
WORLD = "examples/worlds/two_rooms.yaml"


def _tour(network: str, estimate: str, compared: tuple[str, ...] = (), *, world_path: str = WORLD,
          robot: str = "examples/robots/diff_explorer.yaml", seconds: float = 120.0):
    ir = build(network).ir
    world = load_world(world_path)
    simulation = Simulation(Interpreter(ir), make_backend(
        "pymunk", load_robot(robot), world, ir.dt),
        trace_columns=ir.trace_columns(), network=ir.name,
        estimate=(f"{estimate}.x", f"{estimate}.y", f"{estimate}.theta"), compared=compared,
        map_period=5.0)
    return simulation.run(seconds, seed=0, stop_when_done=True), world


def test_the_mapping_tour_maps_the_house(tmp_path, capsys):
    assert main(["sim", MAPPING, "--world", WORLD, "--seconds", "120", "--until-goals",
                 "--max-collisions", "0", "--map-period", "10", "-o", str(tmp_path)]) == 0
    report = capsys.readouterr().out
    assert "13/13 goals reached" in report
    assert "map (`occupancy` against the world): " in report
    assert (tmp_path / "map_occupancy.png").stat().st_size > 10_000
    assert (tmp_path / "map_sectors.png").stat().st_size > 10_000
    with open(tmp_path / "trace.mcap", "rb") as stream:
        grids = [(channel.topic, json.loads(message.data))
                 for schema, channel, message in make_reader(stream).iter_messages()
                 if schema.name == "foxglove.Grid"]
    topics = {topic for topic, _ in grids}
    assert topics == {"/ib2c/map/occupancy", "/ib2c/map/sectors"}
    last = [g for topic, g in grids if topic == "/ib2c/map/occupancy"][-1]
    assert last["column_count"] == 170 and last["cell_size"] == {"x": 0.05, "y": 0.05}
    cells = np.frombuffer(base64.b64decode(last["data"]), dtype="<f4")
    assert cells.size == 170 * 130 and np.isfinite(cells).mean() > 0.8


def test_maps_agree_with_the_world():
    result, world = _tour(MAPPING, "pose")
    geometry = world.geometry()
    occupancy = map_agreement(result.maps["occupancy"][-1][1], geometry)
    sectors = map_agreement(result.maps["sectors"][-1][1], geometry)
    # seed 0 gives 99.3 % (occupied 99.8 %, free 99.2 %) and 98.0 % (100 %, 97.7 %)
    assert occupancy.right_percent > 98.0 and occupancy.observed_percent > 80.0
    assert occupancy.occupied_right / occupancy.occupied > 0.97
    assert sectors.right_percent > 96.0 and sectors.occupied_right / sectors.occupied > 0.95
    # the snapshots grow: a later one has observed at least as many cells as an earlier one
    known = [int(np.isfinite(image.values).sum()) for _, image in result.maps["occupancy"]]
    assert known == sorted(known) and known[0] < known[-1]


def test_scan_matching_corrects_the_drifting_odometry():
    result, world = _tour(SCAN_MATCHING, "pose", ("odometry",))
    assert result.collisions == 0 and result.goals_reached == 13
    corrected, corrected_heading = result.localization_errors()
    odometry, odometry_heading = result.localization_errors("odometry")
    # seed 0: mean 0.088 m against 0.351 m, max 0.317 m against 1.153 m
    assert corrected.mean() < 0.5 * odometry.mean() and corrected.max() < 0.5 * odometry.max()
    assert corrected_heading.mean() < 0.6 * odometry_heading.mean()
    geometry = world.geometry()
    raw = map_agreement(result.maps["map_odometry"][-1][1], geometry)
    better = map_agreement(result.maps["map_corrected"][-1][1], geometry)
    assert better.right_percent > raw.right_percent + 3.0


def test_fastslam_on_landmarks_corrects_the_drifting_odometry():
    result, _ = _tour(FASTSLAM, "pose", ("odometry",),
                      world_path="examples/worlds/two_rooms_pillars.yaml",
                      robot="examples/09_fastslam/robot.yaml", seconds=150.0)
    assert result.collisions == 0 and result.goals_reached == 13
    corrected, corrected_heading = result.localization_errors()
    odometry, odometry_heading = result.localization_errors("odometry")
    # seed 0: mean 0.096 m against 0.348 m, max 0.154 m against 1.144 m
    assert corrected.mean() < 0.5 * odometry.mean() and corrected.max() < 0.4 * odometry.max()
    assert corrected_heading.mean() < 0.5 * odometry_heading.mean()


def test_the_planned_tour_follows_plans_nearly_as_short_as_the_world_allows():
    from ib2c.designer.robot_description import body_reach
    from ib2c.runtime.plans import plan_length, shortest_path_length

    result, world = _tour(PLANNED, "pose")
    assert result.collisions == 0 and result.goals_reached == 13
    plans = result.plans["plan"]
    assert len(plans) > 10 and all(len(points) >= 1 for _, points in plans)
    goals = np.array(world.goals, dtype=float)
    for _, points in plans:  # every plan ends at a goal, or within its tolerance
        gap = np.hypot(*(goals - points[-1]).T).min()
        assert gap <= world.goal_tolerance + 1e-9
        assert plan_length(points) >= float(np.hypot(*(points[-1] - points[0]))) - 1e-9
    path = result.trajectory[:, :2]
    travelled = float(np.hypot(*np.diff(path, axis=0).T).sum())
    shortest = shortest_path_length(world.geometry(), body_reach(
        load_robot("examples/robots/diff_explorer.yaml").body), world.start, world.goals,
        world.goal_tolerance)
    # seed 0: 23.47 m against 22.58 m
    assert shortest < travelled < 1.15 * shortest

"""Local navigation reproduces the shared vectors of `tests/vectors/navigation/local_*.json`.

The vectors come from `tests/vectors/make_navigation_local_vectors.py`, which computes every
expected value by another route than the library (see its docstring).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ib2c.library.mapping.sector_map import SectorLayout
from ib2c.library.navigation.basic_abilities import s_curve_geometry, s_curve_inclination
from ib2c.library.navigation.curvature_turn import QuarticTurn, TrigonometricTurn
from ib2c.library.navigation.detour import detour_point
from ib2c.library.navigation.elastic_band import BandParameters, ElasticBand
from ib2c.library.navigation.generalized_cones import shore_intersection
from ib2c.library.navigation.path_tracker import PathTracker
from ib2c.library.navigation.polar_histogram import steering_index
from ib2c.library.navigation.river import foot_point, within_segment
from ib2c.library.navigation.turn_profile import SmoothTurn
from ib2c.library.navigation.vehicle_footprint import body_corners, world_corners
from tests.navigation_world import move

HERE = Path(__file__).parent / "vectors"


def load(name: str) -> dict:
    return json.loads((HERE / "navigation" / f"{name}.json").read_text())


def test_vectors_are_up_to_date():
    result = subprocess.run([sys.executable, str(HERE / "make_navigation_local_vectors.py"),
                             "--check"], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


@pytest.mark.parametrize("case", load("local_turn_profile")["cases"], ids=lambda c: str(c["angle"]))
def test_turn_profile(case):
    turn = SmoothTurn.limited(case["angle"], case["limit"])
    assert turn.duration == pytest.approx(case["duration"], rel=1e-9)
    assert turn.amplitude == pytest.approx(case["amplitude"], rel=1e-9)
    assert [turn.rate(t) for t in case["times"]] == pytest.approx(case["rates"], abs=1e-9)
    assert [turn.acceleration(t) for t in case["times"][1:-1]] == pytest.approx(
        case["accelerations"], rel=1e-6)
    assert [turn.heading(t) for t in case["times"]] == pytest.approx(case["headings"], abs=1e-6)


def test_s_curve():
    data = load("local_s_curve")
    for case in data["cases"]:
        assert s_curve_geometry(case["radius"], case["inclination"]) == pytest.approx(
            (case["offset"], case["advance"], case["length"]), abs=1e-9)
    for case in data["inverse"]:
        assert s_curve_inclination(case["radius"], case["offset"]) == pytest.approx(
            case["inclination"], abs=1e-9)


@pytest.mark.parametrize("case", load("local_curvature_turn")["cases"],
                         ids=lambda c: f"{c['radius']}-{c['half_angle']:.3f}")
def test_curvature_turns(case):
    for kind, expected in ((QuarticTurn, case["quartic"]), (TrigonometricTurn, case["cosine"])):
        turn = kind(case["radius"], case["half_angle"])
        assert turn.half_width == pytest.approx(expected["half_width"], rel=1e-9)
        assert turn.amplitude == pytest.approx(expected["amplitude"], rel=1e-9)
        assert turn.clearance == pytest.approx(expected["clearance"], rel=1e-9)
        assert turn.leg_length == pytest.approx(expected["leg_length"], rel=1e-9)
        assert turn.half_length() == pytest.approx(expected["half_length"], rel=1e-6)
    quartic = QuarticTurn(case["radius"], case["half_angle"])
    assert quartic.second(0.0) / 2 == pytest.approx(-1 / (2 * case["radius"]))
    assert (quartic.height(1.0) - quartic.amplitude + 1 / (2 * case["radius"])) == pytest.approx(
        case["quartic"]["quartic"], rel=1e-9)


@pytest.mark.parametrize("case", load("local_path_tracker")["cases"], ids=lambda c: str(c["q0"]))
def test_path_tracker_follows_the_error_law(case):
    speed = case["speed"]
    # start so that z_e = error and z_e' = error rate on the reference x_r = v t, y_r = 0
    x, y = -case["error"][0], -case["error"][1]
    vx, vy = speed - case["error_rate"][0], -case["error_rate"][1]
    tracker = PathTracker(case["q0"], case["q1"], 0.01, 10.0, 50.0)
    tracker.reset(math.hypot(vx, vy))
    pose, out, dt = (x, y, math.atan2(vy, vx)), [0.0, 0.0], 2e-4
    steps = round(case["duration"] / dt)
    for k in range(steps + 1):
        tracker.step(pose, (speed * k * dt, 0.0, speed, 0.0, 0.0, 0.0), dt, out)
        pose = move(pose, out[0], out[1], dt)
    assert tracker.error == pytest.approx(tuple(case["final_error"]), abs=2e-3)
    assert tracker.error_rate == pytest.approx(tuple(case["final_error_rate"]), abs=2e-3)


def test_polar_histogram_choice():
    for case in load("local_polar_histogram")["cases"]:
        layout = SectorLayout(case["start"], case["width"], case["count"])
        assert steering_index(layout, np.array(case["density"]), case["goal"],
                              case["min_width"]) == case["index"], case


def test_elastic_band_update():
    for case in load("local_elastic_band")["cases"]:
        parameters = BandParameters(**case["parameters"])
        band = ElasticBand(parameters, 0.0, 1.0)
        band.reset(case["centres"], 1.0)
        band.count = len(case["centres"])
        band.centres[: band.count] = case["centres"]  # the vector's exact bubbles
        band.spacing = 0.0  # no bubble is dropped
        band.step(case["centres"][0], np.array(case["obstacles"]), 0.1)
        assert band.centres[: band.count] == pytest.approx(np.array(case["moved"]), abs=1e-12)
        assert band.radii[: band.count] == pytest.approx(np.array(case["radii"]), abs=1e-12)


def test_river_foot_points():
    for case in load("local_river_feet")["cases"]:
        q = foot_point(case["point"], case["first"], case["second"])
        assert q == pytest.approx(tuple(case["foot"]), abs=1e-9)
        assert within_segment(q, case["first"], case["second"]) == case["within"]


def test_vehicle_corners():
    for case in load("local_vehicle_corners")["cases"]:
        corners = body_corners(case["length"], case["width"], case["rear_offset"])
        assert world_corners(case["pose"], corners) == pytest.approx(
            np.array(case["corners"]), abs=1e-9)


def test_detour_points():
    for case in load("local_detour_point")["cases"]:
        m = detour_point(case["start"], case["end"], case["centre"], case["radius"],
                         case["side"])
        assert m == pytest.approx(tuple(case["point"]), abs=1e-9)


def test_cone_intersections():
    for case in load("local_cone_intersection")["cases"]:
        s = shore_intersection(case["first"], case["first_angle"], case["second"],
                               case["second_angle"])
        assert s == pytest.approx(tuple(case["crossing"]), abs=1e-9)

"""Landmark triangulation and trilateration, the twin-laser beacon and GPS fixes.

Each printed-formula erratum has a test that evaluates the book's form and shows it misses.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from ib2c.library.localization.active_landmarks import (
    position_from_beacon,
    twin_laser_bearing,
    twin_laser_distance,
)
from ib2c.library.localization.gps import (
    LocalTangentPlane,
    enu_rotation,
    geodetic_to_ecef,
    solve_pseudoranges,
    weighted_fix,
)
from ib2c.library.localization.landmarks import (
    bearing_circle,
    pose_from_three_bearings,
    position_from_two_ranges,
)

VECTORS = json.loads((Path(__file__).parent / "vectors" / "localization.json").read_text())


@pytest.mark.parametrize("case", VECTORS["three_bearings"])
def test_three_bearings_recover_the_pose(case):
    pose = pose_from_three_bearings(case["landmarks"], case["bearings"])
    assert pose[:2] == pytest.approx(case["pose"][:2], abs=1e-9)
    assert math.remainder(pose[2] - case["pose"][2], 2 * math.pi) == pytest.approx(0, abs=1e-9)


@settings(max_examples=200, deadline=None)
@given(st.floats(-20, 20), st.floats(-20, 20), st.floats(-math.pi, math.pi))
def test_three_bearings_property(x, y, heading):
    marks = np.array([[0.0, 5.0], [5.0, 5.0], [5.0, 0.0]])
    radius = math.sqrt(12.5)
    assume(abs(math.hypot(x - 2.5, y - 2.5) - radius) > 0.2)  # not on the circumcircle
    assume(all(math.hypot(x - mx, y - my) > 0.2 for mx, my in marks))
    for i in range(3):  # not collinear with a landmark pair
        p, q = marks[i], marks[(i + 1) % 3]
        d = q - p
        assume(abs(d[0] * (y - p[1]) - d[1] * (x - p[0])) / np.linalg.norm(d) > 0.2)
    bearings = np.arctan2(marks[:, 1] - y, marks[:, 0] - x) - heading
    pose = pose_from_three_bearings(marks, bearings)
    assert pose[:2] == pytest.approx([x, y], abs=1e-6 * (1 + abs(x) + abs(y)) ** 2)


def test_circumcircle_is_singular():
    case = VECTORS["circumcircle"]
    marks = np.array(case["landmarks"])
    x, y = case["position"]
    assert math.hypot(x - 2.5, y - 2.5) == pytest.approx(3.535534, abs=1e-6)
    bearings = np.arctan2(marks[:, 1] - y, marks[:, 0] - x)
    with pytest.raises(ValueError):
        pose_from_three_bearings(marks, bearings, min_centre_distance=1e-4)


def printed_circle_one(p1, p2, phi):
    """Eqs. 4.40–4.47 as printed: midpoint as a half difference, centre moved along the chord."""
    a_star = math.dist(p1, p2)
    radius = a_star / (2 * math.sin(phi))
    xm, ym = (p2[0] - p1[0]) / 2, (p2[1] - p1[1]) / 2
    z = radius * math.cos(phi)
    alpha = math.atan2(p2[1] - p1[1], p2[0] - p1[0])
    return np.array([xm + z * math.cos(alpha), ym + z * math.sin(alpha)]), radius


def printed_circle_two(p2, p3, phi):
    """Eqs. 4.49–4.53 as printed: b* with sin, R₂ without the 2, divisions by cot."""
    alpha = math.atan2(p3[1] - p2[1], p3[0] - p2[0])
    b_star = (p3[0] - p2[0]) / math.sin(alpha)
    radius = b_star / math.sin(phi)
    cot = 1 / math.tan(phi)
    centre = np.array([(p3[0] - p2[0]) / 2 - b_star / (2 * cot * math.sin(alpha)),
                       (p3[1] - p2[1]) / 2 + b_star / (2 * cot * math.cos(alpha))])
    return centre, radius


def test_erratum_4_42_to_4_47_first_circle():
    marks = np.array([[1.0, 6.0], [6.0, 5.0]])
    position = np.array([2.0, 1.5])
    b = np.arctan2(marks[:, 1] - position[1], marks[:, 0] - position[0])
    centre, radius = bearing_circle(marks[0], marks[1], b[1] - b[0])
    # the corrected circle passes through both landmarks and the vehicle
    for point in (*marks, position):
        assert math.dist(centre, point) == pytest.approx(radius, abs=1e-9)
    printed_centre, printed_radius = printed_circle_one(marks[0], marks[1], b[1] - b[0])
    assert abs(printed_radius) == pytest.approx(radius)
    assert abs(math.dist(printed_centre, position) - abs(printed_radius)) > 0.5


def test_erratum_4_49_to_4_53_second_circle():
    marks = np.array([[6.0, 5.0], [4.0, -1.0]])
    position = np.array([1.0, 1.5])
    b = np.arctan2(marks[:, 1] - position[1], marks[:, 0] - position[0])
    phi = math.remainder(b[1] - b[0], 2 * math.pi)
    centre, radius = bearing_circle(marks[0], marks[1], phi)
    for point in (*marks, position):
        assert math.dist(centre, point) == pytest.approx(radius, abs=1e-9)
    printed_centre, printed_radius = printed_circle_two(marks[0], marks[1], phi)
    assert abs(abs(printed_radius) - radius) > 0.5 or \
        abs(math.dist(printed_centre, position) - abs(printed_radius)) > 0.5


@pytest.mark.parametrize("case", VECTORS["two_ranges"])
def test_two_ranges_trilaterate(case):
    point = position_from_two_ranges(case["first"], case["second"], case["range_1"],
                                     case["range_2"], case["side"])
    assert point == pytest.approx(case["position"], abs=1e-9)
    mirror = position_from_two_ranges(case["first"], case["second"], case["range_1"],
                                      case["range_2"], -case["side"])
    assert math.dist(mirror, case["first"]) == pytest.approx(case["range_1"])


def test_erratum_4_59_swapped_ranges():
    case = VECTORS["two_ranges"][1]
    p1, p2 = np.array(case["first"]), np.array(case["second"])
    r1, r2 = case["range_1"], case["range_2"]
    length = np.linalg.norm(p2 - p1)
    printed_x = (r2 ** 2 - r1 ** 2 + length ** 2) / (2 * length)
    corrected_x = (r1 ** 2 - r2 ** 2 + length ** 2) / (2 * length)
    truth_x = np.dot(np.array(case["position"]) - p1, (p2 - p1) / length)
    assert corrected_x == pytest.approx(truth_x)
    assert abs(printed_x - truth_x) > 0.5


def test_two_ranges_that_miss_clamp_to_the_baseline():
    point = position_from_two_ranges([0.0, 0.0], [10.0, 0.0], 4.0, 5.0)
    assert point == pytest.approx([(16.0 - 25.0 + 100.0) / 20.0, 0.0])


def test_twin_laser_distance_and_printed_form_erratum_4_61():
    case = VECTORS["twin_laser"]
    exact = twin_laser_distance(case["separation"], case["period"], case["twin_interval"])
    assert exact == pytest.approx(case["distance"], abs=1e-12)
    printed = case["separation"] / (2 * math.sin(case["twin_interval"] / case["period"]) * math.pi)
    assert printed == pytest.approx(case["printed_distance"], abs=1e-12)
    # first-order agreement only: off by more than rounding, less than a millimetre
    assert 1e-5 < abs(printed - case["distance"]) < 1e-3


def test_twin_laser_bearing_and_position():
    # counter-rotating disks: half a period between the pulses is a quarter turn (180°, not 360°)
    assert twin_laser_bearing(0.2, 0.0, 0.1) == pytest.approx(math.pi / 2)
    assert twin_laser_bearing(0.2, 0.02, 0.04) == pytest.approx(math.pi * 0.05 / 0.2)
    assert position_from_beacon([0, 0], 0.0, 2.0, math.pi / 2) == pytest.approx([0, 2])


def test_gps_pseudorange_fix_matches_catalogue():
    case = VECTORS["gps"]
    assert case["pseudoranges"] == pytest.approx(case["catalogue"]["pseudoranges"], abs=1e-5)
    fix = solve_pseudoranges(case["satellites"], case["pseudoranges"])
    assert fix.position == pytest.approx(case["receiver"], abs=1e-6)
    assert fix.position == pytest.approx(case["catalogue"]["receiver"], abs=1e-5)
    assert fix.clock_bias == pytest.approx(3000.0, abs=1e-6)
    assert fix.iterations <= 8
    assert fix.gdop == pytest.approx(case["gdop"], rel=1e-9)
    assert fix.gdop == pytest.approx(case["catalogue"]["gdop"], abs=5e-4)
    assert fix.pdop == pytest.approx(case["catalogue"]["pdop"], abs=5e-4)
    hdop, vdop = fix.local_dops(enu_rotation(math.radians(49.44), math.radians(7.77)))
    assert hdop ** 2 + vdop ** 2 == pytest.approx(fix.pdop ** 2)


def test_gps_with_more_satellites_is_least_squares():
    rng = np.random.default_rng(5)
    receiver = geodetic_to_ecef(math.radians(10.0), math.radians(20.0), 100.0)
    sats = np.array([geodetic_to_ecef(math.radians(la), math.radians(lo), 2.02e7)
                     for la, lo in [(60, 0), (20, 50), (0, 10), (30, -10), (-10, 30), (45, 45)]])
    d = np.linalg.norm(sats - receiver, axis=1) + 42.0 + rng.normal(0, 1e-3, 6)
    fix = solve_pseudoranges(sats, d)
    assert fix.position == pytest.approx(receiver, abs=0.05)
    assert fix.clock_bias == pytest.approx(-42.0, abs=0.05)
    with pytest.raises(ValueError):
        solve_pseudoranges(sats[:3], d[:3])


def test_wgs84_and_local_plane():
    # the equator at the prime meridian is one semi-major axis from the centre
    assert geodetic_to_ecef(0.0, 0.0) == pytest.approx([6378137.0, 0.0, 0.0])
    # the pole is b = a(1 − f) away
    assert geodetic_to_ecef(math.pi / 2, 0.0)[2] == pytest.approx(6356752.314245, abs=1e-6)
    plane = LocalTangentPlane(math.radians(49.44), math.radians(7.77))
    east, north = plane.to_plane(math.radians(49.44), math.radians(7.77 + 1e-3))
    # a parallel's radius is N cos φ; 1e-3° of longitude along it
    n = 6378137.0 / math.sqrt(1 - 0.00669437999014 * math.sin(math.radians(49.44)) ** 2)
    assert east == pytest.approx(n * math.cos(math.radians(49.44)) * math.radians(1e-3), rel=1e-6)
    assert abs(north) < 1e-3


def test_dop_weighted_fix():
    position, variance = weighted_fix([[0.0, 0.0], [2.0, 2.0], [4.0, 0.0]], [1.0, 1.0, 2.0], 3.0)
    weights = np.array([1.0, 1.0, 0.25]) / 9.0
    assert position == pytest.approx((weights @ np.array([[0, 0], [2, 2], [4, 0.0]]))
                                     / weights.sum())
    assert variance == pytest.approx(1 / weights.sum())

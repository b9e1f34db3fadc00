"""Correlation of laser scans (book §6.2.1, eqs. 6.1–6.15) on the catalogue's room (B2)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.slam.scan_correlation import (
    circular_correlation,
    correlate_scans,
    cyclic_angle_histogram,
    main_direction_points,
    peak_centre,
    point_histogram,
    shift_correlation,
)
from tests.slam_scenes import room_scan

CASES = [  # P1 (x, y, ψ [deg]); the catalogue's lags
    ((0.60, 0.30, 10.0), {"peak": 10, "centre": 10.41, "mx": 10, "my": 5}),
    ((0.45, -0.20, -7.0), {"peak": -7, "centre": -6.55, "mx": 7, "my": -3}),
]


@pytest.mark.parametrize(("pose", "book"), CASES)
def test_catalogue_cases_within_the_acceptance(pose, book):
    r0, a0 = room_scan((0.0, 0.0, 0.0))
    r1, a1 = room_scan((pose[0], pose[1], math.radians(pose[2])))
    result = correlate_scans(r0, a0, r1, a1)
    assert abs(math.degrees(result.rotation) - pose[2]) <= 1.0
    assert abs(result.x - pose[0]) <= 0.06 and abs(result.y - pose[1]) <= 0.06
    assert (result.peak_lag, result.shift_x, result.shift_y) == (book["peak"], book["mx"],
                                                                 book["my"])
    # the catalogue's centre of gravity to a tenth of a bin (walls on bin borders, see vectors)
    assert result.rotation_lag == pytest.approx(book["centre"], abs=0.1)


def _translation_with(rotation_sign: float, pose) -> tuple[int, int]:
    """Δx, Δy bins when scan 1 is turned by φ − γ0 + sign·Δα (γ0 = 0)."""
    r0, a0 = room_scan((0.0, 0.0, 0.0))
    r1, a1 = room_scan(pose)
    turn = correlate_scans(r0, a0, r1, a1).rotation
    p0 = main_direction_points(r0, a0, 0.0)
    p1 = main_direction_points(r1, a1, 0.0, rotation_sign * turn)
    shifts = []
    for axis in (0, 1):
        lags, q = shift_correlation(point_histogram(p0[:, axis], 0.06, 200),
                                    point_histogram(p1[:, axis], 0.06, 200), 30, 100)
        shifts.append(int(lags[np.argmax(q)]))
    return shifts[0], shifts[1]


def test_erratum_6_7_printed_sign_loses_the_translation():
    pose = (0.60, 0.30, math.radians(10.0))
    corrected = _translation_with(+1.0, pose)
    printed = _translation_with(-1.0, pose)  # φ − (γ0 + Δα) as printed in (6.7–6.8)
    assert corrected == (10, 5)
    assert abs(printed[0] * 0.06 - pose[0]) > 0.06 or abs(printed[1] * 0.06 - pose[1]) > 0.06


def test_rotation_sign_follows_the_robot_turn():
    # ψ1 = ψ0 + Δα: a robot turned left (CCW) gives a positive Δα
    r0, a0 = room_scan((0.0, 0.0, 0.0))
    for degrees in (-20.0, -3.0, 4.0, 25.0):
        r1, a1 = room_scan((0.1, 0.1, math.radians(degrees)))
        assert math.degrees(correlate_scans(r0, a0, r1, a1).rotation) == pytest.approx(
            degrees, abs=1.0)


def test_rectangular_room_is_limited_to_under_45_degrees():
    r0, a0 = room_scan((0.0, 0.0, 0.0))
    r1, a1 = room_scan((0.0, 0.0, math.radians(80.0)))
    # 80° looks like −10° in a rectangle's mod-90° symmetry
    assert math.degrees(correlate_scans(r0, a0, r1, a1).rotation) == pytest.approx(-10.0,
                                                                                   abs=1.0)


def test_correlation_against_a_direct_sum():
    rng = np.random.default_rng(2)
    a, b = rng.uniform(0, 5, 12), rng.uniform(0, 5, 12)
    lags, values = circular_correlation(a, b)
    for m, value in zip(lags, values, strict=True):
        direct = sum((a[k] - a.mean()) * (b[(k - m) % 12] - b.mean()) for k in range(12)) / 24
        assert value == pytest.approx(direct, abs=1e-12)


def test_histograms_skip_missing_beams_and_count_by_bin():
    ranges = np.array([1.0, np.inf, 1.0, np.nan])
    angles = np.radians([0.0, 90.0, 180.0, 270.0])
    # pairs (0, 2) and, cyclically, (2, 0) both vote for direction 0; the rest has no range
    assert cyclic_angle_histogram(ranges, angles, 2, math.pi / 2).tolist() == [2.0, 0.0]
    assert point_histogram(np.array([0.0, 0.059, 0.06, -0.001, np.nan]), 0.06, 2).tolist() == \
        [0.0, 1.0, 2.0, 1.0]


def test_peak_centre_wraps_round_the_circle():
    lags = np.arange(-4, 4)
    values = np.array([2.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, 2.0])  # lags −4 and 3 touch
    # lag 3 continues lag −4 across the wrap as −5: (2·(−4) + 2·(−5)) / 4
    assert peak_centre(lags, values) == pytest.approx(-4.5)
    assert peak_centre(lags, values, circular=False) == pytest.approx(-4.0)


def test_the_skill_reproduces_the_catalogue_case():
    from ib2c.library.slam.skills_scan_correlation import ScanCorrelation

    module = ScanCorrelation({"beams": 720, "first_angle": -math.pi,
                              "angle_increment": 2 * math.pi / 720})
    out = [0.0, 0.0, 0.0]
    module.step([room_scan((0.0, 0.0, 0.0))[0]], 0.1, out)
    assert out == pytest.approx([0.0, 0.0, 0.0], abs=1e-12)
    module.step([room_scan((0.60, 0.30, math.radians(10.0)))[0]], 0.1, out)
    assert abs(math.degrees(out[0]) - 10.0) <= 1.0
    assert out[1:] == pytest.approx([0.60, 0.30], abs=1e-9)  # m_x = 10, m_y = 5 bins
    module.step([np.full(720, np.nan)], 0.1, out)
    assert all(math.isnan(v) for v in out)
    module.reset()  # the next scan is the new reference
    module.step([room_scan((0.60, 0.30, math.radians(10.0)))[0]], 0.1, out)
    assert out == pytest.approx([0.0, 0.0, 0.0], abs=1e-12)

"""Laser features: safety fence (Python and C++), angle histogram, box, edges, lines."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.library.localization.angle_histogram import (
    angle_histogram,
    box_feature,
    heading_in_room,
    scan_to_points,
    wall_direction,
)
from ib2c.library.localization.safety_fence import FenceState, SafetyFence, cone_half_angle
from ib2c.library.localization.scan_edges import angle_edges, range_edges
from ib2c.library.localization.split_and_merge import (
    chord_distances,
    cluster_scan,
    extract_lines,
    fit_line,
    project_onto_line,
    split,
)
from tests.cpp_support import compile_cpp, have_compiler, run_numbers

VECTORS = json.loads((Path(__file__).parent / "vectors" / "localization.json").read_text())
BEAMS = np.radians(np.arange(-90.0, 90.5, 1.0))


def fence_by_geometry(ranges, width, r01, r02):
    """Classification straight from the cone definition, beam by beam."""
    state = FenceState.FREE
    for r, phi in zip(ranges, BEAMS, strict=True):
        if abs(phi) <= math.atan(width / (2 * r01)) and r < r01:
            return FenceState.EMERGENCY_STOP
        if abs(phi) <= math.atan(width / (2 * r02)) and r < r02:
            state = FenceState.EVADE
    return state


def test_cone_angle_formula():
    # α = 2·arctan(b/(2 r₀)): a 0.6 m wide vehicle at 0.3 m sees a right angle
    assert 2 * cone_half_angle(0.6, 0.3) == pytest.approx(math.pi / 2)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(0.05, 5.0), min_size=len(BEAMS), max_size=len(BEAMS)))
def test_fence_matches_cone_geometry(ranges):
    ranges = np.array(ranges)
    fence = SafetyFence(0.6, 0.5, 1.5, BEAMS)
    assert fence.classify(ranges) == fence_by_geometry(ranges, 0.6, 0.5, 1.5)
    sectors = fence.sector_distances(ranges, np.empty(3))
    half = math.atan(0.6 / 3.0)
    assert sectors[1] == ranges[np.abs(BEAMS) <= half].min()
    assert sectors[0] == ranges[BEAMS > half].min()
    assert sectors[2] == ranges[BEAMS < -half].min()


def test_fence_sees_near_point_beside_the_cone_only_in_a_side_sector():
    ranges = np.full(len(BEAMS), 10.0)
    ranges[BEAMS == np.radians(40.0)] = 0.3  # close, but outside the narrow cone
    fence = SafetyFence(0.6, 0.5, 1.5, BEAMS)
    assert fence.classify(ranges) is FenceState.FREE
    assert fence.sector_distances(ranges, np.empty(3))[0] == 0.3


CPP_FENCE = r"""
#include <cstdio>
#include "ib2c/skills/safety_fence.hpp"
int main() {
  ib2c::skills::SafetyFence<double, 181> fence;
  fence.width = 0.6; fence.emergency_distance = 0.5; fence.evade_distance = 1.5;
  for (int i = 0; i < 181; ++i) fence.angles[i] = (i - 90) * 3.14159265358979323846 / 180.0;
  std::array<double, 181> r{};
  for (;;) {
    for (auto& v : r) if (std::scanf("%lf", &v) != 1) return 0;
    std::array<double, 3> s{};
    fence.sector_distances(r, s);
    std::printf("%d %.17g %.17g %.17g\n", static_cast<int>(fence.classify(r)), s[0], s[1], s[2]);
  }
}
"""


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_cpp_fence_matches_python():
    rng = np.random.default_rng(11)
    scans = [rng.uniform(0.05, 4.0, len(BEAMS)) for _ in range(40)]
    scans += [np.full(len(BEAMS), 0.45), np.full(len(BEAMS), 1.2), np.full(len(BEAMS), 3.0)]
    got = run_numbers(compile_cpp(CPP_FENCE), [s.tolist() for s in scans])
    fence = SafetyFence(0.6, 0.5, 1.5, np.arange(-90, 91) * math.pi / 180.0)
    for row, scan in zip(got, scans, strict=True):
        assert row[0] == int(fence.classify(scan))
        assert row[1:] == fence.sector_distances(scan, np.empty(3)).tolist()


def room_scan(width, depth, centre, heading, beams=720):
    """Ranges from a vehicle at `centre` with `heading` inside an axis-parallel room."""
    angles = np.linspace(-math.pi, math.pi, beams, endpoint=False)
    world = angles + heading
    c, s = np.cos(world), np.sin(world)
    with np.errstate(divide="ignore"):
        tx = np.where(c > 0, (width / 2 - centre[0]) / c, (-width / 2 - centre[0]) / c)
        ty = np.where(s > 0, (depth / 2 - centre[1]) / s, (-depth / 2 - centre[1]) / s)
    return np.minimum(np.abs(tx), np.abs(ty)), angles


def test_room_direction_heading_and_box():
    heading = math.radians(25.25)
    ranges, angles = room_scan(6.0, 4.0, (1.0, -0.5), heading)
    width = math.radians(0.5)
    hist = angle_histogram(ranges, angles, step=3, bin_width=width)
    phi = wall_direction(hist, width)
    # the walls run at −heading (mod π/2) in the vehicle frame
    assert math.remainder(phi + heading, math.pi / 2) == pytest.approx(0.0, abs=width)
    assert heading_in_room(phi) == pytest.approx(heading, abs=width)
    lx, ly = sorted(box_feature(scan_to_points(ranges, angles), phi, 0.05))
    assert (lx, ly) == (pytest.approx(4.0, abs=0.1), pytest.approx(6.0, abs=0.1))


def test_erratum_4_38_bin_centres_remove_the_half_bin_bias():
    width = math.radians(1.0)
    hist = np.zeros(180)
    hist[30] = 1.0  # every vote in [30°, 31°): the unbiased estimate is its centre
    corrected = wall_direction(hist, width, half_window=0)
    printed = 30 * width  # Σ nⱼ·j·δα / Σ nⱼ
    assert corrected == pytest.approx(math.radians(30.5))
    assert abs(printed - math.radians(30.5)) == pytest.approx(width / 2)


def test_histogram_is_circular():
    # a wall along the x-axis votes near 0 and near π; the peak must not split
    x = np.linspace(-3, 3, 61)
    points = np.c_[x, np.full_like(x, 1.0) + 1e-9 * np.sin(17 * x)]
    ranges, angles = np.hypot(points[:, 0], points[:, 1]), np.arctan2(points[:, 1], points[:, 0])
    hist = angle_histogram(ranges, angles, 3, math.radians(1.0))
    phi = wall_direction(hist, math.radians(1.0))
    assert min(phi, math.pi - phi) < math.radians(1.0)


def test_range_edges_catalogue_vector():
    case = VECTORS["edges"]
    assert range_edges(np.array(case["ranges"], dtype=float), case["threshold"]).tolist() \
        == case["indices"]


def test_angle_edges_find_the_room_corner():
    side = np.linspace(0, 2, 21)
    points = np.r_[np.c_[side, np.zeros(21)], np.c_[np.full(20, 2.0), side[1:]]]
    assert angle_edges(points, 3, math.radians(30)).tolist() == [19, 20, 21]


@pytest.mark.parametrize("case", VECTORS["split"])
def test_split_catalogue_vectors(case):
    points = np.array(case["points"], dtype=float)
    assert split(points, case["tolerance"]) == [tuple(p) for p in case["pieces"]]
    lines = extract_lines(points, max_gap=1.5, tolerance=case["tolerance"])
    assert [(s.first, s.last) for s in lines] == [tuple(p) for p in case["pieces"]]
    if "h_of_3" in case:
        assert chord_distances(points)[3] == pytest.approx(case["h_of_3"], abs=1e-6)


@pytest.mark.parametrize("case", VECTORS["regression"])
def test_regression_catalogue_vectors(case):
    centroid, gamma = fit_line(np.array(case["points"], dtype=float))
    assert centroid == pytest.approx(tuple(case["centroid"]), abs=1e-12)
    assert math.degrees(gamma) == pytest.approx(case["degrees"], abs=1e-6)


def test_erratum_5_15_printed_b_gives_the_wrong_direction():
    points = np.array(VECTORS["regression"][3]["points"], dtype=float)
    d = points - points.mean(axis=0)
    a = float(d[:, 0] @ d[:, 1])
    printed_b = a  # 5.15 as printed
    z = -printed_b / (2 * a) + math.sqrt(1 + printed_b ** 2 / (4 * a ** 2))
    printed_gamma = math.degrees(math.atan(z))
    assert abs(printed_gamma - VECTORS["regression"][3]["degrees"]) > 1.0
    _, gamma = fit_line(points)
    assert math.degrees(gamma) == pytest.approx(VECTORS["regression"][3]["degrees"], abs=1e-6)


@settings(max_examples=200, deadline=None)
@given(st.floats(-math.pi / 2 + 0.01, math.pi / 2), st.floats(-5, 5), st.floats(-5, 5))
def test_fit_line_minimises_perpendicular_distances(gamma, ox, oy):
    rng = np.random.default_rng(abs(int(gamma * 1e6)))
    t = np.linspace(-2, 2, 15)
    noise = rng.normal(0, 0.02, 15)
    points = np.c_[ox + t * math.cos(gamma) - noise * math.sin(gamma),
                   oy + t * math.sin(gamma) + noise * math.cos(gamma)]
    centroid, fitted = fit_line(points)

    def cost(direction):
        n = np.array([-math.sin(direction), math.cos(direction)])
        return float((((points - centroid) @ n) ** 2).sum())

    assert cost(fitted) <= cost(fitted + 0.01) and cost(fitted) <= cost(fitted - 0.01)
    assert abs(math.remainder(fitted - gamma, math.pi)) < 0.05


def test_end_point_shift_moves_along_the_normal():
    # book 5.17–5.21 print Δx = +h·sin ψ; the foot of the perpendicular needs −h·sin ψ
    point, psi = np.array([1.0, 2.0]), math.radians(30.0)
    foot = np.array(project_onto_line(point, (0.0, 0.0), psi))
    direction = np.array([math.cos(psi), math.sin(psi)])
    assert abs(float(foot[0] * direction[1] - foot[1] * direction[0])) < 1e-12  # on the line
    assert float((point - foot) @ direction) == pytest.approx(0.0, abs=1e-12)
    h = point[1] * math.cos(psi) - point[0] * math.sin(psi)
    printed = point - np.array([-h * math.sin(psi), h * math.cos(psi)]) * [-1, 1]
    assert np.linalg.norm(printed - foot) > 0.1


def test_clustering_bridges_one_outlier_and_drops_small_clusters():
    x = np.linspace(0, 1, 11)
    points = np.c_[x, np.zeros(11)]
    points[5] = [0.5, 3.0]  # one outlier inside the run
    points = np.r_[points, [[8.0, 8.0], [8.05, 8.0]]]  # a two-point corner
    assert cluster_scan(points, 0.25, 3) == [(0, 10)]
    lines = extract_lines(np.delete(points, 5, axis=0)[:10], 0.25, 0.05)
    assert len(lines) == 1 and lines[0].length == pytest.approx(1.0)

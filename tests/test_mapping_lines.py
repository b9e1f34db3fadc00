"""Line maps (book §5.1.1): Algorithm 5.1, end-point fit, regression, shift, fusion, sides."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.localization.split_and_merge import fit_line
from ib2c.library.mapping.lines import (
    chord_offsets,
    end_point_fit,
    fuse_book,
    fuse_lines,
    is_room,
    regression_line,
    segment_scan,
    shift_end_points,
    side_of_line,
    signed_area,
)
from tests.test_errata import CATALOGUE_SCAN, book_segmentation

ROTATED = [(0, 0), (0.7160, 0.7598), (1.5821, 1.2598), (2.4481, 1.7598), (3.4641, 2.0)]
FLAT = [(0, 0), (1, 0.3), (2, 0.3), (3, 0.3), (4, 0)]


# --- Algorithm 5.1 ----------------------------------------------------------------------------
def test_segmentation_matches_the_catalogue():
    result = segment_scan(CATALOGUE_SCAN, 0.25, 2)
    assert result.clusters == [[0, 1, 2, 3, 4, 6, 7, 8], [9, 10, 11], [13, 14]]
    assert result.corners == [[5], [12], [13, 14]]
    assert result.segments == [[0, 1, 2, 3, 4, 6, 7, 8], [9, 10, 11]]


def test_erratum_alg_5_1_printed_walk_differs_from_the_library():
    # Each printed bug changes the result (or hangs); the library gives the corrected one.
    corrected = segment_scan(CATALOGUE_SCAN, 0.25, 2)
    assert book_segmentation(CATALOGUE_SCAN, outlier_step=1)[2] != corrected.segments
    assert book_segmentation(CATALOGUE_SCAN, count_segments_with_k=False)[2] != \
        corrected.segments
    assert book_segmentation(CATALOGUE_SCAN, last_point=False)[0] != corrected.clusters
    with pytest.raises(RuntimeError):
        book_segmentation(CATALOGUE_SCAN, isolated_step=0)
    assert book_segmentation(CATALOGUE_SCAN)[0] == corrected.clusters


def test_segmentation_of_tiny_scans():
    assert segment_scan(np.zeros((0, 2)), 0.1, 1).clusters == []
    assert segment_scan([(0, 0)], 0.1, 1).corners == [[0]]
    two = segment_scan([(0, 0), (1, 0)], 0.1, 1)
    assert two.clusters == [[0], [1]] and two.segments == []
    with pytest.raises(ValueError):
        segment_scan([(0, 0)], 0.0, 1)


def test_after_an_isolated_point_the_cluster_opens_at_the_next_point():
    # P0 far from P1; P1 far from P2 but near P3; the book makes P1 a corner and opens the
    # next cluster at P2 (it never bridges from the isolated point).
    pts = [(0, 0), (5, 0), (9, 0), (5.1, 0), (9.1, 0)]
    result = segment_scan(pts, 0.25, 1)
    assert result.corners[0] == [1]
    assert [2, 4] in result.clusters


# --- end-point fit ----------------------------------------------------------------------------
def test_end_point_fit_of_an_l_with_a_vertical_leg():
    # atan2 keeps the vertical chord from (3,0) to (3,3) valid; the corner is vertex 3.
    pts = [(0, 0), (1, 0.02), (2, -0.02), (3, 0), (3.01, 1), (2.99, 2), (3, 3)]
    assert end_point_fit(pts, 0.1) == [0, 3, 6]
    assert end_point_fit(pts, 5.0) == [0, 6]


def test_chord_offsets_by_hand():
    # chord (0,0)→(4,0): offsets are the y values (5.3 with ψ = 0)
    assert chord_offsets(FLAT).tolist() == pytest.approx([0, 0.3, 0.3, 0.3, 0])


# --- regression line --------------------------------------------------------------------------
def test_regression_line_by_hand():
    # FLAT: y_s = 0.18, a = Σ(x−2)(y−0.18) = 0 by symmetry → horizontal (b' > 0)
    line = regression_line(FLAT)
    assert line.centroid == pytest.approx((2.0, 0.18))
    assert line.direction == 0.0 and line.a == pytest.approx(0.0, abs=1e-12)
    # Sxx = 4 + 1 + 0 + 1 + 4 = 10, Syy = 3·0.12² + 2·0.18² = 0.108
    assert line.b_prime == pytest.approx(10.0 - 0.108)
    assert line.residual == pytest.approx(3 * 0.12 ** 2 + 2 * 0.18 ** 2)
    vertical = regression_line([(1, 0), (1, 1), (1, 2)])
    assert vertical.direction == pytest.approx(math.pi / 2)
    rotated = regression_line(ROTATED)
    assert math.degrees(rotated.direction) == pytest.approx(30.0, abs=1e-2)


def test_regression_line_agrees_with_the_atan2_form():
    rng = np.random.default_rng(8)
    for _ in range(20):
        pts = rng.normal(size=(7, 2)) * [3.0, 0.4] @ np.array([[0.6, 0.8], [-0.8, 0.6]])
        line = regression_line(pts)
        _, gamma = fit_line(pts)
        assert math.remainder(line.direction - gamma, math.pi) == pytest.approx(0.0, abs=1e-9)


def test_erratum_5_15_printed_b_is_not_the_minimum():
    # Printed (5.15) sets b' = a, so z² + z − 1 = 0 for any a ≠ 0: z = (−1 ± √5)/2.
    # For points on y = 2x the true slope is 2; the printed roots are 0.618 and −1.618.
    pts = np.array([(0, 0), (1, 2), (2, 4), (3, 6.0)])
    printed_roots = [(-1 + math.sqrt(5)) / 2, (-1 - math.sqrt(5)) / 2]
    assert all(abs(z - 2.0) > 1.0 for z in printed_roots)
    line = regression_line(pts)
    assert math.tan(line.direction) == pytest.approx(2.0)
    assert line.residual == pytest.approx(0.0, abs=1e-12)


def test_regression_rejects_degenerate_input():
    with pytest.raises(ValueError):
        regression_line([(1, 1)])
    with pytest.raises(ValueError):
        regression_line([(1, 1), (1, 1)])


# --- end-point shift --------------------------------------------------------------------------
def test_shift_matches_the_catalogue():
    q, r = shift_end_points(FLAT)
    assert q.tolist() == pytest.approx([0.0, 0.18]) and r.tolist() == pytest.approx([4.0, 0.18])
    q, r = shift_end_points(ROTATED)
    assert q.tolist() == pytest.approx([-0.0900, 0.1559], abs=1e-4)
    assert r.tolist() == pytest.approx([3.3741, 2.1559], abs=1e-4)


def test_erratum_5_17_5_20_printed_shift_leaves_the_line():
    pts = np.array(ROTATED)
    psi = math.atan2(pts[-1, 1] - pts[0, 1], pts[-1, 0] - pts[0, 0])
    xs, ys = pts.mean(axis=0)
    h_s = (ys - pts[0, 1]) * math.cos(psi) - (xs - pts[0, 0]) * math.sin(psi)
    printed_q = pts[0] + [h_s * math.sin(psi), h_s * math.cos(psi)]  # Δx = +h_s sin ψ
    line = regression_line(pts)
    assert abs(line.distances(printed_q)[0]) > 0.08  # 2·h_s·sin²ψ = 0.09 off
    q, _ = shift_end_points(pts)
    assert abs(line.distances(q)[0]) < 1e-3
    # (5.17) printed with (x_i − x_s): for the first point that is x_q − x_s, the wrong sign
    printed_h = (ys - pts[0, 1]) * math.cos(psi) - (pts[0, 0] - xs) * math.sin(psi)
    assert abs(printed_h - 0.18) > 0.1 and h_s == pytest.approx(0.18, abs=1e-4)


# --- fusion -----------------------------------------------------------------------------------
def test_fusion_rule_1_needs_the_second_line_to_reach_beyond():
    first = ((0, 0), (2, 0))
    longer = ((1.5, 0.01), (4, 0.0))     # |P'i P'k| = 2.5 > |P'i Pk| = 0.5
    shorter = ((0.5, 0.01), (1.5, 0.0))  # ends before P_k
    merged = fuse_book(first, longer, 0.05, 0.1)
    assert merged is not None and merged[1].tolist() == [4.0, 0.0]
    assert fuse_book(first, shorter, 0.05, 0.1) is None


def test_erratum_fusion_rule_1_printed_inequality_cuts_the_first_line():
    # Printed |P'i Pk| > |P'i P'k| accepts the inner line and would return (P_i, P'_k),
    # shorter than the first line; the corrected rule does not merge it that way.
    first, inner = ((0, 0), (2, 0)), ((0.5, 0.01), (1.5, 0.0))
    p_k, q_i, q_k = np.array(first[1]), np.array(inner[0]), np.array(inner[1])
    printed_accepts = np.linalg.norm(p_k - q_i) > np.linalg.norm(q_k - q_i)
    assert printed_accepts and np.linalg.norm(q_k - np.array(first[0])) < 2.0
    assert fuse_book(first, inner, 0.05, 0.1) is None


def test_fusion_rule_2_small_gap():
    merged = fuse_book(((0, 0), (2, 0)), ((2.05, 0.03), (4, 0.3)), 0.05, 0.1)
    assert merged is not None and merged[1].tolist() == [4.0, 0.3]


def test_general_fusion():
    fused = fuse_lines(((0, 0), (2, 0)), ((1, 0.01), (3.5, -0.01)), 0.1, 0.05, 0.1)
    assert fused is not None
    # longer line (1,0.01)→(3.5,−0.01) spans 2.5; extremes project to x ≈ 0 and 3.5
    xs = sorted(p[0] for p in fused)
    assert xs == pytest.approx([0.0, 3.5], abs=1e-3)
    assert fuse_lines(((0, 0), (2, 0)), ((0, 1), (2, 1)), 0.1, 0.05, 0.1) is None  # parallel
    assert fuse_lines(((0, 0), (2, 0)), ((1, 0), (1, 2)), 0.1, 0.05, 0.1) is None  # crossing
    assert fuse_lines(((0, 0), (2, 0)), ((2.5, 0), (4, 0)), 0.1, 0.05, 0.1) is None  # gap


# --- oriented lines ---------------------------------------------------------------------------
def test_free_side_is_right_of_the_swept_direction():
    assert (side_of_line((0, 0), (0, 2), [(1, 1), (-1, 1)]) * [1, 1]).tolist() == [-2.0, 2.0]


def test_room_is_clockwise_obstacle_counter_clockwise():
    room = [(0, 0), (0, 3), (4, 3), (4, 0)]
    assert signed_area(room) == -12.0 and is_room(room)
    assert not is_room(room[::-1])


def test_regression_line_with_a_subnormal_correlation_is_the_axis_line():
    # points almost on the x axis: Σ(x−x̄)(y−ȳ) is subnormal, 4a² underflows to 0
    points = [(0.0, 0.0), (1.0, 1e-160), (2.0, 0.0), (3.0, -1e-160)]
    line = regression_line(points)
    assert abs(line.direction) < 1e-150 and line.residual < 1e-300
    vertical = regression_line([(y, x) for x, y in points])
    assert abs(abs(vertical.direction) - math.pi / 2) < 1e-12

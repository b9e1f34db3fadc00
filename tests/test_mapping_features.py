"""Feature maps (book §5.1.2–5.1.3): RANSAC planes, invariants, anchor points, matching."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.mapping.invariants import (
    axis_distances,
    centre_of_gravity,
    inertia_ellipse,
    moment,
    second_moment,
    smoothed_distances,
)
from ib2c.library.mapping.ransac import extract_planes, fit_plane, sampling_limit
from ib2c.library.mapping.segmentation import (
    JUMP_EDGE,
    WALL_CORNER,
    WALL_END,
    anchor_distances,
    anchor_points,
    feature_distance,
    match_graphs,
    normalise_continuous,
    normalise_ordered,
    segment_ranges,
)

CLOUD = [(2, 0), (-2, 0), (0, 1), (0, -1), (1, 0.5), (-1, -0.5)]


# --- invariants (A8) --------------------------------------------------------------------------
def test_catalogue_invariants():
    assert centre_of_gravity(CLOUD) == (0.0, 0.0)
    assert [second_moment(CLOUD, math.radians(a)) for a in (0, 45, 90, 135)] == pytest.approx(
        [2.5, 5.25, 10.0, 7.25])
    e = inertia_ellipse(CLOUD)
    assert e.f_min == pytest.approx(2.368956, abs=1e-6)
    assert math.degrees(e.direction) == pytest.approx(7.465709, abs=1e-6)
    assert e.f_max == pytest.approx(10.131044, abs=1e-6)
    assert e.ratio == pytest.approx(0.233831, abs=1e-6)
    assert e.axis_ratio == pytest.approx(0.483561, abs=1e-6)
    assert [moment(CLOUD, 2, 0), moment(CLOUD, 0, 2), moment(CLOUD, 1, 1)] == pytest.approx(
        [1.666667, 0.416667, 0.166667], abs=1e-6)
    assert moment(CLOUD, 1, 0) == 0.0


def test_ellipse_extremes_are_the_extremes_of_the_sweep():
    sweep = [second_moment(CLOUD, a) for a in np.linspace(-math.pi / 2, math.pi / 2, 2001)]
    e = inertia_ellipse(CLOUD)
    assert min(sweep) == pytest.approx(e.f_min, abs=1e-4)
    assert max(sweep) == pytest.approx(e.f_max, abs=1e-4)


def test_erratum_5_35_printed_sign_is_not_translation_invariant():
    # d = (y − y_s) − tan ψ (x − x_s) expands to y − y_s − tan ψ·x + tan ψ·x_s; the printed
    # "− tan ψ·x_s" changes when the cloud is moved along x.
    psi = math.radians(30.0)
    shifted = np.array(CLOUD) + [5.0, 0.0]
    xs, ys = centre_of_gravity(shifted)
    printed = ((shifted[:, 1] - ys - math.tan(psi) * shifted[:, 0] - math.tan(psi) * xs)
               * math.cos(psi))
    truth = axis_distances(CLOUD, psi)
    assert np.abs(printed - truth).max() > 1.0
    assert axis_distances(shifted, psi) == pytest.approx(truth)


def test_catalogue_smoothing():
    assert smoothed_distances(CLOUD, 0.0, 4.0).tolist() == pytest.approx(
        [0, 0, 0.747626, -0.747626, 0.463551, -0.463551], abs=1e-6)


# --- RANSAC planes (A7) -----------------------------------------------------------------------
def room_cloud(rng, scale: int = 2):
    """Floor z = 0 (2.4 m × 2.4 m) and a wall x = 2.4, both 4 mm noise, plus clutter."""
    floor = np.c_[rng.uniform(0, 2.4, (3000 * scale, 2)), rng.normal(0, 0.004, 3000 * scale)]
    wall = np.c_[2.4 + rng.normal(0, 0.004, 2000 * scale), rng.uniform(0, 2.4, 2000 * scale),
                 rng.uniform(0.25, 2.0, 2000 * scale)]
    clutter = rng.uniform([0.3, 0.3, 0.5], [1.8, 1.8, 1.5], (100 * scale, 3))
    return np.vstack([floor, wall, clutter])


def test_planes_of_a_floor_and_a_wall():
    rng = np.random.default_rng(12)
    cloud = room_cloud(rng)
    planes = extract_planes(cloud, np.random.default_rng(5))
    assert len(planes) == 2
    floor, wall = planes
    assert abs(floor.normal[2]) == pytest.approx(1.0, abs=1e-3)
    assert abs(floor.offset) < 0.005
    assert abs(wall.normal[0]) == pytest.approx(1.0, abs=1e-3)
    assert abs(wall.offset) == pytest.approx(2.4, abs=0.005)
    assert np.abs(floor.distances(cloud[floor.members])).max() <= 0.05 + 1e-9
    assert len(floor.members) > 5500 and len(wall.members) > 3600
    assert floor.cells >= 10 and wall.lower[0] > 2.3


def test_planes_are_reproducible_with_a_seed():
    cloud = room_cloud(np.random.default_rng(2), scale=1)
    first = extract_planes(cloud, np.random.default_rng(9))
    second = extract_planes(cloud, np.random.default_rng(9))
    assert len(first) == 2
    assert [p.members.tolist() for p in first] == [p.members.tolist() for p in second]


def test_few_supporting_cells_are_discarded():
    rng = np.random.default_rng(3)
    patch = np.c_[rng.uniform(0, 0.35, (400, 2)), np.zeros(400)]  # four cells only
    assert extract_planes(patch, rng) == []
    assert len(extract_planes(patch, rng, min_cells=4)) == 1
    with pytest.raises(ValueError):
        extract_planes(np.zeros((4, 2)), rng)


def test_pca_plane_by_hand_and_sampling_limit():
    normal, offset = fit_plane([(0, 0, 1), (1, 0, 2), (0, 1, 1), (1, 1, 2.0)])  # z = x + 1
    n = normal * np.sign(normal[2])
    assert n == pytest.approx([-1 / math.sqrt(2), 0, 1 / math.sqrt(2)])
    assert offset * np.sign(normal[2]) == pytest.approx(1 / math.sqrt(2))
    assert sampling_limit(0.10, math.radians(0.5)) == pytest.approx(11.4589, abs=1e-4)


# --- segmentation and anchor points (A10) -----------------------------------------------------
def test_range_segmentation_branches():
    # 1: join; 2: outlier 3 bridged; 4 at i = 5: 3.0 and 5.0 jump twice → 6 singular, a
    # segment opens at 7; 3 at i = 7: 5.0 → 1.0 is a jump, then 1.0 → 1.1 is smooth
    r = [2.0, 2.1, 2.0, 4.0, 2.1, 2.0, 3.0, 5.0, 1.0, 1.1]
    s = segment_ranges(r, 0.5)
    assert s.segments == [[0, 1, 2, 4, 5], [7], [8, 9]]
    assert s.singular == [3, 6] and s.jumps == [5, 7]


def test_erratum_alg_5_3_branch_three_reads_the_next_difference():
    # Printed δr_i in branch 3 repeats the failed test of branch 1, so branch 3 never fires:
    # the jump after beam 1 would fall to branch 4 and make beam 2, the first of the far
    # wall, a singular point. Read as Δr_{i+1}, beam 2 opens the new segment.
    r = np.array([1.0, 1.0, 3.0, 3.0, 3.0])
    s = 0.5
    printed_branch_3 = abs(r[2] - r[1]) < s
    corrected_branch_3 = abs(r[3] - r[2]) < s
    assert not printed_branch_3 and corrected_branch_3
    result = segment_ranges(r, s)
    assert result.segments == [[0, 1], [2, 3, 4]] and result.singular == []
    assert result.jumps == [1]


def test_anchor_points_of_a_corner_a_box_and_a_cylinder():
    phi = np.radians(np.arange(-40.0, 60.5, 1.0))
    with np.errstate(divide="ignore"):
        r = np.minimum(2 / np.cos(phi), np.where(phi > 0, 1.5 / np.abs(np.sin(phi)), 9.0))
    r[10:20] = 1.0
    found = [(a.index, a.kind) for a in anchor_points(r, phi, 0.3)]
    corner = round(math.degrees(math.atan2(1.5, 2.0))) + 40  # beam nearest 36.87°
    assert found == [(10, JUMP_EDGE), (19, JUMP_EDGE), (corner, WALL_CORNER)]
    # a cylinder of radius 0.5 at (2, 0) in front of the wall x = 2.5
    phi = np.radians(np.arange(-45.0, 45.5, 0.5))
    d = np.c_[np.cos(phi), np.sin(phi)]
    b = d @ [2.0, 0.0]
    disc = b * b - (4.0 - 0.25)
    with np.errstate(invalid="ignore"):
        hit = np.where(disc >= 0, b - np.sqrt(np.maximum(disc, 0)), np.inf)
    r = np.minimum(hit, 2.5 / np.cos(phi))
    kinds = [a.kind for a in anchor_points(r, phi, 0.3, angle_tolerance=math.radians(1.0))]
    assert kinds.count(JUMP_EDGE) == 2 and kinds.count(WALL_END) == 2


def test_anchor_distances_are_pose_invariant():
    rng = np.random.default_rng(6)
    world = rng.uniform(-3, 3, (5, 2))
    matrices = []
    for x, y, heading in ((0.0, 0.0, 0.0), (0.7, -0.4, 1.1)):
        rel = world - [x, y]
        matrices.append(anchor_distances(np.hypot(rel[:, 0], rel[:, 1]),
                                         np.arctan2(rel[:, 1], rel[:, 0]) - heading))
    truth = np.linalg.norm(world[:, None] - world[None], axis=2)
    assert matrices[0] == pytest.approx(truth) and matrices[1] == pytest.approx(truth)


# --- graph comparison (A11) and feature matching (A12) ----------------------------------------
def test_catalogue_graph_comparison_with_occlusion_and_ghost():
    stored = np.array([(0, 0), (4, 0), (4, 3), (0, 3.0)])
    c, s = math.cos(0.6), math.sin(0.6)
    seen = np.array([(0, 0), (4, 0), (4, 3), (1, 1.0)])  # A, B, C and the ghost E
    seen = seen @ np.array([[c, s], [-s, c]]) + [2.0, -1.0]
    g = np.linalg.norm(stored[:, None] - stored[None], axis=2)
    h = np.linalg.norm(seen[:, None] - seen[None], axis=2)
    match = match_graphs(g, h, 0.05, [3] * 4, [3] * 4)
    assert match.mapping == {0: 0, 1: 1, 2: 2} and match.score == 3  # distances 4, 3, 5
    assert match_graphs(g, h, 0.05, [3] * 4, [2] * 4).score == 0  # types must agree
    # Shuffled (E, C, A, B): the rectangle's half-turn symmetry makes A→C*, C→A*, D→B* just
    # as consistent; either answer has three matched distances and leaves the ghost out.
    order = [3, 2, 0, 1]
    shuffled = match_graphs(g, h[order][:, order], 0.05)
    assert shuffled.score == 3 and 0 not in shuffled.mapping.values()
    assert shuffled.mapping in ({0: 2, 1: 3, 2: 1}, {0: 1, 2: 2, 3: 3})


def test_feature_distances():
    assert normalise_continuous(7.0, 2.0, 12.0) == pytest.approx(0.5)
    assert [normalise_ordered(r, 3) for r in (1, 2, 3)] == [0.0, 0.5, 1.0]
    with pytest.raises(ValueError):
        normalise_ordered(4, 3)
    assert feature_distance([0.1, 0.9], [0.4, 0.5]) == pytest.approx(0.5)
    assert feature_distance([0.1, 0.9], [0.4, 0.5], [("a", "a")]) == pytest.approx(0.5)
    assert feature_distance([0.1, 0.9], [0.4, 0.5], [("a", "b")]) == pytest.approx(math.sqrt(3))
    assert feature_distance([0, 0], [1, 1]) == pytest.approx(math.sqrt(2))  # d ≤ √k

"""ICP with the closed-form alignment and the outlier filters (book §6.2.2, eqs. 6.16–6.32)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.slam.icp import (
    icp,
    planar_alignment,
    rigid_alignment,
    rotation_angle,
)
from ib2c.library.slam.projection_filter import (
    common_circle_mask,
    facing_mask,
    occlusion_mask,
    projection_filter,
)
from tests.slam_scenes import rigid, room_cloud

MOTIONS = [(0.05, (0.10, -0.05)), (-0.08, (-0.12, 0.07)), (0.0, (0.15, 0.0))]


@pytest.mark.parametrize(("angle", "shift"), MOTIONS)
def test_noise_free_motion_is_recovered_to_1e_9(angle, shift):
    model = room_cloud(1500, seed=3)
    data = rigid(model - shift, -angle, (0.0, 0.0))  # so that model = R data + T
    result = icp(model, data, max_iterations=100)
    assert rotation_angle(result.rotation) == pytest.approx(angle, abs=1e-9)
    assert result.translation == pytest.approx(np.array(shift), abs=1e-9)
    assert result.transform(data) == pytest.approx(model, abs=1e-9)
    assert result.converged and result.mse < 1e-18


def test_noise_leaves_the_motion_within_the_noise():
    rng = np.random.default_rng(5)
    model = room_cloud(2000, seed=4)
    truth = rigid(model, 0.04, (-0.1, 0.06))  # data = R' model + T', i.e. model = R data + T
    data = truth + rng.normal(0.0, 0.005, truth.shape)
    result = icp(model, data, max_distance=0.3, max_iterations=60)
    assert rotation_angle(result.rotation) == pytest.approx(-0.04, abs=2e-3)
    back = result.transform(truth)
    # a point-to-point fit on noisy, differently sampled walls: centimetres, not exact
    assert np.sqrt(np.mean(np.sum((back - model) ** 2, axis=1))) < 0.02
    assert result.pairs > 0.9 * len(data)


def test_far_pairs_are_rejected_so_outliers_do_not_pull():
    rng = np.random.default_rng(6)
    model = room_cloud(1000, seed=6)
    data = rigid(model, -0.03, (0.05, 0.02))
    outliers = rng.uniform(8.0, 12.0, (100, 2))
    kept = icp(model, np.r_[data, outliers], max_distance=0.5, max_iterations=100)
    pulled = icp(model, np.r_[data, outliers], max_iterations=100)
    expected = icp(model, data, max_iterations=100)
    assert kept.rotation == pytest.approx(expected.rotation, abs=1e-9)
    assert kept.pairs == len(data)
    assert abs(rotation_angle(pulled.rotation) - rotation_angle(expected.rotation)) > 1e-3


def test_loop_stops_at_the_threshold_or_the_cap():
    model = room_cloud(500, seed=7)
    data = rigid(model, 0.02, (0.03, 0.0))
    capped = icp(model, data, max_iterations=2)
    assert capped.iterations == 2 and not capped.converged
    loose = icp(model, data, mse_threshold=1.0)
    assert loose.iterations == 0 and loose.converged
    assert icp(model, data[:2], min_pairs=3).iterations == 0


def test_reflection_guard_returns_a_rotation():
    rng = np.random.default_rng(8)
    data = rng.uniform(-1, 1, (20, 2))
    mirrored = data * [-1.0, 1.0]
    rotation, _ = rigid_alignment(mirrored, data)
    assert np.linalg.det(rotation) == pytest.approx(1.0)
    theta, _, _ = planar_alignment(mirrored[:, 0], mirrored[:, 1], data[:, 0], data[:, 1])
    assert rotation_angle(rotation) == pytest.approx(theta, abs=1e-12)
    # the printed R = V Uᵀ would have been the mirror itself
    u, _, vt = np.linalg.svd((data - data.mean(0)).T @ (mirrored - mirrored.mean(0)))
    assert (vt.T @ u.T) == pytest.approx(np.diag([-1.0, 1.0]), abs=1e-12)


def test_planar_form_equals_the_svd_form():
    rng = np.random.default_rng(9)
    data = rng.uniform(-3, 3, (50, 2))
    model = rigid(data, 1.1, (0.4, -2.0)) + rng.normal(0, 0.05, data.shape)
    rotation, translation = rigid_alignment(model, data)
    theta, x, y = planar_alignment(model[:, 0], model[:, 1], data[:, 0], data[:, 1])
    assert rotation_angle(rotation) == pytest.approx(theta, abs=1e-12)
    assert translation == pytest.approx(np.array([x, y]), abs=1e-12)


def test_three_dimensional_alignment():
    rng = np.random.default_rng(10)
    data = rng.uniform(-1, 1, (30, 3))
    c, s = math.cos(0.4), math.sin(0.4)
    rotation = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    found, shift = rigid_alignment(data @ rotation.T + [1, 2, 3], data)
    assert found == pytest.approx(rotation, abs=1e-12) and shift == pytest.approx([1, 2, 3])


def test_alignment_needs_two_pairs():
    with pytest.raises(ValueError):
        rigid_alignment([[0.0, 0.0]], [[1.0, 1.0]])


# --- outlier filters --------------------------------------------------------------------------
def test_common_circle_keeps_what_both_sensors_reach():
    points = np.array([[0.0, 0.0], [3.5, 0.0], [-3.5, 0.0], [1.0, 3.5], [1.0, 3.9]])
    assert common_circle_mask(points, (0, 0), (2, 0), 4.0).tolist() == [True, True, False, True,
                                                                        False]


def test_filter_a_drops_faces_turned_away():
    # a thin box: its left face seen from the reference, the new pose behind the box
    face = np.c_[np.full(9, 2.0), np.linspace(-0.4, 0.4, 9)]
    far_wall = np.c_[np.full(9, 6.0), np.linspace(-3.0, 3.0, 9)]
    points = np.r_[face, far_wall]
    kept = facing_mask(points, (0.0, 0.0), (4.0, 0.0), max_gap=0.2)
    assert not kept[:9].any() and kept[9:].all()
    assert facing_mask(points, (0.0, 0.0), (0.5, 1.0), max_gap=0.2).all()
    # neighbours farther apart than max_gap are not one surface and are never compared
    assert facing_mask(points, (0.0, 0.0), (4.0, 0.0), max_gap=0.05).all()


def test_filter_b_keeps_only_the_nearest_on_a_ray():
    near = np.c_[np.full(5, 1.0), np.linspace(-0.2, 0.2, 5)]
    behind = np.c_[np.full(5, 3.0), np.linspace(-0.6, 0.6, 5)]
    aside = np.array([[0.0, 2.0]])
    points = np.r_[near, behind, aside]
    kept = occlusion_mask(points, (0.0, 0.0), math.radians(1.0), 0.1)
    assert kept.tolist() == [True] * 5 + [False] * 5 + [True]
    # within the depth tolerance both stay (the same surface seen twice)
    assert occlusion_mask(points, (0.0, 0.0), math.radians(1.0), 5.0).all()
    # a point another filter removed is not kept, but still hides what lies behind it
    candidates = np.r_[np.zeros(5, bool), np.ones(6, bool)]
    assert occlusion_mask(points, (0.0, 0.0), math.radians(1.0), 0.1, candidates).tolist() == \
        [False] * 10 + [True]


def test_filter_b_wraps_round_the_back():
    points = np.array([[-1.0, 1e-4], [-3.0, -1e-4]])
    assert occlusion_mask(points, (0.0, 0.0), 0.01, 0.1).tolist() == [True, False]


def test_projection_filter_removes_what_the_new_pose_cannot_see():
    # the reference sees the front of a pillar that the new pose, behind it, cannot see
    s = np.linspace(0.0, 1.0, 60)[:, None]
    room = np.r_[np.c_[s[:, 0] * 10 - 5, np.full(60, -3.0)], np.c_[s[:, 0] * 10 - 5,
                                                                    np.full(60, 3.0)],
                 np.c_[np.full(60, -5.0), s[:, 0] * 6 - 3], np.c_[np.full(60, 5.0),
                                                                 s[:, 0] * 6 - 3]]
    pillar_front = np.c_[np.full(30, 1.0), np.linspace(-0.3, 0.3, 30)]
    reference = np.r_[room, pillar_front]
    kept = projection_filter(reference, (-2.0, 0.0), (3.0, 0.0), max_gap=0.3,
                             angular_tolerance=0.01, depth_tolerance=0.2)
    assert not kept[len(room):].any()
    # the pillar's face, turned away, still hides the wall behind it from the new pose
    bearing = np.arctan2(room[:, 1], room[:, 0] - 3.0)
    off_axis = np.abs(np.abs(bearing) - math.pi)
    edge = math.atan2(0.3, 2.0)  # the pillar's half width seen from the new pose
    shadow, clear = off_axis < edge - 0.01, off_axis > edge + 0.02  # borders left out
    assert shadow.sum() > 0 and not kept[:len(room)][shadow].any()
    assert kept[:len(room)][clear].all()


def test_visible_icp_drops_the_unpartnered_points():
    from ib2c.library.slam.poses import compose
    from ib2c.library.slam.projection_filter import visible_icp
    from tests.slam_scenes import box_segments, segment_ranges

    walls = box_segments(-5.0, -3.0, 5.0, 3.0) + box_segments(-0.4, -0.3, 0.4, 0.5) + [
        (2.0, -3.0, 3.0, -1.5)]
    beams = 720
    angles = -math.pi + np.arange(beams) * 2.0 * math.pi / beams
    reference_pose, new_pose = (-1.0, 1.5, 0.0), (1.0, 1.6, 0.2)
    r = segment_ranges(walls, reference_pose, beams)
    reference = np.c_[r * np.cos(angles), r * np.sin(angles)] + reference_pose[:2]
    r = segment_ranges(walls, new_pose, beams)
    new = np.c_[r * np.cos(angles), r * np.sin(angles)]
    predicted = compose(new_pose, (0.08, -0.06, 0.02))
    pose, result, kept = visible_icp(reference, reference_pose[:2], new, predicted,
                                     max_range=20.0, max_gap=0.1,
                                     angular_tolerance=math.radians(0.5), depth_tolerance=0.2,
                                     max_distance=0.5, max_iterations=200)
    assert 0 < (~kept).sum() < len(kept) // 4  # the pillar's far face and what it hides
    c, s = math.cos(predicted[2]), math.sin(predicted[2])
    placed = new @ np.array([[c, s], [-s, c]]) + predicted[:2]
    plain = icp(placed, reference, max_distance=0.5, max_iterations=200)
    # the points without a partner are gone: the fit is tighter, the pose within 2 cm
    assert result.mse < 0.6 * plain.mse
    assert math.dist(pose[:2], new_pose[:2]) < 0.02 and abs(pose[2] - new_pose[2]) < 0.01


def test_large_clouds_need_no_dense_distance_matrix():
    # 40 000 × 40 000 distances would take 12.8 GB; the k-d tree pairs them in well under a second
    model = room_cloud(40_000, seed=12)
    data = rigid(model - (0.02, 0.01), -0.01, (0.0, 0.0))
    result = icp(model, data, max_iterations=3)
    assert result.iterations == 3 and result.pairs == len(data)

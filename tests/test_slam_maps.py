"""Loop closing (§6.2.3), the uncertainty model (§6.3.1) and relocalization (§6.1)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.slam.loop_closing import ScanGraph, spread_linearly
from ib2c.library.slam.poses import compose, relative_pose, transform_points
from ib2c.library.slam.relocalization import FeatureMap, landmark_pose
from ib2c.library.slam.uncertainty import (
    covariance_eigenvalues,
    covariance_ellipse,
    range_bearing_covariance,
)
from tests.slam_scenes import room_cloud

# --- loop closing -------------------------------------------------------------------------------
SQUARE = [(0, 0), (1, 0), (2, 0), (3, 0), (4, 0), (4, 1), (4, 2), (4, 3), (3, 3), (2, 3), (1, 3),
          (0, 3), (0, 2), (0, 1.1), (0.3, 0.2)]


def test_catalogue_loop_candidates():
    graph = ScanGraph()
    for x, y in SQUARE:
        graph.add_node(np.zeros((0, 2)), pose=(x, y, 0.0))
    found = graph.loop_candidates(0.8, exclude_last=3)
    assert [k for k, _ in found] == [0, 1]
    assert [round(d, 4) for _, d in found] == [0.3606, 0.7280]
    # without the exclusion the direct predecessor 13 would be a candidate too at 0.9487
    assert 13 in [k for k, _ in graph.loop_candidates(1.0, exclude_last=0)]
    assert graph.loop_candidates(0.8, exclude_last=14) == []


def _world_scan(pose, cloud, radius=4.0):
    """The cloud's points within `radius` of `pose`, in the pose's frame."""
    near = cloud[np.hypot(*(cloud - pose[:2]).T) < radius]
    return transform_points(relative_pose(pose, (0.0, 0.0, 0.0)), near)


def test_a_drifted_loop_is_found_matched_and_spread():
    cloud = room_cloud(6000, seed=11)
    truth = [(-2.0 + 0.5 * k, -2.0, 0.0) for k in range(8)] + \
            [(1.5 - 0.5 * k, -1.5, math.pi) for k in range(7)] + [(-2.0, -2.0, 0.0)]
    graph = ScanGraph()
    drift = (0.0, 0.0, 0.0)
    for k, pose in enumerate(truth):
        scan = _world_scan(pose, cloud)
        if k == 0:
            graph.add_node(scan, pose=pose)
            continue
        step = relative_pose(truth[k - 1], pose)
        drift = (0.0, 0.03, 0.01)  # each edge is off by a little, the chain by a lot
        graph.add_node(scan, relative=compose(step, drift))
    end_error = math.dist(graph.nodes[-1].pose[:2], truth[-1][:2])
    assert end_error > 0.2
    closure = graph.match_loop(radius=1.5, exclude_last=3, max_mse=0.01, max_distance=0.5)
    assert closure is not None and closure.candidate == 0
    assert closure.relative == pytest.approx((0.0, 0.0, 0.0), abs=0.02)
    before = [node.pose for node in graph.nodes]
    graph.close_loop(closure)
    assert math.dist(graph.nodes[-1].pose[:2], truth[-1][:2]) < 0.03
    assert graph.nodes[0].pose == before[0]
    # linear: the middle node moves by about half of what the last one moves
    moved = [math.dist(a[:2], b.pose[:2]) for a, b in zip(before, graph.nodes, strict=True)]
    assert moved[8] == pytest.approx(moved[-1] * 8 / 15, rel=0.05)
    assert graph.edges[-1][:2] == (0, len(truth) - 1)


def test_no_closure_when_the_match_is_poor():
    graph = ScanGraph()
    rng = np.random.default_rng(1)
    graph.add_node(rng.uniform(-3, 3, (200, 2)), pose=(0.0, 0.0, 0.0))
    for k in range(1, 5):
        graph.add_node(rng.uniform(-3, 3, (200, 2)), pose=(0.1 * k, 0.0, 0.0))
    assert graph.match_loop(radius=1.0, exclude_last=2, max_mse=1e-4) is None


def test_spreading_is_linear_in_every_coordinate():
    graph = ScanGraph()
    for k in range(5):
        graph.add_node(np.zeros((0, 2)), pose=(float(k), 0.0, 0.0))
    spread_linearly(graph.nodes, 1, 4, (0.3, -0.6, 0.09))
    flat = [v for node in graph.nodes for v in node.pose]
    assert flat == pytest.approx([0, 0, 0, 1, 0, 0, 2.1, -0.2, 0.03, 3.2, -0.4, 0.06,
                                  4.3, -0.6, 0.09])


# --- uncertainty --------------------------------------------------------------------------------
def test_catalogue_range_bearing_covariance():
    sigma = range_bearing_covariance(29.34, 0.75, 0.1, math.radians(1.0))
    major, minor, angle = covariance_ellipse(sigma)
    # exact GRGᵀ: semi-axes σ_r along the line of sight and r·σ_b across it
    assert minor == pytest.approx(0.1, abs=1e-12)
    assert major == pytest.approx(29.34 * math.radians(1.0), abs=1e-12)
    assert math.degrees(angle) == pytest.approx(math.degrees(0.75) - 90.0, abs=1e-9)  # −47.0°
    # the catalogue's 0.009986 and 0.262214 are those of Σ rounded to 4 decimals
    small, large = covariance_eigenvalues(np.round(sigma, 4))
    assert (round(small, 6), round(large, 6)) == (0.009986, 0.262214)
    assert (round(math.sqrt(small), 5), round(math.sqrt(large), 5)) == (0.09993, 0.51207)


def test_book_rounded_covariance():
    small, large = covariance_eigenvalues([[0.13, -0.13], [-0.13, 0.14]])
    assert (round(small, 6), round(large, 6)) == (0.004904, 0.265096)
    angle = covariance_ellipse([[0.13, -0.13], [-0.13, 0.14]])[2]
    assert round(math.degrees(angle) % 180.0, 1) == 133.9


def test_ellipse_scale_and_orientation():
    major, minor, angle = covariance_ellipse([[1.0, 0.0], [0.0, 4.0]], scale=2.0)
    assert (major, minor) == pytest.approx((4.0, 2.0)) and angle == pytest.approx(math.pi / 2)


# --- relocalization -----------------------------------------------------------------------------
def _seen(pose, landmarks):
    return transform_points(relative_pose(pose, (0.0, 0.0, 0.0)), np.asarray(landmarks))


def test_landmark_pose_from_two_or_more():
    landmarks = np.array([[3.0, 1.0], [-1.0, 4.0], [2.0, -2.0], [0.0, 5.0]])
    pose = (0.7, -0.4, 2.5)
    for count in (2, 3, 4):
        found = landmark_pose(_seen(pose, landmarks[:count]), landmarks[:count])
        assert found == pytest.approx(pose, abs=1e-12)
    with pytest.raises(ValueError):
        landmark_pose(_seen(pose, landmarks[:1]), landmarks[:1])


def test_feature_map_follows_the_book_rules():
    world = np.array([[2.0, 0.0], [0.0, 2.0], [3.0, 3.0], [4.0, -1.0], [5.0, 2.0]])
    features = FeatureMap(world[:2].copy(), association_radius=0.3, max_new=1)
    truth = (0.5, 0.2, 0.1)
    update = features.update((0.6, 0.1, 0.12), _seen(truth, world))
    assert update.relocated and update.pose == pytest.approx(truth, abs=1e-12)
    assert update.matched[:2] == (0, 1) and len(update.added) == 1  # one new landmark per step
    # the nearest new one: (4, −1) at 3.70 m before (3, 3) at 3.75 m
    assert features.landmarks[2] == pytest.approx(world[3], abs=1e-12)
    # with only one old landmark in view nothing is corrected and nothing added
    lonely = FeatureMap(world[:1].copy(), association_radius=0.3)
    step = lonely.update((0.6, 0.1, 0.12), _seen(truth, world))
    assert not step.relocated and step.added == () and len(lonely.landmarks) == 1
    assert step.pose == (0.6, 0.1, 0.12)


def test_small_steps_keep_the_map_consistent():
    # walking in small steps, adding one landmark per step, the map stays true (Fig. 6.3)
    rng = np.random.default_rng(3)
    grid = np.stack(np.meshgrid(np.arange(-6.0, 6.1, 1.5), np.arange(-6.0, 6.1, 1.5)), -1)
    world = grid.reshape(-1, 2) + rng.uniform(-0.3, 0.3, (81, 2))  # ≥ 0.9 m apart
    world = world[np.argsort(np.hypot(*world.T))]  # the map starts with the three nearest
    features = FeatureMap(world[:3].copy(), association_radius=0.4, max_new=1)
    truth = (0.0, 0.0, 0.0)
    estimate = truth
    for _ in range(25):
        step = (0.2, 0.0, 0.05)
        truth = compose(truth, step)
        predicted = compose(estimate, (0.21, 0.01, 0.055))  # odometry a little off
        visible = world[np.hypot(*(world - truth[:2]).T) < 5.0]
        estimate = features.update(predicted, _seen(truth, visible)).pose
    assert estimate == pytest.approx(truth, abs=1e-9)
    placed = features.landmarks
    nearest = np.min(np.hypot(*(placed[:, None, :] - world[None, :, :]).transpose(2, 0, 1)),
                     axis=1)
    assert np.all(nearest < 1e-9)

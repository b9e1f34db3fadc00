"""The wandering standpoint algorithm (book §7.2.6, Algorithm 7.12) with the 360° fix."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.navigation.wandering_standpoint import (
    WandererState,
    WanderingStandpoint,
    in_distance_band,
    obstacle_edges,
)
from tests.navigation_world import box, clearance, move, scan

BEAMS = np.radians(np.arange(-179.0, 180.0, 2.0))


def wanderer(**changes):
    settings = dict(angles=BEAMS, sensor_range=3.0, deviation_distance=0.2,
                    follow_distance=0.6, width=0.4, speed=0.4, turn_gain=2.0)
    settings.update(changes)
    return WanderingStandpoint(**settings)


def drive(walls, start, goal, steps=4000, dt=0.05):
    controller = wanderer()
    pose, out = start, [0.0, 0.0]
    nearest = math.inf
    states = set()
    for _ in range(steps):
        controller.step(pose, goal, scan(pose, BEAMS, walls, 3.0), dt, out)
        states.add(controller.state)
        if controller.state == WandererState.ARRIVED:
            break
        pose = move(pose, out[0], out[1], dt)
        nearest = min(nearest, clearance(pose[:2], walls))
    return controller, pose, nearest, states


def test_erratum_distance_band_is_r0_below_r_below_rs():
    r0, rs = 0.2, 3.0
    assert in_distance_band(1.0, r0, rs)
    assert not in_distance_band(0.1, r0, rs) and not in_distance_band(3.5, r0, rs)
    # printed r_s < r < r_0 is empty for r_0 ≪ r_s
    assert not any(rs < r < r0 for r in np.linspace(0.0, 5.0, 501))
    with pytest.raises(ValueError):
        wanderer(follow_distance=0.1)
    with pytest.raises(ValueError):
        wanderer(follow_distance=3.5)


def test_obstacle_edges_measured_from_the_goal_direction():
    angles = np.radians(np.arange(-40.0, 41.0, 5.0))
    ranges = np.full(angles.shape, np.inf)
    ranges[4:12] = 1.5  # −20° … 15°
    ranges[14] = 1.5    # a separate obstacle at 30° (a gap at 25°)
    left, right = obstacle_edges(angles, ranges, np.radians(3.0), 3.0, 0.3)
    assert math.degrees(left) == pytest.approx(12.0)
    assert math.degrees(right) == pytest.approx(23.0)
    assert all(math.isnan(a) for a in obstacle_edges(angles, ranges, np.radians(35.0), 3.0,
                                                     0.3))


def test_convex_box_goal_reached_with_less_than_a_full_turn():
    controller, pose, nearest, states = drive(box(2.0, -1.0, 3.0, 0.7), (0.0, 0.0, 0.0),
                                              (5.0, 0.0))
    assert controller.state == WandererState.ARRIVED
    assert WandererState.FOLLOW in states
    assert abs(controller.total_turning) < 2 * math.pi
    assert nearest > 0.2


def test_cup_around_the_start_is_left_and_the_goal_reached():
    cup = [(2.0, -1.5, 2.0, 1.5), (0.0, 1.5, 2.0, 1.5), (0.0, -1.5, 2.0, -1.5)]
    controller, pose, nearest, states = drive(cup, (1.0, 0.0, 0.0), (5.0, 0.0))
    assert controller.state == WandererState.ARRIVED
    assert nearest > 0.2


def circle_poses(goal, radius_of, turns=1.2, count=600):
    for k in range(count):
        angle = 2 * math.pi * turns * k / count
        radius = radius_of(k / count)
        yield ((goal[0] + radius * math.cos(angle), goal[1] + radius * math.sin(angle),
                angle + math.pi / 2))


def test_full_turn_at_constant_goal_distance_switches_to_the_larger_angle():
    controller = wanderer(preference_time=5.0)
    goal, out = (0.0, 0.0), [0.0, 0.0]
    free = np.full(BEAMS.shape, np.inf)
    for pose in circle_poses(goal, lambda u: 2.0):
        controller.step(pose, goal, free, 0.01, out)
    assert controller.checks_failed == 1
    assert controller.side == -1.0
    assert controller.larger_for > 0.0
    # an obstacle whose left edge is nearer: the preferred side is now the larger angle
    ranges = np.where((BEAMS > np.radians(-40)) & (BEAMS < np.radians(10)), 0.5, np.inf)
    controller.side = 1.0
    controller.step((1.5, 0.0, 0.0), (3.0, 0.0), ranges, 0.01, out)
    assert controller.state == WandererState.FOLLOW
    assert controller.side == -1.0  # turned right, towards the larger angle
    controller.reset()
    controller.step((1.5, 0.0, 0.0), (3.0, 0.0), ranges, 0.01, out)
    assert controller.side == 1.0  # the smaller angle without the preference


def test_full_turn_spiralling_inwards_carries_on():
    controller = wanderer()
    goal, out = (0.0, 0.0), [0.0, 0.0]
    free = np.full(BEAMS.shape, np.inf)
    for pose in circle_poses(goal, lambda u: 2.5 - 1.5 * u):
        controller.step(pose, goal, free, 0.01, out)
    assert controller.checks_failed == 0
    assert controller.side == 1.0 and controller.larger_for == 0.0
    assert controller.total_turning > 2 * math.pi

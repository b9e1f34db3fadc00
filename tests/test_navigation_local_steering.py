"""Reactive steering: polar histogram, potential field, safety cone and wall following."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.mapping.sector_map import PolarSectorMap, SectorLayout
from ib2c.library.navigation.obstacle_avoidance import ConeAvoidance, cone_opening
from ib2c.library.navigation.polar_histogram import (
    PolarHistogramSteering,
    obstacle_density,
    steering_direction,
    steering_index,
)
from ib2c.library.navigation.potential_field import PotentialFieldSteering, potential_force
from ib2c.library.navigation.wall_following import WallFollower
from tests.navigation_world import box, clearance, move, scan

DEG = math.radians
BEAMS = np.radians(np.arange(-179.0, 180.0, 2.0))


# ------------------------------------------------------------------ polar histogram (C18)
def test_density_counts_only_obstacles_within_the_horizon():
    clear = np.array([0.2, 1.0, 3.0, np.inf])
    density = obstacle_density(clear, 2.0, np.empty(4))
    assert density.tolist() == pytest.approx([0.9, 0.5, 0.0, 0.0])


def test_valley_nearest_the_goal_wins_ties_to_the_lower_index():
    layout = SectorLayout.centred(DEG(180.0), 18)  # 10° sectors, centres −85 … 85
    density = np.ones(18)
    density[2:6] = 0.0    # centres −65 … −35
    density[12:17] = 0.0  # centres 35 … 75
    goal = DEG(10.0)
    index = steering_index(layout, density, goal, min_width=3)
    centres = np.degrees(layout.centres())
    candidates = [i for i in list(range(3, 5)) + list(range(13, 16))]
    expected = min(candidates, key=lambda i: (abs(centres[i] - 10.0), i))
    assert index == expected == 13
    # the valley of four sectors is too narrow for five
    assert steering_index(layout, density, DEG(-50.0), min_width=5) == 14
    # symmetric candidates: the lower index
    symmetric = np.ones(18)
    symmetric[[4, 13]] = 0.0
    assert steering_index(layout, symmetric, 0.0) == 4
    assert math.isnan(steering_direction(layout, np.ones(18), 0.0))


def test_goal_bearing_itself_when_its_sector_is_free():
    layout = SectorLayout.centred(DEG(180.0), 18)
    density = np.zeros(18)
    assert steering_direction(layout, density, DEG(12.5)) == pytest.approx(DEG(12.5))
    density[10] = 0.4  # the goal's sector, 10° … 20°, blocked
    assert steering_direction(layout, density, DEG(12.5)) == pytest.approx(DEG(5.0))


def sector_clearances(layout, pose, walls, radius, max_range=4.0):
    ranges = scan(pose, BEAMS, walls, max_range)
    sectors = PolarSectorMap.from_scan(layout, BEAMS, ranges, max_range)
    return sectors.ranges - radius


def test_histogram_steering_drives_through_the_gap_nearest_the_goal():
    # a wall across the way with two gaps; the goal lies behind the right-hand one
    walls = [(3.0, -4.0, 3.0, -1.6), (3.0, -0.6, 3.0, 1.5), (3.0, 2.5, 3.0, 5.0)]
    goal = (6.0, -2.5)
    layout = SectorLayout.centred(DEG(360.0) - 1e-9, 72)
    steering = PolarHistogramSteering(layout, 1.2, 0.4, DEG(180.0), min_width=3)
    pose, out, dt = (0.0, 0.0, 0.0), [0.0, 0.0], 0.05
    crossed_at = None
    for _ in range(1200):
        bearing = math.atan2(goal[1] - pose[1], goal[0] - pose[0]) - pose[2]
        steering.step(sector_clearances(layout, pose, walls, 0.2), bearing, dt, out)
        previous = pose
        pose = move(pose, out[0], out[1], dt)
        assert clearance(pose[:2], walls) > 0.15
        if previous[0] < 3.0 <= pose[0]:
            crossed_at = pose[1]
        if math.hypot(goal[0] - pose[0], goal[1] - pose[1]) < 0.3:
            break
    assert crossed_at is not None and -1.6 < crossed_at < -0.6
    assert math.hypot(goal[0] - pose[0], goal[1] - pose[1]) < 0.3


def test_histogram_steering_stops_when_boxed_in():
    layout = SectorLayout.centred(DEG(360.0) - 1e-9, 36)
    steering = PolarHistogramSteering(layout, 2.0, 0.4, 1.0)
    out = [1.0, 1.0]
    rating = steering.step(np.full(36, 0.3), 0.0, 0.1, out)
    assert (rating, out) == (1.0, [0.0, 0.0])


# ----------------------------------------------------------------- potential field (C17)
def test_force_magnitudes_and_directions():
    ranges, bearings = np.array([2.0, 0.5, 1.0]), np.radians([30.0, -90.0, 120.0])
    fx, fy = potential_force(ranges, bearings, DEG(20.0), 0.7)
    # only the sector ahead (30°) pushes: F = cos φ/d, away from the obstacle
    push = math.cos(DEG(30.0)) / 2.0
    assert fx == pytest.approx(0.7 * math.cos(DEG(20.0)) - push * math.cos(DEG(30.0)))
    assert fy == pytest.approx(0.7 * math.sin(DEG(20.0)) - push * math.sin(DEG(30.0)))


def test_potential_steering_reaches_the_goal_around_a_post():
    walls = box(2.0, -0.3, 2.6, 0.2)
    goal = (5.0, 0.0)
    layout = SectorLayout.centred(DEG(360.0) - 1e-9, 72)
    steering = PotentialFieldSteering(1.0, 0.4, 1.5)
    pose, out, dt = (0.0, 0.0, 0.0), [0.0, 0.0], 0.05
    for _ in range(1500):
        ranges = scan(pose, BEAMS, walls, 3.0)
        sectors = PolarSectorMap.from_scan(layout, BEAMS, ranges, 3.0)
        bearing = math.atan2(goal[1] - pose[1], goal[0] - pose[0]) - pose[2]
        steering.step(sectors.ranges, sectors.bearings, bearing, out)
        pose = move(pose, out[0], out[1], dt)
        assert clearance(pose[:2], walls) > 0.1
        if math.hypot(goal[0] - pose[0], goal[1] - pose[1]) < 0.2:
            break
    assert math.hypot(goal[0] - pose[0], goal[1] - pose[1]) < 0.2


def test_potential_steering_reports_a_local_minimum():
    steering = PotentialFieldSteering(1.0, 0.4, 1.5)
    out = [1.0, 1.0]
    rating = steering.step(np.array([1.0]), np.array([0.0]), 0.0, out)  # F_Z = F_i
    assert (rating, out) == (1.0, [0.0, 0.0])


# ------------------------------------------------------------------- safety cone (C15)
def test_catalogue_cone_opening():
    assert math.degrees(cone_opening(0.6, 1.0)) == pytest.approx(33.398, abs=1e-3)
    assert cone_opening(0.6, 1.0) == pytest.approx(2 * math.atan(0.6 / 2.0))


def test_cone_avoidance_stops_evades_and_passes_through():
    angles = np.radians([-60.0, -5.0, 0.0, 5.0, 60.0])
    avoid = ConeAvoidance(0.6, 0.4, 1.2, angles, 0.8)
    out = [0.0, 0.0]
    assert avoid.step(np.full(5, 5.0), 0.5, 0.1, 0.1, out) == 0.0 and out == [0.5, 0.1]
    assert avoid.step(np.array([5.0, 5.0, 0.3, 5.0, 5.0]), 0.5, 0.1, 0.1, out) == 1.0
    assert out == [0.0, 0.0]
    # an echo ahead-left at 5°: in the corridor, the one at 60° is not
    rating = avoid.step(np.array([5.0, 5.0, 5.0, 0.8, 1.0]), 0.5, 0.1, 0.1, out)
    front = 0.8 * math.cos(DEG(5.0))
    assert rating == pytest.approx((1.2 - front) / (1.2 - 0.4))
    assert out[0] == pytest.approx(0.5 * (1 - rating))
    assert out[1] == pytest.approx(0.1 - 0.8 * (1 - front / 1.2))  # turns right, away
    # the correction fades once the corridor is free
    avoid.step(np.full(5, 5.0), 0.5, 0.1, 0.5, out)
    assert out[1] == pytest.approx(0.1 - 0.8 * (1 - front / 1.2) * math.exp(-0.5))
    avoid.reset()
    avoid.step(np.full(5, 5.0), 0.5, 0.1, 0.5, out)
    assert out[1] == 0.1


def test_cone_avoidance_keeps_the_vehicle_off_an_obstacle_on_its_path():
    walls = box(2.0, -0.05, 2.3, 0.4)  # a post across the left part of the straight path
    avoid = ConeAvoidance(0.5, 0.3, 1.2, BEAMS, 2.0)
    pose, out, dt = (0.0, 0.0, 0.0), [0.0, 0.0], 0.02
    nearest = math.inf
    for _ in range(700):
        ranges = scan(pose, BEAMS, walls, 4.0)
        planned_rate = -1.0 * pose[1] - 1.5 * pose[2]  # the planned path is y = 0
        avoid.step(ranges, 0.4, planned_rate, dt, out)
        pose = move(pose, out[0], out[1], dt)
        nearest = min(nearest, clearance(pose[:2], walls))
    assert nearest > 0.25  # half the vehicle width: no contact
    assert pose[0] > 4.0 and abs(pose[1]) < 0.05  # back on the planned path


# ----------------------------------------------------------------- wall following (C19.7)
@pytest.mark.parametrize("side", [1, -1])
def test_wall_follower_settles_at_the_distance_and_turns_inside_corners(side):
    # a corridor wall along y = side·1.0 that ends in a wall across at x = 6
    wall_y = side * 1.0
    walls = [(-1.0, wall_y, 6.0, wall_y), (6.0, wall_y, 6.0, wall_y - side * 6.0)]
    layout = SectorLayout.centred(DEG(360.0) - 1e-9, 72)
    follower = WallFollower(side, 0.5, 0.3, 2.0, 2.0, 1.0, 0.7, 0.3)
    pose, out, dt = (0.0, 0.0, side * DEG(10.0)), [0.0, 0.0], 0.05
    distances = []
    for _ in range(500):
        ranges = scan(pose, BEAMS, walls, 3.0)
        follower.step(PolarSectorMap.from_scan(layout, BEAMS, ranges, 3.0), out)
        pose = move(pose, out[0], out[1], dt)
        assert clearance(pose[:2], walls) > 0.25
        if pose[0] < 4.0:
            distances.append(abs(wall_y - pose[1]))
    assert distances[-1] == pytest.approx(0.5, abs=0.03)
    # round the inside corner: now following the wall x = 6, driving away from the first wall
    assert 6.0 - pose[0] == pytest.approx(0.5, abs=0.1)
    assert side * pose[1] < -0.5

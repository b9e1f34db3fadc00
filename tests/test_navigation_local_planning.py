"""Geometric local planning (book §7.2.1, §7.2.8): detours, rivers, balloons, cones, footprints."""

from __future__ import annotations

import math
from itertools import pairwise

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from ib2c.library.navigation.detour import detour_point, plan_detour, tangent_direction
from ib2c.library.navigation.door_passage import DoorPassage
from ib2c.library.navigation.generalized_cones import (
    bisector_angles,
    line_distance,
    narrow_way_point,
    shore_intersection,
)
from ib2c.library.navigation.grown_obstacles import (
    dilate_grid,
    grow_polygon,
    visibility_path,
    visible,
)
from ib2c.library.navigation.polygons import segment_distance, segment_polygon_distance
from ib2c.library.navigation.river import (
    balloon,
    balloon_path,
    convex_points,
    foot_point,
    river_path_points,
    within_segment,
)
from ib2c.library.navigation.schweikard import extent_along, first_cut, schweikard_path
from ib2c.library.navigation.vehicle_footprint import (
    body_corners,
    book_corner,
    corridor_width,
    curve_is_free,
    footprint_hits,
    swept_corners,
    world_corners,
)

DEG = math.radians


def rectangle(cx, cy, half_x, half_y, angle=0.0):
    corners = np.array([[-half_x, -half_y], [half_x, -half_y], [half_x, half_y],
                        [-half_x, half_y]])
    rotation = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    return np.array([cx, cy]) + corners @ rotation.T


# ------------------------------------------------------------------------- detour (C4)
def test_tangents_touch_the_circle():
    point, centre, radius = (0.0, 0.0), (3.0, 1.0), 1.2
    for side in (1.0, -1.0):
        direction = tangent_direction(point, centre, radius, side)
        far = (point[0] + 10 * math.cos(direction), point[1] + 10 * math.sin(direction))
        assert segment_distance(centre, point, far) == pytest.approx(radius)
    with pytest.raises(ValueError):
        tangent_direction((3.0, 1.5), centre, radius, 1.0)


def test_detour_point_lies_on_both_tangents_beyond_the_circle():
    start, end, centre, radius = (0.0, 0.0), (6.0, 1.0), (3.0, 1.2), 0.8
    m = detour_point(start, end, centre, radius, 1.0)
    assert segment_distance(centre, start, m) == pytest.approx(radius)
    assert segment_distance(centre, m, end) == pytest.approx(radius)
    assert m[1] > centre[1]  # passes the point on the left of S → Z


def test_algorithm_7_3_single_obstacle_takes_the_shorter_side():
    obstacle = rectangle(3.0, -0.4, 0.5, 0.8)  # reaches 0.4 above the line, 1.2 below
    path = plan_detour((0.0, 0.0), (6.0, 0.0), [obstacle], 0.5)
    assert len(path) >= 3
    assert all(p[1] >= 0.0 for p in path)
    clearances = [segment_polygon_distance(a, b, obstacle) for a, b in pairwise(path)]
    assert min(clearances) >= 0.5 - 1e-9


def test_algorithm_7_3_free_segment_close_to_a_corner_is_bent_away():
    obstacle = rectangle(3.0, 0.6, 0.5, 0.4)  # its lower edge at y = 0.2 < d_min
    path = plan_detour((0.0, 0.0), (6.0, 0.0), [obstacle], 0.5)
    assert len(path) > 2 and min(p[1] for p in path) < 0.0
    assert min(segment_polygon_distance(a, b, obstacle)
               for a, b in pairwise(path)) >= 0.5 - 1e-9
    assert plan_detour((0.0, 0.0), (6.0, 0.0), [rectangle(3.0, 3.0, 0.5, 0.5)], 0.5) == [
        (0.0, 0.0), (6.0, 0.0)]


def test_detours_keep_the_clearance_in_large_free_space():
    rng = np.random.default_rng(703)
    for _ in range(60):
        obstacles = [rectangle(cx + rng.uniform(-0.5, 0.5), rng.uniform(-1, 1),
                               *rng.uniform(0.3, 1.2, 2), rng.uniform(0, math.pi))
                     for cx in (3.0, 8.0)]
        path = plan_detour((0.0, 0.0), (12.0, 0.0), obstacles, 0.4)
        nearest = min(segment_polygon_distance(a, b, o)
                      for a, b in pairwise(path) for o in obstacles)
        assert nearest >= 0.4 - 1e-9


# ------------------------------------------------------------------ Schweikard (C5)
def test_cut_and_extent_helpers():
    square = rectangle(1.5, 0.5, 0.5, 0.5)
    assert first_cut((0.0, 0.5), (4.0, 0.5), square) == pytest.approx(0.25)
    assert first_cut((0.0, 2.0), (4.0, 2.0), square) is None
    assert extent_along((1.2, 0.3), (0.0, 1.0), square) == pytest.approx(0.7)
    assert extent_along((1.2, 1.3), (0.0, 1.0), square) == 0.0


def test_schweikard_corridor_keeps_half_width_clear():
    rng = np.random.default_rng(705)
    for _ in range(60):
        obstacles = [rectangle(cx + rng.uniform(-0.5, 0.5), rng.uniform(-1, 1),
                               *rng.uniform(0.3, 1.2, 2), rng.uniform(0, math.pi))
                     for cx in (3.0, 8.0)]
        path = schweikard_path((0.0, 0.0), (12.0, 0.0), obstacles, 0.5, 0.3)
        assert min(segment_polygon_distance(a, b, o)
                   for a, b in pairwise(path) for o in obstacles) >= 0.3 - 1e-9


def test_schweikard_concave_obstacle_steps_past_its_depth():
    # a U open upwards across the way: the line at right angles runs inside the arm for
    # δ = 1.0 below the path (less than the 1.5 above), so the path point lies δ + d off
    u = np.array([[2.0, -1.0], [4.0, -1.0], [4.0, 1.5], [3.8, 1.5], [3.8, -0.8], [2.2, -0.8],
                  [2.2, 1.5], [2.0, 1.5]])
    path = schweikard_path((0.0, 0.0), (6.0, 0.0), [u], 0.4, 0.25)
    assert path[1][1] == pytest.approx(-(1.0 + 0.4))
    assert min(segment_polygon_distance(a, b, u) for a, b in pairwise(path)) >= 0.25 - 1e-9


# ------------------------------------------------------------------- river (C7, eq. 7.1)
def printed_foot(point, first, second):
    x, y = point
    (x1, y1), (x2, y2) = first, second
    phi = math.atan2(y2 - y1, x2 - x1)
    d = (y2 - y1 + math.tan(phi) * (x - x1)) * math.cos(phi)
    return x + d * math.sin(phi), y - d * math.cos(phi)


@pytest.mark.parametrize("point, first, second", [
    ((1.0, 3.0), (0.0, 0.0), (4.0, 1.0)),
    ((2.0, -2.0), (-1.0, 2.0), (5.0, 0.5)),
    ((0.5, 0.5), (3.0, 3.0), (0.0, 1.0)),
])
def test_erratum_7_1_foot_point_is_perpendicular(point, first, second):
    q = foot_point(point, first, second)
    direction = np.subtract(second, first)
    assert np.dot(np.subtract(point, q), direction) == pytest.approx(0.0, abs=1e-12)
    offset = np.subtract(q, first)
    assert offset[0] * direction[1] - offset[1] * direction[0] == pytest.approx(0.0, abs=1e-12)
    wrong = printed_foot(point, first, second)
    assert math.dist(wrong, q) > 1e-3


def test_erratum_foot_point_bounds_for_decreasing_coordinates():
    first, second = (4.0, 3.0), (0.0, 1.0)  # x and y decrease from P1 to P2
    q = foot_point((2.0, 4.0), first, second)
    assert within_segment(q, first, second)
    x1, y1 = first
    x2, y2 = second
    assert not (x1 <= q[0] <= x2 and y1 <= q[1] <= y2)  # the printed test rejects it


def test_river_path_points_lie_midway_between_the_shores():
    lower = [(0.0, 0.0), (1.0, 0.4), (2.0, 0.0), (3.0, 0.6), (4.0, 0.0)]  # river above
    upper = [(-1.0, 2.0), (1.5, 2.2), (5.0, 1.8)]
    assert convex_points(lower) == [1, 3]
    points = river_path_points(lower, upper)
    assert len(points) == 2
    for k, index in zip(points, [1, 3], strict=True):
        p = np.array(lower[index])
        # K is the midpoint of P and a perpendicular foot on the upper shore
        q = 2 * np.array(k) - p
        distances = [segment_distance(q, a, b) for a, b in pairwise(upper)]
        assert min(distances) == pytest.approx(0.0, abs=1e-9)


def test_balloon_touches_the_other_shore_at_the_radius():
    def f1(x):
        return 0.3 * math.sin(x) - 0.1 * x * x

    def d1(x):
        return 0.3 * math.cos(x) - 0.2 * x

    def f2(x):
        return 2.0 + 0.1 * x * x

    x_p = 0.4
    centre, radius = balloon(f1, d1, f2, x_p, 0.25, epsilon=1e-4)
    # independent: the distance from M to f2 minimised numerically equals r
    nearest = minimize_scalar(lambda x: math.hypot(x - centre[0], f2(x) - centre[1]),
                              bounds=(centre[0] - 3, centre[0] + 3), method="bounded",
                              options={"xatol": 1e-10})
    assert nearest.fun == pytest.approx(radius, abs=1e-3)
    assert math.hypot(centre[0] - x_p, centre[1] - f1(x_p)) == pytest.approx(radius)
    path = balloon_path(f1, d1, lambda x: -0.3 * math.sin(x) - 0.2, f2, [0.4, 4.5], 0.25)
    assert len(path) == 1  # f1'' > 0 at 4.5: not a convex point


# ---------------------------------------------------------- generalized cones (C10)
def test_erratum_alpha_is_a_direction_angle():
    p1, a1, p2, a2 = (0.0, 0.0), DEG(10.0), (0.0, 3.0), DEG(-35.0)
    s = shore_intersection(p1, a1, p2, a2)
    # (7.14–7.15) with tan α
    xs = (math.tan(a1) * p1[0] - math.tan(a2) * p2[0] + p2[1] - p1[1]) / (math.tan(a1)
                                                                          - math.tan(a2))
    assert s == pytest.approx((xs, math.tan(a1) * (xs - p1[0]) + p1[1]))
    # α used as the slope itself, as in (7.11)/(7.13), misses
    xs_slope = (a1 * p1[0] - a2 * p2[0] + p2[1] - p1[1]) / (a1 - a2)
    assert abs(xs_slope - s[0]) > 0.1
    assert shore_intersection(p1, a1, p2, a1 + math.pi) is None


def test_bisector_points_are_equidistant_from_both_shores():
    p1, a1, p2, a2 = (0.0, 0.0), DEG(10.0), (0.0, 3.0), DEG(-35.0)
    s = shore_intersection(p1, a1, p2, a2)
    for direction in bisector_angles(a1, a2):
        for t in (-2.0, 1.5, 4.0):
            point = (s[0] + t * math.cos(direction), s[1] + t * math.sin(direction))
            assert line_distance(point, p1, a1) == pytest.approx(line_distance(point, p2, a2))


@pytest.mark.parametrize("opposite_angle", [math.pi, math.pi + DEG(20.0), math.pi - DEG(50.0)])
def test_narrow_way_point_on_the_normal_and_the_bisector(opposite_angle):
    p, point_angle, opposite = (0.0, 0.0), DEG(5.0), (4.0, 2.0)
    w = narrow_way_point(p, point_angle, opposite, opposite_angle)
    assert line_distance(w, p, point_angle) == pytest.approx(line_distance(w, opposite,
                                                                           opposite_angle))
    q = foot_point(p, opposite, (opposite[0] + math.cos(opposite_angle),
                                 opposite[1] + math.sin(opposite_angle)))
    assert segment_distance(w, p, q) == pytest.approx(0.0, abs=1e-12)
    parallel = narrow_way_point(p, 0.0, opposite, math.pi)
    assert parallel == pytest.approx((0.0, 1.0))


# ------------------------------------------------------------- grown obstacles (C6)
def test_grown_polygon_contains_the_minkowski_sum():
    polygon = rectangle(1.0, 2.0, 0.6, 0.3, 0.4)
    grown = grow_polygon(polygon, 0.25, 12)
    rng = np.random.default_rng(6)
    from ib2c.library.navigation.polygons import inside_polygon
    for _ in range(300):
        point = rng.uniform([-0.5, 0.5], [2.5, 3.5])
        distance = 0.0 if inside_polygon(point, polygon) else min(
            segment_distance(point, polygon[i], polygon[(i + 1) % 4]) for i in range(4))
        if distance < 0.25:
            assert inside_polygon(point, grown)
    # conservative but tight: vertices no farther out than the circumscribed radius
    outer = 0.25 / math.cos(math.pi / 12)
    for vertex in grown:
        distance = min(segment_distance(vertex, polygon[i], polygon[(i + 1) % 4])
                       for i in range(4))
        assert 0.25 - 1e-9 <= distance <= outer + 1e-9


def test_visibility_path_is_shortest_and_keeps_clearance():
    obstacle = rectangle(2.0, 0.2, 0.5, 1.0)
    grown = grow_polygon(obstacle, 0.3, 16)
    path = visibility_path((0.0, 0.0), (4.0, 0.0), [grown])
    assert len(path) > 2
    for a, b in pairwise(path):
        assert visible(a, b, [grown])
        assert segment_polygon_distance(a, b, obstacle) >= 0.3 - 1e-9
    # below is shorter: the obstacle reaches 1.2 up but only 0.8 down
    assert max(p[1] for p in path) <= 0.0
    blocked = visibility_path((0.0, 0.0), (4.0, 0.0), [grown, grow_polygon(
        np.array([[-1.0, -5.0], [5.0, -5.0], [5.0, -4.0], [-1.0, -4.0]]), 0.3)])
    assert blocked[0] == (0.0, 0.0) and blocked[-1] == (4.0, 0.0)


def test_dilated_grid_marks_cells_within_the_radius():
    occupied = np.zeros((9, 9), dtype=bool)
    occupied[4, 4] = True
    grown = dilate_grid(occupied, 0.25, 0.1)
    i, k = np.indices(occupied.shape)
    expected = np.hypot(i - 4, k - 4) * 0.1 <= 0.25
    assert (grown == expected).all()


# ----------------------------------------------------- rectangular vehicle (C19.5)
def test_catalogue_corner_vector():
    corners = body_corners(1.0, 0.6, 0.2)
    world = world_corners((1.0, 2.0, DEG(30.0)), corners)
    assert world == pytest.approx(np.array([[1.5428, 2.6598], [1.8428, 2.1402],
                                            [0.9768, 1.6402], [0.6768, 2.1598]]), abs=1e-4)
    d, alpha = math.hypot(0.8, 0.3), math.atan2(0.3, 0.8)
    assert (round(d, 6), round(math.degrees(alpha), 3)) == (0.8544, 20.556)
    assert book_corner((1.0, 2.0, DEG(30.0)), d, alpha) == pytest.approx(tuple(world[0]))


def test_erratum_corner_4_turns_the_wrong_way():
    corners = body_corners(1.0, 0.6, 0.2)
    rear_left = corners[3]  # corner 4
    e, beta = math.hypot(*rear_left), math.atan2(abs(rear_left[0]), rear_left[1])
    for heading in (DEG(0.0), DEG(30.0), DEG(-50.0)):
        pose = (1.0, 2.0, heading)
        generic = world_corners(pose, [rear_left])[0]
        # the rigid transform keeps the corner's distance from the centre and the body angle
        assert math.dist(generic, pose[:2]) == pytest.approx(e)
        printed = (pose[0] - e * math.cos(DEG(90.0) - beta - heading),
                   pose[1] - e * math.sin(DEG(90.0) - beta - heading))
        if heading != 0.0:
            assert math.dist(printed, generic) > 0.05
    assert corridor_width(0.6, 0.1) == pytest.approx(0.8)


def test_long_vehicle_sweeps_wider_on_a_curve():
    def bend(x):
        return 0.5 * x * x

    def slope(x):
        return x

    xs = np.linspace(0.0, 2.0, 201)
    short = swept_corners(bend, slope, xs, body_corners(1.0, 0.6, 0.2))
    long = swept_corners(bend, slope, xs, body_corners(3.0, 0.6, 0.2))

    def spread(sweep):  # farthest corner from the centre line y = f(x) across the sweep
        return max(abs(cy - bend(cx)) for pose in sweep for cx, cy in pose)

    assert spread(long) > spread(short)
    obstacle = [(2.0, 0.0)]  # ahead of the bend: only the long front overhang sweeps it
    assert curve_is_free(bend, slope, xs, body_corners(1.0, 0.6, 0.2), obstacle, 0.05)
    assert not curve_is_free(bend, slope, xs, body_corners(3.0, 0.6, 0.2), obstacle, 0.05)
    assert footprint_hits((0.0, 0.0, 0.0), body_corners(1.0, 0.6, 0.2), [(0.0, 0.35)], 0.1)
    assert not footprint_hits((0.0, 0.0, 0.0), body_corners(1.0, 0.6, 0.2), [(0.0, 0.45)], 0.1)


# ----------------------------------------------------------- door passage (C19.6)
def test_door_passage_replays_taught_actions():
    door = DoorPassage(3, critical_distance=0.05, max_visits=100)
    rng = np.random.default_rng(19)
    situations = rng.uniform(0.0, 1.0, (12, 3))
    actions = [(float(v), float(w)) for v, w in rng.uniform([0.1, -1.0], [0.5, 1.0], (12, 2))]
    nodes = [door.teach(s, a) for s, a in zip(situations, actions, strict=True)]
    assert len(set(nodes)) == 12
    for node, action in zip(nodes, actions, strict=True):
        assert door.action(door.net.nodes[node]) == pytest.approx(action)
    # between two nodes: the inverse-distance mix of the two nearest
    a, b = situations[0], situations[1]
    query = a + 0.25 * (b - a)
    distances = np.linalg.norm(situations - query, axis=1)
    first, second = np.argsort(distances)[:2]
    weights = 1 / distances[[first, second]]
    expected = (weights @ np.array([actions[first], actions[second]])) / weights.sum()
    assert door.action(query) == pytest.approx(tuple(expected))
    assert DoorPassage(2, 0.1).action([0.5, 0.5]) == (0.0, 0.0)

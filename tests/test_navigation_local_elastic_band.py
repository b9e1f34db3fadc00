"""Elastic bands (book §7.2.1, eqs. 7.2–7.9, Algorithm 7.6)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from ib2c.library.navigation.elastic_band import (
    BOOK_PARAMETERS,
    BandParameters,
    ElasticBand,
    arc_positions,
    bubble_step,
    bubbles_along,
    critical_obstacle,
    external_force,
    internal_force,
    masking_distances,
)


def test_book_parameters_in_metres():
    p = BOOK_PARAMETERS
    assert (p.shortest, p.longest, p.masking, p.radius_limit, p.epsilon) == (
        2.0, 8.0, 0.0, 1.6, 0.05)
    assert p.internal_gain == pytest.approx(10.0 / 1000.0)  # 10 mm per step


def test_masking_and_critical_obstacle():
    parameters = BandParameters(masking=1.0)
    centres = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 4.0], [9.0, 4.0]])
    positions = arc_positions(centres)
    assert positions.tolist() == [0.0, 3.0, 7.0, 13.0]
    assert masking_distances(positions, parameters) == pytest.approx([0.0, 1 / 6, 5 / 6, 1.0])
    obstacles = np.array([[0.5, 0.0], [0.0, 1.5], [4.0, 4.0]])
    assert critical_obstacle((0.0, 0.0), obstacles, 0.0) == (0, 0.5)
    assert critical_obstacle((0.0, 0.0), obstacles, 0.6) == (1, 1.5)
    assert critical_obstacle((0.0, 0.0), obstacles, 9.0) == (-1, math.inf)
    assert critical_obstacle((0.0, 0.0), np.zeros((0, 2)), 0.0) == (-1, math.inf)


def test_forces_follow_7_8_and_7_9():
    p = BandParameters(internal_gain=0.2, external_gain=0.5, radius_limit=1.6, epsilon=0.05)
    assert internal_force((1.0, 1.0), (4.0, 5.0), p) == pytest.approx([0.12, 0.16])
    assert internal_force((1.0, 1.0), (1.0, 1.04), p).tolist() == [0.0, 0.0]
    centre, obstacle = np.array([1.0, 2.0]), np.array([1.6, 2.8])
    radius = 1.0
    assert external_force(centre, obstacle, radius, p) == pytest.approx(
        0.5 * 0.6 / 1.0 * (centre - obstacle))
    assert external_force(centre, obstacle, 1.6, p).tolist() == [0.0, 0.0]
    assert external_force(centre, obstacle, 0.04, p).tolist() == [0.0, 0.0]


def test_agility_and_the_clamped_step():
    unclamped = dataclasses.replace(BOOK_PARAMETERS, step_limit=None)
    centre, obstacle = np.array([0.0, 0.8]), np.array([0.0, 0.0])
    radius = 0.8
    raw = bubble_step((-1.0, 0.8), centre, (1.0, 0.8), obstacle, radius, unclamped)
    # α_tot = r/r_lim = ½; f_ext = α_ext(r_lim − r)/r·(c − p) = 10·1·(0, 0.8); f_int cancel
    assert raw == pytest.approx([0.0, 0.5 * 10.0 * (1.6 - 0.8) / 0.8 * 0.8])
    assert np.hypot(*raw) == pytest.approx(4.0)  # the catalogue's warning: metres per step
    clamped = bubble_step((-1.0, 0.8), centre, (1.0, 0.8), obstacle, radius, BOOK_PARAMETERS)
    assert np.hypot(*clamped) == pytest.approx(0.5 * radius)
    assert clamped / np.hypot(*clamped) == pytest.approx(raw / np.hypot(*raw))


def test_minimal_bubble_set_along_a_path():
    path = [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0)]
    centres = bubbles_along(path, 0.4)
    assert centres[0].tolist() == [0.0, 0.0] and centres[-1].tolist() == [2.0, 1.0]
    gaps = np.hypot(*np.diff(centres, axis=0).T)
    assert gaps.max() <= 0.4 + 1e-12
    assert len(centres) == math.ceil(3.0 / 0.4) + 1


def test_band_bends_away_from_an_obstacle_and_keeps_its_ends():
    band = ElasticBand(dataclasses.replace(BOOK_PARAMETERS, internal_gain=0.02), 0.4, 5.0)
    band.reset([(0.0, 0.0), (6.0, 0.0)], 0.4)
    obstacles = np.array([[3.0, -0.3], [3.2, -0.35], [2.8, -0.35]])
    first = band.step((0.0, 0.0), obstacles, 0.1)
    for _ in range(300):
        smallest = band.step((0.0, 0.0), obstacles, 0.1)
    centres = band.centres[: band.count]
    assert centres[0].tolist() == [0.0, 0.0] and centres[-1].tolist() == [6.0, 0.0]
    assert smallest > first
    assert smallest > 0.4  # wide enough for the robot
    middle = centres[np.argmin(np.abs(centres[:, 0] - 3.0))]
    assert middle[1] > 0.2  # pushed away from the obstacle below the path
    assert not band.needs_replanning


def test_robot_bubble_is_dropped_and_a_blocked_band_asks_for_replanning():
    band = ElasticBand(BOOK_PARAMETERS, 0.4, 1.0)
    band.reset([(0.0, 0.0), (2.0, 0.0)], 0.5)
    count = band.count
    band.step((0.4, 0.0), np.zeros((0, 2)), 0.1)  # nearly on the second bubble
    assert band.count == count - 1
    assert band.centres[0].tolist() == [0.4, 0.0]
    wall = np.array([[x, y] for x in (1.2,) for y in np.linspace(-3.0, 3.0, 61)])
    for _ in range(9):
        band.step((0.4, 0.0), wall, 0.1)
    assert not band.needs_replanning  # a person may step aside: wait
    for _ in range(3):
        band.step((0.4, 0.0), wall, 0.1)
    assert band.needs_replanning

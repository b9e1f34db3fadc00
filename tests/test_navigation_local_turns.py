"""Smooth turns, S-curves, wall avoidance and curvature-steady turns (book §7.2.7–7.2.8)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from ib2c.library.navigation.basic_abilities import (
    SCurve,
    constant_turn_displacement,
    s_curve_geometry,
    s_curve_inclination,
    turn_displacement,
    turning_radius,
    wall_reaction_distance,
)
from ib2c.library.navigation.curvature_turn import (
    CurveDriver,
    QuarticTurn,
    TrigonometricTurn,
    curvature,
    ramp_heading,
    ramp_rate,
)
from ib2c.library.navigation.turn_profile import SmoothTurn, SmoothTurner
from tests.navigation_world import move

DEG = math.radians


# ------------------------------------------------------------------ turn profile (C18, C19.1)
def test_profile_integrates_to_the_angle_and_starts_and_ends_at_rest():
    turn = SmoothTurn(DEG(75.0), 1.7)
    integral = quad(turn.rate, 0.0, turn.duration)[0]
    assert integral == pytest.approx(turn.angle, abs=1e-12)
    assert turn.rate(0.0) == 0.0 and turn.rate(turn.duration) == pytest.approx(0.0, abs=1e-15)
    assert max(turn.rate(t) for t in np.linspace(0, 1.7, 101)) == pytest.approx(
        2.0 * turn.angle / turn.duration)
    assert turn.heading(0.85) == pytest.approx(quad(turn.rate, 0.0, 0.85)[0], abs=1e-12)


def test_erratum_7_18_acceleration_uses_2pi_over_T():
    turn = SmoothTurn(1.2, 3.0)
    for t in (0.3, 1.1, 2.4):
        h = 1e-6
        numeric = (turn.rate(t + h) - turn.rate(t - h)) / (2 * h)
        assert turn.acceleration(t) == pytest.approx(numeric, rel=1e-7)
        printed = turn.amplitude * 2 * math.pi / t * math.sin(2 * math.pi / turn.duration * t)
        assert abs(printed - numeric) > 1e-2 * abs(numeric)


def test_limits_7_19_to_7_21_are_consistent():
    limit = DEG(120.0)
    turn = SmoothTurn.limited(-DEG(60.0), limit)
    assert turn.amplitude < 0.0
    samples = [abs(turn.acceleration(t)) for t in np.linspace(0, turn.duration, 2001)]
    assert max(samples) == pytest.approx(limit, rel=1e-5)
    assert turn.max_acceleration == pytest.approx(limit)
    assert turn.amplitude ** 2 == pytest.approx(DEG(60.0) * limit / (2 * math.pi))
    assert turn.duration ** 2 == pytest.approx(2 * math.pi * DEG(60.0) / limit)


def test_turner_table_reproduces_the_closed_form_and_turns_the_vehicle():
    turner = SmoothTurner(DEG(90.0))
    turner.start(-DEG(135.0))
    turn = SmoothTurn.limited(-DEG(135.0), DEG(90.0))
    assert turner.duration == pytest.approx(turn.duration)
    dt = 0.01
    pose, t = (0.0, 0.0, 0.3), 0.0
    while turner.active:
        rate = turner.step(dt)
        assert rate == pytest.approx(turn.rate(t), abs=1e-4)
        pose = move(pose, 0.5, rate, dt)
        t += dt
    assert pose[2] - 0.3 == pytest.approx(-DEG(135.0), abs=DEG(0.5))
    assert turner.step(dt) == 0.0
    turner.start(0.0)
    assert not turner.active


# --------------------------------------------------------------------- S-curve (C19.2)
def test_catalogue_s_curve_values():
    assert s_curve_geometry(1.0, DEG(30.0)) == pytest.approx((0.267949, 1.0, 1.047198),
                                                              abs=1e-6)
    assert math.degrees(s_curve_inclination(1.0, 0.5)) == pytest.approx(41.409622, abs=1e-6)
    with pytest.raises(ValueError):
        s_curve_inclination(1.0, 4.5)


def test_erratum_s_curve_radius_is_v_over_omega():
    speed, rate = 0.8, 0.5
    pose = (0.0, 0.0, 0.0)
    dt = 0.001
    for _ in range(int(round(math.pi / rate / dt))):  # half a circle
        pose = move(pose, speed, rate, dt)
    driven_radius = 0.5 * math.hypot(pose[0], pose[1])
    assert turning_radius(speed, rate) == pytest.approx(driven_radius, rel=1e-3)
    assert abs(speed * rate - driven_radius) > 0.5  # printed r = v·ω0


@pytest.mark.parametrize("speed, offset", [(0.5, 0.4), (0.5, -0.3), (-0.4, 0.25)])
def test_s_curve_and_docking_shift_sideways_and_keep_heading(speed, offset):
    curve = SCurve(speed, 0.6, offset)
    out = [0.0, 0.0]
    dt = 0.001
    pose = (0.0, 0.0, 0.0)
    while not curve.done:
        curve.step(dt, out)
        pose = move(pose, out[0], out[1], dt)
    travel = 1.0 if speed > 0 else -1.0
    # the shift is left of the direction of travel
    lateral = pose[1] * travel
    assert lateral == pytest.approx(offset, abs=2e-3)
    assert pose[2] == pytest.approx(0.0, abs=2e-3)
    assert abs(pose[0]) == pytest.approx(s_curve_geometry(curve.radius, curve.inclination)[1],
                                         abs=2e-3)
    assert curve.step(dt, out) == 0.0 and out == [0.0, 0.0]


# ---------------------------------------------------------------- avoiding a wall (C19.3)
def test_erratum_wall_turn_brings_the_vehicle_4_over_pi_nearer():
    advance, lateral = constant_turn_displacement(1.0, DEG(45.0), DEG(90.0))
    assert advance == pytest.approx(4.0 / math.pi, abs=1e-12)
    assert advance == pytest.approx(1.273240, abs=1e-6)
    assert abs(advance - 1.275) > 1e-3  # the printed value
    assert lateral == pytest.approx(advance)


def test_smooth_wall_turn_displacement_matches_a_simulation():
    turn = SmoothTurn.with_amplitude(DEG(90.0), DEG(45.0))
    assert turn.duration == pytest.approx(2.0)
    advance, lateral = turn_displacement(1.0, turn)
    assert (advance, lateral) == pytest.approx((1.168818, 1.168818), abs=1e-6)
    turner = SmoothTurner(turn.max_acceleration, samples=4096)
    turner.start(turn.angle)
    pose, dt = (0.0, 0.0, 0.0), 1e-3
    while turner.active:
        pose = move(pose, 1.0, turner.step(dt), dt)
    assert pose[:2] == pytest.approx((advance, lateral), abs=2e-3)
    assert wall_reaction_distance(1.0, turn, 0.3) == pytest.approx(advance + 0.3)


# --------------------------------------------------------- curvature-steady turn (C19.4)
def test_erratum_7_22_curvature_exponent_three_halves():
    radius, x = 2.0, 0.7  # circle y = √(R² − x²)
    slope = -x / math.sqrt(radius ** 2 - x ** 2)
    second = -radius ** 2 / (radius ** 2 - x ** 2) ** 1.5
    assert curvature(slope, second) == pytest.approx(-1.0 / radius)
    printed = second / (1.0 + slope ** 2) ** (2.0 / 3.0)
    assert abs(printed + 1.0 / radius) > 1e-2


@pytest.mark.parametrize("kind", [TrigonometricTurn, QuarticTurn])
@pytest.mark.parametrize("radius, half_angle", [(1.0, DEG(30.0)), (2.5, DEG(50.0))])
def test_turns_meet_the_boundary_conditions(kind, radius, half_angle):
    turn = kind(radius, half_angle)
    x0 = turn.half_width
    assert turn.height(x0) == pytest.approx(0.0, abs=1e-12)
    assert turn.height(0.0) == pytest.approx(turn.amplitude)
    assert turn.slope(-x0) == pytest.approx(math.tan(half_angle))
    assert turn.slope(x0) == pytest.approx(-math.tan(half_angle))
    assert turn.slope(0.0) == pytest.approx(0.0, abs=1e-12)
    assert turn.second(x0) == pytest.approx(0.0, abs=1e-12)
    assert turn.curvature(0.0) == pytest.approx(-1.0 / radius)
    # no point of the curve turns tighter than R
    xs = np.linspace(-x0, x0, 401)
    assert max(abs(turn.curvature(x)) for x in xs) <= 1.0 / radius + 1e-12
    assert turn.corner_height == pytest.approx(x0 * math.tan(half_angle))
    assert turn.leg_length == pytest.approx(math.hypot(x0, turn.corner_height))


def test_erratum_7_24_amplitude_from_y_second_at_zero():
    turn = TrigonometricTurn(1.5, DEG(35.0))
    k = math.pi / (2.0 * turn.half_width)
    assert turn.amplitude * k * k == pytest.approx(1.0 / 1.5)  # −y''(0) = 1/R
    assert turn.second(turn.half_width) == pytest.approx(0.0, abs=1e-12)  # y''(x0) is zero


def test_erratum_7_29_clearance_has_tan_squared():
    radius, alpha = 1.3, DEG(25.0)
    turn = TrigonometricTurn(radius, alpha)
    assert turn.clearance == pytest.approx((math.pi / 2 - 1) * radius * math.tan(alpha) ** 2)
    assert abs(turn.clearance - (math.pi / 2 - 1) * radius * math.tan(alpha)) > 0.1
    quartic = QuarticTurn(radius, alpha)
    assert quartic.clearance == pytest.approx(9 / 16 * radius * math.tan(alpha) ** 2)
    assert quartic.leg_length == pytest.approx(3 * radius * math.tan(alpha)
                                               / (2 * math.cos(alpha)))
    assert turn.leg_length == pytest.approx(math.pi * radius * math.tan(alpha)
                                            / (2 * math.cos(alpha)))


def test_erratum_7_26_quartic_signs():
    radius, alpha = 1.0, DEG(40.0)
    turn = QuarticTurn(radius, alpha)
    tan2 = math.tan(alpha) ** 2

    def printed(x):
        return -x ** 4 / (27 * radius ** 3 * tan2) + x ** 2 / (2 * radius) + 15 / 16 * radius * tan2

    x0 = turn.half_width
    assert turn.height(x0) == pytest.approx(0.0, abs=1e-12)
    assert abs(printed(x0)) > 0.1  # the printed curve misses the joint P2


def test_erratum_arc_element_and_commands():
    turn = TrigonometricTurn(1.0, DEG(45.0))
    exact = turn.half_length()
    xs = np.linspace(-turn.half_width, 0.0, 20001)
    corrected = np.sum([math.sqrt(1 + turn.slope(x) ** 2) for x in xs[:-1]]) * (xs[1] - xs[0])
    printed = np.sum([math.sqrt(max(0.0, 1 + turn.second(x))) for x in xs[:-1]]) * (xs[1] - xs[0])
    assert corrected == pytest.approx(exact, rel=1e-3)
    assert abs(printed - exact) > 0.05
    # driving ω = v·K(x) turns the heading by 2α and ends on the leg's direction
    driver = CurveDriver(turn, 0.5)
    out = [0.0, 0.0]
    pose, dt = (-turn.half_width, 0.0, math.atan(turn.slope(-turn.half_width))), 1e-3
    steps = 0
    while not driver.done:
        driver.step(dt, out)
        pose = move(pose, out[0], out[1], dt)
        steps += 1
    assert pose[2] == pytest.approx(-DEG(45.0), abs=2e-3)
    assert pose[0] == pytest.approx(turn.half_width, abs=2e-3)
    assert pose[1] == pytest.approx(0.0, abs=2e-3)
    assert steps * dt * 0.5 == pytest.approx(2 * exact, abs=2e-3)


def test_erratum_ramp_acceleration_is_v_over_RT():
    speed, radius, ramp = 1.2, 0.8, 1.5
    assert ramp_rate(2.0 + ramp, speed, radius, ramp, start=2.0) == pytest.approx(speed / radius)
    printed = speed / radius * ramp * ramp  # a = v/R·T reaches this at t0 + T
    assert abs(printed - speed / radius) > 0.5
    total = quad(lambda t: ramp_rate(t, speed, radius, ramp), 0.0, 2 * ramp, points=[ramp])[0]
    assert ramp_heading(10.0, speed, radius, ramp) == pytest.approx(total)
    assert total == pytest.approx(speed * ramp / radius)
    for t in (0.4, 1.0, 2.1):
        assert ramp_heading(t, speed, radius, ramp) == pytest.approx(
            quad(lambda s: ramp_rate(s, speed, radius, ramp), 0.0, t)[0])

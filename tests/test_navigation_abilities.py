"""Basic-ability skills (book §7.2.8): shared vectors, principles, errata, closed loops."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from ib2c.library import registry
from ib2c.library.navigation.skills_abilities import (
    MAX_HALF_ANGLE,
    AvoidWall,
    ChangeDirection,
    CurvatureTurn,
    SCurve,
)
from ib2c.library.signature import SkillKind
from tests.cpp_support import compile_cpp, have_compiler, run_numbers
from tests.navigation_world import move
from tests.skill_vectors import VECTORS, agree, load
from tests.test_navigation_behaviours import _cpp_program, _cycle, _expected, _step_inputs

ABILITIES = {"navigation.change_direction": ChangeDirection, "navigation.s_curve": SCurve,
             "navigation.curvature_turn": CurvatureTurn, "navigation.avoid_wall": AvoidWall}
FILES = {name: VECTORS / f"{name}.json" for name in ABILITIES}


def test_vectors_are_up_to_date():
    script = VECTORS.parent / "make_ability_skill_vectors.py"
    result = subprocess.run([sys.executable, str(script), "--check"], capture_output=True,
                            text=True, cwd=script.parent)
    assert result.returncode == 0, result.stderr


def test_every_ability_is_registered_and_declared():
    for name, cls in ABILITIES.items():
        signature = registry.signature(name)
        assert signature is cls.signature and signature.kind is SkillKind.BEHAVIOUR
        assert signature.activity == "iota" and signature.rating and not signature.transfer
        assert signature.properties == frozenset({"P1", "P2", "P3"})
        assert signature.cpp_header == "ib2c/skills/navigation_abilities.hpp"


@pytest.mark.parametrize("name", sorted(ABILITIES))
def test_python_matches_vectors(name):
    for case in load(FILES[name])["cases"]:
        skill = ABILITIES[name](case["params"])
        for index, step in enumerate(case["steps"]):
            inputs, iota = _step_inputs(skill.signature, step)
            got = _cycle(skill, inputs, iota, case["dt"])
            for want, value in zip(_expected(skill.signature, step), got, strict=True):
                assert agree(want, value, case["tolerance"]), (case["name"], index, got)


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
@pytest.mark.parametrize("name", sorted(ABILITIES))
def test_cpp_matches_vectors(name):
    signature = registry.signature(name)
    for case in load(FILES[name])["cases"]:
        exe = compile_cpp(_cpp_program(name, case), ("-ffp-contract=off",))
        rows = [[_step_inputs(signature, step)[0][0], _step_inputs(signature, step)[1]]
                for step in case["steps"]]
        got = run_numbers(exe, rows)
        for index, (step, row) in enumerate(zip(case["steps"], got, strict=True)):
            for want, value in zip(_expected(signature, step), row, strict=True):
                assert agree(want, value, case["tolerance"]), (case["name"], index, row)


# ------------------------------------------------------------------ principles P1-P3
def _params(data, cls) -> dict:
    return {p.name: data.draw(st.floats(*p.range)) for p in cls.signature.params}


commands = st.one_of(st.floats(-10.0, 10.0), st.just(math.nan), st.just(math.inf),
                     st.just(0.0))
iotas = st.floats(0.0, 1.0)


@pytest.mark.parametrize("cls", list(ABILITIES.values()), ids=list(ABILITIES))
@settings(max_examples=120, deadline=None)
@given(data=st.data())
def test_principles_over_runs(cls, data):
    """P1, the rating's range, P2 when idle, and P3: a run whose ι crosses the threshold at
    the same cycles but otherwise differs rates and commands the same."""
    params = _params(data, cls)
    first, second = cls(params), cls(params)
    threshold, dt = params["start_threshold"], data.draw(st.floats(1e-3, 0.5))
    for _ in range(data.draw(st.integers(1, 30))):
        command, iota = data.draw(commands), data.draw(iotas)
        other = data.draw(st.floats(threshold, 1.0) if iota >= threshold
                          else st.floats(0.0, threshold, exclude_max=True))
        a = _cycle(first, [command], iota, dt)
        b = _cycle(second, [command], other, dt)
        assert 0.0 <= a[-1] <= 1.0
        assert 0.0 <= a[-2] <= iota  # P1
        if a[-1] == 0.0:
            assert a[-2] == iota  # P2: a = ι in the goal state
        assert np.array_equal(a[-1:], b[-1:], equal_nan=True)  # P3: the same rating
        assert np.array_equal(a[:2], b[:2], equal_nan=True)  # and the same commands


def _run(skill, command, dt, cycles, pose=(0.0, 0.0, 0.0), iota=1.0):
    """Drive a unicycle with the skill; (poses, ratings) of the cycles."""
    poses, ratings = [pose], []
    for _ in range(cycles):
        v, omega, _, rating = _cycle(skill, [command], iota, dt)
        ratings.append(rating)
        pose = move(pose, v, omega, dt)
        poses.append(pose)
    return poses, ratings


def _running_cycles(ratings) -> int:
    return sum(1 for r in ratings if r > 0.0)


# ------------------------------------------------------------------ change of direction
@pytest.mark.parametrize("angle", [math.pi / 2, -2.5, 0.3])
def test_change_direction_turns_by_the_command_in_the_profile_time(angle):
    limit, dt = 1.2, 0.01
    skill = ChangeDirection({"speed": 0.4, "max_acceleration": limit})
    poses, ratings = _run(skill, angle, dt, 600)
    duration = math.sqrt(2 * math.pi * abs(angle) / limit)  # (7.21)
    assert poses[-1][2] == pytest.approx(angle, abs=1e-9)
    assert _running_cycles(ratings) == math.ceil(duration / dt)
    assert ratings[-1] == 0.0 and max(ratings) == 1.0
    running = [r for r in ratings if r > 0.0]
    assert all(x >= y for x, y in zip(running, running[1:], strict=False))


def test_change_direction_acceleration_peaks_at_the_limit_with_two_pi_over_t():
    """dω/dt = ω₀(2π/T)·sin(2πt/T) (7.18 corrected); printed 2π/t it is not the profile."""
    limit, dt, angle = 0.8, 1e-3, 1.0
    skill = ChangeDirection({"speed": 0.0, "max_acceleration": limit})
    rates = []
    for _ in range(4000):
        rates.append(_cycle(skill, [angle], 1.0, dt)[1])
    rates = rates[1:]  # the first cycle only starts the turn
    accelerations = [(b - a) / dt for a, b in zip(rates, rates[1:], strict=False)]
    assert max(accelerations) == pytest.approx(limit, rel=1e-3)  # (7.19)
    duration = math.sqrt(2 * math.pi * angle / limit)
    amplitude = angle / duration
    k = int(0.1 * duration / dt)
    t = (k + 1) * dt  # between the means over cycles k and k + 1
    corrected = amplitude * 2 * math.pi / duration * math.sin(2 * math.pi * t / duration)
    printed = amplitude * 2 * math.pi / t * math.sin(2 * math.pi * t / duration)
    assert accelerations[k] == pytest.approx(corrected, rel=1e-3)
    assert abs(accelerations[k] - printed) > 0.5 * corrected


def test_change_direction_needs_a_rising_activation_to_restart():
    skill = ChangeDirection({"max_acceleration": 10.0})
    _, ratings = _run(skill, 0.5, 0.05, 40)
    assert _running_cycles(ratings) > 0 and ratings[-1] == 0.0
    assert _running_cycles(_run(skill, 0.5, 0.05, 40)[1]) == 0  # ι stayed high
    _cycle(skill, [0.5], 0.0, 0.05)
    assert _running_cycles(_run(skill, 0.5, 0.05, 40)[1]) > 0


# ------------------------------------------------------------------ S-curve and docking
@pytest.mark.parametrize("speed, offset", [(0.5, 0.4), (0.3, -0.25), (-0.4, 0.3)])
def test_s_curve_shifts_by_the_offset_with_the_heading_restored(speed, offset):
    rate, dt = 0.7, 0.005
    skill = SCurve({"speed": speed, "rate": rate})
    poses, ratings = _run(skill, offset, dt, 2000)
    radius = abs(speed) / rate  # r = v/ω₀, not v·ω₀
    inclination = math.acos(1 - abs(offset) / (2 * radius))
    x, y, heading = poses[-1]
    travelled = abs(speed) * dt * 2000
    assert heading == pytest.approx(0.0, abs=1e-9)
    # offset to the left of the travel: backwards that is −y
    assert y * math.copysign(1.0, speed) == pytest.approx(offset, abs=2e-3)
    # along the travel: the curve's advance 2r sin φ₀ instead of its length 2rφ₀
    shortfall = abs(x) - (travelled - 2 * radius * inclination + 2 * radius * math.sin(inclination))
    assert abs(shortfall) < 5e-3
    assert _running_cycles(ratings) == math.ceil(2 * inclination / rate / dt)


def test_s_curve_radius_is_speed_over_rate_not_their_product():
    speed, rate, offset = 0.5, 0.25, 0.6
    skill = SCurve({"speed": speed, "rate": rate})
    poses, _ = _run(skill, offset, 0.005, 6000)
    assert poses[-1][1] == pytest.approx(offset, abs=2e-3)
    printed = speed * rate  # the offset would need φ₀ = arccos(1 − d/(2vω₀)): impossible
    assert offset > 4 * printed


def test_docking_backwards_ends_parallel_beside_the_start():
    skill = SCurve({"speed": -0.2, "rate": 0.5})
    poses, _ = _run(skill, 0.3, 0.01, 1500, pose=(2.0, 1.0, math.pi))
    x, y, heading = poses[-1]
    assert math.remainder(heading - math.pi, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    assert y == pytest.approx(1.0 + 0.3, abs=2e-3)  # left of the backward travel (+x)


# ------------------------------------------------------------------ curvature-steady turn
@pytest.mark.parametrize("angle, radius", [(math.pi / 2, 0.6), (-1.0, 1.5), (2.4, 0.3)])
def test_curvature_turn_changes_heading_between_the_legs(angle, radius):
    speed, dt = 0.4, 0.002
    skill = CurvatureTurn({"speed": speed, "radius": radius})
    poses, ratings = _run(skill, angle, dt, 20000)
    assert poses[-1][2] == pytest.approx(angle, rel=5e-3)
    alpha = abs(angle) / 2
    tangent = math.tan(alpha)
    x0, amplitude = math.pi / 2 * radius * tangent, radius * tangent ** 2
    k = math.pi / (2 * x0)
    # the arc length √(1 + y'²)dx (7.31 corrected) sets the time on the curve
    length = quad(lambda x: math.hypot(1.0, amplitude * k * math.sin(k * x)), -x0, x0)[0]
    assert _running_cycles(ratings) * speed * dt == pytest.approx(length, rel=2e-3)


def test_curvature_turn_peaks_at_v_over_r_and_its_curvature_integrates_to_two_alpha():
    """|K(0)| = 1/R needs A = R tan²α from y''(0); the turned heading ∫|K| ds = 2α needs the
    exponent 3/2 (7.22), the printed 2/3 turns by another angle."""
    speed, radius, angle, dt = 0.5, 0.8, 1.2, 1e-3
    skill = CurvatureTurn({"speed": speed, "radius": radius})
    rates = [_cycle(skill, [angle], 1.0, dt)[1] for _ in range(12000)]
    assert max(rates) == pytest.approx(speed / radius, rel=1e-5)
    assert sum(rates) * dt == pytest.approx(angle, rel=2e-3)
    tangent = math.tan(angle / 2)
    x0, amplitude = math.pi / 2 * radius * tangent, radius * tangent ** 2
    k = math.pi / (2 * x0)

    def turned(exponent: float) -> float:
        def integrand(x: float) -> float:
            first = amplitude * k * math.sin(k * x)
            second = amplitude * k * k * math.cos(k * x)
            return second / (1 + first * first) ** exponent * math.hypot(1.0, first)
        return quad(integrand, -x0, x0)[0]
    assert turned(1.5) == pytest.approx(angle, rel=1e-9)
    assert abs(turned(2 / 3) - angle) > 0.1 * angle


def test_curvature_turn_limits_the_half_angle():
    skill = CurvatureTurn({"speed": 1.0, "radius": 0.05})
    rates = [_cycle(skill, [-3.1], 1.0, 1e-3)[1] for _ in range(20000)]
    assert sum(rates) * 1e-3 == pytest.approx(-2 * MAX_HALF_ANGLE, rel=5e-3)


# ------------------------------------------------------------------ avoiding a wall
def _toward_wall(skill, wall, dt, cycles):
    pose, poses, ratings = (0.0, 0.0, 0.0), [], []
    for _ in range(cycles):
        c = math.cos(pose[2])
        distance = (wall - pose[0]) / c if c > 1e-9 else math.inf
        v, omega, _, rating = _cycle(skill, [distance], 1.0, dt)
        pose = move(pose, v, omega, dt)
        poses.append(pose)
        ratings.append(rating)
    return poses, ratings


def test_avoid_wall_turns_ninety_degrees_four_over_pi_nearer():
    """v = 1 m/s, ω₀ = 45°/s: the turn advances r = 4/π = 1.2732 m (printed 1.275 m)."""
    dt, wall, margin = 0.02, 3.0, 0.25
    skill = AvoidWall({"speed": 1.0, "rate": math.pi / 4, "margin": margin})
    poses, ratings = _toward_wall(skill, wall, dt, 200)
    start = next(k for k, r in enumerate(ratings) if r > 0.0)
    end = start + _running_cycles(ratings[start:])
    advance = poses[end - 1][0] - poses[start - 1][0]
    assert advance == pytest.approx(4 / math.pi, abs=1e-6)
    assert abs(advance - 1.275) > 1e-3
    assert poses[end - 1][2] == pytest.approx(math.pi / 2, abs=1e-9)
    # the turn starts at the first cycle that would end it within the margin
    clearance = wall - max(p[0] for p in poses)
    assert margin - 1.0 * dt < clearance <= margin + 1e-9


def test_avoid_wall_turns_right_and_waits_for_the_wall():
    skill = AvoidWall({"speed": 0.5, "rate": 1.0, "side": -1.0})
    assert _cycle(skill, [math.inf], 1.0, 0.1)[1:] == [0.0, 1.0, 0.0]
    _cycle(skill, [0.5 + 0.2 + 0.05 + 1e-9], 1.0, 0.1)
    assert not skill.running
    _cycle(skill, [0.5 + 0.2 + 0.05], 1.0, 0.1)
    assert _cycle(skill, [math.inf], 1.0, 0.1)[1] == pytest.approx(-1.0)

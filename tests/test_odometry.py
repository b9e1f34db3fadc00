"""Tick odometry, dead reckoning and the odometry error model in Python and C++."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from ib2c.library import registry
from ib2c.library.localization import dead_reckoning, odometry, odometry_error
from ib2c.library.localization.skills import DeadReckoning, Odometry
from ib2c.library.sensing.skills import EncoderSpeed
from tests.cpp_support import compile_cpp, have_compiler, run_numbers

VECTORS = json.loads((Path(__file__).parent / "vectors" / "odometry.json").read_text())


def test_tick_increment_catalogue_vector() -> None:
    case = VECTORS["increment"]
    distance, turn = odometry.tick_increment(
        case["right_ticks"], case["left_ticks"], case["ticks_per_revolution"],
        case["wheel_radius"], case["track_width"])
    assert math.degrees(turn) == pytest.approx(case["turn_deg"], rel=1e-14)
    assert distance == pytest.approx(case["distance"], rel=1e-14)
    assert distance == pytest.approx(0.690291355, abs=1e-9)


def test_eq_4_2_erratum_left_wheel_runs_on_the_inner_circle() -> None:
    # Erratum 9: s2 = (R − d/2)·φ. With the printed R + d/2 both wheels would roll equally.
    right, left, track = 1.3, 0.7, 0.6
    radius = odometry.turning_radius(right, left, track)
    turn = (right - left) / track
    assert left == pytest.approx((radius - track / 2) * turn)
    assert right == pytest.approx((radius + track / 2) * turn)
    assert abs(left - (radius + track / 2) * turn) > 0.5


def test_radius_error_sensitivity_erratum() -> None:
    case = VECTORS["radius_error"]
    turns = case["distance"] / (2 * math.pi * case["wheel_radius"])
    got = math.degrees(odometry.heading_error_from_radius_error(
        turns, 1.0, case["radius_error"], case["track_width"]))
    assert got == pytest.approx(case["heading_error_deg"], rel=1e-12)
    # The book's 7.2° is what 10 whole turns would give; 6 m are only 9.55 turns.
    assert abs(got - case["heading_error_deg_book"]) > 0.3
    assert math.degrees(odometry.heading_error_from_radius_error(10, 1, 0.001, 0.5)) == \
        pytest.approx(7.2)


@pytest.mark.parametrize("index", range(len(VECTORS["tick_sequences"])))
def test_tick_odometry_follows_exact_arcs(index: int) -> None:
    seq = VECTORS["tick_sequences"][index]
    odo = odometry.TickOdometry(seq["ticks_per_revolution"], seq["wheel_radius"],
                                seq["track_width"])
    module = Odometry({k: seq[k] for k in ("ticks_per_revolution", "wheel_radius",
                                           "track_width")})
    out = [0.0, 0.0, 0.0]
    for (left, right), pose in zip(seq["ticks"], seq["poses"], strict=True):
        assert odo.update(left, right) == pytest.approx(pose, abs=1e-12)
        module.step([left, right], 0.02, out)
        assert out == pytest.approx(pose, abs=1e-12)


def test_arc_step_small_turns_are_continuous() -> None:
    for turn in (0.0, 1e-12, 1e-6, 1.999e-4, 2.001e-4):
        x, y, theta = odometry.arc_step(0.0, 0.0, 0.3, 1.0, turn)
        if turn == 0.0:
            assert (x, y) == pytest.approx((math.cos(0.3), math.sin(0.3)), abs=1e-15)
        else:
            radius = 1.0 / turn
            chord = 2 * radius * math.sin(turn / 2)
            assert math.hypot(x, y) == pytest.approx(chord, rel=1e-14)
        assert theta == 0.3 + turn


@pytest.mark.parametrize("index", range(len(VECTORS["dead_reckoning"])))
def test_dead_reckoning_trapezoid(index: int) -> None:
    seq = VECTORS["dead_reckoning"][index]
    poses = dead_reckoning.dead_reckon(np.array(seq["speeds"]), np.array(seq["yaw_rates"]),
                                       seq["dt"])
    assert poses == pytest.approx(np.array(seq["poses"]), abs=1e-12)
    incremental = dead_reckoning.TrapezoidDeadReckoning()
    module = DeadReckoning({})
    out = [0.0, 0.0, 0.0]
    for v, w, pose in zip(seq["speeds"], seq["yaw_rates"], seq["poses"], strict=True):
        assert incremental.step(v, w, seq["dt"]) == pytest.approx(pose, abs=1e-12)
        module.step([v, w], seq["dt"], out)
        assert out == pytest.approx(pose, abs=1e-12)


def test_gyro_heading_integration_drift() -> None:
    rates = np.full(601, math.radians(0.01))
    assert math.degrees(dead_reckoning.integrate_trapezoid(rates, 0.1)[-1]) == pytest.approx(0.6)


def test_gaussian_normalisation_erratum() -> None:
    case = VECTORS["gaussian_peak"]
    assert odometry_error.gaussian_density(0.0, 0.0, case["sigma"]) == pytest.approx(
        case["correct"], rel=1e-14)
    assert abs(case["correct"] - case["as_printed"]) > 3.0
    grid = np.linspace(-1.0, 1.0, 20001)
    density = np.array([odometry_error.gaussian_density(v, 0.0, 0.1) for v in grid])
    assert np.trapezoid(density, grid) == pytest.approx(1.0, abs=1e-9)


def test_covariance_of_a_straight_path_matches_the_closed_form() -> None:
    # Heading variance k_θ per metre: the heading error at s has variance k_θ·s and moves
    # the end point sideways by (L − s); integrated, var(y) = k_θ·L³/3, var(x) = k_s·L.
    k_s, k_theta, length, steps = 1e-4, 3e-4, 10.0, 2000
    model = odometry_error.OdometryCovariance(k_s, k_theta)
    for _ in range(steps):
        model.step(0.0, length / steps, 0.0)
    cov = model.covariance
    assert cov[0, 0] == pytest.approx(k_s * length, rel=1e-9)
    assert cov[1, 1] == pytest.approx(k_theta * length**3 / 3, rel=1e-5)
    assert cov[2, 2] == pytest.approx(k_theta * length, rel=1e-9)
    assert cov[1, 2] == pytest.approx(k_theta * length**2 / 2, rel=1e-5)
    major, minor, direction = model.ellipse()
    assert major > minor
    assert abs(abs(direction) - math.pi / 2) < 1e-3  # elongated across the path


def test_skills_are_registered() -> None:
    for name in ("localization.odometry", "localization.dead_reckoning",
                 "sensing.encoder_speed"):
        cls = registry.lookup(name)
        assert cls is not None, name
        assert cls.signature.name == name
    assert registry.lookup("sensing.encoder_speed") is EncoderSpeed
    assert Odometry.signature.input_names == ("left_ticks", "right_ticks")
    assert Odometry.signature.output_names == ("x", "y", "theta")
    assert set(Odometry.signature.param_defaults()) == {
        "ticks_per_revolution", "wheel_radius", "track_width"}


CPP_ODOMETRY = r"""
#include <ib2c/skills/odometry.hpp>
#include <cstdio>
#include <iostream>
int main() {
  double mode, a, b, c;
  ib2c::skills::OdometryModule<double> odo;
  ib2c::skills::DeadReckoningModule<double> dr;
  std::array<double, 3> out{};
  while (std::cin >> mode >> a >> b >> c) {
    if (mode == 0) {  // configure odometry: n0, r, d
      odo.params.ticks_per_revolution = a; odo.params.wheel_radius = b;
      odo.params.track_width = c; odo.reset(); continue;
    }
    if (mode == 1) odo.step({a, b}, 0.02, out);
    if (mode == 2) { dr.reset(); continue; }
    if (mode == 3) dr.step({a, b}, c, out);
    std::printf("%.17g %.17g %.17g\n", out[0], out[1], out[2]);
  }
}
"""


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_cpp_odometry_matches_vectors_and_python() -> None:
    rows: list[list[float]] = []
    expected: list[list[float]] = []
    python: list[list[float]] = []
    for seq in VECTORS["tick_sequences"]:
        rows.append([0, seq["ticks_per_revolution"], seq["wheel_radius"], seq["track_width"]])
        module = Odometry({k: seq[k] for k in ("ticks_per_revolution", "wheel_radius",
                                               "track_width")})
        out = [0.0, 0.0, 0.0]
        for (left, right), pose in zip(seq["ticks"], seq["poses"], strict=True):
            rows.append([1, left, right, 0])
            expected.append(pose)
            module.step([left, right], 0.02, out)
            python.append(list(out))
    for seq in VECTORS["dead_reckoning"]:
        rows.append([2, 0, 0, 0])
        module = DeadReckoning({})
        out = [0.0, 0.0, 0.0]
        for v, w, pose in zip(seq["speeds"], seq["yaw_rates"], seq["poses"], strict=True):
            rows.append([3, v, w, seq["dt"]])
            expected.append(pose)
            module.step([v, w], seq["dt"], out)
            python.append(list(out))
    got = run_numbers(compile_cpp(CPP_ODOMETRY), rows)
    assert len(got) == len(expected)
    for row, want, py in zip(got, expected, python, strict=True):
        assert row == pytest.approx(want, abs=1e-12)
        assert row == pytest.approx(py, rel=1e-15, abs=1e-15)

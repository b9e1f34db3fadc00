"""Sensing conversions in Python and C++ checked against the shared vectors."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from ib2c.library.sensing import compass as compass_module
from ib2c.library.sensing import (
    encoder,
    inclinometer,
    inertial,
    infrared,
    laser,
    stereo,
    stereo_matching,
    ultrasonic,
)
from tests.cpp_support import compile_cpp, have_compiler, run_numbers

VECTORS = json.loads((Path(__file__).parent / "vectors" / "sensing.json").read_text())


def test_encoder_conversions() -> None:
    for case in VECTORS["encoder"]:
        n, n0, r = case["ticks"], case["ticks_per_revolution"], case["wheel_radius"]
        assert encoder.ticks_to_angle(n, n0) == pytest.approx(case["angle"], rel=1e-14, abs=0)
        assert encoder.ticks_to_distance(n, n0, r) == pytest.approx(case["distance"], rel=1e-14)
        assert encoder.angle_to_ticks(case["angle"], n0) == n
    for case in VECTORS["wheel_speed"]:
        got = encoder.ticks_to_wheel_speed(case["delta_ticks"], case["dt"],
                                           case["ticks_per_revolution"])
        assert got == pytest.approx(case["wheel_speed"], rel=1e-14)
    resolution = VECTORS["book_parts"]["encoder_resolution_deg"]
    assert math.degrees(encoder.angular_resolution(4096)) == pytest.approx(resolution, rel=1e-15)


def test_time_of_flight() -> None:
    for case in VECTORS["time_of_flight"]:
        if case["temperature"] is not None:
            assert ultrasonic.speed_of_sound(case["temperature"]) == pytest.approx(case["speed"])
        t = ultrasonic.time_of_flight_from_range(case["range"], case["speed"])
        assert t == pytest.approx(case["time_of_flight"], rel=1e-14)
        back = ultrasonic.range_from_time_of_flight(case["time_of_flight"], case["speed"])
        assert back == pytest.approx(case["range"], rel=1e-14)
    for case in VECTORS["laser_pulse"]:
        got = laser.range_from_pulse_time(case["time_of_flight"])
        assert got == pytest.approx(case["range"], rel=1e-14)


def test_stereo_triangulation_and_projection() -> None:
    for case in VECTORS["stereo"]:
        b, f = case["baseline"], case["focal_length"]
        point = stereo.triangulate(case["left_x"], case["right_x"], case["left_y"], b, f)
        assert point == pytest.approx(case["point"], rel=1e-12, abs=1e-12)
        assert stereo.depth_from_disparity(case["disparity"], b, f) == pytest.approx(
            case["point"][0], rel=1e-12)
        projected = stereo.project(tuple(case["point"]), b, f)
        assert projected == pytest.approx(
            [case["left_x"], case["right_x"], case["left_y"]], rel=1e-12, abs=1e-9)
        assert stereo.depth_error(case["point"][0], 1.0, b, f) == pytest.approx(
            case["depth_error_per_pixel"], rel=1e-12)
    assert stereo.depth_from_disparity(0.0, 0.1, 100.0) == math.inf
    assert math.isnan(stereo.depth_from_disparity(-1.0, 0.1, 100.0))


def test_stereo_matching_catalogue_vector() -> None:
    case = VECTORS["stereo_matching"]
    left = np.array([case["left"]], dtype=float)
    right = np.array([case["right"]], dtype=float)
    sad = stereo_matching.matching_costs(left, right, case["max_disparity"], case["half_width"])
    ssd = stereo_matching.matching_costs(left, right, case["max_disparity"], case["half_width"],
                                         measure="ssd")
    assert sad[:, 0, 6].tolist() == case["sad_u6"]
    assert ssd[:, 0, 6].tolist() == case["ssd_u6"]
    assert sad[:, 0, 9].tolist() == case["sad_u9"]
    disparities = stereo_matching.disparity_map(left, right, 4, 1)
    assert disparities[0, 5:14].tolist() == case["disparity_5_to_13"]
    assert disparities[0, 0] == -1  # the window leaves the image


def test_stereo_matching_recovers_a_shifted_texture() -> None:
    rng = np.random.default_rng(3)
    left = rng.uniform(0.0, 255.0, size=(12, 40))
    right = np.zeros_like(left)
    right[:, :-5] = left[:, 5:]
    disparities = stereo_matching.disparity_map(left, right, 8, 2, half_height=1)
    assert np.all(disparities[1:-1, 10:-3] == 5)


def test_infrared_triangulation() -> None:
    for case in VECTORS["infrared"]:
        got = infrared.triangulation_range(case["spot_position"], case["focal_length"],
                                           case["baseline"])
        assert got == pytest.approx(case["range"], rel=1e-14)
    assert infrared.triangulation_range(0.0, 0.01, 0.02) == math.inf


def test_book_parts() -> None:
    parts = VECTORS["book_parts"]
    for case in parts["adxl202"]:
        assert inertial.adxl202_acceleration(case["duty"] * 1e-3, 1e-3) == pytest.approx(
            case["g"], abs=1e-12)
    for case in parts["murata"]:
        assert math.degrees(inertial.murata_rate(case["voltage"])) == pytest.approx(
            case["deg_per_s"], rel=1e-12, abs=1e-12)
    sag = parts["sagnac"]
    got = inertial.sagnac_phase(sag["rate"], sag["fiber_length"], sag["coil_diameter"],
                                sag["wavelength"])
    assert got == pytest.approx(sag["phase"], abs=5e-7)
    roll, pitch = inclinometer.tilt_from_specific_force(*parts["inclinometer"]["force"])
    assert math.degrees(pitch) == pytest.approx(parts["inclinometer"]["pitch_deg"], abs=1e-7)
    assert roll == 0.0
    heading = compass_module.heading_from_field(*parts["compass"]["field"])
    assert math.degrees(heading) == pytest.approx(parts["compass"]["heading_deg"], abs=1e-12)


CPP_SENSING = r"""
#include <ib2c/skills/sensing.hpp>
#include <cstdio>
#include <iostream>
using namespace ib2c::skills;
int main() {
  double kind_value;
  while (std::cin >> kind_value) {
    const int kind = static_cast<int>(kind_value);
    double a, b, c, d, e;
    std::cin >> a >> b >> c >> d >> e;
    if (kind == 0) {
      std::printf("%.17g %.17g %lld\n", ticks_to_angle(a, b), ticks_to_distance(a, b, c),
                  angle_to_ticks(ticks_to_angle(a, b), b));
    } else if (kind == 1) {
      std::printf("%.17g\n", ticks_to_wheel_speed(a, b, c));
    } else if (kind == 2) {
      std::printf("%.17g %.17g %.17g\n", time_of_flight_from_range(a, b),
                  range_from_time_of_flight(c, b), speed_of_sound(d));
    } else if (kind == 3) {
      const StereoPoint<double> p = triangulate(a, b, c, d, e);
      std::printf("%.17g %.17g %.17g %.17g %d\n", p.x, p.y, p.z,
                  depth_from_disparity(a - b, d, e), p.valid ? 1 : 0);
    } else if (kind == 4) {
      std::printf("%.17g %.17g\n", triangulation_range(a, b, c), range_from_pulse_time(d));
    }
  }
  return 0;
}
"""


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_cpp_sensing_matches_vectors() -> None:
    exe = compile_cpp(CPP_SENSING)
    rows: list[list[float]] = []
    expected: list[list[float]] = []
    for case in VECTORS["encoder"]:
        rows.append([0, case["ticks"], case["ticks_per_revolution"], case["wheel_radius"], 0, 0])
        expected.append([case["angle"], case["distance"], case["ticks"]])
    for case in VECTORS["wheel_speed"]:
        rows.append([1, case["delta_ticks"], case["dt"], case["ticks_per_revolution"], 0, 0])
        expected.append([case["wheel_speed"]])
    for case in VECTORS["time_of_flight"]:
        temperature = case["temperature"] if case["temperature"] is not None else 20.0
        rows.append([2, case["range"], case["speed"], case["time_of_flight"], temperature, 0])
        expected.append([case["time_of_flight"], case["range"], 331.3 + 0.606 * temperature])
    for case in VECTORS["stereo"]:
        rows.append([3, case["left_x"], case["right_x"], case["left_y"], case["baseline"],
                     case["focal_length"]])
        expected.append([*case["point"], case["point"][0], 1])
    rows.append([3, 1.0, 1.0, 0.0, 0.1, 100.0])
    for case, pulse in zip(VECTORS["infrared"], VECTORS["laser_pulse"], strict=False):
        rows.append([4, case["spot_position"], case["focal_length"], case["baseline"],
                     pulse["time_of_flight"], 0])
        expected.append([case["range"], pulse["range"]])
    out = run_numbers(exe, rows)
    assert out[-len(VECTORS["infrared"]) - 1][4] == 0  # zero disparity is invalid
    del out[-len(VECTORS["infrared"]) - 1]
    assert len(out) == len(expected)
    for got, want in zip(out, expected, strict=True):
        assert got == pytest.approx(want, rel=1e-12, abs=1e-12)


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_cpp_encoder_speed_module_matches_python() -> None:
    from ib2c.library.sensing.skills import EncoderSpeed

    source = r"""
#include <ib2c/skills/sensing.hpp>
#include <cstdio>
#include <iostream>
int main() {
  ib2c::skills::EncoderSpeedModule<double> m;
  m.params.ticks_per_revolution = 500; m.params.wheel_radius = 0.07; m.reset();
  double ticks, dt;
  std::array<double, 2> out{};
  while (std::cin >> ticks >> dt) {
    m.step({ticks}, dt, out);
    std::printf("%.17g %.17g\n", out[0], out[1]);
  }
}
"""
    samples = [[0.0, 0.02], [13.0, 0.02], [40.0, 0.02], [31.0, 0.05], [31.0, 0.05]]
    got = run_numbers(compile_cpp(source), samples)
    module = EncoderSpeed({"ticks_per_revolution": 500, "wheel_radius": 0.07})
    out = [0.0, 0.0]
    for (ticks, dt), row in zip(samples, got, strict=True):
        module.step([ticks], dt, out)
        assert row == out
    assert got[2][0] == pytest.approx(2 * math.pi * 27 / (500 * 0.02), rel=1e-14)

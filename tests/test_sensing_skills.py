"""Sensing module skills: what the shared vectors cannot say.

Live param changes, reset, non-finite inputs that must not raise, the errata the modules
apply (a test fails on the printed form), the integration rule, and the C++ classes for
T = float as well as double (with g++ and, where present, clang++).
"""

from __future__ import annotations

import math
import re
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest

from ib2c.library import registry
from ib2c.library.sensing.skills import CompassHeading, EncoderDistance, EncoderSpeed
from ib2c.library.sensing.skills_inertial import GyroHeading, Strapdown
from ib2c.library.sensing.skills_ranges import ScanPoints, SonarRange, SonarRing
from ib2c.library.signature import SkillKind, port_length
from tests import cpp_support
from tests.cpp_support import compile_cpp, have_compiler, run_numbers
from tests.skill_vectors import agree, run_cpp, run_python

G = 9.80665
MINE = ("sensing.encoder_speed", "sensing.encoder_distance", "sensing.compass_heading",
        "sensing.inclinometer", "sensing.gyro_heading", "sensing.strapdown",
        "sensing.infrared_range", "sensing.sonar_range", "sensing.sonar_ring",
        "sensing.laser_range", "sensing.scan_points")
HEADERS = Path(__file__).resolve().parent.parent / "library" / "cpp" / "include" / "ib2c" / "skills"


def _module(name: str, params: dict | None = None, sizes: dict | None = None):
    cls = registry.lookup(name)
    return cls({**(params or {}), **(sizes or {})})


def _buffers(name: str, sizes: dict | None = None) -> tuple[list, list]:
    signature = registry.signature(name)
    sizes = sizes or {}
    inputs = [np.zeros(port_length(p.shape, sizes)) if p.shape else 0.0
              for p in signature.inputs]
    outputs = [np.zeros(port_length(p.shape, sizes)) if p.shape else 0.0
               for p in signature.outputs]
    return inputs, outputs


def _strapdown_step(module: Strapdown, rate, force, dt: float) -> list:
    outputs = [0.0, 0.0, 0.0, np.zeros(3), np.zeros(3), 0.0]
    module.step([np.array(rate, dtype=float), np.array(force, dtype=float)], dt, outputs)
    return outputs


# -- registration -----------------------------------------------------------------------------

def test_skills_are_registered_as_sensing_modules_with_documented_ports() -> None:
    for name in MINE:
        signature = registry.signature(name)
        assert signature is not None, name
        assert signature.kind is SkillKind.SENSING
        assert "§" in signature.doc, f"{name}: the doc names no book section"
        assert signature.cpp_header and signature.cpp_class, name
        assert (HEADERS.parent.parent / signature.cpp_header).exists(), name
        for item in (*signature.inputs, *signature.outputs, *signature.params):
            assert item.unit and item.doc, f"{name}.{item.name} lacks a unit or doc"
        for param in signature.params:
            assert param.range is not None and param.admits(param.default), \
                f"{name}.{param.name}"


def test_scalar_outputs_are_python_floats() -> None:
    samples = {"sensing.encoder_speed": [3.0], "sensing.encoder_distance": [3.0],
               "sensing.compass_heading": [2e-5, 1e-5], "sensing.inclinometer": [0.1, 0.2, 9.7],
               "sensing.gyro_heading": [0.1], "sensing.infrared_range": [1e-3],
               "sensing.sonar_range": [0.01, 20.0], "sensing.laser_range": [1e-8]}
    for name, values in samples.items():
        module = _module(name)
        inputs, outputs = _buffers(name)
        for _ in range(2):
            module.step(list(values), 0.02, outputs)
        assert all(type(v) is float for v in outputs), (name, [type(v) for v in outputs])
    module = _module("sensing.strapdown")
    for _ in range(2):
        out = _strapdown_step(module, (0.1, 0.2, 0.3), (0.1, 0.0, G), 0.02)
    assert all(type(out[k]) is float for k in (0, 1, 2, 5))


# -- non-finite inputs ------------------------------------------------------------------------

@pytest.mark.parametrize("name", MINE)
def test_non_finite_inputs_do_not_raise_and_give_nan(name: str) -> None:
    sizes = {"sensing.sonar_ring": {"count": 3}, "sensing.scan_points": {"beams": 4}}.get(name)
    signature = registry.signature(name)
    module = _module(name, sizes=sizes)
    inputs, outputs = _buffers(name, sizes)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for bad in (math.nan, math.inf, -math.inf):
            for k, port in enumerate(signature.inputs):
                for j, other in enumerate(signature.inputs):
                    if other.shape:
                        inputs[j][:] = 0.5
                    else:
                        inputs[j] = other.default if other.default is not None else 0.5
                if port.shape:
                    inputs[k][:] = bad
                else:
                    inputs[k] = bad
                module.step(inputs, 0.02, outputs)
                flat = [v for out in outputs for v in (out if isinstance(out, np.ndarray)
                                                       else [out])]
                assert all(math.isnan(v) for v in flat), (name, port.name, bad, flat)


def test_integrators_hold_their_state_across_a_nan_sample() -> None:
    gyro = GyroHeading({})
    out = [0.0, 0.0]
    for reading in (0.5, 0.5, math.nan, 0.5):
        gyro.step([reading], 0.1, out)
    assert out[0] == pytest.approx(0.15, abs=1e-15)  # three intervals of 0.05 rad
    imu = Strapdown({})
    for rate in (0.4, math.nan, 0.4):
        result = _strapdown_step(imu, (0.0, 0.0, rate), (0.0, 0.0, G), 0.25)
    assert result[2] == pytest.approx(0.2, abs=1e-14)  # yaw over both intervals
    assert np.abs(result[3]).max() < 1e-14


# -- live params and reset --------------------------------------------------------------------

def test_params_changed_between_cycles_take_effect_at_once() -> None:
    encoder = EncoderSpeed({"ticks_per_revolution": 100, "wheel_radius": 0.5})
    out = [0.0, 0.0]
    encoder.step([0.0], 0.1, out)
    encoder.step([10.0], 0.1, out)
    assert out[1] == pytest.approx(math.pi)
    encoder.params["wheel_radius"] = 0.25
    encoder.step([20.0], 0.1, out)
    assert out[1] == pytest.approx(0.5 * math.pi)

    compass = CompassHeading({})
    compass.step([2e-5, 0.0], 0.02, out)
    assert out[0] == 0.0
    compass.params["declination"] = 0.1
    compass.step([2e-5, 0.0], 0.02, out)
    assert out[0] == pytest.approx(-0.1, abs=1e-15)

    gyro = GyroHeading({})
    gyro.step([0.2], 1.0, out)
    gyro.params["bias"] = 0.2
    gyro.step([0.2], 1.0, out)
    assert out == [pytest.approx(0.1), 0.0]  # (0.2 + 0.0)/2 over one second

    scan = ScanPoints({"beams": 2, "first_angle": 0.0, "angle_increment": 0.5 * math.pi})
    xy = [np.zeros(2), np.zeros(2)]
    scan.step([np.array([1.0, 2.0])], 0.02, xy)
    scan.params["mount_yaw"] = 0.5 * math.pi
    scan.params["max_range"] = 1.5
    scan.step([np.array([1.0, 2.0])], 0.02, xy)
    assert xy[0][0] == pytest.approx(0.0, abs=1e-15) and xy[1][0] == pytest.approx(1.0)
    assert math.isnan(xy[0][1]) and math.isnan(xy[1][1])

    imu = Strapdown({"initial_roll": 0.05, "correction_weight": 0.0})
    first = _strapdown_step(imu, (0.0, 0.0, 0.0), (0.0, 0.0, G), 0.02)
    assert first[0] == pytest.approx(0.05) and first[5] == 0.0
    imu.params["correction_weight"] = 1.0
    second = _strapdown_step(imu, (0.0, 0.0, 0.0), (0.0, 0.0, G), 0.02)
    assert second[0] == pytest.approx(0.0, abs=1e-15) and second[5] == pytest.approx(0.05)


def test_reset_returns_to_the_initial_state() -> None:
    distance = EncoderDistance({"ticks_per_revolution": 100, "wheel_radius": 0.5})
    out = [0.0, 0.0]
    distance.step([500.0], 0.02, out)
    distance.step([600.0], 0.02, out)
    assert out[1] == pytest.approx(math.pi)
    distance.reset()
    distance.step([600.0], 0.02, out)
    assert out == [0.0, 0.0]

    gyro = GyroHeading({"initial_heading": 1.0})
    for _ in range(5):
        gyro.step([0.3], 0.1, out)
    gyro.params["initial_heading"] = -2.0
    gyro.reset()
    gyro.step([0.3], 0.1, out)
    assert out[0] == -2.0  # the first sample after a reset integrates nothing

    imu = Strapdown({"initial_roll": 0.2, "initial_pitch": -0.1, "initial_yaw": 0.7,
                     "correction_weight": 0.0})
    for _ in range(5):
        after = _strapdown_step(imu, (0.3, -0.2, 0.1), (1.0, 0.5, G), 0.1)
    assert np.abs(after[4]).max() > 0.01
    imu.reset()
    fresh = _strapdown_step(imu, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.1)
    assert fresh[:3] == [pytest.approx(0.2), pytest.approx(-0.1), pytest.approx(0.7)]
    assert fresh[3].tolist() == [0.0, 0.0, 0.0] and fresh[4].tolist() == [0.0, 0.0, 0.0]


# -- errata and integration rules -------------------------------------------------------------

def test_sonar_uses_the_temperature_speed_of_sound_not_the_printed_330() -> None:
    # Book §3.4.2 prints c = 330 m/s; at 20 °C the speed is 331.3 + 0.606·20 = 343.42 m/s
    # (catalogue S9). An echo of 20 ms is 3.4342 m away, not 3.3 m.
    out = [0.0]
    SonarRange({}).step([0.02, 20.0], 0.02, out)
    assert out[0] == pytest.approx(3.4342, rel=1e-14)
    assert abs(out[0] - 0.5 * 330.0 * 0.02) > 0.1
    ring = SonarRing({"count": 2})
    ranges = [np.zeros(2)]
    ring.step([np.array([0.02, 0.01]), -2.1452], 0.02, ranges)  # where 331.3 + 0.606·T = 330
    assert ranges[0].tolist() == pytest.approx([3.3, 1.65], rel=1e-4)


def test_gravity_correction_compares_the_specific_force_before_gravity_is_removed() -> None:
    # Erratum 12: eqs. 4.26-4.28 print a_w, which (4.23) has gravity removed, so a vehicle at
    # rest would compare |a_w| ≈ 0 with g and never be corrected. f_w = B·a_b is right.
    from ib2c.library.localization.strapdown import attitude_from_euler

    imu = Strapdown({"initial_roll": 0.1, "initial_pitch": -0.05})
    out = _strapdown_step(imu, (0.0, 0.0, 0.0), (0.0, 0.0, G), 0.02)
    assert out[0] == pytest.approx(0.0, abs=1e-14) and out[1] == pytest.approx(0.0, abs=1e-14)
    assert out[5] == pytest.approx(math.acos(math.cos(0.1) * math.cos(0.05)), rel=1e-12)
    # The printed gate on a_w = f_w − g_w of the same state would have refused the correction.
    printed = attitude_from_euler(0.1, -0.05, 0.0) @ np.array([0.0, 0.0, G]) \
        - np.array([0.0, 0.0, G])
    assert abs(float(np.linalg.norm(printed)) - G) > imu.params["correction_tolerance"]


def test_attitude_increment_turns_about_the_body_axis() -> None:
    # Erratum 12: σ_b must be taken into the world frame (σ_w = B·σ_b, 4.13) before B is
    # multiplied from the left; σ_b on the left would turn about a world axis instead.
    def rotation_x(a: float) -> np.ndarray:
        return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])

    def rotation_z(a: float) -> np.ndarray:
        return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])

    def euler(b: np.ndarray) -> list[float]:
        return [math.atan2(b[2, 1], b[2, 2]), math.asin(-b[2, 0]), math.atan2(b[1, 0], b[0, 0])]

    imu = Strapdown({"initial_roll": 0.6, "correction_weight": 0.0})
    _strapdown_step(imu, (0.0, 0.0, 0.2), (0.0, 0.0, 0.0), 1.0)
    out = _strapdown_step(imu, (0.0, 0.0, 0.2), (0.0, 0.0, 0.0), 1.0)
    body = euler(rotation_x(0.6) @ rotation_z(0.2))
    world = euler(rotation_z(0.2) @ rotation_x(0.6))
    assert out[:3] == pytest.approx(body, abs=1e-14)
    assert max(abs(a - b) for a, b in zip(body, world, strict=True)) > 0.05


def test_gyro_heading_is_the_trapezoid_not_the_rectangle_rule() -> None:
    gyro = GyroHeading({})
    out = [0.0, 0.0]
    dt = 0.1
    for k in range(11):
        gyro.step([0.2 * k * dt], dt, out)
    # ψ = ∫ 0.2 t dt = 0.1 t², which the trapezoid reproduces exactly; both rectangle rules
    # miss it by ±0.01 rad after one second.
    assert out[0] == pytest.approx(0.1, abs=1e-15)
    rectangle = sum(0.2 * k * dt * dt for k in range(10))
    assert abs(rectangle - 0.1) > 5e-3


def test_gyro_heading_undoes_the_gyro_model_of_the_library() -> None:
    from ib2c.library.sensing.inertial import GyroModel

    model = GyroModel(bias=0.003, scale_factor=-0.04)
    gyro = GyroHeading({"bias": 0.003, "scale_factor": -0.04})
    out = [0.0, 0.0]
    truth = [0.4 * math.sin(0.3 * k) for k in range(50)]
    for rate in truth:
        gyro.step([model.measure(rate, 0.05, None)], 0.05, out)
        assert out[1] == pytest.approx(rate, abs=1e-15)
    expected = sum(0.5 * 0.05 * (a + b) for a, b in zip(truth[:-1], truth[1:], strict=True))
    assert out[0] == pytest.approx(expected, abs=1e-13)


def test_scan_points_match_the_library_for_a_simulated_scan() -> None:
    from ib2c.library.sensing.laser import LaserScannerModel, beam_angles

    scanner = LaserScannerModel(max_range=8.0, sigma=0.0, resolution=0.0)
    truth = np.array([2.0 + math.sin(0.1 * i) for i in range(361)])
    truth[100:110] = np.inf  # nothing there: the scanner reports 8.0, a miss
    ranges = scanner.measure(truth, None)
    module = ScanPoints({"beams": 361})
    out = [np.zeros(361), np.zeros(361)]
    module.step([ranges], 0.02, out)
    angles = beam_angles(361)
    hit = np.isfinite(truth)
    assert np.allclose(out[0][hit], (ranges * np.cos(angles))[hit], atol=1e-12)
    assert np.allclose(out[1][hit], (ranges * np.sin(angles))[hit], atol=1e-12)
    assert np.isnan(out[0][~hit]).all() and np.isnan(out[1][~hit]).all()


# -- C++ --------------------------------------------------------------------------------------

_INSTANCES = [
    "ib2c::skills::EncoderSpeedModule<T>", "ib2c::skills::EncoderDistanceModule<T>",
    "ib2c::skills::CompassHeadingModule<T>", "ib2c::skills::InclinometerModule<T>",
    "ib2c::skills::GyroHeadingModule<T>", "ib2c::skills::StrapdownModule<T>",
    "ib2c::skills::InfraredRangeModule<T>", "ib2c::skills::SonarRangeModule<T>",
    "ib2c::skills::SonarRingModule<T, 16>", "ib2c::skills::LaserRangeModule<T>",
    "ib2c::skills::ScanPointsModule<T, 361>",
]

_FLOAT_PROGRAM = r"""
#include "ib2c/skills/sensing_modules.hpp"
#include <cstdio>
#include <type_traits>
#include <utility>

template <class Module, class T>
void exercise() {
  static_assert(noexcept(std::declval<Module&>().reset()), "reset must be noexcept");
  static_assert(noexcept(std::declval<Module&>().step(
      std::declval<const typename Module::Inputs&>(), T(0),
      std::declval<typename Module::Outputs&>())), "step must be noexcept");
  Module module{};
  module.reset();
  typename Module::Inputs in{};
  typename Module::Outputs out{};
  for (std::size_t k = 0; k < Module::kInputs; ++k) in[k] = T(0.25) + T(k % 7) * T(0.01);
  module.step(in, T(0.02), out);
  module.step(in, T(0.02), out);
}

template <class T>
void all() {
%INSTANCES%
}

int main() {
  all<float>();
  all<double>();
  // A strapdown turning at 0.1 rad/s for 10 s, in float: yaw 1 rad.
  ib2c::skills::StrapdownModule<float> imu{};
  imu.reset();
  ib2c::skills::StrapdownModule<float>::Outputs out{};
  for (int k = 0; k <= 100; ++k) imu.step({0.0f, 0.0f, 0.1f, 0.0f, 0.0f, 9.80665f}, 0.1f, out);
  std::printf("%.9g %.9g\n", static_cast<double>(out[2]), static_cast<double>(out[6]));
}
"""


def _compilers() -> list[str]:
    found = [cpp_support.compiler()] if have_compiler() else []
    if shutil.which("clang++") and "clang++" not in found:
        found.append("clang++")
    return found


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
@pytest.mark.parametrize("compiler", _compilers())
def test_cpp_classes_compile_warning_free_for_float_and_double(compiler, monkeypatch) -> None:
    monkeypatch.setenv("CXX", compiler)
    body = "\n".join(f"  exercise<{c}, T>();" for c in _INSTANCES)
    exe = compile_cpp(_FLOAT_PROGRAM.replace("%INSTANCES%", body) + f"// {compiler}\n")
    yaw, position_x = run_numbers(exe, [0.0])[0]
    assert yaw == pytest.approx(1.0, abs=1e-5)
    assert abs(position_x) < 1e-3


def test_cpp_headers_include_only_standard_and_ib2c_headers() -> None:
    allowed = {"algorithm", "array", "cmath", "cstddef", "limits"}
    for name in ("sensing_modules.hpp", "strapdown.hpp", "sensing.hpp"):
        text = (HEADERS / name).read_text()
        for include in re.findall(r'#include\s+[<"]([^>"]+)[>"]', text):
            assert include in allowed or include.startswith("ib2c/"), (name, include)
        assert not re.search(r"\bnew\b|malloc|throw\b|std::vector|iostream", text), name


_LIVE_PROGRAM = r"""
#include "ib2c/skills/sensing_modules.hpp"
#include <cstdio>
int main() {
  ib2c::skills::GyroHeadingModule<double> gyro{};
  gyro.params.initial_heading = 1.0;
  gyro.reset();
  std::array<double, 2> out{};
  gyro.step({0.2}, 1.0, out);
  gyro.params.bias = 0.2;               // live change: the next sample reads 0
  gyro.step({0.2}, 1.0, out);
  std::printf("%.17g %.17g\n", out[0], out[1]);
  gyro.params.initial_heading = -2.0;
  gyro.reset();
  gyro.step({0.3}, 0.1, out);
  std::printf("%.17g %.17g\n", out[0], out[1]);
  ib2c::skills::StrapdownModule<double> imu{};
  imu.params.initial_roll = 0.05;
  imu.params.correction_weight = 0.0;
  imu.reset();
  std::array<double, 10> state{};
  imu.step({0, 0, 0, 0, 0, 9.80665}, 0.02, state);
  std::printf("%.17g %.17g\n", state[0], state[9]);
  imu.params.correction_weight = 1.0;   // live change: corrected in this cycle
  imu.step({0, 0, 0, 0, 0, 9.80665}, 0.02, state);
  std::printf("%.17g %.17g\n", state[0], state[9]);
  imu.params.initial_yaw = 0.7;
  imu.reset();
  imu.step({0, 0, 0, 0, 0, 0}, 0.02, state);
  std::printf("%.17g %.17g\n", state[0], state[2]);
}
"""


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_cpp_live_params_and_reset_match_python() -> None:
    rows = run_numbers(compile_cpp(_LIVE_PROGRAM), [0.0])
    rows = [[float(v) for v in line] for line in rows]
    gyro = GyroHeading({"initial_heading": 1.0})
    out = [0.0, 0.0]
    gyro.step([0.2], 1.0, out)
    gyro.params["bias"] = 0.2
    gyro.step([0.2], 1.0, out)
    assert rows[0] == out
    gyro.params["initial_heading"] = -2.0
    gyro.reset()
    gyro.step([0.3], 0.1, out)
    assert rows[1] == out
    imu = Strapdown({"initial_roll": 0.05, "correction_weight": 0.0})
    first = _strapdown_step(imu, (0, 0, 0), (0, 0, G), 0.02)
    imu.params["correction_weight"] = 1.0
    second = _strapdown_step(imu, (0, 0, 0), (0, 0, G), 0.02)
    imu.params["initial_yaw"] = 0.7
    imu.reset()
    third = _strapdown_step(imu, (0, 0, 0), (0, 0, 0), 0.02)
    for row, python in zip(rows[2:], ((first[0], first[5]), (second[0], second[5]),
                                      (third[0], third[2])), strict=True):
        assert all(agree(p, c, 1e-12) for p, c in zip(python, row, strict=True)), (row, python)


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_cpp_strapdown_agrees_with_python_over_a_long_run() -> None:
    signature = registry.signature("sensing.strapdown")
    generator = np.random.default_rng(7)
    steps = []
    for k in range(400):
        rate = (0.3 * generator.standard_normal(3)).tolist()
        force = (np.array([0.0, 0.0, G]) + 0.15 * generator.standard_normal(3)).tolist()
        if k % 97 == 50:
            rate[1] = math.nan
        steps.append({"inputs": {"rate": rate, "specific_force": force}})
    case = {"name": "random", "params": {"correction_weight": 0.2, "initial_pitch": 0.3,
                                         "correction_fluctuation": 0.4},
            "dt": 0.01, "steps": steps}
    python, cpp = run_python(signature, case), run_cpp(signature, case)
    corrections = sum(1 for row in python if row[-1] > 0.0)
    assert 10 < corrections < 390  # the gates both pass and block in this run
    for k, (a, b) in enumerate(zip(python, cpp, strict=True)):
        assert all(agree(x, y, 1e-12) for x, y in zip(a, b, strict=True)), (k, a, b)

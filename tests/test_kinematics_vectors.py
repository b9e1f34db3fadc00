"""Python and C++ kinematics against the shared vectors in tests/vectors/kinematics.json."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ib2c.library.kinematics import frames, pose
from ib2c.library.kinematics.drives import make_drive
from tests.cpp_support import compile_cpp, have_compiler, run_numbers
from tests.vectors import make_kinematics_vectors

VECTORS = json.loads((Path(__file__).parent / "vectors" / "kinematics.json").read_text())
TOLERANCE = 1e-12

# Row layout fed to the C++ driver: code, direction, 5 params, 6 inputs.
DRIVE_CODES = {"differential": 0, "tricycle": 1, "ackermann": 2, "double_ackermann": 3,
               "synchro": 4, "omni_steered": 5, "mecanum": 6, "omni_two_steered": 7}
PARAM_ORDER = {
    "differential": ("track_width", "wheel_radius"),
    "tricycle": ("wheelbase", "wheel_radius"),
    "ackermann": ("wheelbase", "track_width", "wheel_radius"),
    "double_ackermann": ("wheelbase", "track_width", "wheel_radius"),
    "synchro": ("wheel_radius",),
    "omni_steered": ("wheel_distance", "wheel_radius", "wheel_angle1", "wheel_angle2",
                     "wheel_angle3"),
    "mecanum": ("half_length", "half_width", "wheel_radius"),
    "omni_two_steered": ("wheel_distance", "wheel_radius"),
}

DRIVER = r"""
#include <cstdio>
#include <iostream>
#include "ib2c/skills/kinematics.hpp"

using namespace ib2c::kinematics;

template <class Drive>
void run(Drive drive, int direction, const double* x) {
  if (direction == 0) {
    const auto c = drive.inverse(x[0], x[1], x[2]);
    for (double value : c) std::printf("%.17g ", value);
  } else {
    typename Drive::Commands c{};
    for (std::size_t i = 0; i < c.size(); ++i) c[i] = x[i];
    const auto v = drive.forward(c);
    std::printf("%.17g %.17g %.17g", v.vx, v.vy, v.omega);
  }
  std::printf("\n");
}

int main() {
  double row[13];
  while (true) {
    for (double& value : row)
      if (!(std::cin >> value)) return 0;
    const int code = static_cast<int>(row[0]);
    const int direction = static_cast<int>(row[1]);
    const double* p = row + 2;
    const double* x = row + 7;
    switch (code) {
      case 0: run(Differential<double>{p[0], p[1]}, direction, x); break;
      case 1: run(Tricycle<double>{p[0], p[1]}, direction, x); break;
      case 2: run(Ackermann<double>{p[0], p[1], p[2]}, direction, x); break;
      case 3: run(double_ackermann(p[0], p[1], p[2]), direction, x); break;
      case 4: run(Synchro<double>{p[0]}, direction, x); break;
      case 5: run(omni_steered(p[0], p[1], p[2], p[3], p[4]), direction, x); break;
      case 6: run(Mecanum<double>{p[0], p[1], p[2]}, direction, x); break;
      case 7: run(omni_two_steered(p[0], p[1]), direction, x); break;
      case 20: {
        const Pose<double> q = integrate_arc(Pose<double>{p[0], p[1], p[2]},
                                             BodyVelocity<double>{x[0], x[1], x[2]}, p[3]);
        std::printf("%.17g %.17g %.17g\n", q.x, q.y, q.heading);
        break;
      }
      case 21: {
        const Pose<double> q = integrate_trapezoid(
            Pose<double>{p[0], p[1], p[2]}, BodyVelocity<double>{x[3], x[4], x[5]},
            BodyVelocity<double>{x[0], x[1], x[2]}, p[3]);
        std::printf("%.17g %.17g %.17g\n", q.x, q.y, q.heading);
        break;
      }
      case 30:
      case 31: {
        const auto m = code == 30 ? rpy_matrix(x[0], x[1], x[2])
                                  : euler_zxz_matrix(x[0], x[1], x[2]);
        for (const auto& line : m)
          for (double value : line) std::printf("%.17g ", value);
        std::printf("\n");
        break;
      }
      default: return 2;
    }
  }
}
"""


def assert_close(got: list[float], expected: list[float], label: str) -> None:
    assert len(got) == len(expected), label
    for g, e in zip(got, expected, strict=True):
        assert abs(g - e) <= TOLERANCE * max(1.0, abs(e)), f"{label}: {got} != {expected}"


def drive_row(case: dict) -> list[float]:
    params = [case["params"][name] for name in PARAM_ORDER[case["kind"]]]
    inputs = list(case["input"])
    return ([float(DRIVE_CODES[case["kind"]]), 0.0 if case["direction"] == "inverse" else 1.0]
            + params + [0.0] * (5 - len(params)) + inputs + [0.0] * (6 - len(inputs)))


def pose_row(case: dict) -> list[float]:
    code = 20.0 if case["method"] == "arc" else 21.0
    previous = case.get("previous", [0.0, 0.0, 0.0])
    return [code, 0.0, *case["pose"], case["dt"], 0.0, *case["velocity"], *previous]


def rotation_row(case: dict) -> list[float]:
    code = 30.0 if case["kind"] == "rpy" else 31.0
    return [code, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, *case["angles"], 0.0, 0.0, 0.0]


def test_generator_reproduces_the_vectors_file() -> None:
    text = (Path(__file__).parent / "vectors" / "kinematics.json").read_text()
    assert make_kinematics_vectors.render() == text


def test_every_drive_kind_has_vectors_both_ways() -> None:
    seen = {(case["kind"], case["direction"]) for case in VECTORS["drives"]}
    assert seen == {(kind, d) for kind in DRIVE_CODES for d in ("inverse", "forward")}


@pytest.mark.parametrize("case", VECTORS["drives"],
                         ids=lambda c: f"{c['kind']}-{c['direction']}")
def test_python_drives(case: dict) -> None:
    drive = make_drive(case["kind"], **case["params"])
    if case["direction"] == "inverse":
        got = drive.inverse(*case["input"]).tolist()
    else:
        got = list(drive.forward(np.array(case["input"])))
    assert_close(got, case["expected"], case["kind"])


@pytest.mark.parametrize("case", VECTORS["pose"], ids=lambda c: c["method"])
def test_python_pose(case: dict) -> None:
    if case["method"] == "arc":
        got = pose.integrate_arc(*case["pose"], *case["velocity"], case["dt"])
    else:
        got = pose.integrate_trapezoid(*case["pose"], tuple(case["previous"]),
                                       tuple(case["velocity"]), case["dt"])
    assert_close(list(got), case["expected"], case["method"])


@pytest.mark.parametrize("case", VECTORS["rotations"], ids=lambda c: c["kind"])
def test_python_rotations(case: dict) -> None:
    build = frames.rpy_matrix if case["kind"] == "rpy" else frames.euler_zxz_matrix
    assert_close(build(*case["angles"]).ravel().tolist(), case["expected"], case["kind"])


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_cpp_against_the_same_vectors() -> None:
    exe = compile_cpp(DRIVER)
    cases = ([(c, drive_row(c)) for c in VECTORS["drives"]]
             + [(c, pose_row(c)) for c in VECTORS["pose"]]
             + [(c, rotation_row(c)) for c in VECTORS["rotations"]])
    rows = run_numbers(exe, [row for _, row in cases])
    assert len(rows) == len(cases)
    for (case, _), got in zip(cases, rows, strict=True):
        assert_close(got, case["expected"], json.dumps(case)[:80])

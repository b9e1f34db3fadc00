"""The filter skills (localization.ekf, .kalman, .corridor_filter) beyond their vectors.

The shared vectors prove the formulas step by step; these tests prove behaviour: the EKF
converges to its fixes, the gate rejects outliers and only them, reset takes the start pose
again, params changed between cycles take effect (in Python and in C++ alike), non-finite
inputs never raise, nothing allocates per cycle, the C++ classes compile warning-free for
float, and the committed vector files are what the generator makes.
"""

from __future__ import annotations

import importlib.util
import json
import math
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.library import registry
from ib2c.library.localization.skills_filters import CorridorFilter, LinearKalman
from ib2c.library.localization.skills_pose import PoseEkf
from tests.cpp_support import compile_cpp, have_compiler, run_numbers

NAN = math.nan
HERE = Path(__file__).resolve().parent
NO_FIX = [NAN] * 7


def ekf_inputs(v: float = 0.0, omega: float = 0.0, heading: float = NAN,
               fix: tuple[float, float] = (NAN, NAN),
               landmark: tuple[float, float, float, float] = (NAN, NAN, NAN, NAN),
               start: tuple[float, float, float] = (0.0, 0.0, 0.0),
               fix_sigma: float = NAN) -> list[float]:
    return [v, omega, heading, *fix, *landmark, *start, fix_sigma]


def step(module, inputs, dt: float = 0.1) -> list[float]:
    out = [0.0] * len(module.signature.outputs)
    module.step(inputs, dt, out)
    return out


# ---------------------------------------------------------------- signatures
def test_signatures_declare_the_ports_params_and_optional_inputs() -> None:
    ekf = registry.signature("localization.ekf")
    assert ekf.input_names == ("v", "omega", "heading", "fix_x", "fix_y", "landmark_x",
                               "landmark_y", "landmark_range", "landmark_bearing", "start_x",
                               "start_y", "start_theta", "fix_sigma")
    assert ekf.output_names == ("x", "y", "theta", "sigma_x", "sigma_y", "sigma_theta")
    defaults = {p.name: p.default for p in ekf.inputs}
    assert defaults["v"] is None and defaults["omega"] is None
    assert all(math.isnan(defaults[name]) for name in ekf.input_names[2:9])
    assert [defaults[name] for name in ekf.input_names[9:12]] == [0.0, 0.0, 0.0]
    assert math.isnan(defaults["fix_sigma"])
    assert ekf.param("gate").default == math.inf
    kalman = registry.signature("localization.kalman")
    assert [z.name for z in kalman.sizes] == ["states", "controls", "measurements",
                                              "transition_elements", "control_elements",
                                              "observation_elements"]
    assert [p.shape for p in kalman.inputs] == [("controls",), ("measurements",)]
    corridor = registry.signature("localization.corridor_filter")
    assert corridor.inputs[1].default == 1.0 and corridor.inputs[0].default is None
    for signature in (ekf, kalman, corridor):
        assert registry.lookup(signature.name).signature is signature
        assert signature.cpp_header == "ib2c/skills/localization_modules.hpp"
        assert all(p.admits(p.default) for p in signature.params if not p.shape)


# ---------------------------------------------------------------- localization.ekf
def test_ekf_converges_to_a_repeated_position_fix_and_its_sigma_shrinks() -> None:
    ekf = PoseEkf({"initial_position_sigma": 5.0, "position_sigma": 0.5})
    out = step(ekf, ekf_inputs(start=(10.0, -4.0, 0.0)))
    sigmas = [out[3]]
    for _ in range(200):   # standing (no odometry): corrections only
        out = step(ekf, ekf_inputs(NAN, NAN, fix=(1.0, 2.0)))
        sigmas.append(out[3])
    assert out[0] == pytest.approx(1.0, abs=0.05) and out[1] == pytest.approx(2.0, abs=0.05)
    assert all(b < a for a, b in zip(sigmas, sigmas[1:], strict=False))
    assert out[3] < 0.05 and out[3] == pytest.approx(out[4])


def test_ekf_finds_its_heading_from_landmarks_while_driving() -> None:
    marks = [(6.0, 0.0), (0.0, 6.0), (-5.0, -2.0)]
    truth = [0.0, 0.0, 0.4]
    ekf = PoseEkf({"initial_position_sigma": 1.0, "initial_heading_sigma": 0.8,
                   "range_sigma": 0.05, "bearing_sigma": 0.01})
    out = step(ekf, ekf_inputs(start=(0.5, -0.5, -0.2)))
    dt, v, w = 0.1, 0.3, 0.2
    for k in range(150):
        middle = truth[2] + 0.5 * w * dt
        truth = [truth[0] + v * dt * math.cos(middle), truth[1] + v * dt * math.sin(middle),
                 truth[2] + w * dt]
        lx, ly = marks[k % 3]
        dx, dy = lx - truth[0], ly - truth[1]
        out = step(ekf, ekf_inputs(v, w, landmark=(lx, ly, math.hypot(dx, dy),
                                                   math.atan2(dy, dx) - truth[2])), dt)
    assert out[:2] == pytest.approx(truth[:2], abs=1e-3)
    assert out[2] == pytest.approx(math.remainder(truth[2], 2 * math.pi), abs=1e-3)
    assert out[5] < 0.01


def test_ekf_gate_rejects_the_outlier_and_keeps_the_inliers() -> None:
    def run(gate: float, outlier: tuple[float, float]) -> list[list[float]]:
        ekf = PoseEkf({"gate": gate, "position_sigma": 0.2, "initial_position_sigma": 0.3})
        rows = [step(ekf, ekf_inputs(start=(0.0, 0.0, 0.0)))]
        for k in range(1, 30):
            fix = outlier if k == 15 else (0.05 * k + 0.01 * math.sin(k), 0.02 * math.cos(k))
            rows.append(step(ekf, ekf_inputs(0.5, 0.0, fix=fix)))
        return rows

    missing = (NAN, NAN)
    assert run(9.21, missing) == run(math.inf, missing)    # every inlier applied
    gated, without = run(9.21, (25.0, -3.0)), run(math.inf, (25.0, -3.0))
    assert gated == run(math.inf, missing)                 # the outlier left no trace
    assert without[15][0] > gated[15][0] + 1.0              # ungated, it drags the estimate
    assert without[:15] == gated[:15]


def test_ekf_compass_gate_and_wrap_across_the_seam() -> None:
    ekf = PoseEkf({"initial_heading_sigma": 0.1, "heading_sigma": 0.1, "gate": 6.63})
    step(ekf, ekf_inputs(start=(0.0, 0.0, math.pi - 0.01)))
    out = step(ekf, ekf_inputs(NAN, heading=-math.pi + 0.03))   # 0.04 rad away, across ±π
    assert out[2] == pytest.approx(-math.pi + 0.01, abs=1e-12)   # half way: θ + 0.02
    assert out[5] == pytest.approx(math.sqrt(0.005), rel=1e-12)
    before = list(out)
    out = step(ekf, ekf_inputs(NAN, heading=0.5))                # 2.6 rad off: gated out
    assert out == before


def test_ekf_reset_takes_the_start_pose_again() -> None:
    params = {"initial_position_sigma": 0.4, "initial_heading_sigma": 0.3}
    ekf = PoseEkf(params)
    step(ekf, ekf_inputs(start=(1.0, 2.0, 0.5)))
    for _ in range(20):
        step(ekf, ekf_inputs(0.8, 0.3, fix=(3.0, 3.0), start=(7.0, 7.0, 1.0)))
    ekf.reset()
    out = step(ekf, ekf_inputs(0.8, 0.3, start=(-1.0, 4.0, 3.5)))
    assert out == pytest.approx([-1.0, 4.0, 3.5 - 2 * math.pi, 0.4, 0.4, 0.3], rel=1e-15)
    fresh = PoseEkf(params)
    rows = [step(fresh, ekf_inputs(0.8, 0.3, start=(-1.0, 4.0, 3.5)))]
    rows += [step(fresh, ekf_inputs(0.8, 0.3)) for _ in range(5)]
    again = [out] + [step(ekf, ekf_inputs(0.8, 0.3)) for _ in range(5)]
    assert again == rows


def test_ekf_waits_for_a_finite_start_pose_and_holds_on_non_finite_odometry() -> None:
    ekf = PoseEkf({})
    out = step(ekf, ekf_inputs(1.0, 0.0, fix=(3.0, 3.0), start=(NAN, 0.0, 0.0)))
    assert all(math.isnan(v) for v in out)
    out = step(ekf, ekf_inputs(1.0, 0.0, start=(2.0, 0.0, 0.0)))
    assert out[:3] == [2.0, 0.0, 0.0]        # the start cycle does not predict
    held = step(ekf, ekf_inputs(NAN, 0.0))
    assert held == out
    held = step(ekf, ekf_inputs(1.0, math.inf))
    assert held == out
    moved = step(ekf, ekf_inputs(1.0, 0.0))
    assert moved[0] == pytest.approx(2.1) and moved[3] > out[3]


def test_ekf_reads_its_params_every_cycle() -> None:
    def run(change: bool) -> list[float]:
        ekf = PoseEkf({"position_sigma": 1.0})
        step(ekf, ekf_inputs(start=(0.0, 0.0, 0.0)))
        step(ekf, ekf_inputs(0.5, 0.1, fix=(0.2, 0.1)))
        if change:
            ekf.params["position_sigma"] = 0.01
            ekf.params["speed_sigma"] = 0.5
        return step(ekf, ekf_inputs(0.5, 0.1, fix=(1.0, 1.0)))

    same, changed = run(False), run(True)
    assert changed[0] == pytest.approx(1.0, abs=0.01)      # a precise fix now dominates
    assert abs(same[0] - 1.0) > 0.3


def test_ekf_landmark_at_the_estimated_position_is_skipped() -> None:
    ekf = PoseEkf({})
    start = step(ekf, ekf_inputs(start=(1.0, 1.0, 0.0)))
    out = step(ekf, ekf_inputs(NAN, landmark=(1.0, 1.0, 0.5, 0.2)))
    assert out == start


# ---------------------------------------------------------------- localization.kalman
def kalman_params(**changes) -> dict:
    params = {"states": 2, "controls": 1, "measurements": 1, "transition_elements": 4,
              "control_elements": 2, "observation_elements": 2,
              "transition": [1.0, 1.0, 0.0, 1.0], "control": [0.5, 1.0],
              "observation": [1.0, 0.0], "process_variance": [1e-5, 1e-5],
              "measurement_variance": [1.0], "initial_state": [0.0, 0.0],
              "initial_variance": [1.0, 1.0], "gate": math.inf}
    params.update(changes)
    return params


def kalman_step(module, u, z) -> tuple[list[float], list[float]]:
    n = module.params["states"]
    out = [np.zeros(n), np.zeros(n)]
    module.step([np.array(u, dtype=float), np.array(z, dtype=float)], 1.0, out)
    return out[0].tolist(), out[1].tolist()


def test_kalman_sizes_must_fit_the_matrices() -> None:
    with pytest.raises(ValueError, match="transition_elements"):
        LinearKalman(kalman_params(transition_elements=3))
    with pytest.raises(ValueError, match="observation_elements"):
        LinearKalman(kalman_params(observation_elements=4))
    with pytest.raises(ValueError, match="sizes"):
        LinearKalman({"states": 2})


def test_kalman_follows_a_constant_speed_and_skips_nan_measurements() -> None:
    kf = LinearKalman(kalman_params(control=[0.0, 0.0]))
    for k in range(1, 60):
        x, sigma = kalman_step(kf, [0.0], [0.5 * k])
    assert x == pytest.approx([29.5, 0.5], abs=0.05)
    before = sigma
    x2, sigma2 = kalman_step(kf, [0.0], [NAN])      # prediction only: the variance grows
    assert x2[0] == pytest.approx(x[0] + x[1]) and sigma2[0] > before[0]
    x3, _ = kalman_step(kf, [NAN], [0.5 * 61])      # NaN control: corrected, not predicted
    x4, _ = kalman_step(kf, [0.0], [NAN])
    assert x4 == x3


def test_kalman_control_moves_the_prediction() -> None:
    kf = LinearKalman(kalman_params(process_variance=[0.0, 0.0], initial_variance=[0.0, 0.0]))
    kalman_step(kf, [2.0], [NAN])
    x, sigma = kalman_step(kf, [0.0], [NAN])
    assert x == [1.0, 2.0] and sigma == [0.0, 0.0]          # B·u = (0.5·2, 1·2)


def test_kalman_gate_rejects_only_the_outlier_and_reset_restarts() -> None:
    def run(gate: float, outlier: float) -> list[list[float]]:
        kf = LinearKalman(kalman_params(gate=gate, control=[0.0, 0.0]))
        return [kalman_step(kf, [0.0], [0.5 * k + (outlier if k == 20 else 0.0)])[0]
                for k in range(30)]

    clean, gated = run(6.63, 0.0), run(6.63, 40.0)
    assert clean == run(math.inf, 0.0)                  # every inlier applied
    assert gated[:20] == clean[:20]
    assert gated[20] == [clean[19][0] + clean[19][1], clean[19][1]]   # prediction only
    assert run(math.inf, 40.0)[20][0] > clean[20][0] + 5.0   # ungated, it drags
    kf = LinearKalman(kalman_params(initial_state=[3.0, -1.0], initial_variance=[4.0, 9.0]))
    kalman_step(kf, [1.0], [5.0])
    kf.reset()
    assert kalman_step(kf, [0.0], [NAN]) == ([3.0, -1.0], [2.0, 3.0])


def test_kalman_reads_its_params_every_cycle() -> None:
    kf = LinearKalman(kalman_params(control=[0.0, 0.0]))
    kalman_step(kf, [0.0], [0.0])
    kf.params["measurement_variance"] = [1e-12]
    x, sigma = kalman_step(kf, [0.0], [7.0])
    assert x[0] == pytest.approx(7.0, abs=1e-9) and sigma[0] < 1e-5
    kf.params["transition"] = [1.0, 0.0, 0.0, 0.0]
    kalman_step(kf, [0.0], [NAN])
    x, _ = kalman_step(kf, [0.0], [NAN])
    assert x[1] == 0.0


# ---------------------------------------------------------------- corridor_filter
def test_corridor_module_reproduces_the_textbook_run() -> None:
    vectors = json.loads((HERE / "vectors" / "localization.json").read_text())
    kf = CorridorFilter({})
    for row in vectors["corridor"]:
        out = step(kf, [row["y"], 0.0 if row["hidden"] else 1.0], 1.0)
        assert out[0] == pytest.approx(row["position"], abs=1e-9)
        assert out[1] == pytest.approx(row["speed"], abs=1e-9)
        assert out[2] ** 2 == pytest.approx(row["position_variance"], abs=1e-9)


def test_corridor_module_uses_its_dt_params_live_and_reset() -> None:
    kf = CorridorFilter({"initial_speed": 2.0, "initial_position_variance": 0.0,
                         "initial_speed_variance": 0.0})
    step(kf, [NAN, 1.0], 0.25)
    assert step(kf, [NAN, 1.0], 0.25)[0] == 0.5           # x += dt·speed with dt = 0.25
    kf.reset()
    kf.params["initial_position"] = 10.0
    assert step(kf, [NAN, 1.0], 0.25)[:2] == [10.0, 2.0]
    hidden, unknown, visible = CorridorFilter({}), CorridorFilter({}), CorridorFilter({})
    a, b = step(hidden, [4.0, 0.0], 1.0), step(visible, [4.0, 1.0], 1.0)
    assert a[0] == pytest.approx(4.0 / 11.0) and b[0] == pytest.approx(2.0)
    assert step(unknown, [4.0, NAN], 1.0) == a               # NaN visible reads as hidden
    hidden.params["hidden_variance"] = 1e-12
    assert step(hidden, [5.0, 0.0], 1.0)[0] == pytest.approx(5.0, abs=1e-9)


# ---------------------------------------------------------------- robustness, allocation
FLOATS = st.one_of(st.floats(-50.0, 50.0), st.sampled_from([NAN, math.inf, -math.inf, 0.0]))


@settings(max_examples=150, deadline=None)
@given(st.lists(st.lists(FLOATS, min_size=13, max_size=13), min_size=1, max_size=8))
def test_ekf_never_raises_and_keeps_theta_wrapped(rows) -> None:
    ekf = PoseEkf({"gate": 20.0})
    for row in rows:
        out = step(ekf, row)
        assert all(isinstance(v, float) for v in out)
        assert math.isnan(out[2]) or -math.pi < out[2] <= math.pi
        assert all(math.isnan(v) or v >= 0.0 for v in out[3:])


@settings(max_examples=100, deadline=None)
@given(st.lists(st.lists(FLOATS, min_size=3, max_size=3), min_size=1, max_size=8))
def test_kalman_and_corridor_never_raise(rows) -> None:
    kf = LinearKalman(kalman_params(measurements=2, observation_elements=4,
                                    observation=[1.0, 0.0, 0.0, 1.0],
                                    measurement_variance=[1.0, 0.5]))
    corridor = CorridorFilter({"gate": 9.0})
    for u, z1, z2 in rows:
        kalman_step(kf, [u], [z1, z2])
        out = step(corridor, [z1, z2], 0.5)
        assert all(isinstance(v, float) for v in out)


def test_modules_do_not_allocate_per_cycle() -> None:
    ekf = PoseEkf({"gate": 9.21})
    kf = LinearKalman(kalman_params())
    corridor = CorridorFilter({})
    ekf_out, corridor_out = [0.0] * 6, [0.0] * 4
    kalman_out = [np.zeros(2), np.zeros(2)]
    row = ekf_inputs(0.5, 0.1, heading=0.05, fix=(0.1, 0.0), landmark=(3.0, 1.0, 3.1, 0.3))
    u, z = np.array([0.1]), np.array([0.3])

    def cycle() -> None:
        ekf.step(row, 0.1, ekf_out)
        kf.step([u, z], 0.1, kalman_out)
        corridor.step([0.3, 1.0], 0.1, corridor_out)

    for _ in range(5):
        cycle()
    tracemalloc.start()
    before = tracemalloc.take_snapshot()
    for _ in range(200):
        cycle()
    after = tracemalloc.take_snapshot()
    tracemalloc.stop()
    grown = sum(s.size_diff for s in after.compare_to(before, "filename") if s.size_diff > 0)
    assert grown < 4096


# ---------------------------------------------------------------- the vector files
def test_vector_files_are_what_the_generator_makes() -> None:
    spec = importlib.util.spec_from_file_location(
        "make_filter_skill_vectors", HERE / "vectors" / "make_filter_skill_vectors.py")
    generator = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(generator)
    for skill, cases in (("localization.odometry", generator.odometry_cases()),
                         ("localization.dead_reckoning", generator.dead_reckoning_cases()),
                         ("localization.ekf", generator.ekf_cases()),
                         ("localization.kalman", generator.kalman_cases()),
                         ("localization.corridor_filter", generator.corridor_cases())):
        stored = json.loads((HERE / "vectors" / "skills" / f"{skill}.json").read_text())
        assert stored["skill"] == skill
        assert stored["cases"] == generator.clean(cases), skill


# ---------------------------------------------------------------- C++
CPP_LIVE = r"""
#include "ib2c/skills/localization_modules.hpp"
#include <cstdio>
#include <cstdlib>
// rows: reset flag, position_sigma, speed_sigma, gate, then the 13 inputs
int main() {
  using Module = ib2c::skills::PoseEkfModule<double>;
  Module module{};
  module.reset();
  Module::Inputs in{};
  Module::Outputs out{};
  for (;;) {
    double head[4];
    char word[64];
    for (double& value : head) {
      if (std::scanf("%63s", word) != 1) return 0;
      value = std::strtod(word, nullptr);
    }
    for (double& value : in) {
      if (std::scanf("%63s", word) != 1) return 1;
      value = std::strtod(word, nullptr);
    }
    if (head[0] != 0.0) module.reset();
    module.params.position_sigma = head[1];
    module.params.speed_sigma = head[2];
    module.params.gate = head[3];
    module.step(in, 0.1, out);
    for (double value : out) std::printf("%.17g ", value);
    std::printf("\n");
  }
}
"""


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_cpp_ekf_reads_params_live_and_resets_like_python() -> None:
    rows = []
    for k in range(40):
        reset = 1.0 if k == 25 else 0.0
        sigma = 1.0 if k < 12 else 0.05
        speed = 0.05 if k < 18 else 0.4
        gate = math.inf if k < 30 else 9.21
        fix = (0.05 * k + (8.0 if k == 33 else 0.0), 0.01 * k) if k % 3 == 0 else (NAN, NAN)
        inputs = ekf_inputs(0.5, 0.2, heading=0.02 * k if k % 4 == 1 else NAN, fix=fix,
                            start=(1.0 + k, -2.0, 0.5))
        rows.append([reset, sigma, speed, gate, *inputs])
    got = run_numbers(compile_cpp(CPP_LIVE, ("-ffp-contract=off",)), rows)
    ekf = PoseEkf({})
    for row, cpp in zip(rows, got, strict=True):
        if row[0]:
            ekf.reset()
        ekf.params.update(position_sigma=row[1], speed_sigma=row[2], gate=row[3])
        python = step(ekf, row[4:])
        assert cpp == pytest.approx(python, rel=1e-12, abs=1e-12)
    assert got[25][:3] == [26.0, -2.0, 0.5]


CPP_ALL_MODULES = r"""
#include "ib2c/skills/localization_modules.hpp"
#include "ib2c/skills/odometry.hpp"
template <class T>
T run() {
  using namespace ib2c::skills;
  PoseEkfModule<T> ekf{};
  LinearKalmanModule<T, 3, 2, 3, 9, 6, 9> kalman{};
  CorridorFilterModule<T> corridor{};
  OdometryModule<T> odometry{};
  DeadReckoningModule<T> dead_reckoning{};
  ekf.reset(); kalman.reset(); corridor.reset(); odometry.reset(); dead_reckoning.reset();
  typename PoseEkfModule<T>::Inputs ekf_in{};
  typename PoseEkfModule<T>::Outputs ekf_out{};
  ekf_in[3] = T(1); ekf_in[4] = T(2);
  typename LinearKalmanModule<T, 3, 2, 3, 9, 6, 9>::Inputs kalman_in{};
  typename LinearKalmanModule<T, 3, 2, 3, 9, 6, 9>::Outputs kalman_out{};
  kalman.params.transition = {T(1), T(0.1), T(0), T(0), T(1), T(0), T(0), T(0), T(1)};
  kalman.params.observation = {T(1), T(0), T(1), T(0), T(1), T(0), T(1), T(0), T(0)};
  kalman_in[2] = T(1);
  typename CorridorFilterModule<T>::Outputs corridor_out{};
  typename OdometryModule<T>::Outputs odometry_out{};
  typename DeadReckoningModule<T>::Outputs dead_reckoning_out{};
  T sum = T(0);
  for (int k = 0; k < 10; ++k) {
    ekf.step(ekf_in, T(0.1), ekf_out);
    kalman.step(kalman_in, T(0.1), kalman_out);
    corridor.step({T(0.5) * T(k), T(1)}, T(1), corridor_out);
    odometry.step({T(10 * k), T(12 * k)}, T(0.1), odometry_out);
    dead_reckoning.step({T(1), T(0.1)}, T(0.1), dead_reckoning_out);
    sum += ekf_out[0] + kalman_out[0] + corridor_out[0] + odometry_out[2] + dead_reckoning_out[0];
  }
  static_assert(noexcept(ekf.step(ekf_in, T(0.1), ekf_out)), "noexcept");
  static_assert(noexcept(kalman.step(kalman_in, T(0.1), kalman_out)), "noexcept");
  return sum;
}
int main() { return run<double>() > 0.0 && run<float>() > 0.0f ? 0 : 1; }
"""


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_cpp_modules_compile_clean_for_float_and_double() -> None:
    exe = compile_cpp(CPP_ALL_MODULES)   # -Wall -Wextra -Wpedantic -Werror
    assert run_numbers(exe, [[0.0]]) == []


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_cpp_kalman_rejects_sizes_that_do_not_fit() -> None:
    program = CPP_ALL_MODULES.replace("LinearKalmanModule<T, 3, 2, 3, 9, 6, 9>",
                                      "LinearKalmanModule<T, 3, 2, 3, 8, 6, 9>")
    with pytest.raises(AssertionError, match="transition_elements must equal"):
        compile_cpp(program)


CPP_DEFAULTS = r"""
#include "ib2c/skills/localization_modules.hpp"
#include <cstdio>
int main() {
  using namespace ib2c::skills;
  const PoseEkfModule<double>::Params e{};
  const double ekf[] = {e.speed_sigma, e.turn_rate_sigma, e.heading_sigma, e.position_sigma,
                        e.range_sigma, e.bearing_sigma, e.initial_position_sigma,
                        e.initial_heading_sigma, e.position_process_sigma,
                        e.heading_process_sigma, e.considered_heading, e.gate};
  for (double v : ekf) std::printf("%.17g ", v);
  std::printf("\n");
  const LinearKalmanModule<double, 2, 1, 1, 4, 2, 2>::Params k{};
  const double kalman[] = {k.transition[3], k.control[1], k.observation[1],
                           k.process_variance[1], k.measurement_variance[0],
                           k.initial_state[1], k.initial_variance[1], k.gate};
  for (double v : kalman) std::printf("%.17g ", v);
  std::printf("\n");
  const CorridorFilterModule<double>::Params c{};
  const double corridor[] = {c.measurement_variance, c.hidden_variance,
                             c.position_process_variance, c.speed_process_variance,
                             c.initial_position, c.initial_speed, c.initial_position_variance,
                             c.initial_speed_variance, c.gate};
  for (double v : corridor) std::printf("%.17g ", v);
  std::printf("\n");
}
"""


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_cpp_param_defaults_match_the_signatures() -> None:
    got = run_numbers(compile_cpp(CPP_DEFAULTS), [[0.0]])
    for row, name in zip(got, ("localization.ekf", "localization.kalman",
                               "localization.corridor_filter"), strict=True):
        defaults = [p.default for p in registry.signature(name).params]
        assert row == defaults, name

"""Linear Kalman filter (corridor example) and odometry EKF, Python and C++ on shared vectors."""

from __future__ import annotations

import json
import math
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.library.localization.ekf import OdometryEkf
from ib2c.library.localization.kalman import KalmanFilter, corridor_filter, invert_small
from tests.cpp_support import compile_cpp, have_compiler, run_numbers

VECTORS = json.loads((Path(__file__).parent / "vectors" / "localization.json").read_text())
GAP_NOISE = np.array([[10.0]])


def run_corridor(initial_variance: float) -> list[tuple[float, float, float]]:
    kf = corridor_filter(initial_variance=initial_variance)
    rows = []
    for step in VECTORS["corridor"]:
        kf.update([step["y"]], GAP_NOISE if step["hidden"] else None)
        rows.append((kf.state[0], kf.state[1], kf.covariance[0, 0]))
        kf.predict()
    return rows


def test_corridor_matches_textbook_gain_formulas():
    for name, p0 in (("corridor", 1.0), ("corridor_p0_100", 100.0)):
        rows = run_corridor(p0)
        for got, want in zip(rows, VECTORS[name], strict=True):
            assert got[0] == pytest.approx(want["position"], abs=1e-9)
            assert got[1] == pytest.approx(want["speed"], abs=1e-9)
            assert got[2] == pytest.approx(want["position_variance"], abs=1e-9)


def test_corridor_reproduces_catalogue_table_and_book_behaviour():
    rows = run_corridor(1.0)
    for k, position, speed, variance in VECTORS["corridor_catalogue"]:
        assert rows[k - 1][0] == pytest.approx(position, abs=2e-6)
        assert rows[k - 1][1] == pytest.approx(speed, abs=2e-6)
        assert rows[k - 1][2] == pytest.approx(variance, abs=2e-6)
    first_gain = corridor_filter()
    first_gain.update([0.5])
    assert first_gain.gain[:, 0].tolist() == [0.5, 0.0]
    gap = [rows[k - 1][2] for k in range(49, 100)]
    assert all(b > a for a, b in zip(gap, gap[1:], strict=False))  # variance grows in the gap
    assert abs(rows[19][0] - 10.0) < 0.05 and abs(rows[48][0] - 24.5) < 0.05
    assert rows[98][0] < 0.5 * 99  # lags the truth inside the gap
    assert rows[110][2] < rows[98][2] and abs(rows[199][0] - 100.0) < 0.05
    p100 = run_corridor(100.0)
    assert p100[0][0] == pytest.approx(0.495050, abs=1e-6)
    assert p100[199][0] == pytest.approx(100.014328, abs=1e-6)


def test_gaussian_density_erratum_4_70():
    # the printed density (1/(σ√π))·exp[(e/σ)²] grows without bound and does not integrate
    # to one; the Gaussian behind the filter's variance does
    sigma = 0.7
    e = np.linspace(-10 * sigma, 10 * sigma, 200001)
    corrected = np.exp(-e ** 2 / (2 * sigma ** 2)) / (sigma * math.sqrt(2 * math.pi))
    printed = np.exp((e / sigma) ** 2) / (sigma * math.sqrt(math.pi))
    assert np.trapezoid(corrected, e) == pytest.approx(1.0, abs=1e-9)
    assert np.trapezoid(printed, e) > 1e10
    assert np.trapezoid(e ** 2 * corrected, e) == pytest.approx(sigma ** 2, rel=1e-9)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(-50, 50), min_size=1, max_size=30),
       st.floats(0.01, 100.0), st.floats(0.01, 10.0))
def test_gain_minimises_trace_and_covariance_stays_symmetric_positive(ys, p0, r):
    kf = corridor_filter(initial_variance=p0, measurement_variance=r)
    for y in ys:
        prior_p = kf.covariance.copy()
        prior_x = kf.state.copy()
        kf.update([y])
        h = np.array([[1.0, 0.0]])
        # any other gain gives a larger posterior trace (4.69: ∂trace(P)/∂K = 0)
        for delta in (np.array([[0.01], [0.0]]), np.array([[0.0], [-0.01]])):
            k = kf.gain + delta
            ikh = np.eye(2) - k @ h
            other = ikh @ prior_p @ ikh.T + k * r @ k.T
            assert np.trace(other) > np.trace(kf.covariance)
        expected_x = prior_x + kf.gain[:, 0] * (y - prior_x[0])
        assert kf.state == pytest.approx(expected_x, abs=1e-9)
        assert np.allclose(kf.covariance, kf.covariance.T, atol=1e-12)
        assert np.all(np.linalg.eigvalsh(kf.covariance) > 0)
        kf.predict()


def test_predict_and_update_do_not_allocate_per_cycle():
    kf = corridor_filter()
    ekf = OdometryEkf(0.1, 0.05, covariance=np.eye(3) * 0.1)
    measurement, fix = np.array([1.0]), np.eye(2) * 0.5
    for _ in range(5):  # warm caches
        kf.update(measurement), kf.predict()
        ekf.predict(0.5, 0.1, 0.1), ekf.update_landmark(3.0, 1.0, 2.5, 0.3, 0.1, 0.02)
        ekf.update_position(0.1, 0.0, fix)
    tracemalloc.start()
    before = tracemalloc.take_snapshot()
    for _ in range(200):
        kf.update(measurement)
        kf.predict()
        ekf.predict(0.5, 0.1, 0.1)
        ekf.update_landmark(3.0, 1.0, 2.5, 0.3, 0.1, 0.02)
        ekf.update_position(0.1, 0.0, fix)
    after = tracemalloc.take_snapshot()
    tracemalloc.stop()
    grown = sum(s.size_diff for s in after.compare_to(before, "filename") if s.size_diff > 0)
    assert grown < 4096  # no per-cycle growth (a few bytes of interpreter bookkeeping)


def test_invert_small_matches_numpy():
    rng = np.random.default_rng(3)
    for size in (1, 2, 3):
        m = rng.normal(size=(size, size)) + np.eye(size) * 3
        assert invert_small(m, np.empty((size, size))) == pytest.approx(np.linalg.inv(m))


def test_kalman_with_control_input():
    kf = KalmanFilter([[1.0]], [[1.0]], [[0.0]], [[1.0]], control=[[2.0]], state=[1.0])
    kf.predict([0.5])
    assert kf.state.tolist() == [2.0]


def run_ekf_python():
    data = VECTORS["ekf"]
    ekf = OdometryEkf(data["speed_sigma"], data["turn_rate_sigma"], state=data["state"],
                      covariance=data["covariance"])
    results = []
    for step in data["steps"]:
        op = step["op"]
        if op[0] == "predict":
            ekf.predict(*op[1:])
        elif op[0] == "landmark":
            ekf.update_landmark(*op[1:])
        else:
            _, x, y, cxx, cxy, cyy = op
            ekf.update_position(x, y, np.array([[cxx, cxy], [cxy, cyy]]))
        results.append((ekf.state.copy(), ekf.covariance.copy()))
    return results


def test_ekf_matches_plain_numpy_steps():
    for (state, cov), step in zip(run_ekf_python(), VECTORS["ekf"]["steps"], strict=True):
        assert state == pytest.approx(step["state"], abs=1e-10)
        assert cov == pytest.approx(np.array(step["covariance"]), abs=1e-10)


def test_ekf_converges_on_landmarks_from_a_wrong_start():
    marks = [(4.0, 0.0), (0.0, 4.0), (-4.0, -1.0)]
    truth = np.array([0.0, 0.0, 0.0])
    ekf = OdometryEkf(0.05, 0.02, state=[0.8, -0.6, 0.3], covariance=np.diag([1.0, 1.0, 0.3]))
    for _ in range(60):
        ekf.predict(0.2, 0.1, 0.1)
        truth += [0.02 * math.cos(truth[2] + 0.005), 0.02 * math.sin(truth[2] + 0.005), 0.01]
        for mx, my in marks:
            dx, dy = mx - truth[0], my - truth[1]
            ekf.update_landmark(mx, my, math.hypot(dx, dy), math.atan2(dy, dx) - truth[2],
                                0.05, 0.01)
    assert ekf.state == pytest.approx(truth, abs=1e-3)
    assert np.all(np.linalg.eigvalsh(ekf.covariance) > 0)


def test_ekf_bearing_innovation_wraps():
    ekf = OdometryEkf(0.1, 0.1, state=[0.0, 0.0, math.pi - 0.01],
                      covariance=np.diag([1e-6, 1e-6, 0.1]))
    # landmark straight behind the x-axis: expected bearing −π + 0.01, measured π − 0.01 + …
    d2 = ekf.update_landmark(-5.0, 0.0, 5.0, 0.01 + 0.02, 0.01, 0.01)
    assert d2 < 1.0
    assert abs(ekf.state[2]) <= math.pi


CPP_PROGRAM = r"""
#include <cstdio>
#include "ib2c/skills/ekf.hpp"
#include "ib2c/skills/kalman.hpp"
using namespace ib2c::skills;

int main() {
  double mode;
  if (std::scanf("%lf", &mode) != 1) return 2;
  if (mode == 0.0) {  // corridor: rows "y hidden"
    KalmanFilter<double, 2, 1> kf;
    kf.transition = {{{1.0, 1.0}, {0.0, 1.0}}};
    kf.observation = {{{1.0, 0.0}}};
    kf.process_noise = {{{1e-5, 0.0}, {0.0, 1e-5}}};
    kf.measurement_noise = {{{1.0}}};
    double p0;
    if (std::scanf("%lf", &p0) != 1) return 2;
    kf.covariance = {{{p0, 0.0}, {0.0, p0}}};
    const Matrix<double, 1, 1> gap{{{10.0}}};
    double y, hidden;
    while (std::scanf("%lf %lf", &y, &hidden) == 2) {
      if (hidden != 0.0) kf.update({y}, gap); else kf.update({y});
      std::printf("%.17g %.17g %.17g\n", kf.state[0], kf.state[1], kf.covariance[0][0]);
      kf.predict();
    }
    return 0;
  }
  OdometryEkf<double> ekf;  // rows "kind a b c d e f"
  double sv, sw;
  if (std::scanf("%lf %lf", &sv, &sw) != 2) return 2;
  ekf.speed_sigma = sv; ekf.turn_rate_sigma = sw;
  for (int i = 0; i < 3; ++i) if (std::scanf("%lf", &ekf.state[i]) != 1) return 2;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) if (std::scanf("%lf", &ekf.covariance[i][j]) != 1) return 2;
  double k, a[6];
  while (std::scanf("%lf %lf %lf %lf %lf %lf %lf", &k, &a[0], &a[1], &a[2], &a[3], &a[4],
                    &a[5]) == 7) {
    if (k == 0.0) ekf.predict(a[0], a[1], a[2]);
    else if (k == 1.0) ekf.update_landmark(a[0], a[1], a[2], a[3], a[4], a[5]);
    else ekf.update_position(a[0], a[1], {{{a[2], a[3]}, {a[3], a[4]}}});
    for (int i = 0; i < 3; ++i) std::printf("%.17g ", ekf.state[i]);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) std::printf("%.17g ", ekf.covariance[i][j]);
    std::printf("\n");
  }
  return 0;
}
"""


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_cpp_kalman_and_ekf_match_vectors():
    exe = compile_cpp(CPP_PROGRAM)
    for name, p0 in (("corridor", 1.0), ("corridor_p0_100", 100.0)):
        rows = [[0.0, p0]] + [[s["y"], float(s["hidden"])] for s in VECTORS[name]]
        got = run_numbers(exe, rows)
        for g, want in zip(got, VECTORS[name], strict=True):
            assert g == pytest.approx([want["position"], want["speed"],
                                       want["position_variance"]], abs=1e-9)
    data = VECTORS["ekf"]
    kinds = {"predict": 0.0, "landmark": 1.0, "position": 2.0}
    rows = [[1.0, data["speed_sigma"], data["turn_rate_sigma"], *data["state"],
             *np.ravel(data["covariance"])]]
    for step in data["steps"]:
        op = step["op"]
        rows.append([kinds[op[0]], *op[1:], *([0.0] * (7 - len(op)))])
    got = run_numbers(exe, rows)
    for g, step in zip(got, data["steps"], strict=True):
        assert g[:3] == pytest.approx(step["state"], abs=1e-10)
        assert g[3:] == pytest.approx(np.ravel(step["covariance"]), abs=1e-10)


def test_pose_filter_on_lists_equals_the_numpy_filter_bit_for_bit():
    """PoseFilter (the pose EKF module's lists) against OdometryEkf over random cycles."""
    from ib2c.library.localization.pose_filter import PoseFilter

    rng = np.random.default_rng(7)
    reference = OdometryEkf(0.05, 0.03, process_noise=np.diag([1e-4, 1e-4, 4e-4]))
    reference.reset(0.5, -0.2, 3.0, 0.25, 0.04)
    lists = PoseFilter()
    lists.reset(0.5, -0.2, 3.0, 0.25, 0.04)
    for cycle in range(400):
        v, w = float(rng.normal(0.4, 0.2)), float(rng.normal(0.0, 0.8))
        reference.predict(v, w, 0.05)
        lists.predict(v, w, 0.05, 0.05 * 0.05, 0.03 * 0.03, 1e-4, 4e-4)
        got, want = [], []
        if cycle % 3 == 0:
            heading = float(rng.uniform(-math.pi, math.pi))
            want.append(reference.update_heading(heading, 0.1, 6.63))
            got.append(lists.update_heading(heading, 0.1, 6.63))
        if cycle % 5 == 0:
            x, y = (float(value) for value in rng.normal(0.0, 2.0, 2))
            want.append(reference.update_position(x, y, np.eye(2) * 0.3 * 0.3, 9.21))
            got.append(lists.update_position(x, y, 0.3 * 0.3, 9.21))
        if cycle % 7 == 0:
            lx, ly, r, b = (float(value) for value in rng.uniform(-3.0, 3.0, 4))
            want.append(reference.update_landmark(lx, ly, abs(r), b, 0.1, 0.05, 9.21))
            got.append(lists.update_landmark(lx, ly, abs(r), b, 0.1, 0.05, 9.21))
        assert [repr(d) for d in got] == [repr(float(d)) for d in want], cycle  # NaN as NaN
        assert lists.state == reference.state.tolist(), cycle
        assert lists.covariance == reference.covariance.tolist(), cycle

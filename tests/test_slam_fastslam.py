"""FastSLAM 1.0 against the book's worked example (§6.3.5, Tables 6.1–6.4), its errata and vectors.

The book's tables are printed rounded to two decimals, and its motion noise (T. Bailey's MATLAB
package) is not given, so the particle poses of the tables are taken as inputs: from them the
first sighting (6.46–6.47), the weights of t = 2 (6.53) and the resampling of t = 5 can be
reproduced; the poses themselves cannot.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ib2c.library.slam.counter_noise import counter_normals, counter_uniform, splitmix64_int
from ib2c.library.slam.fastslam import FastSlam
from tests.cpp_support import compile_cpp, have_compiler, run_numbers

VECTORS = Path(__file__).parent / "vectors"
SIGMA_RANGE, SIGMA_BEARING = 0.1, math.pi / 180.0
TABLE_6_2_POSES = [(7.54, 2.94, 0.37), (7.56, 2.83, 0.36), (7.56, 2.93, 0.37),
                   (7.57, 2.91, 0.36), (7.64, 2.73, 0.34)]
TABLE_6_2_MEANS = [(28.93, 23.03), (29.24, 22.59), (28.99, 22.98), (29.20, 22.72),
                   (29.60, 22.19)]
TABLE_6_2_COVARIANCES = [[[0.13, -0.13], [-0.13, 0.14]], [[0.12, -0.13], [-0.13, 0.15]],
                         [[0.13, -0.13], [-0.13, 0.14]], [[0.13, -0.13], [-0.13, 0.15]],
                         [[0.12, -0.13], [-0.13, 0.15]]]
TABLE_6_3_POSES = [(8.22, 3.30, 0.39), (8.22, 3.17, 0.37), (8.21, 3.27, 0.39),
                   (8.22, 3.27, 0.38), (8.29, 3.06, 0.36)]
Z1, Z2 = (29.34, 0.38), (28.66, 0.39)


def book_filter(poses) -> FastSlam:
    slam = FastSlam(len(poses), 1, SIGMA_RANGE, SIGMA_BEARING)
    slam.poses[:] = poses
    return slam


def filter_at_t2() -> FastSlam:
    """Table 6.3's poses with Table 6.2's landmark estimates, before z₂."""
    slam = book_filter(TABLE_6_3_POSES)
    slam.means[:, 0] = TABLE_6_2_MEANS
    slam.covariances[:, 0] = TABLE_6_2_COVARIANCES
    slam.seen[:, 0] = True
    return slam


def measurement(pose, mean):
    """h(μ) = (|μ − s|, atan2(μ − s) − θ), the range–bearing model."""
    dx, dy = mean[0] - pose[0], mean[1] - pose[1]
    return np.array([math.hypot(dx, dy), math.atan2(dy, dx) - pose[2]])


def numeric_jacobian(pose, mean, step=1e-6):
    """∂h/∂μ by central differences, independent of the printed formulas."""
    columns = []
    for axis in range(2):
        offset = np.zeros(2)
        offset[axis] = step
        columns.append((measurement(pose, mean + offset) - measurement(pose, mean - offset))
                       / (2 * step))
    return np.array(columns).T


def ekf_reference(pose, mean, cov, z, jacobian):
    """μ', Σ', S and ε of the EKF with a given Jacobian (plain numpy algebra)."""
    noise = np.diag([SIGMA_RANGE ** 2, SIGMA_BEARING ** 2])
    innovation_cov = jacobian @ cov @ jacobian.T + noise
    eps = np.asarray(z) - measurement(pose, mean)
    eps[1] = math.remainder(eps[1], 2 * math.pi)
    gain = cov @ jacobian.T @ np.linalg.inv(innovation_cov)
    return mean + gain @ eps, (np.eye(2) - gain @ jacobian) @ cov, innovation_cov, eps


# --- the book's example ------------------------------------------------------------------

def test_first_sighting_reproduces_table_6_2():
    slam = book_filter(TABLE_6_2_POSES)
    slam.observe(*Z1, 0)
    # a heading printed to 0.01 rad moves μ by up to 0.005·29.34 m ≈ 0.15 m
    assert np.abs(slam.means[:, 0] - TABLE_6_2_MEANS).max() < 0.15
    # Σ barely depends on the rounded heading: the printed values to their rounding
    assert np.abs(slam.covariances[:, 0] - TABLE_6_2_COVARIANCES).max() < 0.006
    assert slam.log_likelihood.tolist() == [0.0] * 5  # the weight is unchanged (6.47)
    assert slam.log_weights.tolist() == [0.0] * 5


def test_first_sighting_covariance_is_the_catalogue_ellipse():
    """Σ = G R Gᵀ for r = 29.34 m and θ + b = 0.75 rad: semi-axes σ_r and r·σ_b (B5)."""
    slam = book_filter([(0.0, 0.0, 0.37)])
    slam.observe(29.34, 0.38, 0)
    values, vectors = np.linalg.eigh(slam.covariances[0, 0])
    assert values == pytest.approx([0.1 ** 2, (29.34 * SIGMA_BEARING) ** 2], rel=1e-12)
    assert abs(vectors[:, 0] @ (math.cos(0.75), math.sin(0.75))) == pytest.approx(1.0)


def test_weights_of_t2_have_the_book_size_with_the_inverse():
    """Erratum 6.53: with S⁻¹ the weights are 28.4–43.1, the book's size; without, 45–53."""
    slam = filter_at_t2()
    slam.observe(*Z2, 0)
    inverse, literal = [], []
    for m in range(5):
        pose = np.array(TABLE_6_3_POSES[m])
        mean, cov = np.array(TABLE_6_2_MEANS[m]), np.array(TABLE_6_2_COVARIANCES[m])
        _, _, s, eps = ekf_reference(pose, mean, cov, Z2, numeric_jacobian(pose, mean))
        scale = 2 * math.pi * math.sqrt(np.linalg.det(s))
        inverse.append(math.exp(-0.5 * eps @ np.linalg.inv(s) @ eps) / scale)
        literal.append(math.exp(-0.5 * eps @ s @ eps) / scale)
    weights = np.exp(slam.log_likelihood)
    assert weights == pytest.approx(inverse, rel=1e-6)
    assert min(weights) == pytest.approx(28.4, abs=0.05)
    assert max(weights) == pytest.approx(43.1, abs=0.05)
    assert min(literal) > 45.0 and max(weights) < 45.0  # the printed form is too big
    book = np.array([0.19, 0.22, 0.22, 0.17, 0.21])
    assert np.abs(slam.weights() - book).max() < 0.03


def test_update_of_t2_reproduces_table_6_3():
    slam = filter_at_t2()
    slam.observe(*Z2, 0)
    table_6_3_means = [(28.73, 23.28), (29.07, 22.81), (28.81, 23.18), (28.96, 23.02),
                       (29.4, 22.43)]
    assert np.abs(slam.means[:, 0] - table_6_3_means).max() < 0.06
    assert np.abs(slam.covariances[:, 0] - [[0.06, -0.06], [-0.06, 0.07]]).max() < 0.0051


def test_the_jacobian_has_the_corrected_range_row():
    """Erratum 6.50–6.51: the update equals the EKF with the true ∂h/∂μ, not the printed one."""
    slam = filter_at_t2()
    slam.observe(*Z2, 0)
    for m in range(5):
        pose = np.array(TABLE_6_3_POSES[m])
        mean, cov = np.array(TABLE_6_2_MEANS[m]), np.array(TABLE_6_2_COVARIANCES[m])
        jacobian = numeric_jacobian(pose, mean)
        right_mean, right_cov, _, _ = ekf_reference(pose, mean, cov, Z2, jacobian)
        printed = jacobian.copy()
        printed[0] /= math.hypot(*(mean - pose[:2]))  # d/|d|² in the range row
        wrong_mean, wrong_cov, _, _ = ekf_reference(pose, mean, cov, Z2, printed)
        assert slam.means[m, 0] == pytest.approx(right_mean, abs=1e-7)
        assert slam.covariances[m, 0] == pytest.approx(right_cov, abs=1e-9)
        assert np.abs(wrong_cov - right_cov).max() > 1e-4  # far beyond the tolerance above


def test_no_resampling_at_t2_by_the_book_rule():
    slam = book_filter(TABLE_6_3_POSES)
    slam.log_weights[:] = np.log([28.51, 32.63, 33.15, 24.86, 31.2])
    assert slam.resample_book() is False
    assert slam.poses.tolist() == [list(p) for p in TABLE_6_3_POSES]


def test_resampling_at_t5_copies_the_third_particle_twice_and_the_fifth_once():
    """Table 6.4: particles 1–3 become the third, 4–5 the fifth."""
    raw = [3.89, 6.13, 13.97, 3.91, 13.18]
    mean = sum(raw) / 5
    assert [w < 0.75 * mean for w in raw] == [True, True, False, True, False]
    slam = book_filter([(float(m), 0.0, 0.0) for m in range(5)])
    slam.log_weights[:] = np.log(raw)
    slam.means[:, 0, 0] = np.arange(5)
    assert slam.resample_book() is True
    assert slam.poses[:, 0].tolist() == [2.0, 2.0, 2.0, 4.0, 4.0]
    assert slam.means[:, 0, 0].tolist() == [2.0, 2.0, 2.0, 4.0, 4.0]
    assert slam.weights().tolist() == pytest.approx([0.2] * 5)


# --- resampling, motion, noise -----------------------------------------------------------

def test_low_variance_resampling_keeps_the_expected_counts():
    weights = np.array([0.05, 0.4, 0.05, 0.3, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0])
    slam = FastSlam(10, 1)
    slam.poses[:, 0] = np.arange(10)
    with np.errstate(divide="ignore"):
        slam.log_weights[:] = np.log(weights)
    slam.resample_low_variance()
    counts = np.bincount(slam.poses[:, 0].astype(int), minlength=10)
    assert np.all(counts >= np.floor(10 * weights)) and np.all(counts <= np.ceil(10 * weights))
    assert slam.effective_particles() == pytest.approx(10.0)


def test_motion_without_noise_follows_the_arc():
    slam = FastSlam(3, 1, speed_sigma=0.0, turn_rate_sigma=0.0)
    slam.reset(1.0, 2.0, 0.5)
    slam.predict(0.8, 0.4, 2.5)
    # the arc by many short straight steps along the mid heading
    x, y, theta, steps = 1.0, 2.0, 0.5, 20000
    for _ in range(steps):
        mid = theta + 0.4 * 2.5 / steps / 2
        x += 0.8 * 2.5 / steps * math.cos(mid)
        y += 0.8 * 2.5 / steps * math.sin(mid)
        theta += 0.4 * 2.5 / steps
    assert slam.poses[:, 0] == pytest.approx([x] * 3, abs=1e-9)
    assert slam.poses[:, 1] == pytest.approx([y] * 3, abs=1e-9)
    assert slam.poses[:, 2] == pytest.approx([theta] * 3, abs=1e-9)
    before = slam.poses[0].copy()
    slam.predict(1.0, 0.0, 1.0)
    assert slam.poses[0, 0] == pytest.approx(before[0] + math.cos(before[2]), abs=1e-12)
    assert slam.poses[0, 1] == pytest.approx(before[1] + math.sin(before[2]), abs=1e-12)


def test_motion_noise_has_the_given_spread():
    slam = FastSlam(20000, 1, speed_sigma=0.2, turn_rate_sigma=0.0, seed=9)
    slam.predict(1.0, 0.0, 1.0)
    assert float(slam.poses[:, 0].mean()) == pytest.approx(1.0, abs=0.01)
    assert float(slam.poses[:, 0].std()) == pytest.approx(0.2, abs=0.01)
    again = FastSlam(20000, 1, speed_sigma=0.2, turn_rate_sigma=0.0, seed=9)
    again.predict(1.0, 0.0, 1.0)
    assert np.array_equal(again.poses, slam.poses)


def test_motion_noise_drawn_ahead_follows_a_change_of_sigma():
    """The noise is made ahead for several steps; a new sigma must scale the next step's."""
    slam = FastSlam(6, 1, speed_sigma=0.2, turn_rate_sigma=0.0, seed=4)
    slam.reset()
    particles = np.arange(6, dtype=np.uint64)
    for step, sigma in enumerate([0.2, 0.5, 0.5, 0.05]):
        slam.speed_sigma = sigma
        before = slam.poses[:, 0].copy()
        slam.predict(1.0, 0.0, 0.5)  # straight along x: Δx = (v + σ n) dt
        expected = (1.0 + sigma * counter_normals(4, step, particles, 0)[0]) * 0.5
        assert slam.poses[:, 0] - before == pytest.approx(expected, rel=1e-14)


def test_counter_noise_is_splitmix64_of_the_counters():
    seed, step, k = 123456789, 77, 3
    particles = np.arange(5, dtype=np.uint64)
    draws = counter_uniform(seed, step, particles, k)
    for m in range(5):
        h = splitmix64_int(splitmix64_int(splitmix64_int(splitmix64_int(seed) ^ step) ^ m) ^ k)
        assert draws[m] == ((h >> 11) + 0.5) / 2.0 ** 53
    first, second = counter_normals(seed, step, particles, 1)
    u1, u2 = counter_uniform(seed, step, particles, 2), counter_uniform(seed, step, particles, 3)
    radius = np.sqrt(-2 * np.log(u1))
    assert first == pytest.approx(radius * np.cos(2 * np.pi * u2), rel=1e-14)
    assert second == pytest.approx(radius * np.sin(2 * np.pi * u2), rel=1e-14)


# --- association and a whole run ---------------------------------------------------------

def observe_from(pose, landmark):
    dx, dy = landmark[0] - pose[0], landmark[1] - pose[1]
    return math.hypot(dx, dy), math.remainder(math.atan2(dy, dx) - pose[2], 2 * math.pi)


def test_unknown_association_creates_one_landmark_per_feature():
    landmarks = [(3.0, 1.0), (1.0, -4.0)]
    slam = FastSlam(4, 3, speed_sigma=0.0, turn_rate_sigma=0.0)
    slam.reset()
    for _ in range(3):
        for landmark in landmarks:
            slam.observe_unknown(*observe_from((0.0, 0.0, 0.0), landmark))
    assert slam.seen.sum(axis=1).tolist() == [2] * 4
    assert slam.means[:, :2] == pytest.approx(np.array([landmarks] * 4), abs=1e-9)
    slam.observe_unknown(*observe_from((0.0, 0.0, 0.0), (-5.0, 5.0)))
    slam.observe_unknown(*observe_from((0.0, 0.0, 0.0), (6.0, 6.0)))  # no free slot: ignored
    assert slam.seen.all() and slam.means[0, 2] == pytest.approx([-5.0, 5.0])


@pytest.mark.parametrize("unknown", [False, True])
def test_a_run_round_a_circle_maps_the_landmarks(unknown):
    landmarks = [(4.0, 0.0), (0.0, 4.0), (-4.0, 0.0), (0.0, -4.0), (2.5, 2.5)]
    rng = np.random.default_rng(4)
    slam = FastSlam(100, 6, speed_sigma=0.05, turn_rate_sigma=0.02, seed=1,
                    new_landmark_likelihood=1e-4)
    slam.reset(0.0, -2.0, 0.0)
    pose, v, omega, dt = np.array([0.0, -2.0, 0.0]), 0.5, 0.25, 0.5
    for _ in range(100):
        pose = pose + [v / omega * (math.sin(pose[2] + omega * dt) - math.sin(pose[2])),
                       v / omega * (math.cos(pose[2]) - math.cos(pose[2] + omega * dt)),
                       omega * dt]
        slam.predict(v + rng.normal(0, 0.03), omega + rng.normal(0, 0.01), dt)
        for k, landmark in enumerate(landmarks):
            r, b = observe_from(pose, landmark)
            if r < 4.5:
                r, b = r + rng.normal(0, 0.05), b + rng.normal(0, 0.01)
                if unknown:
                    slam.observe_unknown(r, b)
                else:
                    slam.observe(r, b, k)
        slam.normalise()
        if slam.effective_particles() < 50:
            slam.resample_low_variance()
    x, y, theta = slam.estimate()
    assert math.hypot(x - pose[0], y - pose[1]) < 0.3
    assert abs(math.remainder(theta - pose[2], 2 * math.pi)) < 0.1
    best = int(np.argmax(slam.weights()))
    found = slam.means[best][slam.seen[best]]
    assert len(found) == len(landmarks)
    for landmark in landmarks:
        assert np.min(np.hypot(*(found - landmark).T)) < 0.3


# --- batches, memo, weights handed on, in-place resampling in C++ -------------------------

def filter_with_landmarks(seed: int = 2) -> FastSlam:
    """Eight particles with three seen landmarks, spread poses and unequal weights."""
    rng = np.random.default_rng(seed)
    slam = FastSlam(8, 4, speed_sigma=0.1, turn_rate_sigma=0.05, seed=seed)
    slam.reset()
    slam.poses[:] = np.column_stack([rng.normal(0, 0.2, 8), rng.normal(0, 0.2, 8),
                                     rng.normal(0, 0.1, 8)])
    for k, landmark in enumerate([(4.0, 1.0), (-2.0, 3.0), (1.0, -5.0)]):
        slam.observe(*observe_from((0.0, 0.0, 0.0), landmark), k)
    return slam


def test_a_batch_of_distinct_landmarks_equals_one_observation_after_another():
    batch, single = filter_with_landmarks(), filter_with_landmarks()
    z = [(4.2, 0.3, 0), (3.5, 1.9, 1), (6.0, 0.5, 3), (5.0, -1.3, 2)]  # slot 3 is new
    batch.observe_many(np.array([r for r, _, _ in z]), np.array([b for _, b, _ in z]),
                       np.array([k for _, _, k in z], dtype=np.intp))
    for r, b, k in z:
        single.observe(r, b, k)
    assert batch.means == pytest.approx(single.means, rel=1e-12, abs=1e-12)
    assert batch.covariances == pytest.approx(single.covariances, rel=1e-12, abs=1e-15)
    assert batch.log_weights == pytest.approx(single.log_weights, rel=1e-12)
    assert batch.seen.all() and single.seen.all()


def test_the_estimate_follows_headings_written_from_outside():
    slam = filter_with_landmarks()
    slam.predict(0.5, 0.2, 1.0)  # leaves the memo of cos θ, sin θ for the new headings
    slam.poses[:, 2] = np.linspace(-3.0, 3.0, 8)  # changes them behind the memo's back
    weights = slam.weights()
    theta = math.atan2(float(np.dot(weights, np.sin(slam.poses[:, 2]))),
                       float(np.dot(weights, np.cos(slam.poses[:, 2]))))
    assert slam.estimate()[2] == pytest.approx(theta, abs=1e-15)


def test_normalise_returns_the_weights_and_stores_their_logarithms():
    slam = filter_with_landmarks()
    slam.log_weights[:] = np.linspace(-800.0, -790.0, 8)  # exp would underflow unshifted
    expected = np.exp(slam.log_weights - slam.log_weights.max())
    expected /= expected.sum()
    weights = slam.normalise()
    assert weights == pytest.approx(expected, rel=1e-12)
    assert slam.log_weights == pytest.approx(np.log(expected), rel=1e-12)
    assert slam.weights() == pytest.approx(expected, rel=1e-12)


def test_resampling_with_the_weights_handed_on_equals_resampling_without():
    handed, computed = filter_with_landmarks(), filter_with_landmarks()
    for slam in (handed, computed):
        slam.log_weights[:] = np.log([0.01, 0.3, 0.01, 0.01, 0.05, 0.25, 0.17, 0.2])
    handed.resample_low_variance(handed.normalise())
    computed.normalise()
    computed.resample_low_variance()
    assert np.array_equal(handed.poses, computed.poses)
    assert np.array_equal(handed.means, computed.means)


CPP_RESAMPLING = """
#include <cstdio>
#include "ib2c/skills/fastslam.hpp"
// Reads: rule (0 low variance, 1 the book's), then 10 log weights; prints the particles' x
// after resampling: particle m starts at x = m with landmark 0 at (m, -m).
int main() {
  static ib2c::skills::FastSlam<double, 10, 2> slam;
  double rule = 0;
  if (std::scanf("%lf", &rule) != 1) return 1;
  slam.seed = 5;
  slam.reset(0, 0, 0);
  slam.step = 3;
  auto& set = slam.particles();
  for (std::size_t m = 0; m < 10; ++m) {
    if (std::scanf("%lf", &set[m].log_weight) != 1) return 1;
    set[m].x = double(m);
    set[m].landmarks[0].x = double(m);
    set[m].landmarks[0].y = -double(m);
    set[m].seen[0] = true;
  }
  const auto& weights = slam.normalise();
  if (rule > 0.5) slam.resample_book(weights); else slam.resample_low_variance(weights);
  for (std::size_t m = 0; m < 10; ++m)
    std::printf("%.17g %.17g %.17g\\n", set[m].x, set[m].landmarks[0].x, set[m].landmarks[0].y);
}
"""


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
@pytest.mark.parametrize("rule", [0.0, 1.0])
def test_cpp_resampling_in_place_copies_the_particles_python_copies(rule):
    """Sources moving both ways, and a chain: slot 3 takes particle 2 while slot 2 takes 1.

    Copying in plain ascending order would hand slot 3 the copy of particle 1.
    """
    log_weights = np.log([0.01, 0.3, 0.1, 0.01, 0.01, 0.25, 0.1, 0.01, 0.2, 0.01])
    slam = FastSlam(10, 2, seed=5)
    slam.step = 3
    slam.poses[:, 0] = np.arange(10)
    slam.means[:, 0, 0], slam.means[:, 0, 1] = np.arange(10), -np.arange(10)
    slam.log_weights[:] = log_weights
    weights = slam.normalise()
    if rule:
        slam.resample_book(weights)
    else:
        slam.resample_low_variance(weights)
    sources = slam.poses[:, 0].astype(int)
    assert np.any(sources > np.arange(10)) and np.any(sources < np.arange(10))
    if not rule:
        assert any(sources[m] < m and sources[sources[m]] != sources[m] for m in range(10))
    got = run_numbers(compile_cpp(CPP_RESAMPLING), [rule, *log_weights])
    assert [row[0] for row in got] == slam.poses[:, 0].tolist()
    assert [row[1:] for row in got] == slam.means[:, 0].tolist()


CPP_TRIG = """
#include <cstdio>
#include "ib2c/skills/fastslam_trig.hpp"
// Reads rows (x, y); prints sin x, cos x and atan2(y, x) of the inline functions.
int main() {
  double x = 0, y = 0;
  while (std::scanf("%lf %lf", &x, &y) == 2) {
    double sine = 0, cosine = 0;
    ib2c::skills::fastslam::sin_cos(x, sine, cosine);
    std::printf("%.17g %.17g %.17g\\n", sine, cosine, ib2c::skills::fastslam::atan2(y, x));
  }
}
"""


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_cpp_inline_trig_is_within_two_ulp_of_libm():
    """The header's sin/cos and atan2 against math (glibc) over the filter's ranges and edges.

    Two units in the last place; near a zero of sin or cos (|value| < 1e-9) the two-part π/2
    of the reduction leaves an absolute error of about 1e-26 instead.
    """
    rng = np.random.default_rng(8)
    xs = np.concatenate([rng.uniform(-20, 20, 3000), rng.uniform(-1e-3, 1e-3, 300),
                         [0.0, math.pi, -math.pi, math.pi / 2, 3 * math.pi / 4, 999.0, 1e4,
                          -2e5, 1e-300, -5e-324]])
    ys = np.concatenate([rng.normal(0, 10, len(xs) - 8), [0.0, -0.0, 1.0, -1.0, 1e-300, 5.0,
                                                          math.inf, -3.0]])
    got = run_numbers(compile_cpp(CPP_TRIG), [[float(x), float(y)] for x, y in zip(xs, ys,
                                                                                    strict=True)])
    for (x, y), (sine, cosine, angle) in zip(zip(xs, ys, strict=True), got, strict=True):
        for value, want in ((sine, math.sin(x)), (cosine, math.cos(x)),
                            (angle, math.atan2(y, x))):
            bound = 2 * math.ulp(want) if abs(want) >= 1e-9 else 1e-24
            assert abs(value - want) <= bound, (x, y, value, want)


# --- shared library vectors --------------------------------------------------------------

def test_vectors_are_up_to_date():
    result = subprocess.run([sys.executable, str(VECTORS / "make_fastslam_skill_vectors.py"),
                             "--check"], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


UPDATE_CASES = json.loads((VECTORS / "slam" / "fastslam.update.json").read_text())["cases"]


@pytest.mark.parametrize("case", UPDATE_CASES, ids=range(len(UPDATE_CASES)))
def test_update_vectors(case):
    slam = FastSlam(1, 1, case["range_sigma"], case["bearing_sigma"])
    slam.poses[0] = case["pose"]
    slam.observe(case["range"], case["bearing"], 0)
    assert slam.means[0, 0] == pytest.approx(case["first_mean"], rel=1e-12, abs=1e-12)
    assert slam.covariances[0, 0] == pytest.approx(np.array(case["first_covariance"]),
                                                   rel=1e-12, abs=1e-15)
    slam.means[0, 0] = case["mean"]
    slam.covariances[0, 0] = case["covariance"]
    slam.observe(case["range"], case["bearing"], 0)
    assert slam.means[0, 0] == pytest.approx(case["updated_mean"], rel=1e-12, abs=1e-12)
    assert slam.covariances[0, 0] == pytest.approx(np.array(case["updated_covariance"]),
                                                   rel=1e-9, abs=1e-15)
    assert np.exp(slam.log_likelihood)[0] == pytest.approx(case["likelihood"], rel=1e-9)

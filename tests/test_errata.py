"""Printed-formula errata of the book (ch. 2–5) not covered elsewhere.

Each test evaluates the printed form inline, shows that it disagrees with a truth derived
independently (geometry, finite differences, a hand-checked number), and checks that the
library matches the truth.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.localization import optical_flow, strapdown
from ib2c.library.localization.kalman import KalmanFilter
from ib2c.library.localization.odometry_error import gaussian_density
from ib2c.library.localization.split_and_merge import cluster_members, extract_lines
from ib2c.library.sensing import correlation, encoder

G = strapdown.STANDARD_GRAVITY


# --- encoder grid offset (§3.2.1): (n + ¼), printed "(n+1)/4" -------------------------------

def grid_channel(position: float) -> int:
    """A slotted grid of unit pitch read by one photo cell: dark on the first half-pitch."""
    return 1 if position % 1.0 >= 0.5 else 0


def decoded_count(offset: float, steps: int) -> int:
    """Count the encoder's (A, B) samples taken every quarter pitch with the library decoder."""
    samples = [(grid_channel(x), grid_channel(x + offset))
               for x in (k / 4 + 1 / 8 for k in range(steps + 1))]
    return sum(encoder.quadrature_step(p, c) for p, c in zip(samples, samples[1:], strict=False))


@pytest.mark.parametrize("n", [1, 2, 3, 5])  # n = 0 is the one case both forms agree
def test_erratum_encoder_grid_offset_quarter_pitch(n: int) -> None:
    # Two grids offset by n + ¼ pitches: moving 12 quarter pitches forward counts +12.
    assert decoded_count(n + 0.25, 12) == 12
    samples = [(grid_channel(k / 4 + 1 / 8), grid_channel(k / 4 + 1 / 8 + n + 0.25))
               for k in range(4)]
    assert samples == [encoder.quadrature_state(k) for k in range(4)]
    # Printed (n+1)/4: for n = 1 the channels are in antiphase, for n = 3 identical (two
    # channels change at once, the direction is lost); for n = 2 B lags and the count runs
    # backwards.
    printed = (n + 1) / 4
    if printed % 1.0 in (0.0, 0.5):
        with pytest.raises(ValueError):
            decoded_count(printed, 12)
    else:
        assert decoded_count(printed, 12) != 12


# --- 4.12: σ_b averages the body-frame rates of both samples ----------------------------------

def test_erratum_4_12_increment_averages_body_rates() -> None:
    # Yawed by 90°, a body roll rate ramping as ω = c·t: the body x axis stays the rotation
    # axis, so B(T) = B₀·R_x(c·T²/2) exactly (the trapezoid is exact for a linear rate).
    start = strapdown.attitude_from_euler(0.0, 0.0, math.pi / 2)
    c, dt, steps = 0.8, 0.01, 100
    imu = strapdown.Strapdown(attitude=start)
    for k in range(steps + 1):
        imu.step(np.array([c * k * dt, 0.0, 0.0]), np.array([0.0, 0.0, G]), dt)
    total = c * (steps * dt) ** 2 / 2
    roll_axis = np.array([1.0, 0.0, 0.0])
    truth = start @ strapdown.rotation_about_axis(roll_axis, total)
    assert imu.attitude == pytest.approx(truth, abs=1e-12)
    # Printed ω^{k−1} without the subscript b, read as the world-frame rate B·ω_b^{k−1}:
    # the increment of the last step then leaves the body x axis.
    current = np.array([c * steps * dt, 0.0, 0.0])
    previous = np.array([c * (steps - 1) * dt, 0.0, 0.0])
    printed_sigma = dt * (current + start @ previous) / 2
    correct_sigma = dt * (current + previous) / 2
    off_axis = np.linalg.norm(np.cross(printed_sigma, roll_axis))
    assert off_axis == pytest.approx(0.5 * dt * previous[0]) and off_axis > 1e-3
    assert np.linalg.norm(np.cross(correct_sigma, roll_axis)) == 0.0


# --- 4.26–4.28: the gate and the angle use the pre-gravity specific force f_w ---------------

def test_erratum_4_26_to_4_28_gravity_correction_uses_specific_force() -> None:
    truth = strapdown.attitude_from_euler(0.02, -0.03, 0.7)
    tilt = 0.05  # the estimate is the truth tilted about the world x axis
    estimate = strapdown.rotation_about_axis(np.array([1.0, 0.0, 0.0]), tilt) @ truth
    force = truth.T @ np.array([0.0, 0.0, G])  # what the triad reads at rest
    epsilon = 0.2
    # Printed: a_w = B·a_b − g (4.23) in the gate and the angle.
    a_w = estimate @ force - np.array([0.0, 0.0, G])
    assert abs(np.linalg.norm(a_w) - G) > epsilon  # the printed gate never opens at rest
    printed_alpha = math.acos(a_w @ [0.0, 0.0, G] / (np.linalg.norm(a_w) * G))
    assert abs(printed_alpha - tilt) > 1.0  # the angle between a small residue and g
    corrected, applied = strapdown.gravity_correction(estimate, force, epsilon, 1e-4)
    assert applied
    # The tilt axis (world x) is perpendicular to g, so the correction undoes it exactly.
    assert corrected == pytest.approx(truth, abs=1e-12)


# --- 4.33: e² is the mean *squared* residual ---------------------------------------------------

def test_erratum_4_33_registration_error_is_mean_squared() -> None:
    rng = np.random.default_rng(3)
    previous = rng.uniform(-2.0, 2.0, (8, 3))
    rotation = strapdown.attitude_from_euler(0.1, -0.2, 0.4)
    current = previous @ rotation.T + [0.3, -0.1, 0.2] + rng.normal(0.0, 0.05, (8, 3))
    r, t = optical_flow.estimate_rigid_motion(previous, current)

    def printed(translation: np.ndarray) -> float:  # 4.33 without the square (stray "L −" dropped)
        residual = current - (previous @ r.T + translation)
        return float(np.mean(np.linalg.norm(residual, axis=1)))

    def squared(translation: np.ndarray) -> float:
        residual = current - (previous @ r.T + translation)
        return float(np.mean(np.sum(residual ** 2, axis=1)))

    # The least-squares estimate is stationary for e² but not for the printed mean distance.
    h = 1e-6
    for axis in np.eye(3):
        assert (squared(t + h * axis) - squared(t - h * axis)) / (2 * h) == pytest.approx(
            0.0, abs=1e-8)
    gradient = [(printed(t + h * a) - printed(t - h * a)) / (2 * h) for a in np.eye(3)]
    assert max(abs(g) for g in gradient) > 1e-3
    # Hand-checked: residuals of length 3 and 4 give e² = (9 + 16)/2 = 12.5, printed 3.5.
    residuals = np.array([[3.0, 0.0, 0.0], [0.0, 4.0, 0.0]])
    value = optical_flow.registration_error(np.zeros((2, 3)), residuals, np.eye(3), np.zeros(3))
    assert value == pytest.approx(12.5)
    assert float(np.mean(np.linalg.norm(residuals, axis=1))) == pytest.approx(3.5)


# --- 4.69: the gain minimises trace(P), not trace(K) -------------------------------------------

def test_erratum_4_69_gain_minimises_trace_of_covariance() -> None:
    prior = np.array([[2.0, 0.3], [0.3, 1.0]])
    observation = np.array([[1.0, 0.0], [0.5, 1.0]])
    noise = np.array([[0.4, 0.0], [0.0, 0.9]])
    kf = KalmanFilter(np.eye(2), observation, np.zeros((2, 2)), noise, covariance=prior)
    kf.update([1.0, -0.5])
    gain = kf.gain.copy()

    def covariance(k: np.ndarray) -> np.ndarray:  # Joseph form, valid for any gain
        a = np.eye(2) - k @ observation
        return a @ prior @ a.T + k @ noise @ k.T

    assert kf.covariance == pytest.approx(covariance(gain), abs=1e-12)
    h = 1e-6
    for i in range(2):
        for j in range(2):
            step = np.zeros((2, 2))
            step[i, j] = h
            d_trace_p = (np.trace(covariance(gain + step))
                         - np.trace(covariance(gain - step))) / (2 * h)
            assert d_trace_p == pytest.approx(0.0, abs=1e-7)
            # Printed ∂trace(K)/∂K = 0 cannot hold: that derivative is the identity.
            d_trace_k = (np.trace(gain + step) - np.trace(gain - step)) / (2 * h)
            assert d_trace_k == pytest.approx(1.0 if i == j else 0.0)
    rng = np.random.default_rng(4)
    for _ in range(20):
        other = gain + rng.normal(0.0, 0.05, (2, 2))
        assert np.trace(covariance(other)) > np.trace(covariance(gain))


# --- 4.70: the component error density -----------------------------------------------------

def test_erratum_4_70_density_has_minus_sign_and_root_two_pi() -> None:
    sigma = 0.5
    for e in (0.0, sigma, 2 * sigma):
        printed = math.exp((e / sigma) ** 2) / (sigma * math.sqrt(math.pi))
        hand = {0.0: 0.797884560803, sigma: 0.483941449038, 2 * sigma: 0.107981933026}[e]
        assert gaussian_density(e, 0.0, sigma) == pytest.approx(hand, rel=1e-11)
        assert abs(printed - hand) > 0.3


# --- 3.7–3.12: discrete correlation via the FFT ----------------------------------------------

def test_erratum_3_10_to_3_12_discrete_correlation_normalisation() -> None:
    code = correlation.pseudo_random_code(5)
    delay = 9
    received = np.zeros(64)
    received[delay: delay + len(code)] = 0.5 * code
    emitted = np.zeros(64)
    emitted[: len(code)] = code
    lags = len(received)
    # Truth by the definition c[m] = Σ_j x_j·y_{j+m}, summed directly over the samples.
    truth = np.array([sum(emitted[j] * received[j + m] for j in range(lags - m))
                      for m in range(lags)])
    assert int(np.argmax(truth)) == delay
    size = 2 * lags  # the printed sums with N = 2ⁿ samples, zero-padded against wrap-around
    emitted, received = np.r_[emitted, np.zeros(lags)], np.r_[received, np.zeros(lags)]
    # Printed: F*_k = Σ x_j e^{−i2πjk/N} (3.10), G_k = Σ y_j e^{+i2πjk/N} (3.11),
    # P(τ_m) = (1/2π) Σ_k F*_k G_k e^{−i2πmk/N} (3.12). The two flipped exponent signs cancel,
    # so the peak is in place but scaled by N/2π (the sign of 3.5 is tested with the sensor).
    j = np.arange(size)
    kernel = np.exp(-2j * np.pi * np.outer(j, j) / size)
    f = kernel @ emitted
    g = np.conj(kernel) @ received
    printed = ((kernel @ (f * g)) / (2 * np.pi)).real[:lags]
    assert printed == pytest.approx(truth * size / (2 * np.pi), abs=1e-9)
    assert np.abs(printed - truth).max() > 1.0
    library = correlation.cross_correlation(code, received[:lags])
    assert library == pytest.approx(truth, abs=1e-9)


# --- Algorithm 5.1: loop and counter bugs ----------------------------------------------------

CATALOGUE_SCAN = np.array([
    (0, 1), (0.1, 1), (0.2, 1), (0.3, 1), (0.4, 1), (0.5, 3), (0.6, 1), (0.7, 1), (0.8, 1),
    (2, 2), (2.1, 2), (2.2, 2), (5, 5), (7, 7), (7.1, 7)], dtype=float)
GAP, COMPACT = 0.25, 2


def book_segmentation(points: np.ndarray, outlier_step: int = 2, isolated_step: int = 2,
                      last_point: bool = True, count_segments_with_k: bool = True):
    """Algorithm 5.1 step by step (0-based); the keywords select the printed bugs."""
    n = len(points)

    def near(a: int, b: int) -> bool:
        return math.dist(points[a], points[b]) < GAP

    clusters, corners, segments = [[0]], [], {}
    i, iterations = 0, 0
    while i < n - 2:
        iterations += 1
        if iterations > 10 * n:
            raise RuntimeError("the walk does not terminate")
        if near(i, i + 1):
            clusters[-1].append(i + 1)
            i += 1
        elif near(i, i + 2):
            corners.append([i + 1])
            clusters[-1].append(i + 2)
            i += outlier_step
        elif near(i + 1, i + 2):
            clusters.append([i + 1, i + 2])
            i += 2
        else:
            corners.append([i + 1])
            clusters.append([i + 2])
            i += isolated_step
    if last_point and i == n - 2:
        if near(n - 2, n - 1):
            clusters[-1].append(n - 1)
        else:
            clusters.append([n - 1])
    j = k = 0
    for cluster in clusters:
        if len(cluster) <= COMPACT:
            corners.append(cluster)
            j += 1
        else:
            segments[k] = cluster
            if count_segments_with_k:
                k += 1
            else:
                j += 1
    return clusters, corners, list(segments.values())


def library_segmentation(points: np.ndarray):
    clusters, outliers = cluster_members(points, GAP)
    corners = [[o] for o in outliers] + [c for c in clusters if len(c) <= COMPACT]
    return [c for c in clusters if len(c) > COMPACT], sorted(corners)


CATALOGUE_SEGMENTS = [[0, 1, 2, 3, 4, 6, 7, 8], [9, 10, 11]]
CATALOGUE_CORNERS = [[5], [12], [13, 14]]


def test_erratum_alg_5_1_corrected_walk_matches_the_catalogue() -> None:
    clusters, corners, segments = book_segmentation(CATALOGUE_SCAN)
    assert clusters == [[0, 1, 2, 3, 4, 6, 7, 8], [9, 10, 11], [13, 14]]
    assert segments == CATALOGUE_SEGMENTS and sorted(corners) == CATALOGUE_CORNERS
    assert library_segmentation(CATALOGUE_SCAN) == (CATALOGUE_SEGMENTS, CATALOGUE_CORNERS)


def test_erratum_alg_5_1_isolated_point_branch_advances() -> None:
    # Printed: no increment after an isolated point (P12 here), so the walk never ends.
    with pytest.raises(RuntimeError):
        book_segmentation(CATALOGUE_SCAN, isolated_step=0)
    assert library_segmentation(CATALOGUE_SCAN)[0] == CATALOGUE_SEGMENTS


def test_erratum_alg_5_1_outlier_branch_skips_the_outlier() -> None:
    # Printed: advancing by one compares from the outlier P5 and cuts the wall in two.
    _, _, segments = book_segmentation(CATALOGUE_SCAN, outlier_step=1)
    assert [0, 1, 2, 3, 4, 6, 7, 8] not in segments
    assert library_segmentation(CATALOGUE_SCAN)[0][0] == [0, 1, 2, 3, 4, 6, 7, 8]


def test_erratum_alg_5_1_segment_branch_counts_k() -> None:
    # Printed: "S_k := H_m; j := j+1" overwrites S_k, so only the last segment survives.
    _, _, segments = book_segmentation(CATALOGUE_SCAN, count_segments_with_k=False)
    assert segments == [[9, 10, 11]]
    assert len(library_segmentation(CATALOGUE_SCAN)[0]) == 2


def test_erratum_alg_5_1_last_point_is_examined() -> None:
    # Printed: "while i < n−1" exits at i = n−1 (1-based) and never looks at P_n (P14 here).
    clusters, _, _ = book_segmentation(CATALOGUE_SCAN, last_point=False)
    assert all(14 not in cluster for cluster in clusters)
    assert [13, 14] in library_segmentation(CATALOGUE_SCAN)[1]


def test_erratum_alg_5_1_bridged_outlier_stays_out_of_the_lines() -> None:
    # The outlier is a corner: the wall y = 1 from x = 0 to 0.8 is one line through its
    # eight points, with direction 0 and centroid x = 3.1/8 (hand sum of the x values).
    lines = extract_lines(CATALOGUE_SCAN, GAP, 0.05)
    wall = lines[0]
    assert (wall.first, wall.last) == (0, 8)
    assert wall.direction == pytest.approx(0.0, abs=1e-12)
    assert wall.centroid == pytest.approx((3.1 / 8, 1.0), abs=1e-12)
    assert wall.start == pytest.approx((0.0, 1.0)) and wall.end == pytest.approx((0.8, 1.0))
    assert [(s.first, s.last) for s in lines] == [(0, 8), (9, 11)]

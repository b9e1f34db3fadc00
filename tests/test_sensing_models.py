"""Sensor models: deterministic behaviour, limits, failure modes and noise statistics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.sensing import correlation, encoder
from ib2c.library.sensing.inertial import STANDARD_GRAVITY, adxl202_acceleration, sagnac_phase
from ib2c.library.sensing.models import (
    AccelerometerModel,
    BumperModel,
    CompassModel,
    EncoderModel,
    ForceSensorModel,
    GyroModel,
    InclinometerModel,
    InfraredModel,
    LaserScannerModel,
    SonarModel,
    SwitchModel,
)

SAMPLES = 40_000
# Five standard errors: a correct model fails by chance with probability < 1e-6.
Z = 5.0


def assert_mean(values: np.ndarray, mean: float, sigma: float) -> None:
    assert abs(values.mean() - mean) < Z * sigma / math.sqrt(len(values))


def assert_std(values: np.ndarray, sigma: float) -> None:
    # The sample variance of a normal has relative standard error sqrt(2/n).
    assert abs(values.var(ddof=1) / sigma**2 - 1.0) < Z * math.sqrt(2.0 / len(values))


def test_laser_noise_statistics_and_limits() -> None:
    rng = np.random.default_rng(11)
    model = LaserScannerModel(max_range=8.0, min_range=0.05, sigma=0.01, resolution=0.0,
                              bias=0.015)
    readings = model.measure(np.full(SAMPLES, 3.0), rng)
    assert_mean(readings, 3.015, 0.01)
    assert_std(readings, 0.01)
    edge = model.measure(np.array([np.inf, np.nan, 8.0, 20.0, 0.0, 0.01]), rng)
    assert edge[:4].tolist() == [8.0] * 4
    assert np.all(edge[4:] >= 0.05) and np.all(edge[4:] < 0.2)


def test_laser_quantisation_and_preallocated_output() -> None:
    model = LaserScannerModel(sigma=0.0, resolution=0.01)
    out = np.empty(4)
    result = model.measure(np.array([1.004, 1.006, 2.5149, 7.999]), None, out=out)
    assert result is out
    assert out == pytest.approx([1.0, 1.01, 2.51, 8.0], abs=1e-12)


def test_sonar_specular_miss_range_limits_and_crosstalk() -> None:
    sonar = SonarModel(min_range=0.2, max_range=10.5, specular_angle=math.radians(25.0))
    assert sonar.measure(2.0, math.radians(24.0), None) == pytest.approx(2.0)
    assert sonar.measure(2.0, math.radians(26.0), None) == 10.5
    assert sonar.measure(2.0, math.radians(-26.0), None) == 10.5
    assert sonar.measure(12.0, 0.0, None) == 10.5
    assert sonar.measure(0.05, 0.0, None) == 0.2
    assert sonar.measure(5.0, 0.0, None, foreign_echo_range=2.5) == 2.5
    assert sonar.measure(2.0, 0.0, None, foreign_echo_range=2.5) == pytest.approx(2.0)
    assert sonar.in_beam(math.radians(15.0)) and not sonar.in_beam(math.radians(15.1))
    rays = sonar.ray_angles(7)
    assert rays[0] == pytest.approx(-math.radians(15.0)) and rays[-1] == pytest.approx(
        math.radians(15.0))


def test_sonar_temperature_scales_the_range() -> None:
    # Air at 0 °C: c = 331.3 m/s; the sensor assumes 20 °C, c = 343.42 m/s.
    sonar = SonarModel(assumed_temperature=20.0, air_temperature=0.0)
    tof = 2.0 * 4.0 / 331.3
    assert sonar.measure(4.0, 0.0, None) == pytest.approx(343.42 * tof / 2.0, rel=1e-12)


def test_sonar_noise_statistics() -> None:
    rng = np.random.default_rng(5)
    sonar = SonarModel(sigma=0.01, relative_sigma=0.01)
    readings = np.array([sonar.measure(3.0, 0.0, rng) for _ in range(20_000)])
    sigma = math.hypot(0.01, 0.03)
    assert_mean(readings, 3.0, sigma)
    assert_std(readings, sigma)


def test_sonar_random_crosstalk_rate() -> None:
    rng = np.random.default_rng(8)
    sonar = SonarModel(crosstalk_probability=0.2)
    readings = np.array([sonar.measure(9.0, 0.0, rng) for _ in range(20_000)])
    shortened = np.mean(readings < 9.0)
    # A foreign echo shortens the reading when it falls in [0.2, 9.0) of [0.2, 10.5].
    expected = 0.2 * (9.0 - 0.2) / (10.5 - 0.2)
    assert abs(shortened - expected) < Z * math.sqrt(expected * (1 - expected) / 20_000)


def test_infrared_limits_and_near_range_fold() -> None:
    ir = InfraredModel(min_range=0.08, max_range=0.8, focal_length=0.01, baseline=0.02)
    assert ir.measure(0.4, None) == pytest.approx(0.4)
    assert ir.measure(0.9, None) == 0.8
    assert ir.measure(math.inf, None) == 0.8
    # Spot 1/d mirrored about 1/min_range: 1/d' = 2/0.08 − 1/0.05 = 5 → d' = 0.2 m.
    assert ir.measure(0.05, None) == pytest.approx(0.2)
    assert ir.measure(0.02, None) == 0.8  # folded beyond the detector
    # The near range is ambiguous: 0.05 m and 0.2 m read the same.
    assert ir.measure(0.05, None) == pytest.approx(ir.measure(0.2, None))


def test_infrared_noise_grows_with_the_square_of_range() -> None:
    rng = np.random.default_rng(9)
    ir = InfraredModel(spot_sigma=1e-6)
    readings = np.array([ir.measure(0.5, rng) for _ in range(20_000)])
    sigma = 0.5**2 * 1e-6 / (0.01 * 0.02)
    assert_std(readings, sigma)
    assert ir.range_sigma(0.5) == pytest.approx(sigma)


def test_gyro_bias_random_walk_statistics() -> None:
    rng = np.random.default_rng(21)
    runs, steps, dt = 2000, 100, 0.01
    drift = 0.02
    final = np.empty(runs)
    gyro = GyroModel(bias=0.0, bias_drift=drift, noise=0.0)
    for i in range(runs):
        gyro.reset()
        for _ in range(steps):
            gyro.measure(0.0, dt, rng)
        final[i] = gyro.bias
    assert_mean(final, 0.0, drift * math.sqrt(steps * dt))
    assert_std(final, drift * math.sqrt(steps * dt))


def test_gyro_noise_scale_factor_and_saturation() -> None:
    rng = np.random.default_rng(4)
    gyro = GyroModel(bias=np.array([0.01, -0.02, 0.0]), noise=0.05, scale_factor=0.02,
                     max_rate=math.radians(150.0))
    readings = np.array([gyro.measure(np.array([1.0, 0.0, -1.0]), 0.01, rng)
                         for _ in range(SAMPLES)])
    assert_mean(readings[:, 0], 1.02 + 0.01, 0.05)
    assert_mean(readings[:, 1], -0.02, 0.05)
    assert_std(readings[:, 2], 0.05)
    assert GyroModel(max_rate=2.0).measure(5.0, 0.01, None) == 2.0


def test_gyro_constant_bias_heading_drift() -> None:
    # Catalogue S6: 0.01 °/s integrated over 60 s is 0.6°.
    gyro = GyroModel(bias=math.radians(0.01))
    readings = [gyro.measure(0.0, 0.1, None) for _ in range(601)]
    heading = sum(0.05 * (a + b) for a, b in zip(readings, readings[1:], strict=False))
    assert math.degrees(heading) == pytest.approx(0.6, rel=1e-12)


def test_accelerometer_statistics_and_range() -> None:
    rng = np.random.default_rng(2)
    acc = AccelerometerModel(bias=0.1, noise=0.2, scale_factor=-0.01,
                             max_acceleration=2 * STANDARD_GRAVITY, resolution=0.0)
    readings = np.array([acc.measure(3.0, 0.01, rng) for _ in range(SAMPLES)])
    assert_mean(readings, 0.99 * 3.0 + 0.1, 0.2)
    assert_std(readings, 0.2)
    assert acc.measure(100.0, 0.01, rng) == 2 * STANDARD_GRAVITY
    quantised = AccelerometerModel(resolution=0.02 * STANDARD_GRAVITY)
    assert quantised.measure(0.029 * STANDARD_GRAVITY, 0.01, None) == pytest.approx(
        0.02 * STANDARD_GRAVITY)


def test_compass_declination_disturbance_and_noise() -> None:
    compass = CompassModel(declination=math.radians(3.0))
    for heading in np.linspace(-3.0, 3.0, 13):
        assert compass.measure(float(heading), None) == pytest.approx(float(heading), abs=1e-12)
    magnetic = CompassModel(declination=math.radians(3.0), report_true_north=False)
    assert magnetic.measure(0.5, None) == pytest.approx(0.5 + math.radians(3.0), abs=1e-12)
    # A disturbance equal to the Earth field, pointing west, turns the field by 45°.
    disturbed = CompassModel(field_strength=20e-6)
    got = disturbed.measure(0.0, None, disturbance=(0.0, 20e-6))
    assert got == pytest.approx(-math.pi / 4, abs=1e-12)
    rng = np.random.default_rng(6)
    noisy = CompassModel(field_noise=0.2e-6)
    readings = np.array([noisy.measure(1.0, rng) for _ in range(20_000)])
    # Small-angle: heading noise ≈ field noise / field strength.
    assert_std(readings - 1.0, 0.01)


def test_inclinometer_and_tactile_models() -> None:
    rng = np.random.default_rng(7)
    model = InclinometerModel(sigma=0.01)
    readings = np.array([model.measure(0.1, -0.2, rng) for _ in range(20_000)])
    assert_mean(readings[:, 0], 0.1, 0.01)
    assert_std(readings[:, 1], 0.01)
    bumper = BumperModel(release_cycles=2)
    assert [bumper.measure(c) for c in (False, True, False, False, False)] == [
        0.0, 1.0, 1.0, 1.0, 0.0]
    assert SwitchModel(3.0).measure(2.9) == 0.0 and SwitchModel(3.0).measure(3.0) == 1.0
    force = ForceSensorModel(max_force=150.0, resolution=1.0)
    assert force.measure(-200.0, None) == -150.0 and force.measure(12.6, None) == 13.0


def test_encoder_model_counts_and_lost_ticks() -> None:
    enc = EncoderModel(ticks_per_revolution=2048, offset=0.5)
    assert enc.measure(0.5) == 0
    assert enc.measure(0.5 + 2 * math.pi * 3.25) == 3 * 2048 + 512
    rng = np.random.default_rng(12)
    lossy = EncoderModel(ticks_per_revolution=1000, missed_tick_probability=0.01)
    count = 0
    for k in range(1, 201):
        count = lossy.measure(2 * math.pi * k, rng)
    ideal = 200 * 1000
    lost = ideal - count
    sd = math.sqrt(ideal * 0.01 * 0.99)
    assert abs(lost - 0.01 * ideal) < Z * sd


def test_quadrature_channels_are_a_quarter_period_apart() -> None:
    # Erratum 8: the grids are offset by (n + 1/4) grid constants, i.e. 90° out of phase.
    # B leads A by exactly one step of four; an offset of (n+1)/4 = 1/2 for n = 1 would make
    # B the inverse of A and the direction unobservable.
    states = [encoder.quadrature_state(k) for k in range(8)]
    a = [s[0] for s in states]
    b = [s[1] for s in states]
    assert b[:-1] == a[1:]
    assert a != [1 - v for v in b]
    count = 0
    for previous, current in zip(states, states[1:], strict=False):
        count += encoder.quadrature_step(previous, current)
    assert count == 7
    backward = zip(states[1:], states, strict=False)
    assert sum(encoder.quadrature_step(later, earlier) for later, earlier in backward) == -7
    with pytest.raises(ValueError):
        encoder.quadrature_step((0, 0), (1, 1))


def test_adxl202_decoding_erratum() -> None:
    # Printed: A = ((T2/T1) − 0.5)/12.5 would give 0.01 g at 62.5 % duty; correct is 1 g.
    assert adxl202_acceleration(0.625, 1.0) == pytest.approx(1.0)
    assert adxl202_acceleration(0.375, 1.0) == pytest.approx(-1.0)
    printed = (1.0 / 0.625 - 0.5) / 12.5
    assert abs(adxl202_acceleration(0.625, 1.0) - printed) > 0.5


def test_sagnac_erratum() -> None:
    phase = sagnac_phase(math.radians(1.0), 1000.0, 0.1, 850e-9)
    printed = 2.0 * math.radians(1.0) * 1000.0 * 0.1 / (850e-9 * 299_792_458.0)
    assert phase == pytest.approx(math.pi * printed, rel=1e-14)
    assert printed == pytest.approx(0.013698, abs=1e-6)
    assert phase == pytest.approx(0.043035, abs=1e-6)


def test_correlation_ranging_separates_two_codes_and_signs() -> None:
    code = correlation.pseudo_random_code(9, seed=1)
    # Another sensor uses the reversed code (the m-sequence of the reciprocal polynomial).
    other = code[::-1].copy()
    # Periodic autocorrelation of an m-sequence: N at lag 0 and −1 elsewhere.
    spectrum = np.fft.fft(code)
    periodic = np.fft.ifft(spectrum * np.conj(spectrum)).real
    assert periodic[0] == pytest.approx(len(code))
    assert np.allclose(periodic[1:], -1.0)
    dt = 2e-5
    delay, foreign_delay = 180, 60
    received = np.zeros(len(code) + 400)
    received[delay: delay + len(code)] += 0.5 * code
    received[foreign_delay: foreign_delay + len(other)] += 1.0 * other
    rng = np.random.default_rng(1)
    received += 0.3 * rng.standard_normal(received.shape)
    assert correlation.echo_delay(code, received, dt) == pytest.approx(delay * dt)
    assert correlation.correlation_range(code, received, dt) == pytest.approx(
        330.0 * delay * dt / 2.0)
    # Erratum 19: with the book's P_xy(τ) = ∫x(t)y(t − τ)dt the echo peaks at τ = −τ0; the
    # library's c[m] = Σ x_j y_{j+m} peaks at +τ0.
    def book_correlation(tau: int) -> float:
        j = np.arange(len(code))
        valid = (j - tau >= 0) & (j - tau < len(received))
        return float(np.dot(code[valid], received[j[valid] - tau]))

    lags = list(range(-300, 301))
    book = [book_correlation(tau) for tau in lags]
    assert lags[int(np.argmax(book))] == -delay
    assert float(np.argmax(correlation.cross_correlation(code, received))) == delay

"""Accelerometer and gyro models with bias, bias drift, scale factor, noise and saturation.

Book §3.3: a reading is y = (1 + k)·x + b + n, where k is the scale-factor error, b the bias
and n white noise. The bias wanders as a random walk, b ← b + σ_b·√Δt·N(0, 1), so after time t
its spread is σ_b·√t; integrated into a heading (eq. 3.1) a constant bias of 0.01°/s drifts
0.6° in a minute. Conversions for the book's parts (ADXL202 PWM, Murata ENC-03J, Sagnac phase)
use the corrected formulas of the catalogue's errata.
"""

from __future__ import annotations

import math

import numpy as np

STANDARD_GRAVITY = 9.80665


class _DriftingSensor:
    """Shared state and arithmetic of the inertial models (one or several axes)."""

    def __init__(self, bias: float | np.ndarray, bias_drift: float, noise: float,
                 scale_factor: float, limit: float, resolution: float) -> None:
        if bias_drift < 0.0 or noise < 0.0 or limit <= 0.0 or resolution < 0.0:
            raise ValueError("bias_drift, noise and resolution must be non-negative, "
                             "the range positive")
        self.initial_bias = np.array(bias, dtype=float)
        self.bias_drift = float(bias_drift)
        self.noise = float(noise)
        self.scale_factor = float(scale_factor)
        self.limit = float(limit)
        self.resolution = float(resolution)
        self._bias = self.initial_bias.copy()
        self._draw = np.zeros(self.initial_bias.shape)
        self._reading = np.zeros(self.initial_bias.shape)

    def reset(self) -> None:
        """Return the bias to its initial value."""
        self._bias[...] = self.initial_bias

    @property
    def bias(self) -> float | np.ndarray:
        """The current bias (a copy) [sensor unit]."""
        return float(self._bias) if self._bias.ndim == 0 else self._bias.copy()

    def _sense(self, truth: float | np.ndarray, dt: float,
               rng: np.random.Generator | None) -> float | np.ndarray:
        if self.bias_drift > 0.0 or self.noise > 0.0:
            if rng is None:
                raise ValueError("a random generator is needed when bias_drift or noise > 0")
        if rng is not None and self.bias_drift > 0.0:
            self._draw[...] = rng.standard_normal(self._draw.shape)
            self._bias += self.bias_drift * math.sqrt(dt) * self._draw
        reading = self._reading
        np.multiply(1.0 + self.scale_factor, truth, out=reading)
        reading += self._bias
        if rng is not None and self.noise > 0.0:
            self._draw[...] = rng.standard_normal(self._draw.shape)
            reading += self.noise * self._draw
        np.clip(reading, -self.limit, self.limit, out=reading)
        if self.resolution > 0.0:
            np.divide(reading, self.resolution, out=reading)
            np.round(reading, out=reading)
            reading *= self.resolution
        return float(reading) if reading.ndim == 0 else reading.copy()


class GyroModel(_DriftingSensor):
    """A turning-rate sensor: ω̃ = (1 + k)·ω + b + n, b a random walk, saturated at ±max_rate.

    The axis count follows the shape of `bias` (a float for one axis, three values for a triad).

    Attributes:
        initial_bias: bias at start and after `reset()` [rad/s].
        bias_drift: random-walk intensity of the bias [rad/s/√s].
        noise: standard deviation of the white noise per sample [rad/s].
        scale_factor: relative scale-factor error k [1].
        limit: measuring range ±max_rate [rad/s].
        resolution: quantisation step [rad/s]; 0 disables it.

    >>> gyro = GyroModel(bias=math.radians(0.01), bias_drift=0.0, noise=0.0)
    >>> heading = sum(gyro.measure(0.0, 1.0, None) for _ in range(60))
    >>> round(math.degrees(heading), 9)
    0.6
    """

    def __init__(self, bias: float | np.ndarray = 0.0, bias_drift: float = 0.0,
                 noise: float = 0.0, scale_factor: float = 0.0,
                 max_rate: float = math.radians(300.0), resolution: float = 0.0) -> None:
        super().__init__(bias, bias_drift, noise, scale_factor, max_rate, resolution)

    def measure(self, true_rate: float | np.ndarray, dt: float,
                rng: np.random.Generator | None) -> float | np.ndarray:
        """Advance the bias by `dt` and return the rate reading.

        Args:
            true_rate: true turning rate(s) [rad/s].
            dt: time since the previous sample [s].
            rng: random source; may be None without drift and noise.

        Returns:
            The measured rate(s) [rad/s].

        >>> GyroModel(scale_factor=0.01).measure(1.0, 0.01, None)
        1.01
        """
        return self._sense(true_rate, dt, rng)


class AccelerometerModel(_DriftingSensor):
    """An accelerometer: ã = (1 + k)·f + b + n on the specific force f, saturated at ±max.

    Attributes:
        initial_bias: bias at start and after `reset()` [m/s²].
        bias_drift: random-walk intensity of the bias [m/s²/√s].
        noise: standard deviation of the white noise per sample [m/s²].
        scale_factor: relative scale-factor error k [1].
        limit: measuring range [m/s²] (ADXL202: ±2 g).
        resolution: quantisation step [m/s²]; 0 disables it.

    >>> acc = AccelerometerModel(bias=np.zeros(3), max_acceleration=2 * STANDARD_GRAVITY)
    >>> acc.measure(np.array([0.0, 0.0, 30.0]), 0.01, None).tolist()
    [0.0, 0.0, 19.6133]
    """

    def __init__(self, bias: float | np.ndarray = 0.0, bias_drift: float = 0.0,
                 noise: float = 0.0, scale_factor: float = 0.0,
                 max_acceleration: float = 5.0 * STANDARD_GRAVITY,
                 resolution: float = 0.0) -> None:
        super().__init__(bias, bias_drift, noise, scale_factor, max_acceleration, resolution)

    def measure(self, true_specific_force: float | np.ndarray, dt: float,
                rng: np.random.Generator | None) -> float | np.ndarray:
        """Advance the bias by `dt` and return the acceleration reading.

        Args:
            true_specific_force: specific force (acceleration minus gravity, so +g upward at
                rest) per axis [m/s²].
            dt: time since the previous sample [s].
            rng: random source; may be None without drift and noise.

        Returns:
            The measured specific force [m/s²].

        >>> AccelerometerModel(bias=0.1).measure(1.0, 0.01, None)
        1.1
        """
        return self._sense(true_specific_force, dt, rng)


def adxl202_acceleration(high_time: float, period: float) -> float:
    """Acceleration from the ADXL202 duty cycle (corrected decoding, erratum 6).

    0 g is 50 % duty and each g changes the duty by 12.5 %; the book's printed
    ((T₂/T₁) − 0.5)/12.5 mixes a fraction with a percentage.

    Args:
        high_time: T₁, high time of the PWM output [s].
        period: T₂, PWM period [s].

    Returns:
        Acceleration [g].

    >>> adxl202_acceleration(0.625e-3, 1e-3), round(adxl202_acceleration(0.55e-3, 1e-3), 12)
    (1.0, 0.4)
    """
    return (high_time / period - 0.5) / 0.125


def murata_rate(voltage: float, zero_rate_voltage: float = 1.35,
                scale_factor: float = 0.67e-3) -> float:
    """Turning rate of a Murata ENC-03J from its output voltage.

    Args:
        voltage: sensor output [V].
        zero_rate_voltage: output at rest [V].
        scale_factor: sensitivity [V/(°/s)].

    Returns:
        Rate [rad/s].

    >>> round(math.degrees(murata_rate(1.417)), 9)
    100.0
    """
    return math.radians((voltage - zero_rate_voltage) / scale_factor)


def sagnac_phase(rate: float, fiber_length: float, coil_diameter: float, wavelength: float,
                 light_speed: float = 299_792_458.0) -> float:
    """Sagnac phase shift of a fiber-optic gyro, Δφ = 2π·L·D·Ω/(λ·c) (erratum 7: the book drops π).

    Args:
        rate: turning rate Ω [rad/s].
        fiber_length: L [m].
        coil_diameter: D [m].
        wavelength: λ [m].
        light_speed: c [m/s].

    Returns:
        Phase shift [rad].

    >>> round(sagnac_phase(math.radians(1.0), 1000.0, 0.1, 850e-9), 6)
    0.043035
    """
    return 2.0 * math.pi * fiber_length * coil_diameter * rate / (wavelength * light_speed)

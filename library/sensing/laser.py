"""Laser scanner range model, Sick PLS/LMS200 type (book §3.4.4).

Pulse time of flight R = c·t/2; a 180° field sampled every 0.5° (361 beams) with 10 mm
resolution, ±15 mm systematic and 5 mm (1σ) statistical error. Beam i points at
φ_i = −90° + i·Δφ from the robot's x axis. A beam that hits nothing within range reports the
maximum range, as the real scanner does.
"""

from __future__ import annotations

import math

import numpy as np

SPEED_OF_LIGHT = 299_792_458.0


def range_from_pulse_time(time_of_flight: float, speed: float = SPEED_OF_LIGHT) -> float:
    """Range from a light pulse's round-trip time, R = c·t/2.

    Args:
        time_of_flight: round-trip time [s].
        speed: propagation speed [m/s].

    Returns:
        The range [m].

    >>> round(range_from_pulse_time(1e-9), 6)
    0.149896
    """
    return 0.5 * speed * time_of_flight


def beam_angles(count: int = 361, field_of_view: float = math.pi) -> np.ndarray:
    """Beam directions of a scan, symmetric about the robot's x axis.

    Args:
        count: number of beams (361 for 0.5° over 180°).
        field_of_view: angle between the first and the last beam [rad].

    Returns:
        φ_i = −fov/2 + i·fov/(count − 1) [rad], first beam to the right.

    >>> np.degrees(beam_angles(5)).tolist()
    [-90.0, -45.0, 0.0, 45.0, 90.0]
    """
    if count < 2:
        raise ValueError("a scan needs at least two beams")
    return np.linspace(-0.5 * field_of_view, 0.5 * field_of_view, count)


def scan_to_points(ranges: np.ndarray, angles: np.ndarray,
                   out: np.ndarray | None = None) -> np.ndarray:
    """Cartesian points of a scan in the sensor frame (x forward, y left).

    Args:
        ranges: measured ranges r_i [m].
        angles: beam angles φ_i [rad].
        out: optional preallocated (n, 2) array to fill.

    Returns:
        Rows (r_i cos φ_i, r_i sin φ_i) [m].

    >>> scan_to_points(np.array([1.0, 2.0]), np.array([0.0, math.pi / 2])).round(12).tolist()
    [[1.0, 0.0], [0.0, 2.0]]
    """
    points = np.empty((len(ranges), 2)) if out is None else out
    np.multiply(ranges, np.cos(angles), out=points[:, 0])
    np.multiply(ranges, np.sin(angles), out=points[:, 1])
    return points


class LaserScannerModel:
    """Range readings of a scanning laser for many beams at once.

    r = quantise(r_true + bias + N(0, σ²)), limited to [min_range, max_range]; beams with no
    target (r_true ≥ max_range, inf or NaN) read max_range; targets nearer than min_range read
    min_range (the scanner saturates rather than pretending the space is free).

    Attributes:
        max_range: farthest range, also reported on a miss [m].
        min_range: nearest range [m].
        sigma: standard deviation of the statistical error [m].
        resolution: quantisation step of the reading [m]; 0 disables it.
        bias: systematic error added to every beam [m].

    >>> scanner = LaserScannerModel(max_range=8.0, min_range=0.05, sigma=0.0, resolution=0.01)
    >>> scanner.measure(np.array([1.234, np.inf, 0.01, 9.0]), None).tolist()
    [1.23, 8.0, 0.05, 8.0]
    """

    def __init__(self, max_range: float = 8.0, min_range: float = 0.05, sigma: float = 0.005,
                 resolution: float = 0.01, bias: float = 0.0) -> None:
        if not 0.0 <= min_range < max_range:
            raise ValueError("need 0 <= min_range < max_range")
        if sigma < 0.0 or resolution < 0.0:
            raise ValueError("sigma and resolution must be non-negative")
        self.max_range = float(max_range)
        self.min_range = float(min_range)
        self.sigma = float(sigma)
        self.resolution = float(resolution)
        self.bias = float(bias)
        self._noise = np.empty(0)
        self._miss = np.empty(0, dtype=bool)

    def _buffers(self, count: int) -> None:
        if self._noise.shape != (count,):
            self._noise = np.empty(count)
            self._miss = np.empty(count, dtype=bool)

    def measure(self, true_ranges: np.ndarray, rng: np.random.Generator | None,
                out: np.ndarray | None = None) -> np.ndarray:
        """Readings for one scan.

        Args:
            true_ranges: distance to the first surface along each beam, inf for none [m].
            rng: random source; may be None when `sigma` is 0.
            out: optional preallocated output of the same length (no allocation per scan).

        Returns:
            The readings [m], the same array as `out` when given.

        >>> scanner = LaserScannerModel(sigma=0.01, resolution=0.0)
        >>> r = scanner.measure(np.full(20000, 4.0), np.random.default_rng(1))
        >>> bool(abs(r.mean() - 4.0) < 1e-3), bool(abs(r.std() - 0.01) < 1e-3)
        (True, True)
        """
        truth = np.asarray(true_ranges, dtype=float).reshape(-1)
        count = truth.shape[0]
        self._buffers(count)
        reading = np.empty(count) if out is None else out
        miss = self._miss
        # NaN compares false, so it lands among the misses.
        np.less(truth, self.max_range, out=miss)
        np.logical_not(miss, out=miss)
        np.add(truth, self.bias, out=reading)
        reading[miss] = self.max_range
        if self.sigma > 0.0:
            if rng is None:
                raise ValueError("a random generator is needed when sigma > 0")
            rng.standard_normal(out=self._noise)
            self._noise *= self.sigma
            reading += self._noise
        if self.resolution > 0.0:
            reading /= self.resolution
            np.round(reading, out=reading)
            reading *= self.resolution
        np.clip(reading, self.min_range, self.max_range, out=reading)
        reading[miss] = self.max_range
        return reading

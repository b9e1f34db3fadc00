"""Correlation ranging with pseudo-random codes (book §3.4.3, eqs. 3.5–3.12, corrected).

A sensor emits a maximal-length binary sequence; the echo is the code delayed by the round
trip. The discrete cross-correlation c[m] = Σ_j x_j·y_{j+m}, computed as
IFFT(conj(FFT(x))·FFT(y)) with zero padding against circular wrap-around (the book's printed
signs and normalisations are inconsistent, erratum 19), peaks at the echo delay. Codes of
different sensors barely correlate, so simultaneous firing no longer causes crosstalk.
"""

from __future__ import annotations

import numpy as np

from ib2c.library.sensing.ultrasonic import BOOK_SPEED_OF_SOUND

# Feedback taps (1-based register stages) of primitive polynomials, one per register length.
_PRIMITIVE_TAPS: dict[int, tuple[int, ...]] = {
    3: (3, 2), 4: (4, 3), 5: (5, 3), 6: (6, 5), 7: (7, 6), 8: (8, 6, 5, 4), 9: (9, 5),
    10: (10, 7), 11: (11, 9), 12: (12, 11, 10, 4), 13: (13, 12, 11, 8), 14: (14, 13, 12, 2),
    15: (15, 14), 16: (16, 15, 13, 4),
}


def pseudo_random_code(register_length: int, seed: int = 1) -> np.ndarray:
    """A maximal-length sequence (m-sequence) of ±1 chips from a Fibonacci LFSR.

    Args:
        register_length: shift-register length n (3–16); the code has 2ⁿ − 1 chips.
        seed: non-zero initial register state, selecting the code's phase.

    Returns:
        The chips as a float array of +1 and −1.

    >>> pseudo_random_code(3).tolist()
    [1.0, -1.0, -1.0, 1.0, -1.0, 1.0, 1.0]
    """
    taps = _PRIMITIVE_TAPS.get(register_length)
    if taps is None:
        raise ValueError(f"register_length must be one of {sorted(_PRIMITIVE_TAPS)}")
    state = seed & ((1 << register_length) - 1)
    if state == 0:
        raise ValueError("seed must have a non-zero low register_length bits")
    length = (1 << register_length) - 1
    chips = np.empty(length)
    for i in range(length):
        bit = state & 1
        chips[i] = 1.0 if bit else -1.0
        feedback = 0
        for tap in taps:
            feedback ^= (state >> (register_length - tap)) & 1
        state = (state >> 1) | (feedback << (register_length - 1))
    return chips


def cross_correlation(emitted: np.ndarray, received: np.ndarray) -> np.ndarray:
    """Linear cross-correlation c[m] = Σ_j x_j·y_{j+m} for lags m = 0 … len(received) − 1.

    Args:
        emitted: the code x as sampled [signal unit].
        received: the received signal y, at least as long as the code [signal unit].

    Returns:
        c[m] for non-negative lags [signal unit²].

    >>> cross_correlation(np.array([1.0, -1.0]), np.array([0.0, 1.0, -1.0, 0.0])).round(9) + 0.0
    array([-1.,  2., -1.,  0.])
    """
    size = len(emitted) + len(received)
    fft_size = 1 << (size - 1).bit_length()
    spectrum = np.conj(np.fft.rfft(emitted, fft_size)) * np.fft.rfft(received, fft_size)
    return np.fft.irfft(spectrum, fft_size)[: len(received)]


def echo_delay(emitted: np.ndarray, received: np.ndarray, sample_period: float) -> float:
    """Round-trip delay of the strongest echo of `emitted` in `received`.

    Args:
        emitted: the code as sampled.
        received: the received signal, sampled with the same period.
        sample_period: Δt [s].

    Returns:
        τ̂ = argmax_m c[m]·Δt [s].

    >>> code = pseudo_random_code(5)
    >>> echo = np.concatenate([np.zeros(7), 0.3 * code, np.zeros(10)])
    >>> round(echo_delay(code, echo, 1e-4), 12)
    0.0007
    """
    return float(np.argmax(cross_correlation(emitted, received))) * sample_period


def correlation_range(emitted: np.ndarray, received: np.ndarray, sample_period: float,
                      speed: float = BOOK_SPEED_OF_SOUND) -> float:
    """Range of the strongest echo, c·τ̂/2.

    Args:
        emitted: the code as sampled.
        received: the received signal, sampled with the same period.
        sample_period: Δt [s].
        speed: propagation speed [m/s].

    Returns:
        The range [m].

    >>> code = pseudo_random_code(6)
    >>> echo = np.concatenate([np.zeros(100), code, np.zeros(5)])
    >>> round(correlation_range(code, echo, 1e-4), 9)
    1.65
    """
    return 0.5 * speed * echo_delay(emitted, received, sample_period)

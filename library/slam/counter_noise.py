"""Counter-based random numbers: the same draws in Python and C++ from (seed, step, particle, k).

A draw is a pure function of its counters, not of a generator's history, so a particle filter
vectorised in numpy and a loop in C++ (`ib2c/skills/fastslam.hpp`) sample identical noise:

    h = s(s(s(s(seed) ⊕ step) ⊕ particle) ⊕ k),    s = the splitmix64 finaliser,
    u = (⌊h / 2¹¹⌋ + ½) · 2⁻⁵³ ∈ (0, 1),
    (n, n') = sqrt(−2 ln u(k = 2j)) · (cos, sin)(2π u(k = 2j + 1))   (Box–Muller, pair j).

All arithmetic is on uint64 and wraps modulo 2⁶⁴, as C++'s unsigned arithmetic does.

>>> int(splitmix64(np.zeros(1, dtype=np.uint64))[0]) == 0xE220A8397B1DCDAF
True
>>> u = counter_uniform(7, 3, np.arange(4, dtype=np.uint64), 0)
>>> bool(np.all((u > 0.0) & (u < 1.0)))
True

The integer forms of one particle's draws (`splitmix64_int`, `counter_uniform_of`) live in
the numpy-free `counter_draws` and are re-exported here; they give the arrays' numbers:

>>> counter_uniform_of(7, 3, 2, 0) == float(u[2])
True
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.typing import NDArray

from ib2c.library.slam.counter_draws import MASK as MASK
from ib2c.library.slam.counter_draws import UNIT as UNIT
from ib2c.library.slam.counter_draws import counter_uniform_of as counter_uniform_of
from ib2c.library.slam.counter_draws import splitmix64_int as splitmix64_int
from ib2c.library.slam.counter_draws import stream_key_int

GOLDEN_GAMMA = np.uint64(0x9E3779B97F4A7C15)
"""The splitmix64 increment, 2⁶⁴/φ rounded to odd [1]."""
_MIX_1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX_2 = np.uint64(0x94D049BB133111EB)
_SHIFTS = (np.uint64(30), np.uint64(27), np.uint64(31), np.uint64(11))
# 0-d arrays: numpy converts a scalar operand on every call, a 0-d array it takes as is
_GAMMA, _MIX = np.array(GOLDEN_GAMMA), (np.array(_MIX_1), np.array(_MIX_2))
_SHIFT = tuple(np.array(shift) for shift in _SHIFTS)
_HALF, _UNIT = np.array(0.5), np.array(UNIT)
_MINUS_TWO, _TWO_PI = np.array(-2.0), np.array(2.0 * math.pi)
xor, shift_right, multiply = np.bitwise_xor, np.right_shift, np.multiply


def splitmix64(values: NDArray[np.uint64], out: NDArray[np.uint64] | None = None,
               work: NDArray[np.uint64] | None = None) -> NDArray[np.uint64]:
    """The splitmix64 finaliser of every element, modulo 2⁶⁴.

    Args:
        values: uint64 inputs.
        out: where to write the result (may be `values`); a new array when None.
        work: scratch of the same shape; a new array when None.

    Returns:
        `out`, the mixed values.

    >>> hex(int(splitmix64(np.array([1], dtype=np.uint64))[0]))
    '0x910a2dec89025cc1'
    """
    if out is None:
        out = np.empty_like(values)
    if work is None:
        work = np.empty_like(values)
    np.add(values, _GAMMA, out)
    shift_right(out, _SHIFT[0], work)
    xor(out, work, out)
    multiply(out, _MIX[0], out)
    shift_right(out, _SHIFT[1], work)
    xor(out, work, out)
    multiply(out, _MIX[1], out)
    shift_right(out, _SHIFT[2], work)
    xor(out, work, out)
    return out


def stream_key(seed: int, step: int) -> np.uint64:
    """s(s(seed) ⊕ step), the part of the hash shared by every particle of one step."""
    return np.uint64(stream_key_int(seed, step))


@functools.lru_cache(maxsize=8)
def _stream_key_array(seed: int, step: int) -> NDArray[np.uint64]:
    """stream_key as a read-only 0-d array, remembered."""
    key = np.array(stream_key_int(seed, step), dtype=np.uint64)
    key.flags.writeable = False
    return key


@functools.lru_cache(maxsize=8)
def _pair_counters(j: int) -> tuple[NDArray[np.uint64], NDArray[np.uint64]]:
    """The counters k = 2j and 2j + 1 of normal pair j as read-only 0-d arrays."""
    counters = (np.array(2 * j, dtype=np.uint64), np.array(2 * j + 1, dtype=np.uint64))
    for counter in counters:
        counter.flags.writeable = False
    return counters


def counter_uniform(seed: int, step: int, particles: NDArray[np.uint64], k: int,
                    out: NDArray[np.float64] | None = None,
                    work: NDArray[np.uint64] | None = None,
                    spare: NDArray[np.uint64] | None = None) -> NDArray[np.float64]:
    """Uniform draws u ∈ (0, 1) for the counters (seed, step, particle, k) of every particle.

    Args:
        seed: the filter's seed.
        step: the step counter.
        particles: particle indices, uint64.
        k: which draw of the particle in this step.
        out: where to write the draws; new when None.
        work: uint64 scratch shaped like `particles`; new when None.
        spare: second uint64 scratch; new when None.

    Returns:
        `out`, one draw per particle [1].
    """
    if out is None:
        out = np.empty(particles.shape)
    if work is None:
        work = np.empty_like(particles)
    if spare is None:
        spare = np.empty_like(particles)
    np.bitwise_xor(particles, stream_key(seed, step), out=work)
    splitmix64(work, out=work, work=spare)
    np.bitwise_xor(work, np.uint64(k & MASK), out=work)
    splitmix64(work, out=work, work=spare)
    np.right_shift(work, _SHIFTS[3], out=work)
    np.copyto(out, work, casting="unsafe")  # exact: the values are below 2⁵³
    np.add(out, 0.5, out=out)
    np.multiply(out, UNIT, out=out)
    return out


def counter_normals(seed: int, step: int, particles: NDArray[np.uint64], j: int,
                    out: NDArray[np.float64] | None = None,
                    scratch: NDArray[np.float64] | None = None,
                    work: NDArray[np.uint64] | None = None,
                    spare: NDArray[np.uint64] | None = None) -> NDArray[np.float64]:
    """Normal pair j of every particle by Box–Muller from the uniforms k = 2j, 2j + 1.

    Both outputs of the transform are used: ρ·cos(2π u₂) and ρ·sin(2π u₂), ρ = sqrt(−2 ln u₁).
    The two uniforms of all particles are hashed as one (2, P) array, which halves the numpy
    calls of two `counter_uniform`s.

    Args:
        seed: the filter's seed.
        step: the step counter.
        particles: (P,) particle indices, uint64.
        j: which pair of the particle in this step.
        out: (2, P) where to write the draws, cosine row first; new when None.
        scratch: (P,) float scratch; new when None.
        work: (2, P) uint64 scratch; new when None.
        spare: (2, P) uint64 scratch; new when None.

    Returns:
        `out`, two independent N(0, 1) draws per particle [1].

    >>> a, b = counter_normals(1, 0, np.arange(20000, dtype=np.uint64), 0)
    >>> abs(float(a.mean())) < 0.03, abs(float(b.std()) - 1.0) < 0.03
    (True, True)
    >>> abs(float(np.corrcoef(a, b)[0, 1])) < 0.03
    True
    """
    shape = (2, *particles.shape)
    if out is None:
        out = np.empty(shape)
    if scratch is None:
        scratch = np.empty(particles.shape)
    if work is None:
        work = np.empty(shape, dtype=np.uint64)
    if spare is None:
        spare = np.empty(shape, dtype=np.uint64)
    return _box_muller(_stream_key_array(seed, step), particles, j, out, scratch, work, spare)


def counter_normals_of_steps(seed: int, first_step: int, particles: NDArray[np.uint64], j: int,
                             out: NDArray[np.float64], scratch: NDArray[np.float64],
                             work: NDArray[np.uint64], spare: NDArray[np.uint64],
                             keys: NDArray[np.uint64]) -> NDArray[np.float64]:
    """Normal pair j of every particle for S steps from `first_step` on, as `counter_normals`.

    A draw depends on its counters only, so the noise of coming steps can be drawn at once:
    one numpy call per operation for S steps instead of S calls.

    Args:
        seed: the filter's seed.
        first_step: the step counter of out[0].
        particles: (P,) particle indices, uint64.
        j: which pair of the particle in each step.
        out: (S, 2, P) where to write the draws; out[s] is `counter_normals` of step
            first_step + s.
        scratch: (S, P) float scratch.
        work: (S, 2, P) uint64 scratch.
        spare: (S, 2, P) uint64 scratch.
        keys: (S, 1) uint64 scratch for the stream keys of the steps.

    Returns:
        `out` [1].

    >>> particles = np.arange(5, dtype=np.uint64)
    >>> block = counter_normals_of_steps(3, 7, particles, 0, np.empty((4, 2, 5)),
    ...     np.empty((4, 5)), *np.empty((2, 4, 2, 5), dtype=np.uint64),
    ...     np.empty((4, 1), dtype=np.uint64))
    >>> bool(np.array_equal(block[2], counter_normals(3, 9, particles, 0)))
    True
    """
    for offset in range(len(keys)):
        keys[offset, 0] = stream_key_int(seed, first_step + offset)
    return _box_muller(keys, particles, j, out, scratch, work, spare)


def _box_muller(keys: NDArray[np.uint64], particles: NDArray[np.uint64], j: int,
                out: NDArray[np.float64], scratch: NDArray[np.float64],
                work: NDArray[np.uint64], spare: NDArray[np.uint64]) -> NDArray[np.float64]:
    """Normal pairs of the stream keys `keys` (0-d, or (S, 1) for S steps) into out (…, 2, P)."""
    base, base_spare = work[..., 0, :], spare[..., 0, :]
    even, odd = _pair_counters(j)
    xor(particles, keys, base)
    splitmix64(base, out=base, work=base_spare)
    xor(base, odd, work[..., 1, :])  # row 1 first: row 0 is `base`
    xor(base, even, base)
    splitmix64(work, out=work, work=spare)
    shift_right(work, _SHIFT[3], work)
    np.add(work, _HALF, out)  # the uint64 values below 2⁵³ convert exactly, as in C++
    multiply(out, _UNIT, out)
    first, angle = out[..., 0, :], out[..., 1, :]
    np.log(first, scratch)
    multiply(scratch, _MINUS_TWO, scratch)
    np.sqrt(scratch, scratch)  # ρ
    multiply(angle, _TWO_PI, angle)
    np.cos(angle, first)
    np.sin(angle, angle)
    multiply(first, scratch, first)
    multiply(angle, scratch, angle)
    return out

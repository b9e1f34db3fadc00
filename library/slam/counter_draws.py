"""The counter-based draws of `counter_noise` for one particle, on Python ints and floats.

The hash h = s(s(s(s(seed) ⊕ step) ⊕ particle) ⊕ k), s the splitmix64 finaliser, runs on
Python ints masked to 64 bits (C++'s unsigned arithmetic), the uniform and the normal pair
on doubles in the C++ header's order (`ib2c/skills/fastslam.hpp`, `normals_of_key`), its
sin/cos from `fastslam_trig`, so a particle filter on lists draws the C++ filter's noise to
the last bit. The module imports no numpy.

>>> splitmix64_int(0) == 0xE220A8397B1DCDAF
True
>>> 0.0 < uniform_of_key(stream_key_int(7, 3), 2, 0) < 1.0
True
"""

from __future__ import annotations

import functools
import math

from ib2c.library.slam.fastslam_trig import sin_cos

MASK = (1 << 64) - 1
UNIT = 2.0 ** -53
"""The spacing of the uniform draws [1]."""
TWO_PI = 2.0 * math.pi


def splitmix64_int(value: int) -> int:
    """The splitmix64 finaliser of one integer, modulo 2⁶⁴.

    >>> hex(splitmix64_int(1))
    '0x910a2dec89025cc1'
    """
    z = (value + 0x9E3779B97F4A7C15) & MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


@functools.lru_cache(maxsize=1024)
def stream_key_int(seed: int, step: int) -> int:
    """s(s(seed) ⊕ step), the part of the hash shared by every particle of one step.

    Remembered: the motion and the resampling of one filter step, and the next motion, hash
    the same (seed, step).
    """
    return splitmix64_int(splitmix64_int(seed & MASK) ^ (step & MASK))


def uniform_of_key(key: int, particle: int, k: int) -> float:
    """The uniform draw u ∈ (0, 1) of the counters (key = `stream_key_int`, particle, k)."""
    h = splitmix64_int(splitmix64_int(key ^ (particle & MASK)) ^ (k & MASK))
    return (float(h >> 11) + 0.5) * UNIT


def counter_uniform_of(seed: int, step: int, particle: int, k: int) -> float:
    """The uniform draw u ∈ (0, 1) of one particle's counters (seed, step, particle, k)."""
    return uniform_of_key(stream_key_int(seed, step), particle, k)


def normal_pair_of_key(key: int, particle: int, j: int) -> tuple[float, float]:
    """Normal pair j of (key = `stream_key_int`, particle) by Box–Muller, as in C++.

    Both outputs: ρ·cos(2π u₂) and ρ·sin(2π u₂), ρ = sqrt(−2 ln u₁), u₁ and u₂ the draws
    k = 2j and 2j + 1, whose hashes share the particle's s(key ⊕ particle).

    >>> first, second = normal_pair_of_key(stream_key_int(1, 0), 0, 0)
    >>> abs(first) < 10.0 and abs(second) < 10.0
    True
    """
    base = splitmix64_int(key ^ (particle & MASK))
    u1 = (float(splitmix64_int(base ^ (2 * j)) >> 11) + 0.5) * UNIT
    u2 = (float(splitmix64_int(base ^ (2 * j + 1)) >> 11) + 0.5) * UNIT
    radius = math.sqrt(math.log(u1) * -2.0)
    sine, cosine = sin_cos(u2 * TWO_PI)
    return cosine * radius, sine * radius

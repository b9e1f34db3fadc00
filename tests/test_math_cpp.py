"""ib2c/math.hpp agrees bit for bit with ib2c.library.mathfn on double arguments."""

from __future__ import annotations

import itertools
import math
import random
import struct

import pytest

from ib2c.library import mathfn
from tests.cpp_support import compile_cpp, have_compiler, run_numbers

pytestmark = pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")

# (name, arity) in the order of the C++ dispatch table below.
FUNCTIONS = [
    ("div", 2), ("power", 2), ("sqrt", 1), ("exp", 1), ("log", 1), ("sin", 1), ("cos", 1),
    ("tan", 1), ("atan2", 2), ("hypot", 2), ("floor", 1), ("ceil", 1), ("minimum", 2),
    ("maximum", 2), ("absolute", 1), ("clamp", 3), ("ramp", 3), ("sigmoid", 3),
    ("wrap_angle", 1),
]

PROGRAM_TEMPLATE = r"""
#include <cstdio>
#include <cstdlib>
#include <ib2c/math.hpp>

namespace m = ib2c::math;

static double call(int id, double a, double b, double c) {
  switch (id) {
%s
    default: return 0.0;
  }
}

int main() {
  char text[4][64];
  while (std::scanf("%%63s %%63s %%63s %%63s", text[0], text[1], text[2], text[3]) == 4) {
    double v[4];
    for (int i = 0; i < 4; ++i) v[i] = std::strtod(text[i], nullptr);
    std::printf("%%.17g\n", call(static_cast<int>(v[0]), v[1], v[2], v[3]));
  }
  return 0;
}
"""

FLOAT_PROGRAM = r"""
#include <cstdio>
#include <ib2c/math.hpp>

namespace m = ib2c::math;

int main() {
  float x = 0.0f;
  if (std::scanf("%f", &x) != 1) return 1;
  const float values[] = {
      m::div(x, 2.0f), m::power(x, 2.0f), m::sqrt(x), m::exp(x), m::log(x), m::sin(x),
      m::cos(x), m::tan(x), m::atan2(x, 1.0f), m::hypot(x, 1e30f), m::floor(x), m::ceil(x),
      m::minimum(x, 0.0f), m::maximum(x, 0.0f), m::absolute(x), m::clamp(x, 0.0f, 1.0f),
      m::ramp(x, 0.0f, 2.0f), m::sigmoid(x, 0.0f, 2.0f), m::wrap_angle(x), m::pi<float>()};
  for (float v : values) std::printf("%.17g ", static_cast<double>(v));
  std::printf("\n");
  return 0;
}
"""


def _argument_list(arity: int) -> str:
    return ", ".join("abc"[:arity])


def _program() -> str:
    cases = "\n".join(
        f"    case {i}: return m::{name}({_argument_list(arity)});"
        for i, (name, arity) in enumerate(FUNCTIONS)
    )
    return PROGRAM_TEMPLATE % cases


SPECIAL = [
    0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 2.0, -2.0, 3.0, -3.0, -8.0, 1.0 / 3.0, 0.1,
    math.inf, -math.inf, math.nan, 1e308, -1e308, 1.7976931348623157e308, 5e-324, -5e-324,
    2.2250738585072014e-308, 1e-300, 1e300, 1e-160, 1e160, 2.0**500, 2.0**-500, 2.0**52 + 0.5,
    math.pi, -math.pi, 2.0 * math.pi, 3.0 * math.pi, -3.0 * math.pi, 709.8, -745.2, 1e22,
    0.3, 0.65, 4.5, -4.5, 2.5, -2.5, 1e16,
]
# A smaller set for the three-argument functions, whose cube grows quickly.
TERNARY_SPECIAL = [
    0.0, -0.0, 1.0, -1.0, 0.5, 0.3, 0.65, math.inf, -math.inf, math.nan, 1e308, -1e308, 5e-324,
]


def _random_doubles(rng: random.Random, count: int) -> list[float]:
    values = []
    for _ in range(count):
        kind = rng.random()
        if kind < 0.4:
            values.append(rng.uniform(-10.0, 10.0))
        elif kind < 0.7:
            values.append(rng.uniform(-1.0, 1.0) * 10.0 ** rng.randint(-320, 308))
        else:
            # Raw bit patterns cover every exponent, subnormals, infinities and NaNs.
            values.append(struct.unpack("<d", struct.pack("<Q", rng.getrandbits(64)))[0])
    return values


def _cases() -> list[tuple[int, tuple[float, ...]]]:
    rng = random.Random(20240611)
    cases: list[tuple[int, tuple[float, ...]]] = []
    for fid, (_, arity) in enumerate(FUNCTIONS):
        pool = SPECIAL if arity < 3 else TERNARY_SPECIAL
        cases.extend((fid, args) for args in itertools.product(pool, repeat=arity))
        randoms = _random_doubles(rng, 300 * arity)
        cases.extend(
            (fid, tuple(randoms[i:i + arity])) for i in range(0, len(randoms), arity)
        )
        # Mix random values with special ones, so corners meet ordinary numbers.
        for _ in range(300):
            cases.append((fid, tuple(rng.choice([rng.choice(SPECIAL), rng.choice(randoms)])
                                     for _ in range(arity))))
    return cases


def _same_bits(x: float, y: float) -> bool:
    if math.isnan(x) and math.isnan(y):
        return True
    return struct.pack("<d", x) == struct.pack("<d", y)


def test_cpp_matches_python_bit_for_bit() -> None:
    exe = compile_cpp(_program())
    cases = _cases()
    rows = [[float(fid), *args, *([0.0] * (3 - len(args)))] for fid, args in cases]
    results = run_numbers(exe, rows)
    assert len(results) == len(cases)
    mismatches = []
    for (fid, args), row in zip(cases, results, strict=True):
        name = FUNCTIONS[fid][0]
        expected = getattr(mathfn, name)(*args)
        if not _same_bits(expected, row[0]):
            mismatches.append(f"{name}{args}: python {expected!r}, c++ {row[0]!r}")
    assert not mismatches, f"{len(mismatches)} mismatches, e.g.\n" + "\n".join(mismatches[:20])


def test_header_instantiates_for_float() -> None:
    exe = compile_cpp(FLOAT_PROGRAM)
    (row,) = run_numbers(exe, [0.5])
    assert len(row) == 20
    assert row[0] == 0.25
    assert row[1] == 0.25
    assert row[13] == 0.5  # maximum(0.5, 0)
    assert row[16] == 0.25  # ramp(0.5, 0, 2)
    assert row[19] == float(struct.unpack("<f", struct.pack("<f", math.pi))[0])
    # hypot(0.5, 1e30) must not overflow in float even though 1e30**2 would.
    assert row[9] == pytest.approx(1e30, rel=1e-6)

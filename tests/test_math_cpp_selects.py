"""The single-select forms of ib2c/math.hpp and the meta guards agree with the general ones.

Generated C++ calls `minimum_with_number`, `maximum_with_number`, `clamp_with_numbers` and
`unit_interval` where `ib2c.codegen.cpp_selects` proves their precondition; each must give
the bits `ib2c.library.mathfn` gives wherever that precondition holds, and the branchless meta
guards the bits of `ib2c.library.fusion.meta_value`. The expectations come from the Python
functions, the arguments from the special values of `tests.test_math_cpp` and random doubles.
"""

from __future__ import annotations

import itertools
import math
import random
from pathlib import Path

import numpy as np
import pytest

from ib2c.library import mathfn
from ib2c.library.fusion import meta_value
from tests.cpp_support import compile_cpp, have_compiler, run_numbers
from tests.test_math_cpp import SPECIAL, TERNARY_SPECIAL, _same_bits

pytestmark = pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")

PROGRAM = r"""
#include <cstdio>
#include <cstdlib>
#include <ib2c/meta.hpp>

namespace m = ib2c::math;

template <class T>
static T call(int id, T a, T b, T c) {
  switch (id) {
    case 0: return m::minimum_with_number(a, b);
    case 1: return m::maximum_with_number(a, b);
    case 2: return m::unit_interval(a);
    case 3: return m::clamp_with_numbers(a, b, c);
    case 4: return ib2c::meta_value(a);
    case 5: return ib2c::meta_nan(a);
    case 6: return m::minimum(a, b);
    case 7: return m::maximum(a, b);
    default: return T(0);
  }
}

#ifndef SCALAR
#define SCALAR double
#endif

int main() {
  char text[4][64];
  while (std::scanf("%63s %63s %63s %63s", text[0], text[1], text[2], text[3]) == 4) {
    double v[4];
    for (int i = 0; i < 4; ++i) v[i] = std::strtod(text[i], nullptr);
    using S = SCALAR;  // float arguments are given as floats, so the conversion is exact
    const S r = call<S>(static_cast<int>(v[0]), S(v[1]), S(v[2]), S(v[3]));
    std::printf("%.17g\n", static_cast<double>(r));
  }
  return 0;
}
"""


def _not(zero: float):
    """A test for a number that is not NaN and not the given signed zero."""
    def allowed(value: float) -> bool:
        return value == value and not (value == 0.0 and math.copysign(1.0, value)
                                       == math.copysign(1.0, zero))
    return allowed


def _float32(value: float) -> float:
    """`value` rounded to float (beyond float's range: an infinity)."""
    with np.errstate(over="ignore"):
        return float(np.float32(value))


def _cases(values: list[float], ternary: list[float]
           ) -> list[tuple[int, tuple[float, float, float], float]]:
    """(function id, arguments, expected) for every function where its precondition holds."""
    cases = []
    for a, b in itertools.product(values, repeat=2):
        if _not(-0.0)(b):
            cases.append((0, (a, b, 0.0), mathfn.minimum(a, b)))
        if _not(0.0)(b):
            cases.append((1, (a, b, 0.0), mathfn.maximum(a, b)))
        cases.append((6, (a, b, 0.0), mathfn.minimum(a, b)))
        cases.append((7, (a, b, 0.0), mathfn.maximum(a, b)))
    for a in values:
        cases.append((2, (a, 0.0, 0.0), mathfn.clamp(a, 0.0, 1.0)))
        cases.append((4, (a, 0.0, 0.0), meta_value(a)))
        if a != a or 0.0 <= a <= 1.0:
            cases.append((5, (a, 0.0, 0.0), meta_value(a)))
    for x, lo, hi in itertools.product(ternary, repeat=3):
        if _not(0.0)(lo) and _not(-0.0)(hi):
            cases.append((3, (x, lo, hi), mathfn.clamp(x, lo, hi)))
    return cases


def _values() -> list[float]:
    rng = random.Random(7)
    return SPECIAL + [rng.uniform(-3.0, 3.0) for _ in range(60)] + [0.0, -0.0] * 5


def _has_avx() -> bool:
    try:
        return "avx" in Path("/proc/cpuinfo").read_text(encoding="ascii").split()
    except OSError:
        return False


@pytest.mark.parametrize("scalar, flags", [
    ("double", ()), ("float", ()),
    pytest.param("double", ("-mavx",), marks=pytest.mark.skipif(not _has_avx(),
                                                                 reason="no AVX here")),
])
def test_selects_match_the_general_functions(scalar: str, flags: tuple[str, ...]) -> None:
    """Also with -mavx, where the selects are the VEX instructions."""
    exe = compile_cpp(PROGRAM, (f"-DSCALAR={scalar}", *flags))
    values, ternary = _values(), TERNARY_SPECIAL
    if scalar == "float":  # arguments representable in float, so the selects pick exactly
        values, ternary = [_float32(v) for v in values], [_float32(v) for v in ternary]
    cases = _cases(values, ternary)
    rows = [[float(fid), *args] for fid, args, _ in cases]
    results = run_numbers(exe, rows)
    assert len(results) == len(cases)
    mismatches = [f"{fid}{args}: expected {expected!r}, c++ {row[0]!r}"
                  for (fid, args, expected), row in zip(cases, results, strict=True)
                  if not _same_bits(_float32(expected) if scalar == "float" else expected,
                                    row[0])]
    assert not mismatches, f"{len(mismatches)} mismatches, e.g.\n" + "\n".join(mismatches[:20])

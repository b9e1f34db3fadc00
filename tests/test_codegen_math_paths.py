"""The fast paths of ib2c/math.hpp at their edges agree bit for bit with ib2c.library.mathfn.

`wrap_angle` skips `fmod` when x + pi lies strictly inside (0, 2 pi), `sigmoid` skips the
cosine when the ramp is 0, and `minimum`/`maximum` leave ties and NaN to cold functions. The
values here sit on and next to those edges, where a wrong comparison would show.
"""

from __future__ import annotations

import math
import struct

import pytest

from ib2c.library import mathfn
from tests.cpp_support import compile_cpp, have_compiler, run_numbers

pytestmark = pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")

PROGRAM = r"""
#include <cstdio>
#include <ib2c/math.hpp>
namespace m = ib2c::math;
int main() {
  double x, y;
  while (std::scanf("%lf %lf", &x, &y) == 2) {
    std::printf("%.17g %.17g %.17g %.17g %.17g\n", m::wrap_angle(x), m::sigmoid(x, y, 1.0),
                m::minimum(x, y), m::maximum(x, y), m::clamp(x, y, 1.0));
  }
}
"""


def _around(value: float) -> list[float]:
    below, above = math.nextafter(value, -math.inf), math.nextafter(value, math.inf)
    return [math.nextafter(below, -math.inf), below, value, above, math.nextafter(above, math.inf)]


def _bits(value: float) -> bytes:
    return b"nan" if math.isnan(value) else struct.pack("<d", value)


def test_fast_path_edges_match_python() -> None:
    edges = [-math.pi, math.pi, 0.0, -0.0, 2.0 * math.pi - math.pi, 1.0, -1.0, 3.0 * math.pi]
    xs = [v for edge in edges for v in _around(edge)] + [math.nan, math.inf, -math.inf]
    ys = [0.0, -0.0, 1.0, math.nan, -math.pi, 0.5]
    rows = [[x, y] for x in xs for y in ys]
    got = run_numbers(compile_cpp(PROGRAM, ("-O2", "-ffp-contract=off")), rows)
    for (x, y), values in zip(rows, got, strict=True):
        expected = [mathfn.wrap_angle(x), mathfn.sigmoid(x, y, 1.0), mathfn.minimum(x, y),
                    mathfn.maximum(x, y), mathfn.clamp(x, y, 1.0)]
        assert [_bits(v) for v in values] == [_bits(v) for v in expected], (x, y)

"""The fast paths of ib2c/math.hpp at their edges agree bit for bit with ib2c.library.mathfn.

`wrap_angle` skips `fmod` when x + pi lies strictly inside (0, 2 pi), `sigmoid` skips the
cosine when the ramp is 0, and `minimum`/`maximum` leave ties and NaN to cold functions. The
values here sit on and next to those edges, where a wrong comparison would show.
"""

from __future__ import annotations

import math
import random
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


WRAP_PROGRAM = r"""
#include <cstdio>
#include <ib2c/math.hpp>
int main() {
  double x;
  while (std::scanf("%lf", &x) == 1) {
    std::printf("%.17g %.17g\n", ib2c::math::wrap_angle(x), ib2c::math::detail::fmod_two_pi(x));
  }
}
"""


def test_wrap_angle_out_of_range_matches_python_bit_for_bit() -> None:
    # wrap_angle's own remainder by 2 pi (exact for |x| below 2^20 turns, libm's fmod beyond)
    # against Python's math.fmod, on and next to multiples of 2 pi where a quotient one off
    # would show, at every magnitude up to the limit and past it.
    two_pi = 2.0 * math.pi
    rng = random.Random(7)
    turns = [1, 2, 3, 7, 1000, 12345, 2**19, 2**20 - 1, 2**20, 2**20 + 1, 2**30, 2**52]
    turns += [rng.randrange(1, 2**20) for _ in range(300)]
    xs = [v for n in turns for edge in (n * two_pi, n * two_pi - math.pi)
          for v in _around(edge)]
    xs += [rng.uniform(-1.0, 1.0) * 2.0 ** rng.randrange(-40, 40) for _ in range(3000)]
    xs += [-x for x in xs] + [0.0, -0.0, 5e-324, 1e300, math.inf, -math.inf, math.nan]
    got = run_numbers(compile_cpp(WRAP_PROGRAM, ("-O2", "-ffp-contract=off")),
                      [[x] for x in xs])
    for x, (wrapped, remainder) in zip(xs, got, strict=True):
        expected = math.nan if not math.isfinite(x) else math.fmod(x, two_pi)
        assert _bits(remainder) == _bits(expected), x
        assert _bits(wrapped) == _bits(mathfn.wrap_angle(x)), x


NEAR_PROGRAM = r"""
#include <cstdio>
#include <ib2c/math.hpp>
namespace m = ib2c::math;
int main() {
  double x;
  while (std::scanf("%lf", &x) == 1) {
    std::printf("%.17g %.17g %.17g %.17g %.17g\n", m::wrap_angle(x), m::ramp(x, 0.7, 0.7),
                m::sigmoid(x, -0.25, -0.25), m::sqrt(x), m::hypot(x, 0.375));
  }
}
"""


@pytest.mark.parametrize("flags", [("-O2", "-ffp-contract=off"),
                                   ("-O2", "-ffp-contract=off", "-mavx")])
def test_in_line_forms_match_python_bit_for_bit(flags: tuple[str, ...]) -> None:
    # wrap_angle's remainder within two turns (y, y - 2 pi, y + 2 pi for y = x + pi), a step
    # ramp and sigmoid between literals (in line, not the cold call), and the square root as
    # one instruction (also in its VEX form), on and next to the edges of each path.
    two_pi = 2.0 * math.pi
    edges = [k * two_pi - math.pi for k in (-3, -2, -1, 0, 1, 2, 3)]
    edges += [0.7, -0.25, 0.0, -0.0, 1.0, 5e-324, 2.0**-1074 * 3, 1e-310, 1e300, -1e300]
    xs = [v for edge in edges for v in _around(edge)] + [-v for v in edges]
    rng = random.Random(11)
    xs += [rng.uniform(-5.0 * two_pi, 5.0 * two_pi) for _ in range(3000)]
    xs += [math.nan, math.inf, -math.inf]
    got = run_numbers(compile_cpp(NEAR_PROGRAM, flags), [[x] for x in xs])
    for x, values in zip(xs, got, strict=True):
        expected = [mathfn.wrap_angle(x), mathfn.ramp(x, 0.7, 0.7),
                    mathfn.sigmoid(x, -0.25, -0.25), mathfn.sqrt(x), mathfn.hypot(x, 0.375)]
        assert [_bits(v) for v in values] == [_bits(v) for v in expected], x


def test_sigmoid_end_needs_no_cosine() -> None:
    # sigmoid's shortcut from x1 on rests on cos(pi) being -1 exactly in the libm the
    # interpreter calls, as it is in glibc's (the shortcut's comment gives the bound).
    assert math.cos(math.pi) == -1.0
    assert mathfn.sigmoid(1.0, 0.0, 1.0) == 1.0

"""The header-only C++ fusion (`ib2c/fusion.hpp`) against `ib2c.library.fusion`, bit for bit.

Generated controllers unroll fusion; the header's loops are what hand-written C++ calls, so
they must keep the library's order of operations, including the normalised weights that keep
subnormal activities from underflowing.
"""

from __future__ import annotations

import random

import pytest

from ib2c.library.fusion import FUSION_MODES
from tests.cpp_support import compile_cpp, have_compiler, run_numbers

MODES = ("maximum", "weighted_average", "weighted_sum")
PROGRAM = r"""
#include <cstdio>
#include <ib2c/fusion.hpp>
int main() {
  double mode, pd, nd, iota;
  while (std::scanf("%lf %lf %lf %lf", &mode, &pd, &nd, &iota) == 4) {
    const std::size_t p = static_cast<std::size_t>(pd), n = static_cast<std::size_t>(nd);
    double a[8], r[8], u[32], out[6];
    for (std::size_t c = 0; c < p; ++c) if (std::scanf("%lf", &a[c]) != 1) return 1;
    for (std::size_t c = 0; c < p; ++c) if (std::scanf("%lf", &r[c]) != 1) return 1;
    for (std::size_t k = 0; k < p * n; ++k) if (std::scanf("%lf", &u[k]) != 1) return 1;
    if (mode == 0) ib2c::fusion::fuse_maximum(a, r, u, p, n, iota, out);
    if (mode == 1) ib2c::fusion::fuse_weighted_average(a, r, u, p, n, iota, out);
    if (mode == 2) ib2c::fusion::fuse_weighted_sum(a, r, u, p, n, iota, out);
    for (std::size_t k = 0; k < 2 + n; ++k) std::printf("%.17g ", out[k]);
    std::printf("\n");
  }
  return 0;
}
"""


def _cases(seed: int) -> list[tuple[int, list[float], list[float], list[float], int, float]]:
    rng = random.Random(seed)
    tiny = (0.0, 5e-324, 1e-310, 2.5e-308)
    cases = []
    for _ in range(300):
        p, n = rng.randint(1, 8), rng.randint(1, 4)
        draw = rng.random()
        activities = [rng.choice(tiny) if draw < 0.3 else rng.choice((0.0, 0.5, 1.0))
                      if draw < 0.45 else rng.random() for _ in range(p)]
        ratings = [rng.random() for _ in range(p)]
        values = [rng.uniform(-100.0, 100.0) for _ in range(p * n)]
        cases.append((rng.randrange(3), activities, ratings, values, n, rng.random()))
    return cases


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_header_fusion_is_the_library_fusion_to_the_last_bit() -> None:
    cases = _cases(7)
    rows = [[float(mode), float(len(a)), float(n), iota, *a, *r, *u]
            for mode, a, r, u, n, iota in cases]
    got = run_numbers(compile_cpp(PROGRAM), rows)
    assert len(got) == len(cases)
    for (mode, a, r, u, n, iota), row in zip(cases, got, strict=True):
        want = [0.0] * (2 + n)
        FUSION_MODES[MODES[mode]](a, r, u, n, iota, want)
        assert [x.hex() for x in row] == [x.hex() for x in want], (MODES[mode], a, r, u, iota)

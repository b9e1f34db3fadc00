"""The polar-histogram benchmark: its scene blocks the goal, and Python and C++ agree."""

from __future__ import annotations

import math

from bench import bench_polar_histogram as bench
from tests.cpp_support import have_compiler


def test_scene_blocks_the_goal_and_leaves_the_doorway():
    first, increment, ranges = bench.make_scan(181, 1)
    assert math.isclose(first + 180 * increment, math.pi / 2)
    goal_beam = round((bench.GOAL_BEARING - first) / increment)
    assert ranges[goal_beam] < bench.HORIZON  # the wall is in the way
    _, (v, omega, rating) = bench.python_cycle(181, 1, 1)
    assert 0.0 < rating < 1.0 and v > 0.0
    # the control angle, goal ± rating·π, has gap/2 of free beams on either side
    half = math.ceil(bench.GAP / 2 / increment - 1e-9)

    def passable(direction):
        beam = round((direction - first) / increment)
        return half <= beam < 181 - half and all(
            ranges[k] >= bench.HORIZON for k in range(beam - half, beam + half + 1))

    deviation = rating * math.pi
    assert passable(bench.GOAL_BEARING + deviation) or passable(bench.GOAL_BEARING - deviation)
    assert omega != 0.0


def test_bench_prints_both_rows_and_agrees(capsys):
    assert bench.main(["--cycles", "2"]) == 0
    out = capsys.readouterr().out
    rows = [line for line in out.splitlines() if line.split("|")[0].strip() in ("181", "720")]
    assert len(rows) == 2
    for row in rows:
        fields = row.replace("|", " ").split()
        assert float(fields[1]) > 0.0
        if have_compiler():
            assert float(fields[2]) > 0.0 and float(fields[3]) > 1.0

"""The wavefront benchmark runs on small grids and its plain flood agrees with the library's."""

from __future__ import annotations

import numpy as np

from bench import bench_wavefront
from ib2c.library.navigation.wavefront import flood


def test_plain_flood_agrees_with_ours():
    for seed in range(3):
        blocked = bench_wavefront.make_grid(23, 17, seed)
        assert blocked.shape == (17, 23) and not blocked[0, 0]
        ours = flood(blocked, (0, 0), 8)
        assert (ours > 1).sum() > 100
        assert np.array_equal(ours, np.array(bench_wavefront.plain_flood(blocked, (0, 0))))


def test_bench_reports_a_row_per_grid(capsys):
    assert bench_wavefront.main(["--grids", "30x20", "24x24", "--runs", "1"]) == 0
    out = capsys.readouterr().out
    for name in ("30×20", "24×24"):
        row = next(line for line in out.splitlines() if line.strip().startswith(name))
        fields = row.replace("|", " ").split()
        assert int(fields[1]) > 0 and float(fields[3]) > 0 and float(fields[4]) > 0
        assert fields[-1] == "yes"

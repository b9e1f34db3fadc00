"""The grid A* benchmark runs on a small grid, agrees on costs and survives without pyastar2d."""

from __future__ import annotations

import sys

import numpy as np

from bench import bench_astar
from ib2c.library.navigation.astar import grid_astar


def test_plain_version_agrees_with_ours():
    for seed in range(3):
        blocked = bench_astar.make_grid(40, seed)
        assert not blocked[0].any() and not blocked[:, -1].any()  # the carved corridor
        ours = grid_astar(blocked, (0, 0), (39, 39))
        cost, path = bench_astar.plain_astar(blocked, (0, 0), (39, 39))
        assert abs(cost - ours.cost) <= 1e-9 and path == ours.cells


def test_bench_reports_a_row_without_pyastar2d(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "pyastar2d", None)  # import raises ImportError
    assert bench_astar.main(["--sizes", "24", "--runs", "1"]) == 0
    out = capsys.readouterr().out
    assert "pyastar2d not installed" in out
    row = next(line for line in out.splitlines() if line.strip().startswith("24×24"))
    fields = row.replace("|", " ").split()
    assert int(fields[1]) > 0 and float(fields[2]) > 0 and float(fields[3]) > 0
    assert np.isclose(float(fields[-4]), float(fields[-3]))  # cost ours, cost plain

"""The import, skill-cycle and pure-Python-bound benchmarks on small cases (no timing)."""

from __future__ import annotations

import math

from bench import bench_imports, bench_pure_bounds, bench_skill_cycles


def test_import_rows_name_what_loads_numpy(capsys) -> None:
    assert bench_imports.main(["--runs", "1", "--examples", "01", "05", "06", "09"]) == 0
    rows = {line.split()[0]: line for line in capsys.readouterr().out.splitlines()
            if line.split()[1:2] == ["now"]}
    assert rows["01_turn_and_stop"].split()[-2:] == ["-", "-"]
    assert rows["05_flagship_explorer"].split()[-2:] == ["-", "-"]  # no numpy, no importer
    assert rows["06_mapping_explorer"].split()[-2:] == ["-", "-"]  # the grid skills on lists
    assert rows["09_fastslam"].split()[-2:] == ["-", "-"]  # FastSLAM on lists


def test_a_ray_along_x_visits_the_cells_up_to_its_reach() -> None:
    grid = [0.0] * 10
    # from x = 0.25 m in 0.5 m cells, 2.0 m along +x: cells 0..4 (the last one holds the end)
    visited = bench_pure_bounds.traverse(grid, 10, 1, 0.25, 0.25, 0.0, 2.0, 0.5)
    assert visited == 5 and grid == [1.0] * 5 + [0.0] * 5
    diagonal = [0.0] * 9
    assert bench_pure_bounds.traverse(diagonal, 3, 3, 0.5, 0.2, math.pi / 4, 10.0, 1.0) >= 3


def test_bounds_and_skill_cycles_run(capsys) -> None:
    assert bench_pure_bounds.main(["--passes", "1"]) == 0
    assert bench_skill_cycles.main(["--seconds", "0.2", "--examples", "05"]) == 0
    out = capsys.readouterr().out
    assert "ICP" in out and "sensing.scan_clearances" in out and "localization.ekf" in out

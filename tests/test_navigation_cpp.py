"""ib2c/skills/astar.hpp finds the same paths as ib2c.library.navigation.astar.grid_astar."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

from ib2c.library.navigation.astar import grid_astar
from tests.cpp_support import compile_cpp, have_compiler

pytestmark = pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")

VECTORS = Path(__file__).parent / "vectors" / "navigation" / "astar.grid.json"

PROGRAM = r"""
#include <cstdio>
#include <vector>
#include <ib2c/skills/astar.hpp>

int main() {
  int rows = 0, cols = 0, sr = 0, sc = 0, gr = 0, gc = 0;
  while (std::scanf("%d %d %d %d %d %d", &rows, &cols, &sr, &sc, &gr, &gc) == 6) {
    std::vector<unsigned char> grid(static_cast<std::size_t>(rows) * cols);
    for (auto& cell : grid) {
      int value = 0;
      if (std::scanf("%d", &value) != 1) return 1;
      cell = static_cast<unsigned char>(value);
    }
    ib2c::skills::GridAstar planner(rows, cols);
    // plan twice: the second run must not depend on the first one's state
    planner.plan(grid.data(), {0, 0}, {rows - 1, cols - 1});
    if (!planner.plan(grid.data(), {sr, sc}, {gr, gc})) {
      std::printf("0\n");
      continue;
    }
    std::printf("1 %.17g %zu %zu", planner.cost(), planner.expanded(), planner.path_length());
    for (std::size_t i = 0; i < planner.path_length(); ++i)
      std::printf(" %d %d", planner.path()[i].row, planner.path()[i].col);
    std::printf("\n");
  }
  return 0;
}
"""


def cases() -> list[dict]:
    shared = json.loads(VECTORS.read_text())["cases"]
    rng = np.random.default_rng(5)
    extra = []
    for size, density in ((50, 0.2), (80, 0.3), (120, 0.25)):
        grid = rng.uniform(size=(size, size + 7)) < density
        grid[0, 0] = grid[-1, -1] = False
        extra.append({"grid": ["".join("1" if v else "0" for v in row) for row in grid],
                      "start": [0, 0], "goal": [size - 1, size + 6]})
    # an empty grid: many ties in f, broken by h and insertion order
    extra.append({"grid": ["0" * 30] * 20, "start": [3, 2], "goal": [17, 25]})
    return shared + extra


def run(program: Path, selected: list[dict]) -> list[list[float]]:
    text = ""
    for case in selected:
        rows, cols = len(case["grid"]), len(case["grid"][0])
        text += f"{rows} {cols} {case['start'][0]} {case['start'][1]} " \
                f"{case['goal'][0]} {case['goal'][1]}\n"
        text += "\n".join(" ".join(row) for row in case["grid"]) + "\n"
    result = subprocess.run([str(program)], input=text, capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stderr
    return [[float(v) for v in line.split()] for line in result.stdout.splitlines()]


def test_cpp_paths_equal_python_paths():
    program = compile_cpp(PROGRAM)
    selected = cases()
    outputs = run(program, selected)
    assert len(outputs) == len(selected)
    for case, output in zip(selected, outputs, strict=True):
        grid = np.array([[c == "1" for c in row] for row in case["grid"]])
        found = grid_astar(grid, tuple(case["start"]), tuple(case["goal"]))
        if found is None:
            assert output == [0.0]
            continue
        assert output[0] == 1.0
        assert output[1] == found.cost  # bit for bit: same sums in the same order
        assert int(output[2]) == found.expanded
        cells = [(int(output[i]), int(output[i + 1])) for i in range(4, len(output), 2)]
        assert int(output[3]) == len(cells) and cells == found.cells
        if case.get("cost") is not None:
            assert found.cost == pytest.approx(case["cost"], abs=1e-9)

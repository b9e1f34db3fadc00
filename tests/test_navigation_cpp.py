"""The C++ grid A* finds the same paths as ib2c.library.navigation.astar.grid_astar.

GridAstar (astar.hpp, heap storage sized at run time) and FixedGridAstar (grid_astar.hpp,
storage in the object, as controllers use it) with double costs agree bit for bit; with the
float costs of a float controller the paths agree on the shared vectors.
"""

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
#include <memory>
#include <vector>
#include <ib2c/skills/astar.hpp>

// PLANNER: the planner type under test

int main() {
  int rows = 0, cols = 0, sr = 0, sc = 0, gr = 0, gc = 0;
  while (std::scanf("%d %d %d %d %d %d", &rows, &cols, &sr, &sc, &gr, &gc) == 6) {
    std::vector<unsigned char> grid(static_cast<std::size_t>(rows) * cols);
    for (auto& cell : grid) {
      int value = 0;
      if (std::scanf("%d", &value) != 1) return 1;
      cell = static_cast<unsigned char>(value);
    }
    // on the heap: a fixed planner's buffers are too large for the stack
    std::unique_ptr<PLANNER> planner(new PLANNER(rows, cols));
    // plan twice: the second run must not depend on the first one's state
    planner->plan(grid.data(), {0, 0}, {rows - 1, cols - 1});
    if (!planner->plan(grid.data(), {sr, sc}, {gr, gc})) {
      std::printf("0\n");
      continue;
    }
    std::printf("1 %.17g %zu %zu", static_cast<double>(planner->cost()), planner->expanded(),
                planner->path_length());
    for (std::size_t i = 0; i < planner->path_length(); ++i)
      std::printf(" %d %d", planner->path()[i].row, planner->path()[i].col);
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


def _program(planner: str) -> Path:
    return compile_cpp(PROGRAM.replace("PLANNER", planner))


# The largest grid of cases(), plus one row and column: capacity need not equal the grid.
FIXED = "ib2c::skills::FixedGridAstar<121, 128>"


def _solved(selected: list[dict], outputs: list[list[float]]):
    """(case, grid, Python's plan, C++ output, C++ cells) of every case with a path; the C++
    program must have found no path where the Python found none."""
    assert len(outputs) == len(selected)
    for case, output in zip(selected, outputs, strict=True):
        grid = np.array([[c == "1" for c in row] for row in case["grid"]])
        found = grid_astar(grid, tuple(case["start"]), tuple(case["goal"]))
        if found is None:
            assert output == [0.0]
            continue
        cells = [(int(output[i]), int(output[i + 1])) for i in range(4, len(output), 2)]
        yield case, grid, found, output, cells


@pytest.mark.parametrize("planner", ["ib2c::skills::GridAstar", FIXED])
def test_cpp_paths_equal_python_paths(planner):
    program = _program(planner)
    selected = cases()
    assert max(len(c["grid"]) for c in selected) < 121
    assert max(len(c["grid"][0]) for c in selected) < 128
    for case, _, found, output, cells in _solved(selected, run(program, selected)):
        assert output[0] == 1.0
        assert output[1] == found.cost  # bit for bit: same sums in the same order
        assert int(output[2]) == found.expanded
        assert int(output[3]) == len(cells) and cells == found.cells
        if case.get("cost") is not None:
            assert found.cost == pytest.approx(case["cost"], abs=1e-9)


def _step_costs(grid: np.ndarray, cells: list[tuple[int, int]]) -> float:
    """The length of an 8-connected path over free cells [cell edges]; AssertionError if not."""
    total = 0.0
    for (r0, c0), (r1, c1) in zip(cells, cells[1:], strict=False):
        dr, dc = r1 - r0, c1 - c0
        assert max(abs(dr), abs(dc)) == 1 and not grid[r1, c1]
        assert not (dr and dc and grid[r0, c1] and grid[r1, c0]), "a diagonal between walls"
        total += np.sqrt(2.0) if dr and dc else 1.0
    return total


def test_float_costs_find_paths_as_short_as_the_python_ones():
    # float costs round differently from the Python's double ones, so ties between equally
    # short paths can fall the other way: the path is another, never a longer one
    selected = cases()
    outputs = run(_program("ib2c::skills::FixedGridAstar<121, 128, float>"), selected)
    same = found_some = 0
    for case, grid, found, output, cells in _solved(selected, outputs):
        found_some += 1
        assert cells[0] == tuple(case["start"]) and cells[-1] == tuple(case["goal"])
        assert _step_costs(grid, cells) == pytest.approx(found.cost, rel=1e-5)
        assert output[1] == pytest.approx(found.cost, rel=1e-5)
        same += cells == found.cells
    assert found_some >= 20 and same >= found_some // 2


def test_a_grid_beyond_the_fixed_capacity_is_not_planned():
    # the capacity counts cells, whatever the grid's shape: 125 x 130 is more than 121 x 128
    case = {"grid": ["0" * 130] * 125, "start": [0, 0], "goal": [124, 129]}
    assert grid_astar(np.zeros((125, 130), bool), (0, 0), (124, 129)) is not None
    assert run(_program(FIXED), [case]) == [[0.0]]

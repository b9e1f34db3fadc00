"""The global planners reproduce the shared vectors of `tests/vectors/navigation/`.

The vectors come from `tests/vectors/make_navigation_vectors.py`, which computes every expected
value by another route than the library (see its docstring).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ib2c.library.mapping.quadtree import Quadtree
from ib2c.library.navigation.astar import ArrayGraph, graph_astar, grid_astar
from ib2c.library.navigation.maze import backtrack
from ib2c.library.navigation.quadtree_planning import quadtree_path
from ib2c.library.navigation.wavefront import flood

HERE = Path(__file__).parent / "vectors"


def load(name: str) -> list[dict]:
    return json.loads((HERE / "navigation" / f"{name}.json").read_text())["cases"]


def grid(rows: list[str]) -> np.ndarray:
    return np.array([[c == "1" for c in row] for row in rows])


def test_vectors_are_up_to_date():
    result = subprocess.run([sys.executable, str(HERE / "make_navigation_vectors.py"), "--check"],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


@pytest.mark.parametrize("case", load("astar.grid"), ids=lambda c: f"{len(c['grid'])}")
def test_grid_astar(case):
    found = grid_astar(grid(case["grid"]), tuple(case["start"]), tuple(case["goal"]))
    if case["cost"] is None:
        assert found is None
    else:
        assert found.cost == pytest.approx(case["cost"], abs=1e-9)


@pytest.mark.parametrize("case", load("astar.graph"), ids=lambda c: str(c["nodes"]))
def test_graph_astar(case):
    graph = ArrayGraph.from_edges(case["nodes"], [tuple(e) for e in case["edges"]])
    found = graph_astar(graph, case["start"], case["goal"], case["heuristic"])
    if case["cost"] is None:
        assert found is None
    else:
        assert found.cost == pytest.approx(case["cost"], abs=1e-9)


@pytest.mark.parametrize("case", load("wavefront.flood"),
                         ids=lambda c: f"{len(c['grid'])}-{c['neighbourhood']}")
def test_wavefront(case):
    numbers = flood(grid(case["grid"]), tuple(case["seed"]), case["neighbourhood"])
    assert numbers.tolist() == case["numbers"]


@pytest.mark.parametrize("case", load("maze.backtrack"), ids=lambda c: str(len(c["adjacency"])))
def test_backtrack(case):
    result = backtrack({n: [tuple(e) for e in es] for n, es in case["adjacency"].items()},
                       case["entrance"], case["goal"])
    assert result.path == case["path"]
    assert result.length == pytest.approx(case["length"], abs=1e-9)
    if case["moves"] is not None:
        assert result.moves == case["moves"]


@pytest.mark.parametrize("case", load("quadtree.plan"),
                         ids=lambda c: f"{len(c['grid'])}-{c['alpha']}")
def test_quadtree_plan(case):
    found = quadtree_path(Quadtree(grid(case["grid"]).astype(int)), tuple(case["start"]),
                          tuple(case["goal"]), case["alpha"], tuple(case["goal_point"]))
    if case["cost"] is None:
        assert found is None
    else:
        assert found.cost == pytest.approx(case["cost"], abs=1e-9)

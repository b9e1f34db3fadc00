"""The speed targets the benchmarks print are judged against their bounds, in both senses."""

from __future__ import annotations

import doctest
import math

import bench.targets
from bench.bench_cycle import targets as cycle_targets
from bench.targets import Target, table


def test_the_targets_module_examples_run() -> None:
    assert doctest.testmod(bench.targets).failed == 0


def test_a_time_is_met_within_its_bound_and_a_speed_up_at_it() -> None:
    assert Target("t", 5.0, 5.0, "s").met is True
    assert Target("t", 5.01, 5.0, "s").met is False
    assert Target("r", 40.0, 40.0, "×", at_least=True).met is True
    assert Target("r", 39.9, 40.0, "×", at_least=True).met is False
    assert Target("r", math.nan, 40.0, "×", at_least=True).met is None
    assert "| r | n/a | ≥ 40 × | not measured |" in table([Target("r", math.nan, 40, "×",
                                                                  at_least=True)])


def _row(size: int, inputs: str, **times: float) -> dict:
    return {"profile": "typical", "size": size, "nodes": size, "inputs": inputs,
            "py_trees": None, "leaf": None, "vectorised": None} | times


def test_the_cycle_bench_judges_the_rows_its_targets_name() -> None:
    found = {t.name: t for t in cycle_targets([
        _row(100, "smooth", cpp=1.3e-6, hand=1.0e-6, python=1e-4, leaf=5e-3),
        _row(100, "random", cpp=1.0e-6, hand=1.0e-6, python=1e-4, leaf=1e-3),
        _row(200, "smooth", python=2e-4, vectorised=1.9e-4, leaf=2e-3),
        _row(2000, "smooth", cmake=10.5)])}
    assert found["generated C++ : hand-written cycle, typical 100, smooth"].met is False
    assert found["generated C++ : hand-written cycle, typical 100, random"].met is True
    assert found["generated Python : bare py_trees leaf per node, typical 100, smooth"].met
    # The leaf and vectorise ratios are judged on smooth inputs only, as the targets are.
    assert not any("leaf" in name and "random" in name for name in found)
    assert found["vectorise : scalar generated Python, typical 200, smooth"].met is True
    assert found["`cmake --build -j2`, typical 2000 (wall)"].met is False
    assert len(found) == 6

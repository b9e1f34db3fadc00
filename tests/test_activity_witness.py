"""Points that show a behaviour's activity positive over its own ranges, without a solver."""

from __future__ import annotations

from pathlib import Path

import z3

from ib2c.designer.activity_witness import active_point
from ib2c.designer.check import check_network
from ib2c.designer.ir import ExpressionBehaviour
from ib2c.designer.proofs_model import World, describe, evaluate
from ib2c.designer.smt import number

NETWORK = """ib2c: 1
network: points
inputs:
  d: {unit: m, range: [0, 4]}
  x: {range: [-1, 1]}
behaviours:
  near:
    stimulation: 1
    inputs: {d: d}
    outputs: {v: 0}
    rating: ramp(d, 1, 0.3)
    activity: iota * rating
  beyond:
    stimulation: 1
    inputs: {d: d}
    outputs: {v: 0}
    rating: ramp(d, 6, 7)
    activity: iota * rating
  narrow:
    stimulation: 1
    inputs: {d: d}
    outputs: {v: 0}
    rating: 0
    activity: select(d > 3.999, iota, 0)
  inverse:
    stimulation: 1
    inputs: {x: x}
    outputs: {v: 0}
    rating: 0
    activity: iota * clamp(1 / x, 0, 1)
  fuse:
    fusion: maximum
    channels: [near, beyond, narrow, inverse]
    fuse: [v]
    stimulation: 1
outputs:
  v: {from: fuse.v}
"""


def _problems(tmp_path: Path, text: str = NETWORK) -> dict:
    path = tmp_path / "points.yaml"
    path.write_text(text, encoding="utf-8")
    ir = check_network(path).ir
    return {n.name: describe(n, ir)[0] for n in ir.behaviours
            if isinstance(n, ExpressionBehaviour)}


def _model_at(problem, values) -> z3.CheckSatResult:
    """z3's answer to the local query (activity > 0 over the ranges) at fixed values."""
    world = World(problem, "")
    solver = z3.Solver()
    solver.add(*world.constraints(), world.activity > 0,
               *[term == number(v) for term, v in zip(world.terms, values, strict=True)])
    return solver.check()


def test_a_point_is_within_the_ranges_and_the_activity_is_positive_there(tmp_path) -> None:
    problem = _problems(tmp_path)["near"]
    point = active_point(problem)
    assert point is not None
    ((_, (lo, hi)),) = problem.variables
    assert lo <= point[0] <= hi
    assert evaluate(problem, point, 1.0).activity > 0
    assert point[0] < 1.0  # ramp(d, 1, 0.3) is 0 from d = 1 on
    assert _model_at(problem, point) == z3.sat


def test_no_point_where_the_activity_is_0_over_the_ranges(tmp_path) -> None:
    problems = _problems(tmp_path)
    assert active_point(problems["beyond"]) is None  # the ramp starts past the range's end
    # Positive only on d > 3.999, a 1/4000 of the range: the points miss it, which proves
    # nothing; the question then goes to the solver.
    assert active_point(problems["narrow"]) is None


def test_a_point_away_from_a_hazard_site_is_one(tmp_path) -> None:
    problem = _problems(tmp_path)["inverse"]
    point = active_point(problem)
    assert point is not None and point[0] > 0  # 1 / x is positive only for x > 0
    assert _model_at(problem, point) == z3.sat


def test_every_point_on_a_generated_network_is_a_model_of_the_local_query(tmp_path) -> None:
    from tests.network_generator import generate_network

    problems = _problems(tmp_path, generate_network(60, 4))
    found = {name: active_point(p) for name, p in problems.items()}
    assert sum(p is not None for p in found.values()) >= len(found) // 2
    for name, point in found.items():
        if point is not None:
            # unknown is allowed: z3 may not decide a libm function at a point
            assert _model_at(problems[name], point) != z3.unsat, name

"""Interval enclosures and the SMT encoding are sound for every catalogue function."""

from __future__ import annotations

import math

import z3
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.designer.expressions import Symbol, parse, resolve
from ib2c.designer.expressions.evaluate import compile_expression
from ib2c.designer.intervals import Interval, enclose
from ib2c.designer.smt import Encoder, number

EXPRESSIONS = [
    "x * y - x / (y + 3)", "min(x, y, 0.3) + max(x, -y)", "abs(x) * clamp(y, -1, 0.5)",
    "sqrt(abs(x)) + exp(y)", "log(abs(x) + 0.5)", "sin(x) * cos(y)", "tan(x / 4)",
    "atan2(y, x) + hypot(x, y)", "floor(x) + ceil(y)", "ramp(x, 0.5, -1) + sigmoid(y, -1, 1)",
    "wrap_angle(3 * x)", "x ** 2 - y ** 3", "select(x > y, x, y / 2)", "(abs(x) + 1) ** y",
]
box = st.tuples(st.floats(-2, 2), st.floats(0, 2), st.floats(-2, 2), st.floats(0, 2))


def _tree(text: str):
    tree, _ = resolve(parse(text), lambda n: Symbol("input", n))
    return tree


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(EXPRESSIONS), box, st.floats(0, 1), st.floats(0, 1))
def test_enclosure_holds_the_value(text, corners, u, v) -> None:
    x0, wx, y0, wy = corners
    bounds = {Symbol("input", "x"): Interval(x0, x0 + wx),
              Symbol("input", "y"): Interval(y0, y0 + wy)}
    x, y = x0 + u * wx, y0 + v * wy
    value = compile_expression(_tree(text), lambda s: {"x": 0, "y": 1}[s.key])([x, y])
    if not math.isfinite(value):
        return
    found = enclose(_tree(text), bounds.get)
    assert found.lo <= value <= found.hi


@settings(max_examples=100, deadline=None)
@given(st.sampled_from(EXPRESSIONS), st.floats(-2, 2), st.floats(-2, 2))
def test_smt_facts_admit_the_true_value(text, x, y) -> None:
    # Soundness: with the variables fixed, the facts must allow the value the runtime computes.
    value = compile_expression(_tree(text), lambda s: {"x": 0, "y": 1}[s.key])([x, y])
    if not math.isfinite(value):
        return
    variables = {Symbol("input", "x"): number(x), Symbol("input", "y"): number(y)}
    encoder = Encoder(variables.__getitem__,
                      lambda s: Interval.point(x if s.key == "x" else y))
    term = encoder.real(_tree(text))
    solver = z3.Solver()
    solver.set("timeout", 5000)
    solver.add(*encoder.side, *encoder.domain)
    solver.add(term >= number(value) - 1e-6 * (1 + abs(value)),
               term <= number(value) + 1e-6 * (1 + abs(value)))
    assert solver.check() != z3.unsat

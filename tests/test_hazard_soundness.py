"""IEEE hazard sites: a reported site is reached by its values, an unreported one never is.

An evaluator here walks the expression as the runtime does (a select evaluates one branch, `and`
and `or` short-circuit) and records every division by zero, root of a negative, logarithm of a
non-positive number and power without a real value it meets. Random behaviours with divisions,
roots and logarithms over their declared ranges are asked for their hazards; each reported
site's values must reach it, and sampling the ranges (corners, zeros of every variable,
random points) must never reach a site that was not reported.
"""

from __future__ import annotations

import math
import random

import pytest
import z3
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ib2c.designer.proofs_hazards as proofs_hazards
from ib2c.designer.expressions import FUNCTIONS, Binary, Call, Compare, Logic, Name, Number, Unary
from ib2c.designer.proofs_hazards import hazards
from ib2c.library import mathfn
from tests.test_proof_precision import _problem
from tests.test_proof_soundness import RANGES, real

_ARITHMETIC = {"+": float.__add__, "-": float.__sub__, "*": float.__mul__, "/": mathfn.div,
               "**": mathfn.power}
_COMPARE = {"<": float.__lt__, "<=": float.__le__, ">": float.__gt__, ">=": float.__ge__,
            "==": float.__eq__, "!=": float.__ne__}


def evaluate(expr, env: dict, hits: set) -> float:
    """The runtime's value of `expr`, adding the (start, end) of every hazard met to `hits`."""
    if isinstance(expr, Number):
        return float(expr.value)
    if isinstance(expr, Name):
        return env[expr.symbol.key]
    if isinstance(expr, Unary):
        inner = evaluate(expr.operand, env, hits)
        return not inner if expr.op == "not" else (-inner if expr.op == "-" else inner)
    if isinstance(expr, Compare):
        return _COMPARE[expr.op](evaluate(expr.left, env, hits), evaluate(expr.right, env, hits))
    if isinstance(expr, Logic):
        left = evaluate(expr.left, env, hits)
        if left == (expr.op == "or"):
            return left
        return evaluate(expr.right, env, hits)
    if isinstance(expr, Binary):
        a, b = evaluate(expr.left, env, hits), evaluate(expr.right, env, hits)
        if expr.op == "/" and b == 0 or expr.op == "**" and (
                a < 0 and not b.is_integer() or a == 0 and b < 0):
            hits.add((expr.start, expr.end))
        return _ARITHMETIC[expr.op](a, b)
    assert isinstance(expr, Call)
    if expr.func == "select":
        chosen = 1 if evaluate(expr.args[0], env, hits) else 2
        return evaluate(expr.args[chosen], env, hits)
    args = [evaluate(a, env, hits) for a in expr.args]
    if expr.func == "sqrt" and args[0] < 0 or expr.func == "log" and args[0] <= 0:
        hits.add((expr.start, expr.end))
    function = getattr(mathfn, FUNCTIONS[expr.func].python_name)
    result = args[0]
    for more in args[1:] if FUNCTIONS[expr.func].variadic else ():
        result = function(result, more)
    return result if FUNCTIONS[expr.func].variadic else function(*args)


@st.composite
def hazardous(draw) -> tuple:
    count = draw(st.integers(1, 2))
    names = [f"v{k}" for k in range(count)]
    ranges = [draw(st.sampled_from(RANGES)) for _ in names]
    value = real(names)
    text = draw(st.one_of(
        st.tuples(value, value).map(lambda t: f"{t[0]} / ({t[1]})"),
        st.tuples(value, value).map(lambda t: f"sqrt({t[0]}) + {t[1]}"),
        value.map(lambda x: f"log({x})"),
        st.tuples(value, value, value).map(lambda t: f"select({t[0]} > 0, 1 / ({t[0]}), {t[2]})"),
        st.tuples(value, value).map(lambda t: f"({t[0]}) ** -1 + ({t[1]}) ** 0.5")))
    return ranges, text


def _points(ranges, rng: random.Random):
    axes = [sorted({lo, hi, min(max(0.0, lo), hi), (lo + hi) / 2}) for lo, hi in ranges]
    found = [[rng.choice(axis) for axis in axes] for _ in range(40)]
    found += [[rng.uniform(lo, hi) for lo, hi in ranges] for _ in range(60)]
    return found


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(hazardous(), st.integers(0, 2**32))
def test_hazard_sites_are_reached_and_no_other(case, seed) -> None:
    ranges, text = case
    problem = _problem(ranges, text)
    sites = hazards(problem, problem.rating, 500)
    reported = {(s.start, s.end) for s in sites}
    for site in sites:
        if not site.values:
            continue  # not decided: reported without values
        env = {f"v{k}": v for k, v in site.values if k >= 0}
        hits: set = set()
        evaluate(problem.rating, env, hits)
        assert (site.start, site.end) in hits, (text, site)
    for point in _points(ranges, random.Random(seed)):
        hits = set()
        evaluate(problem.rating, {f"v{k}": v for k, v in enumerate(point)}, hits)
        assert hits <= reported, (text, point, hits, reported)


def test_a_site_the_solver_cannot_decide_is_reported() -> None:
    # The divisor has a real zero near v0 = 0.9047, v1 = 1, which z3 cannot settle with sin;
    # before, an unknown answer counted as "no hazard".
    problem = _problem([(-3, 3), (-3, 3)],
                       "v0 / (v0 * v0 * v1 - v1 * v1 * v0 + sin(v0) * v1 - 0.7)")
    (site,) = hazards(problem, problem.rating, 500)
    assert site.kind == "division by zero"
    denominator = lambda a, b: a * a * b - b * b * a + math.sin(a) * b - 0.7  # noqa: E731
    assert denominator(0.5, 1.0) < 0 < denominator(1.0, 1.0)  # so a real zero lies between


def test_values_that_only_the_approximation_reaches_are_not_reported() -> None:
    # z3 may put sin(1) = 0; the site is real (sin(0) = 0) but such values would not reach it.
    problem = _problem([(0, 1)], "exp(-abs(sin(v0))) / (sin(v0) / 2)")
    (site,) = hazards(problem, problem.rating, 500)
    hits: set = set()
    if site.values:
        evaluate(problem.rating, {f"v{k}": v for k, v in site.values if k >= 0}, hits)
        assert (site.start, site.end) in hits


@pytest.mark.parametrize("text", [
    "1 / (v0 + 1)", "1 / (v0 - 2)", "sqrt(v0 + 1)", "sqrt(v0 ** 2)", "log(v0 + 1.5)", "v0 ** 2",
    "v0 ** 0", "v0 ** 20", "(v0 + 2) ** 0.5"])
def test_a_site_interval_arithmetic_rules_out_asks_no_solver(text: str, monkeypatch) -> None:
    problem = _problem([(-0.5, 0.5)], text)

    def no_solver():
        raise AssertionError("the enclosure of the operand excludes the hazard")

    monkeypatch.setattr(z3, "Solver", no_solver)
    assert hazards.__wrapped__(problem, problem.rating, 500) == ()


def _hazard_node(expr):
    return next(n for n in proofs_hazards._walk(expr)
                if proofs_hazards._operand(n) is not None)


def test_a_division_by_the_number_zero_is_reported() -> None:
    problem = _problem([(-0.5, 0.5)], "v0 / 0")
    (site,) = hazards.__wrapped__(problem, problem.rating, 500)
    assert site.kind == "division by zero"


# (activity, variable values, ι, reached) with r = v1 / 2: the operand's value at those values is
# computed by hand, and the hazard happens exactly at its zero or on its negative side.
REACHED = [
    ("1 / (v0 - 0.5)", [0.5, 0.0], 0.3, True),
    ("1 / (v0 - 0.5)", [0.25, 0.0], 0.3, False),
    ("1 / (iota - 0.5)", [0.0, 0.0], 0.5, True),
    ("1 / (iota - 0.5)", [0.5, 0.0], 0.25, False),
    ("1 / (rating - 0.5)", [0.0, 1.0], 0.25, True),
    ("1 / (rating - 0.5)", [0.5, 0.5], 0.5, False),
    ("sqrt(v0 - 0.5)", [0.25, 0.0], 1.0, True),
    ("sqrt(v0 - 0.5)", [0.5, 0.0], 1.0, False),
    ("log(v0 - 0.5)", [0.5, 0.0], 1.0, True),
    ("log(v0 - 0.5)", [1.0, 0.0], 1.0, False),
    ("(v0 - 0.5) ** 0.5", [0.25, 0.0], 1.0, True),
    ("(v0 - 0.5) ** 0.5", [0.75, 0.0], 1.0, False),
    ("(v0 - 0.5) ** 0.5", [0.5, 0.0], 1.0, False),
    ("(v0 - 0.5) ** -1", [0.5, 0.0], 1.0, True),
    ("(v0 - 0.5) ** -2", [0.25, 0.0], 1.0, False),
    ("(v0 - 0.5) ** 0", [0.5, 0.0], 1.0, False),  # 0 ** 0 is 1
]


@pytest.mark.parametrize("activity, values, iota, reached", REACHED)
def test_a_model_reaches_a_site_exactly_where_the_runtime_meets_it(
        activity: str, values, iota: float, reached: bool) -> None:
    problem = _problem([(0, 1), (0, 1)], "v1 / 2", activity)
    assert proofs_hazards._reaches(problem, _hazard_node(problem.activity), values, iota) \
        is reached


@pytest.mark.parametrize("rating, reached", [(1.0, True), (0.5, False)])
def test_a_derived_activity_reaches_a_site_through_the_activity(rating: float,
                                                                reached: bool) -> None:
    problem = _problem([(0, 1)], "v0", "iota * rating", derived=("1 / (activity - 0.5)",))
    node = _hazard_node(problem.derived[0])
    assert proofs_hazards._reaches(problem, node, [rating], 0.5) is reached  # a = ι·r


def test_hazard_free_holds_only_where_interval_arithmetic_excludes_every_site():
    from ib2c.designer.expressions import Symbol, parse, resolve
    from ib2c.designer.intervals import Interval
    from ib2c.designer.proofs_hazards import hazard_free

    tree, _ = resolve(parse("sqrt(x) + 1 / (y + 2) + log(x + 1) + 3"),
                      lambda n: Symbol("input", n))

    def ranges(x, y):
        return lambda symbol: {"x": Interval(*x), "y": Interval(*y)}[symbol.key]

    assert hazard_free(tree, ranges((0, 1), (0, 1)))
    assert not hazard_free(tree, ranges((-1, 1), (0, 1)))  # the root of a negative
    assert not hazard_free(tree, ranges((0, 1), (-3, 0)))  # y + 2 reaches zero
    without_sites, _ = resolve(parse("x * y + 2"), lambda n: Symbol("input", n))
    assert hazard_free(without_sites, ranges((-1, 1), (-3, 0)))


def test_a_witness_exact_over_the_reals_is_moved_to_doubles_that_reach_the_site() -> None:
    # Over the reals v0 = -0.04 zeroes v0 + 0.2 ** 2; as doubles 0.2 ** 2 is 0.04000000000000001,
    # so the site's values must be that double's negative, which the runtime divides by zero at.
    problem = _problem([(-1, 1)], "v0 / sqrt(abs(v0 + 0.2 ** 2))")
    (site,) = hazards(problem, problem.rating, 500)
    env = {f"v{k}": v for k, v in site.values if k >= 0}
    hits: set = set()
    evaluate(problem.rating, env, hits)
    assert (site.start, site.end) in hits
    assert env["v0"] != -0.04


@pytest.mark.parametrize("text, free", [
    ("abs(v0) ** 0.5", True), ("abs(v0) ** 1.5", True), ("abs(v0) ** -0.5", False),
    ("v0 ** 0.5", False), ("(v0 + 2) ** 0.3", True)])
def test_a_positive_power_of_a_base_never_negative_needs_no_solver(text, free) -> None:
    # 0 ** y is 0 for y > 0: the intervals exclude the site once the base cannot be negative.
    from ib2c.designer.expressions import Symbol, parse, resolve
    from ib2c.designer.intervals import Interval
    from ib2c.designer.proofs_hazards import hazard_free

    tree, _ = resolve(parse(text), lambda n: Symbol("input", n))
    assert hazard_free(tree, lambda s: Interval(-1.0, 1.0)) is free

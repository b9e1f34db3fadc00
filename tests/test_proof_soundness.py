"""Every verdict of the principle proofs attacked: a "proved" is never broken, a "refuted" replays.

Random behaviours (ratings, activities and derived activities over one to three ranged values)
are decided query by query, each once through the whole engine and once with the interval
shortcut disabled, so that both verdict paths answer for themselves. A proved query is attacked
by sampling the declared ranges at random, at every corner and by a local search from the worst
sample towards the bound; the violation is computed here from the expressions with the
runtime's functions (not with the engine's own replay). A refuted query's counterexample must
lie in the declared ranges and break the claim when replayed the same way. Points where an IEEE
hazard occurs are outside the claims (hazards are reported on their own) and are skipped.
"""

from __future__ import annotations

import itertools
import math
import random

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ib2c.designer.proofs as proofs
from ib2c.designer.expressions import Binary, Call, Number, Symbol, children, parse, resolve
from ib2c.designer.expressions.evaluate import compile_expression
from ib2c.designer.proofs import Status, decide
from ib2c.designer.proofs_model import ACTIVITY, IOTA, RATING, Problem
from ib2c.designer.smt import SLACK

TIMEOUT_MS = 300
TOLERANCE = SLACK + 1e-12  # the proofs' slack, plus float rounding of values of order 1
RANGES = ((0.0, 1.0), (0.0, 5.0), (-1.0, 1.0), (-2.0, 3.0), (0.5, 2.0), (0.3, 0.3))
CONSTANTS = ("0", "0.5", "1", "2", "0.3", "0.2", "1.5")


def real(names: list[str]) -> st.SearchStrategy[str]:
    leaf = st.one_of(st.sampled_from(names), st.sampled_from(CONSTANTS))
    return st.recursive(leaf, lambda inner: st.one_of(
        st.tuples(inner, st.sampled_from("+-*"), inner).map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
        st.tuples(st.sampled_from(CONSTANTS), inner).map(lambda t: f"{t[0]} * {t[1]}"),
        st.tuples(st.sampled_from(("min", "max")), inner, inner).map(
            lambda t: f"{t[0]}({t[1]}, {t[2]})"),
        st.tuples(inner, st.sampled_from(("0", "-1", "0.2")), st.sampled_from(("1", "0.8"))).map(
            lambda t: f"clamp({t[0]}, {t[1]}, {t[2]})"),
        st.tuples(inner, inner, inner, inner).map(
            lambda t: f"select({t[0]} > {t[1]}, {t[2]}, {t[3]})"),
        st.tuples(st.sampled_from(("abs", "sin", "floor")), inner).map(lambda t: f"{t[0]}({t[1]})"),
        inner.map(lambda x: f"{x} / 2"), inner.map(lambda x: f"{x} ** 2"),
        inner.map(lambda x: f"sqrt(abs({x}))"), inner.map(lambda x: f"exp(-abs({x}))"),
    ), max_leaves=4)


@st.composite
def problems(draw) -> Problem:
    count = draw(st.integers(1, 3))
    names = [f"v{k}" for k in range(count)]
    bounds = tuple(draw(st.sampled_from(RANGES)) for _ in names)
    value = real(names)
    ramp = st.tuples(st.sampled_from(names), st.sampled_from(("0", "1", "0.2")),
                     st.sampled_from(("1", "0.3", "5", "0.2"))).map(
        lambda t: f"ramp({t[0]}, {t[1]}, {t[2]})")
    rating = draw(st.one_of(ramp, value.map(lambda x: f"clamp({x}, 0, 1)"), value,
                            value.map(lambda x: f"min(abs({x}) / 2, 1)"),
                            st.tuples(ramp, ramp).map(lambda t: f"max({t[0]}, 0.5 * {t[1]})")))
    factor = real([*names, "rating", "rating"])
    activity = draw(st.one_of(
        factor.map(lambda x: f"iota * clamp({x}, 0, 1)"), factor.map(lambda x: f"min(iota, {x})"),
        st.just("iota * rating"), factor.map(lambda x: f"iota * {x}"),
        factor.map(lambda x: f"select(rating > 0.5, iota * rating, {x})"),
        st.sampled_from(("iota * max(rating, 0.2)", "max(iota, rating) * 0.5", "iota + 1e-9",
                         "iota * sigmoid(rating, 0, 1)", "min(iota, rating + 0.3)"))))
    derived = draw(st.lists(st.one_of(
        st.sampled_from(("activity * 0.5", "min(1, activity + 0.1)", "activity * rating")),
        factor.map(lambda x: f"activity * clamp({x}, 0, 1)"),
        factor.map(lambda x: f"min(activity, {x})")), max_size=1))
    return Problem(tuple(("input", b) for b in bounds), (0.0, 1.0), None, _tree(rating),
                   _tree(activity), tuple(_tree(d) for d in derived))


_SPECIAL = {"iota": IOTA, "rating": RATING, "activity": ACTIVITY}


def _tree(text: str):
    tree, errors = resolve(parse(text), lambda n: _SPECIAL.get(n, Symbol("input", n)))
    assert not errors
    return tree


class Claims:
    """The queries' violations at a point, evaluated with the runtime's functions."""

    def __init__(self, problem: Problem) -> None:
        self.count = len(problem.variables)
        self.bounds = [b for _, b in problem.variables]

        def slot(symbol: Symbol) -> int:
            offset = {"iota": 0, "rating": 1, "activity": 2}.get(symbol.kind)
            return self.count + offset if offset is not None else int(symbol.key[1:])

        self.rating = compile_expression(problem.rating, slot)
        self.activity = compile_expression(problem.activity, slot)
        self.derived = [compile_expression(d, slot) for d in problem.derived]
        sites = [n for e in (problem.rating, problem.activity, *problem.derived)
                 for n in _walk(e) if _hazard_operand(n) is not None]
        self.hazards = [(n, compile_expression(_hazard_operand(n), slot),
                         compile_expression(n.right, slot) if isinstance(n, Binary) else None)
                        for n in sites]

    def values(self, point: list[float], iota: float):
        """(raw rating, raw activity, meta activity, derived), or None at a hazard."""
        slots = [*point, iota, 0.0, 0.0]
        raw_rating = self.rating(slots)
        slots[-2] = raw_rating if 0.0 <= raw_rating <= 1.0 else 0.0
        raw_activity = self.activity(slots)
        slots[-1] = raw_activity if 0.0 <= raw_activity <= 1.0 else 0.0
        derived = [d(slots) for d in self.derived]
        for node, operand, exponent in self.hazards:
            if _hazard(node, operand(slots), exponent(slots) if exponent else None):
                return None
        found = (raw_rating, raw_activity, slots[-1], *derived)
        return found if all(math.isfinite(v) for v in found) else None

    def violation(self, query: str, point: list[float], iota: float, index: int = 0) -> float:
        """How far the claim of `query` fails at one point (≤ 0 where it holds)."""
        found = self.values(point, iota)
        if found is None:
            return -math.inf
        raw_rating, raw_activity, activity, *derived = found
        outside = lambda v: max(-v, v - 1.0)  # noqa: E731
        if query == "rating_range":
            return outside(raw_rating)
        if query == "activity_range":
            return outside(raw_activity)
        if query == "limitation":
            return raw_activity - iota
        if query == "derived_range":
            return outside(derived[index])
        return derived[index] - activity  # derived_limit


def _hazard_operand(node):
    if isinstance(node, Binary) and node.op == "**" and isinstance(node.right, Number) \
            and node.right.value.is_integer() and node.right.value >= 0:
        return None  # always defined
    if isinstance(node, Binary) and node.op in ("/", "**"):
        return node.right if node.op == "/" else node.left
    if isinstance(node, Call) and node.func in ("sqrt", "log"):
        return node.args[0]
    return None


def _hazard(node, x: float, exponent: float | None) -> bool:
    """Whether the runtime meets the site's hazard, given its operand (and exponent)."""
    if isinstance(node, Call):
        return x < 0 if node.func == "sqrt" else x <= 0
    if node.op == "/":
        return x == 0
    return x < 0 and not float(exponent).is_integer() or x == 0 and exponent < 0


def _walk(expr):
    yield expr
    for child in children(expr):
        yield from _walk(child)


def _samples(claims: Claims, rng: random.Random, count: int) -> list[tuple[list[float], float]]:
    """Corners of the box (with ι at 0 and 1), then uniform draws."""
    axes = [(lo, hi) for lo, hi in claims.bounds]
    found = [(list(c[:-1]), c[-1]) for c in itertools.product(*axes, (0.0, 1.0))]
    for _ in range(count):
        found.append(([rng.uniform(lo, hi) for lo, hi in axes], rng.uniform(0.0, 1.0)))
    return found


def _climb(claims: Claims, violation, start: tuple[list[float], float]) -> float:
    """A local search from `start` that raises the violation, coordinate by coordinate."""
    axes = [*claims.bounds, (0.0, 1.0)]
    point = [*start[0], start[1]]
    best = violation(point[:-1], point[-1])
    for fraction in (0.25, 0.1, 0.03, 0.01, 0.001, 1e-5):
        improved = True
        while improved:
            improved = False
            for k, (lo, hi) in enumerate(axes):
                for sign in (-1.0, 1.0):
                    trial = list(point)
                    trial[k] = min(hi, max(lo, trial[k] + sign * fraction * (hi - lo)))
                    value = violation(trial[:-1], trial[-1])
                    if value > best:
                        best, point, improved = value, trial, True
    return best


def _attack(problem: Problem, query: str, index: int, rng: random.Random) -> float:
    """The largest violation found of a single-world query."""
    claims = Claims(problem)

    def violation(point, iota):
        return claims.violation(query, point, iota, index)

    samples = _samples(claims, rng, 150)
    scored = sorted(samples, key=lambda s: violation(*s), reverse=True)
    return max(_climb(claims, violation, s) for s in scored[:3])


def _attack_goal_state(problem: Problem, rng: random.Random) -> float:
    """Two situations with r = 0 and the same ι: the largest difference of their activities."""
    claims = Claims(problem)
    points = [p for p, _ in _samples(claims, rng, 150)]
    worst = -math.inf
    for iota in (0.0, 1.0, rng.random(), rng.random()):
        found = [claims.values(p, iota) for p in points]
        resting = [v[1] for v in found if v is not None and not 0.0 < v[0] <= 1.0]
        if len(resting) > 1:
            worst = max(worst, max(resting) - min(resting))
    return worst


def _attack_independence(problem: Problem, rng: random.Random) -> float:
    """The largest change of the rating when only ι changes."""
    claims = Claims(problem)
    worst = -math.inf
    for point, _ in _samples(claims, rng, 100):
        found = [claims.values(point, iota) for iota in (0.0, 1.0, rng.random())]
        ratings = [v[0] for v in found if v is not None]
        if len(ratings) > 1:
            worst = max(worst, max(ratings) - min(ratings))
    return worst


def _queries(problem: Problem) -> list[tuple[str, int]]:
    found = [("rating_range", 0), ("activity_range", 0), ("limitation", 0), ("goal_state", 0),
             ("independence", 0)]
    return found + [(q, k) for k in range(len(problem.derived))
                    for q in ("derived_range", "derived_limit")]


def _check_refutation(problem: Problem, query: str, index: int, outcome) -> None:
    """The counterexample lies in the ranges and breaks the claim when replayed."""
    claims = Claims(problem)
    for values, iota in outcome.worlds:
        assert 0.0 <= iota <= 1.0
        for value, (lo, hi) in zip(values, claims.bounds, strict=True):
            assert lo <= value <= hi, (query, values)
    if outcome.reason:
        return  # over the reals only: the model holds, the float replay differs by rounding
    if query == "goal_state":
        (first, iota), (second, other) = outcome.worlds
        assert iota == other
        a, b = claims.values(first, iota), claims.values(second, iota)
        assert a is not None and b is not None
        assert not 0.0 < a[0] <= 1.0 and not 0.0 < b[0] <= 1.0 and a[1] != b[1]
    elif query == "independence":
        (first, iota), (second, other) = outcome.worlds
        assert first == second
        assert claims.values(first, iota)[0] != claims.values(second, other)[0]
    else:
        ((point, iota),) = outcome.worlds
        assert claims.violation(query, point, iota, index) > 0.0, (query, point, iota)


@pytest.fixture
def without_shortcut(monkeypatch):
    """The engine with its interval shortcut disabled: every verdict comes from z3."""
    monkeypatch.setattr(proofs, "_shortcut", lambda problem, query: None)
    proofs._decide_cached.cache_clear()
    yield
    proofs._decide_cached.cache_clear()


def _verdicts_hold(problem: Problem, seed: int) -> list[Status]:
    rng = random.Random(seed)
    statuses = []
    for query, index in _queries(problem):
        outcome = decide(problem, query, index, TIMEOUT_MS)
        statuses.append(outcome.status)
        if outcome.status is Status.REFUTED:
            _check_refutation(problem, query, index, outcome)
        elif outcome.status is Status.PROVED:
            if query == "goal_state":
                worst = _attack_goal_state(problem, rng)
            elif query == "independence":
                worst = _attack_independence(problem, rng)
            else:
                worst = _attack(problem, query, index, rng)
            assert worst <= TOLERANCE, (query, index, worst)
    return statuses


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(problems(), st.integers(0, 2**32))
def test_every_verdict_survives_its_attack(problem, seed) -> None:
    _verdicts_hold(problem, seed)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                 HealthCheck.function_scoped_fixture])
@given(problems(), st.integers(0, 2**32))
def test_every_solver_verdict_survives_its_attack(without_shortcut, problem, seed) -> None:
    _verdicts_hold(problem, seed)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(problems(), st.integers(0, 2**32))
def test_every_shortcut_proof_survives_its_attack(problem, seed) -> None:
    # The interval shortcut alone: a proof it gives must hold without the solver's say.
    rng = random.Random(seed)
    for query, index in _queries(problem):
        single = proofs._relevant(problem, query, index)
        found = proofs._shortcut(single, query)
        if found is None:
            continue
        assert found.status is Status.PROVED
        if query == "goal_state":
            assert _attack_goal_state(problem, rng) <= TOLERANCE
        elif query == "independence":
            assert _attack_independence(problem, rng) <= TOLERANCE
        else:
            assert _attack(problem, query, index, rng) <= TOLERANCE, (query, index)

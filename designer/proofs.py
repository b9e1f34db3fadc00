"""Principles 1–3 decided for expression behaviours over the declared ranges (book §8.3.1).

Each query asks z3 for values inside the ranges that violate a principle by more than
`SLACK`: none (unsat) proves it over the reals; a model refutes it and becomes the
counterexample after it is replayed with the runtime's IEEE-754 functions; an unknown answer
(a timeout, or nonlinear arithmetic z3 cannot settle) leaves it undecided. A model that relies on
an over-approximated function (sin, exp, …) counts only when the replay confirms it.

Queries (with their codes):

- `P103` the raw target rating, activity and derived activities lie in [0, 1];
- `P101` activity limitation, a ≤ ι;
- `P102` every derived activity is at most the activity;
- `P201` goal-state activity: two situations with r = 0 and the same ι give the same a
  (inputs and state vary over their ranges, params are shared);
- `P301` target-rating independence: r is the same for any two values of ι.

Results are cached by the canonical problem (expressions and ranges, not names), so a network
with many copies of a behaviour pays for one proof.

>>> from ib2c.designer.check import check_network
>>> ir = check_network("tests/fixtures/activity_bad_limit.yaml").ir
>>> [(r.code, r.status.value) for r in prove_behaviour(ir.node("push"), ir)]
[('P103', 'proved'), ('P103', 'proved'), ('P101', 'refuted'), ('P201', 'proved'), \
('P301', 'proved')]
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import StrEnum

import z3

from ib2c.designer.diagnostics import Counterexample
from ib2c.designer.expressions import Binary, Call, Expr, Name, Symbol, free_symbols
from ib2c.designer.intervals import Interval, enclose
from ib2c.designer.ir import ExpressionBehaviour, ExprField, NetworkIR
from ib2c.designer.proofs_model import (
    ACTIVITY,
    IOTA,
    RATING,
    Names,
    Problem,
    World,
    describe,
    evaluate,
)
from ib2c.designer.smt import SLACK, one_shot_solver

TIMEOUT_MS = 2000
"""Default time box of one solver query [ms]."""

_RETRY_MARGIN = 1e-4  # a wider violation, asked for when the first model does not replay


class Status(StrEnum):
    """The outcome of one proof."""

    PROVED = "proved"
    REFUTED = "refuted"
    UNDECIDED = "undecided"


@dataclass(frozen=True)
class Outcome:
    """A query's answer in canonical terms (what the cache holds).

    Attributes:
        status: proved, refuted or undecided.
        worlds: for a refutation, (variable values, ι) of each copy.
        reason: why it is undecided, or a remark on a refutation.
    """

    status: Status
    worlds: tuple[tuple[tuple[float, ...], float], ...] = ()
    reason: str = ""


@dataclass(frozen=True)
class ProofResult:
    """One principle decided for one behaviour.

    Attributes:
        behaviour: the behaviour's qualified name.
        principle: `P1`, `P2` or `P3`.
        code: the diagnostic code of a refutation (`P101`, `P102`, `P103`, `P201`, `P301`).
        claim: what was decided, e.g. `activity ≤ activation`.
        status: proved, refuted or undecided.
        field: the expression the claim is about (its position is reported).
        counterexample: for a refutation, the values and what they give.
        reason: why it is undecided.
    """

    behaviour: str
    principle: str
    code: str
    claim: str
    status: Status
    field: ExprField
    counterexample: Counterexample | None = None
    reason: str = ""


Goal = Callable[[Sequence[World], float], z3.BoolRef]
Replay = Callable[[Problem, Sequence[tuple[Sequence[float], float]]], bool]


def decide(problem: Problem, query: str, index: int = 0, timeout_ms: int = TIMEOUT_MS
           ) -> Outcome:
    """Decide one query (see the module docstring) for a problem, with caching.

    Args:
        problem: the canonical problem.
        query: `rating_range`, `activity_range`, `limitation`, `derived_range`,
            `derived_limit`, `goal_state` or `independence`.
        index: which derived activity, for the derived queries.
        timeout_ms: time box of the solver [ms].

    Returns:
        The outcome.
    """
    relevant = _relevant(problem, query, index)
    return _decide_cached(relevant, query, 0, timeout_ms)


def _relevant(problem: Problem, query: str, index: int) -> Problem:
    # Drop what a query does not read, so more behaviours share one cache entry.
    derived = (problem.derived[index],) if query.startswith("derived") else ()
    return Problem(problem.variables, problem.iota, problem.sources, problem.rating,
                   problem.activity, derived)


@functools.lru_cache(maxsize=65536)
def _decide_cached(problem: Problem, query: str, index: int, timeout_ms: int) -> Outcome:
    shortcut = _shortcut(problem, query)
    if shortcut is not None:
        return shortcut
    build, replay = _QUERIES[query]
    for margin in (SLACK, _RETRY_MARGIN):
        worlds = _worlds(problem, query)
        solver = one_shot_solver()
        solver.set("timeout", timeout_ms)
        for world in worlds:
            solver.add(*world.constraints())
        solver.add(build(worlds, margin, index))
        answer = solver.check()
        if answer == z3.unsat:
            return Outcome(Status.PROVED) if margin == SLACK else _unconfirmed(worlds)
        if answer == z3.unknown:
            reason = solver.reason_unknown()
            if "timeout" in reason or "canceled" in reason:
                reason = f"time box of {timeout_ms} ms"
            return Outcome(Status.UNDECIDED, reason=f"the solver gave up ({reason})")
        model = solver.model()
        values = tuple((tuple(v), iota) for v, iota in (w.values(model) for w in worlds))
        exact = not any(w.encoder.approximated for w in worlds)
        if replay(problem, values, index):
            return Outcome(Status.REFUTED, values)
        if exact and margin == _RETRY_MARGIN:
            return Outcome(Status.REFUTED, values, "holds over the reals; float replay differs "
                           "by rounding")
    # Only an approximated function's model that does not replay at either margin gets here.
    return _unconfirmed(worlds)


def _unconfirmed(worlds: Sequence[World]) -> Outcome:
    used = sorted(set().union(*(w.encoder.approximated for w in worlds)))
    return Outcome(Status.UNDECIDED, reason="the solver's counterexample relies on the "
                   f"over-approximation of {', '.join(used) or 'rounding'} and does not replay "
                   "with the IEEE-754 functions")


def _worlds(problem: Problem, query: str) -> list[World]:
    if query == "goal_state":
        shared = {k: z3.Real(f"v{k}") for k, (kind, _) in enumerate(problem.variables)
                  if kind == "param"}
        if problem.sources is None:
            iota = z3.Real("iota")
            first = World(problem, "_1", shared, iota)
            second = World(problem, "_2", shared, iota)
            first.facts += [iota >= problem.iota[0], iota <= problem.iota[1]]
            return [first, second]
        first, second = World(problem, "_1", shared), World(problem, "_2", shared)
        first.facts.append(first.iota == second.iota)
        return [first, second]
    if query == "independence":
        collapsed = Problem(problem.variables, problem.iota, None, problem.rating,
                            problem.activity)
        first = World(collapsed, "_1")
        second = World(collapsed, "_2", dict(enumerate(first.terms)))
        return [first, second]
    return [World(problem, "")]


def _shortcut(problem: Problem, query: str) -> Outcome | None:
    """Proofs that need no solver: syntactic facts and interval enclosures (both sound)."""
    if query == "independence" and IOTA not in free_symbols(problem.rating):
        return Outcome(Status.PROVED)
    if query == "goal_state" and free_symbols(problem.activity) <= {IOTA, RATING}:
        return Outcome(Status.PROVED)  # a function of ι and r alone is constant when both are
    bounds = _bounds_of(problem)
    field = {"rating_range": problem.rating, "activity_range": problem.activity}.get(query)
    if query == "derived_range":
        field = problem.derived[0] if len(problem.derived) == 1 else None
    if field is not None and _within_unit(enclose(field, bounds)):
        return Outcome(Status.PROVED)
    if query == "limitation" and _bounded_by(problem.activity, IOTA, bounds):
        return Outcome(Status.PROVED)
    if query == "derived_limit" and len(problem.derived) == 1 \
            and _bounded_by(problem.derived[0], ACTIVITY, bounds):
        return Outcome(Status.PROVED)
    return None


def _bounds_of(problem: Problem) -> Callable[[Symbol], Interval | None]:
    def bounds(symbol: Symbol) -> Interval | None:
        if symbol.kind == "iota":
            return Interval(*problem.iota)
        if symbol.kind in ("rating", "activity"):
            return Interval(0.0, 1.0)
        found = problem.variables[int(symbol.key[1:])][1]
        return Interval(*found) if found is not None else None

    return bounds


def _within_unit(found: Interval | None) -> bool:
    return found is not None and found.lo >= -SLACK and found.hi <= 1 + SLACK


def _bounded_by(expr: Expr, symbol: Symbol, bounds) -> bool:
    """Tell whether `expr` ≤ the (non-negative) value of `symbol` by its form alone.

    The forms: the symbol itself, its product with a factor at most 1, a minimum with it
    among the arguments, a select whose branches are such, or an expression at most 0 (within
    `SLACK`, like the other bounds: an enclosure of an exact 0 is rounded outward).
    """
    if isinstance(expr, Name) and expr.symbol == symbol:
        return True
    if isinstance(expr, Binary) and expr.op == "*":
        for own, other in ((expr.left, expr.right), (expr.right, expr.left)):
            if isinstance(own, Name) and own.symbol == symbol:
                factor = enclose(other, bounds)
                if factor is not None and factor.hi <= 1 + SLACK:
                    return True
    if isinstance(expr, Call) and expr.func == "min":
        return any(_bounded_by(a, symbol, bounds) for a in expr.args)
    if isinstance(expr, Call) and expr.func == "select":
        return all(_bounded_by(a, symbol, bounds) for a in expr.args[1:])
    found = enclose(expr, bounds)
    return found is not None and found.hi <= SLACK


def _outside(term: z3.ArithRef, margin: float) -> z3.BoolRef:
    return z3.Or(term < -margin, term > 1 + margin)


def _in_unit(value: float) -> bool:
    return 0.0 <= value <= 1.0


_QUERIES: dict[str, tuple[Callable, Callable]] = {
    "rating_range": (
        lambda w, m, k: _outside(w[0].raw_rating, m),
        lambda p, v, k: not _in_unit(evaluate(p, *v[0]).raw_rating)),
    "activity_range": (
        lambda w, m, k: _outside(w[0].raw_activity, m),
        lambda p, v, k: not _in_unit(evaluate(p, *v[0]).raw_activity)),
    "limitation": (
        lambda w, m, k: w[0].raw_activity - w[0].iota > m,
        lambda p, v, k: evaluate(p, *v[0]).raw_activity > v[0][1]),
    "derived_range": (
        lambda w, m, k: _outside(w[0].raw_derived[k], m),
        lambda p, v, k: not _in_unit(evaluate(p, *v[0]).derived[k])),
    "derived_limit": (
        lambda w, m, k: w[0].raw_derived[k] - w[0].activity > m,
        lambda p, v, k: (lambda e: e.derived[k] > e.activity)(evaluate(p, *v[0]))),
    "goal_state": (
        lambda w, m, k: z3.And(w[0].rating == 0, w[1].rating == 0,
                               w[0].raw_activity - w[1].raw_activity > m),
        lambda p, v, k: (lambda a, b: a.rating == 0 == b.rating
                         and a.raw_activity != b.raw_activity)(evaluate(p, *v[0]),
                                                               evaluate(p, *v[1]))),
    "independence": (
        lambda w, m, k: w[0].raw_rating - w[1].raw_rating > m,
        lambda p, v, k: evaluate(p, *v[0]).raw_rating != evaluate(p, *v[1]).raw_rating),
}


def prove_behaviour(node: ExpressionBehaviour, ir: NetworkIR, timeout_ms: int = TIMEOUT_MS
                    ) -> list[ProofResult]:
    """Decide principles 1–3 (and the meta ranges) for one expression behaviour."""
    problem, names = describe(node, ir)
    results = []

    def add(principle: str, code: str, claim: str, query: str, field: ExprField,
            index: int = 0) -> None:
        outcome = decide(problem, query, index, timeout_ms)
        example = _counterexample(problem, names, outcome) \
            if outcome.status is Status.REFUTED else None
        results.append(ProofResult(node.name, principle, code, claim, outcome.status, field,
                                   example, outcome.reason))

    add("P1", "P103", "target rating in [0, 1]", "rating_range", node.rating)
    add("P1", "P103", "activity in [0, 1]", "activity_range", node.activity)
    add("P1", "P101", "activity ≤ activation", "limitation", node.activity)
    for k, (name, field) in enumerate(node.derived):
        add("P1", "P103", f"derived activity `{name}` in [0, 1]", "derived_range", field, k)
        add("P1", "P102", f"derived activity `{name}` ≤ activity", "derived_limit", field, k)
    add("P2", "P201", "activity constant when r = 0 and ι is fixed", "goal_state",
        node.activity)
    through = _activation_through_state(node)
    if through is not None:
        # Within one cycle r may not see ι, but a state fed by ι carries it into the next.
        results.append(ProofResult(
            node.name, "P3", "P301", "target rating independent of ι", Status.REFUTED,
            node.rating, reason=f"it reads state `{through}`, whose next value depends on ι"))
    else:
        add("P3", "P301", "target rating independent of ι", "independence", node.rating)
    return results


def _activation_through_state(node: ExpressionBehaviour) -> str | None:
    """A state the rating reads whose next value depends on ι, now or through other states."""
    driven = {"iota", "activity"}  # activity and derived activities are made from ι
    fed: set[str] = set()
    changed = True
    while changed:
        changed = False
        for state in node.state:
            if state.name in fed:
                continue
            reads = free_symbols(state.next.expr)
            if any(symbol.kind in driven or (symbol.kind == "state"
                                             and symbol in {s.symbol for s in node.state
                                                            if s.name in fed})
                   for symbol in reads):
                fed.add(state.name)
                changed = True
    read = free_symbols(node.rating.expr)
    return next((s.name for s in node.state if s.name in fed and s.symbol in read), None)


def _counterexample(problem: Problem, names: Names, outcome: Outcome) -> Counterexample:
    assignment: list[tuple[str, float]] = []
    results: list[tuple[str, float]] = []
    copies = len(outcome.worlds)
    for n, (values, iota) in enumerate(outcome.worlds):
        suffix = f"[{n + 1}]" if copies > 1 else ""
        sources = _sources(problem, names, values, iota)
        for k, (kind, _) in enumerate(problem.variables):
            if kind != "source":
                assignment.append((names.variables[k] + suffix, values[k]))
        assignment += [(name + suffix, value) for name, value in sources]
        assignment.append(("iota" + suffix, iota))
        e = evaluate(problem, values, iota)
        results += [("rating" + suffix, e.raw_rating), ("activity" + suffix, e.raw_activity)]
        results += [(f"derived.{d}{suffix}", v) for d, v in zip(names.derived, e.derived,
                                                                strict=False)]
    return Counterexample(tuple(_dedupe(assignment)), tuple(results))


def _dedupe(pairs: list[tuple[str, float]]) -> list[tuple[str, float]]:
    seen: dict[str, float] = {}
    for name, value in pairs:
        seen.setdefault(name, value)
    return list(seen.items())


def _sources(problem: Problem, names: Names, values: Sequence[float], iota: float
             ) -> list[tuple[str, float]]:
    """Stimulation and inhibition values that give ι (when ι was one collapsed variable)."""
    if problem.sources is not None:
        stimulation, inhibitions = problem.sources
        found = []
        if names.stimulation is not None and isinstance(stimulation, int):
            found.append((names.stimulation, values[stimulation]))
        for name, item in zip(names.inhibitions, inhibitions, strict=True):
            if name is not None and isinstance(item, int):
                found.append((name, values[item]))
        return found
    found = []
    inhibiting = [n for n in names.inhibitions if n is not None]
    if names.stimulation is not None:
        found.append((names.stimulation, iota))
        found += [(n, 0.0) for n in inhibiting]
    elif inhibiting:
        top = problem.iota[1] or 1.0
        found.append((inhibiting[0], 1.0 - iota / top))
        found += [(n, 0.0) for n in inhibiting[1:]]
    return found

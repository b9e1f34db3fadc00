"""An expression behaviour as a canonical, hashable proof problem, and its z3 worlds.

`describe(node, ir)` renames every value an expression behaviour reads to `v0, v1, …` with its
range (spec §4: an input's `range`, activity inputs and meta signals [0, 1], a param's value or
its declared `range`, state unbounded unless ranged), substitutes fixed params and `dt` by their
numbers, and records how the activation is formed. Two behaviours with the same expressions
over the same ranges give equal problems, so proof results are cached by problem, not by name.

The activation ι = s·(1 − max i_k) is one variable over [0, 1] when the stimulation and
inhibition sources are read nowhere else (a principle is a property of the behaviour, whatever
stimulates it today); otherwise the sources are variables and ι is their product, so
correlations with the inputs are kept.

>>> from ib2c.designer.check import check_network
>>> ir = check_network("tests/fixtures/activity_bad_limit.yaml").ir
>>> problem, names = describe(ir.node("push"), ir)
>>> problem.variables, problem.iota, names.variables
((('input', (0.0, 5.0)),), (0.0, 1.0), ('d',))
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import z3

from ib2c.designer.expressions import Expr, Name, Number, Symbol, children
from ib2c.designer.expressions.ast import rebuilt
from ib2c.designer.expressions.evaluate import compile_expression
from ib2c.designer.intervals import Interval
from ib2c.designer.ir import (
    ExpressionBehaviour,
    ModuleIR,
    NetworkIR,
    Ref,
    SignalKind,
    SkillBehaviour,
)
from ib2c.designer.smt import Encoder, meta, number
from ib2c.designer.smt_terms import (
    equal,
    greater,
    greater_equal,
    if_then_else,
    less_equal,
    multiply,
    subtract,
)
from ib2c.library import registry

Bounds = tuple[float, float] | None
IOTA = Symbol("iota", "iota")
RATING = Symbol("rating", "rating")
ACTIVITY = Symbol("activity", "activity")
_UNIT = (0.0, 1.0)
_META = frozenset({SignalKind.ACTIVITY_INPUT, SignalKind.ACTIVITY, SignalKind.DERIVED,
                   SignalKind.TARGET_RATING, SignalKind.ACTIVATION})


@dataclass(frozen=True)
class Problem:
    """What the proofs of one expression behaviour depend on, and nothing else.

    Attributes:
        variables: (kind, bounds) of v0, v1, …; kind is `input`, `param`, `state` or `source`.
        iota: the range of ι.
        sources: None when ι is a free variable over `iota`; else (stimulation, inhibitions),
            each a variable index or a constant.
        rating: the rating expression over the canonical symbols.
        activity: the activity expression (may read `rating`).
        derived: the derived activities (may read `activity`).
        outputs: the output expressions.
        states: the next-state expressions, aligned with `state_indices`.
        state_indices: the variable index of each state.
    """

    variables: tuple[tuple[str, Bounds], ...]
    iota: tuple[float, float]
    sources: tuple[int | float, tuple[int | float, ...]] | None
    rating: Expr
    activity: Expr
    derived: tuple[Expr, ...] = ()
    outputs: tuple[Expr, ...] = ()
    states: tuple[Expr, ...] = ()
    state_indices: tuple[int, ...] = ()


@dataclass(frozen=True)
class Names:
    """How the canonical variables are called in the behaviour, for counterexamples.

    Attributes:
        variables: the name of each variable (local input, param or state name).
        stimulation: the stimulation source as written, or None for a constant.
        inhibitions: the inhibition sources as written (None for constants).
        derived: the names of the derived activities.
    """

    variables: tuple[str, ...]
    stimulation: str | None
    inhibitions: tuple[str | None, ...]
    derived: tuple[str, ...] = ()


def ref_bounds(ref: Ref, ir: NetworkIR) -> Bounds:
    """The range a referenced value may take (None: unbounded).

    Examples:
        >>> from ib2c.designer.check import check_network
        >>> ir = check_network("tests/fixtures/turn_and_stop.yaml").ir
        >>> ref_bounds(ir.node("stop").inputs[0].ref, ir)
        (0.0, 4.0)
    """
    if ref.kind is SignalKind.CONSTANT:
        value = ref.constant if ref.constant is not None else 0.0
        return (value, value)
    if ref.kind in _META:
        return _UNIT
    if ref.node is None:
        try:
            return ir.input(ref.port).bounds
        except KeyError:
            return None
    try:
        node = ir.node(ref.node)
    except KeyError:
        return None
    if isinstance(node, SkillBehaviour | ModuleIR):
        signature = registry.signature(node.skill)
        port = next((p for p in signature.outputs if p.name == ref.port), None) \
            if signature else None
        return port.range if port is not None else None
    return None


def describe(node: ExpressionBehaviour, ir: NetworkIR) -> tuple[Problem, Names]:
    """The canonical problem of an expression behaviour and the names of its variables.

    Kept in `ir.memo`: every rule describes every behaviour, some several times.
    """
    key = ("describe", node.name)
    found = ir.memo.get(key)
    if found is None or found[0] is not node:
        found = ir.memo[key] = (node, _describe(node, ir))
    return found[1]


def _describe(node: ExpressionBehaviour, ir: NetworkIR) -> tuple[Problem, Names]:
    variables: list[tuple[str, Bounds]] = []
    names: list[str] = []
    by_signal: dict[tuple, int] = {}
    mapping: dict[Symbol, Expr] = {IOTA: Name("iota", IOTA)}

    def variable(signal: tuple, kind: str, bounds: Bounds, name: str) -> int:
        if signal not in by_signal:
            by_signal[signal] = len(variables)
            variables.append((kind, bounds))
            names.append(name)
        return by_signal[signal]

    def canonical(index: int) -> Expr:
        return Name(f"v{index}", Symbol("input", f"v{index}"))

    for local in node.inputs:
        ref = local.ref
        if ref.kind is SignalKind.CONSTANT:
            mapping[local.symbol] = Number(ref.constant or 0.0)
            continue
        index = variable((ref.key, ref.delay), "input", ref_bounds(ref, ir), local.name)
        mapping[local.symbol] = canonical(index)
    state_indices = []
    for state in node.state:
        index = variable(("state", state.symbol.key), "state", state.range, state.name)
        mapping[state.symbol] = canonical(index)
        state_indices.append(index)
    for name, symbol in node.symbols:
        if name == "dt":
            mapping[symbol] = Number(ir.dt)
        elif name == "iota":
            mapping[symbol] = Name("iota", IOTA)
        elif name == "rating":
            mapping[symbol] = Name("rating", RATING)
        else:
            mapping[symbol] = Name("activity", ACTIVITY)

    def lookup(symbol: Symbol) -> Expr:
        if symbol in mapping:
            return mapping[symbol]
        if symbol.kind == "param":
            param = ir.param(symbol.key)
            lo, hi = param.bounds
            if lo == hi:
                mapping[symbol] = Number(param.value)
            else:
                mapping[symbol] = canonical(variable(("param", symbol.key), "param", (lo, hi),
                                                     param.name))
            return mapping[symbol]
        raise KeyError(symbol)

    def rename(expr: Expr) -> Expr:
        return substitute(expr, lookup)

    rating, activity = rename(node.rating.expr), rename(node.activity.expr)
    derived = tuple(rename(f.expr) for _, f in node.derived)
    outputs = tuple(rename(f.expr) for _, f in node.outputs)
    states = tuple(rename(s.next.expr) for s in node.state)
    refs = (node.stimulation, *node.inhibition)
    shared = any((r.key, r.delay) in by_signal for r in refs if r.kind is not SignalKind.CONSTANT)
    stimulation = _source_bounds(node.stimulation, ir)
    inhibition = [_source_bounds(r, ir) for r in node.inhibition]
    # A principle is a property of the behaviour, not of its wiring: ι ranges over [0, 1]
    # (unless its sources are read as inputs too; then their relation is kept exactly).
    iota = _UNIT
    sources = None
    if shared:
        items = []
        for ref, bounds in zip(refs, (stimulation, *inhibition), strict=True):
            if ref.kind is SignalKind.CONSTANT:
                items.append(bounds[0])
            else:
                items.append(variable((ref.key, ref.delay), "source", bounds, ref.text))
        sources = (items[0], tuple(items[1:]))
    problem = Problem(tuple(variables), iota, sources, rating, activity, derived, outputs,
                      states, tuple(state_indices))
    labels = Names(tuple(names), None if node.stimulation.kind is SignalKind.CONSTANT
                   else node.stimulation.text,
                   tuple(None if r.kind is SignalKind.CONSTANT else r.text
                         for r in node.inhibition),
                   node.derived_names)
    return problem, labels


def _source_bounds(ref: Ref, ir: NetworkIR) -> tuple[float, float]:
    bounds = ref_bounds(ref, ir) or _UNIT
    return (max(0.0, min(bounds[0], 1.0)), max(0.0, min(bounds[1], 1.0)))


def substitute(expr: Expr, lookup: Callable[[Symbol], Expr]) -> Expr:
    """A copy of `expr` whose names are replaced by `lookup(symbol)` (offsets kept).

    Examples:
        >>> from ib2c.designer.expressions import parse, resolve, to_source
        >>> tree, _ = resolve(parse("x + 1"), lambda n: Symbol("input", n))
        >>> to_source(substitute(tree, lambda s: Number(2.0)))
        '2 + 1'
    """
    if isinstance(expr, Name):
        assert expr.symbol is not None
        replacement = lookup(expr.symbol)
        return dataclasses.replace(replacement, start=expr.start, end=expr.end)
    parts = children(expr)
    if not parts:
        return expr
    replaced = tuple(substitute(p, lookup) for p in parts)
    # A part without names (numbers only) comes back as itself: its node is handed on.
    if hasattr(expr, "args"):
        return rebuilt(expr, args=replaced)
    if hasattr(expr, "operand"):
        return rebuilt(expr, operand=replaced[0])
    return rebuilt(expr, left=replaced[0], right=replaced[1])


class World:
    """One copy of a behaviour's values as z3 terms: variables, ι, r, a and derived activities.

    Args:
        problem: the behaviour's problem.
        tag: distinguishes the variables of several copies in one query.
        shared: terms of variables this copy shares with another (by index).
        iota: a term to use for ι instead of a fresh one (collapsed ι only).
    """

    def __init__(self, problem: Problem, tag: str, shared: dict[int, z3.ArithRef] | None = None,
                 iota: z3.ArithRef | None = None) -> None:
        self.problem = problem
        self.terms = [
            (shared or {}).get(k) if k in (shared or {}) else z3.Real(f"v{k}{tag}")
            for k in range(len(problem.variables))
        ]
        self.facts: list[z3.BoolRef] = []
        for term, (_, bounds) in zip(self.terms, problem.variables, strict=True):
            if bounds is not None:
                if bounds[0] > -math.inf:
                    self.facts.append(greater_equal(term, number(bounds[0])))
                if bounds[1] < math.inf:
                    self.facts.append(less_equal(term, number(bounds[1])))
        self.iota = iota if iota is not None else z3.Real(f"iota{tag}")
        if iota is None:
            if problem.sources is None:
                self.facts += [greater_equal(self.iota, number(problem.iota[0])),
                               less_equal(self.iota, number(problem.iota[1]))]
            else:
                self.facts.append(equal(self.iota, self._activation()))
        self.encoder = Encoder(self._variable, self._bounds)
        self.raw_rating = self.encoder.real(problem.rating)
        self.rating = meta(self.raw_rating)
        self.raw_activity = self.encoder.real(problem.activity)
        self.activity = meta(self.raw_activity)
        self.raw_derived = [self.encoder.real(d) for d in problem.derived]

    def _activation(self) -> z3.ArithRef:
        stimulation, inhibitions = self.problem.sources  # type: ignore[misc]
        inhibition: z3.ArithRef = number(0.0)
        for item in inhibitions:
            term = self._item(item)
            inhibition = if_then_else(greater(term, inhibition), term, inhibition)
        return multiply(self._item(stimulation), subtract(number(1.0), inhibition))

    def _item(self, item: int | float) -> z3.ArithRef:
        return self.terms[item] if isinstance(item, int) else number(item)

    def _variable(self, symbol: Symbol) -> z3.ArithRef:
        if symbol.kind == "iota":
            return self.iota
        if symbol.kind == "rating":
            return self.rating
        if symbol.kind == "activity":
            return self.activity
        return self.terms[int(symbol.key[1:])]

    def _bounds(self, symbol: Symbol) -> Interval | None:
        if symbol.kind == "iota":
            return Interval(*self.problem.iota)
        if symbol.kind in ("rating", "activity"):
            return Interval(0.0, 1.0)
        bounds = self.problem.variables[int(symbol.key[1:])][1]
        return Interval(*bounds) if bounds is not None else None

    def constraints(self, hazard_free: bool = True) -> list[z3.BoolRef]:
        """Ranges, the facts about approximated functions, and the absence of hazards.

        Args:
            hazard_free: assume that no hazard of r and a occurs (the principle queries);
                False for the hazard queries themselves, which ask whether one can.
        """
        domain = self.encoder.domain if hazard_free else []
        return [*self.facts, *self.encoder.side, *domain, *self.encoder.monotonicity()]

    def values(self, model: z3.ModelRef) -> tuple[list[float], float]:
        """The float values of the variables and of ι in a model."""
        from ib2c.designer.smt import value_of

        return [value_of(model, t) for t in self.terms], value_of(model, self.iota)


@dataclass(frozen=True)
class Evaluation:
    """What the runtime computes from given values: raw and sanitised r and a, derived."""

    raw_rating: float
    rating: float
    raw_activity: float
    activity: float
    derived: tuple[float, ...]


@functools.lru_cache(maxsize=4096)
def _compiled(problem: Problem) -> tuple:
    count = len(problem.variables)

    def slot(symbol: Symbol) -> int:
        if symbol.kind == "iota":
            return count
        if symbol.kind == "rating":
            return count + 1
        if symbol.kind == "activity":
            return count + 2
        return int(symbol.key[1:])

    return (compile_expression(problem.rating, slot), compile_expression(problem.activity, slot),
            tuple(compile_expression(d, slot) for d in problem.derived))


def evaluate(problem: Problem, values: Sequence[float], iota: float) -> Evaluation:
    """Evaluate r, a and the derived activities with the runtime's IEEE-754 functions.

    Examples:
        >>> from ib2c.designer.check import check_network
        >>> ir = check_network("tests/fixtures/activity_bad_limit.yaml").ir
        >>> problem, _ = describe(ir.node("push"), ir)
        >>> evaluate(problem, [1.0], 0.2).activity
        0.5
    """
    rating_of, activity_of, derived_of = _compiled(problem)
    slots = [*values, iota, 0.0, 0.0]
    raw_rating = rating_of(slots)
    rating = raw_rating if 0.0 <= raw_rating <= 1.0 else 0.0
    slots[-2] = rating
    raw_activity = activity_of(slots)
    activity = raw_activity if 0.0 <= raw_activity <= 1.0 else 0.0
    slots[-1] = activity
    return Evaluation(raw_rating, rating, raw_activity, activity,
                      tuple(d(slots) for d in derived_of))

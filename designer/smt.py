"""Expressions as z3 terms over the reals, for the principle proofs.

`Encoder.real(expr)` turns a resolved expression into a z3 real term. Every operator and every
piecewise function of the catalogue is encoded exactly (`+ - * /`, comparisons, `and or not`,
`select`, `min max abs clamp ramp floor ceil`, integer powers); the transcendental ones (`sqrt exp
log sin cos tan atan2 hypot sigmoid wrap_angle` and general `**`) become uninterpreted functions
constrained by sound facts: their range, their interval image over the argument's enclosure,
monotonicity, and exact identities such as sqrt(x)² = x. A proof with these facts holds for the
real functions; a counterexample that uses one of them may be spurious, so the caller must
confirm it numerically (`Encoder.approximated` names the functions involved).

The encoding is over the reals: float rounding is not modelled. The callers guard against it by
asking for violations larger than `SLACK` and by replaying every counterexample with the
IEEE-754 functions the runtime uses.

IEEE hazards — a division by zero, the root of a negative, the logarithm of a non-positive number,
a power with no real value — are collected per site with the condition under which they occur
(`Encoder.hazards`); `Encoder.domain` holds the facts that none occurs. Principle queries assume
the domain facts, because hazard sites are reported on their own and the runtime replaces a
NaN or infinite meta signal by 0.

>>> import z3
>>> from ib2c.designer.expressions import parse, resolve, Symbol
>>> tree, _ = resolve(parse("clamp(x / k, 0, 1)"), lambda n: Symbol("input", n))
>>> x, k = z3.Reals("x k")
>>> enc = Encoder({Symbol("input", "x"): x, Symbol("input", "k"): k}.__getitem__)
>>> solver = z3.Solver()
>>> solver.add(enc.real(tree) > 1, *enc.side)
>>> solver.check()
unsat
>>> [h.kind for h in enc.hazards]
['division by zero']
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field

import z3

from ib2c.designer.expressions import (
    Binary,
    Call,
    Compare,
    Expr,
    Logic,
    Name,
    Number,
    Symbol,
    Unary,
)
from ib2c.designer.intervals import PI_UP, Interval, enclose
from ib2c.designer.smt_terms import (
    add,
    applied,
    conjunction,
    divide,
    equal,
    greater,
    greater_equal,
    if_then_else,
    implies,
    less,
    less_equal,
    multiply,
    negation,
    negative,
    subtract,
    unequal,
)

SLACK = 1e-9
"""Violations smaller than this are ignored: they are within float rounding of the real model."""

_ARITIES = (("sqrt", 1), ("exp", 1), ("log", 1), ("sin", 1), ("cos", 1), ("tan", 1),
            ("atan2", 2), ("hypot", 2), ("sigmoid", 1), ("wrap_angle", 1), ("pow", 2))
_MONOTONE = frozenset({"sqrt", "exp", "log", "sigmoid"})


@dataclass(frozen=True)
class _Symbols:
    """The uninterpreted functions and constants of one z3 context."""

    context: z3.Context
    functions: dict[str, z3.FuncDeclRef]
    pi_down: z3.ArithRef  # strictly below π, to stay sound
    pi_bound: z3.ArithRef


_SYMBOLS: dict[int, _Symbols] = {}


def _symbols() -> _Symbols:
    """The symbols of z3's current default context (`own_default_context` may replace it)."""
    context = z3.main_ctx()
    found = _SYMBOLS.get(id(context))
    if found is None or found.context is not context:
        real = z3.RealSort(context)
        found = _Symbols(
            context,
            {name: z3.Function(f"ib2c_{name}", *([real] * arity), real)
             for name, arity in _ARITIES},
            z3.RealVal("3.14159265358979", context), z3.RealVal(repr(PI_UP), context))
        _SYMBOLS[id(context)] = found
    return found


@dataclass(frozen=True)
class Hazard:
    """One place where an IEEE special value can arise.

    Attributes:
        kind: `division by zero`, `square root of a negative`, `logarithm of a non-positive
            number` or `power without a real value`.
        node: the sub-expression (its offsets locate it in the source text).
        condition: when it happens (a z3 condition over the encoder's variables).
    """

    kind: str
    node: Expr
    condition: z3.BoolRef


@dataclass
class Encoder:
    """Encodes expressions over one set of variables.

    Attributes:
        variable: the z3 term of a symbol (a variable or a constant).
        bounds: the interval of a symbol, used to tighten the facts about transcendental
            functions (None: unbounded).
        side: facts about the uninterpreted functions; always assert them.
        domain: facts that no IEEE hazard occurs.
        hazards: every hazard site met, with its condition.
        approximated: names of the functions encoded by facts rather than exactly.
    """

    variable: Callable[[Symbol], z3.ArithRef]
    bounds: Callable[[Symbol], Interval | None] = lambda symbol: None
    side: list[z3.BoolRef] = field(default_factory=list)
    domain: list[z3.BoolRef] = field(default_factory=list)
    hazards: list[Hazard] = field(default_factory=list)
    approximated: set[str] = field(default_factory=set)
    _path: list[z3.BoolRef] = field(default_factory=list)
    _applications: dict[str, list[z3.ArithRef]] = field(default_factory=dict)

    # -- public ----------------------------------------------------------------------------
    def real(self, expr: Expr) -> z3.ArithRef:
        """The z3 term of a real-valued expression."""
        if isinstance(expr, Number):
            return number(expr.value)
        if isinstance(expr, Name):
            assert expr.symbol is not None, f"unresolved name {expr.id}"
            return self.variable(expr.symbol)
        if isinstance(expr, Unary):
            inner = self.real(expr.operand)
            return negative(inner) if expr.op == "-" else inner
        if isinstance(expr, Binary):
            return self._binary(expr)
        if isinstance(expr, Call):
            return self._call(expr)
        raise TypeError(f"not a real expression: {expr!r}")

    def boolean(self, expr: Expr) -> z3.BoolRef:
        """The z3 term of a condition."""
        if isinstance(expr, Compare):
            left, right = self.real(expr.left), self.real(expr.right)
            return _COMPARISONS[expr.op](left, right)
        if isinstance(expr, Logic):
            left = self.boolean(expr.left)
            # The right operand is only evaluated when the left does not decide.
            with _Guard(self, left if expr.op == "and" else z3.Not(left)):
                right = self.boolean(expr.right)
            return z3.And(left, right) if expr.op == "and" else z3.Or(left, right)
        if isinstance(expr, Unary) and expr.op == "not":
            return z3.Not(self.boolean(expr.operand))
        raise TypeError(f"not a condition: {expr!r}")

    def monotonicity(self) -> list[z3.BoolRef]:
        """Order facts between every two applications of the same monotone function."""
        facts = []
        for name, applications in self._applications.items():
            if name not in _MONOTONE:
                continue
            function = _symbols().functions[name]
            for k, a in enumerate(applications):
                for b in applications[k + 1:]:
                    facts.append(z3.Implies(a <= b, function(a) <= function(b)))
                    facts.append(z3.Implies(b <= a, function(b) <= function(a)))
        return facts

    # -- pieces ----------------------------------------------------------------------------
    def _hazard(self, kind: str, node: Expr, condition: z3.BoolRef) -> None:
        guarded = conjunction(*self._path, condition) if self._path else condition
        self.hazards.append(Hazard(kind, node, guarded))
        self.domain.append(negation(guarded))

    def _binary(self, expr: Binary) -> z3.ArithRef:
        left, right = self.real(expr.left), self.real(expr.right)
        if expr.op == "+":
            return add(left, right)
        if expr.op == "-":
            return subtract(left, right)
        if expr.op == "*":
            return multiply(left, right)
        if expr.op == "/":
            self._hazard("division by zero", expr, equal(right, number(0.0), literal=True))
            return divide(left, right)
        return self._power(expr, left, right)

    def _power(self, expr: Binary, base: z3.ArithRef, exponent: z3.ArithRef) -> z3.ArithRef:
        if isinstance(expr.right, Number) and expr.right.value.is_integer() \
                and abs(expr.right.value) <= 16:
            n = int(expr.right.value)
            product: z3.ArithRef = number(1.0)
            for _ in range(abs(n)):
                product = multiply(product, base)
            if n >= 0:
                return product
            self._hazard("division by zero", expr, equal(base, number(0.0), literal=True))
            return divide(number(1.0), product)
        if isinstance(expr.right, Number) and expr.right.value == 0.5:
            return self._root(expr, base)
        self.approximated.add("**")
        self._hazard("power without a real value", expr, z3.Or(
            z3.And(base < 0, z3.Not(z3.IsInt(exponent))), z3.And(base == 0, exponent < 0)))
        value = _symbols().functions["pow"](base, exponent)
        self.side.append(z3.Implies(base > 0, value > 0))
        self.side.append(z3.Implies(exponent == 0, value == 1))
        self.side.append(z3.Implies(exponent == 1, value == base))
        return value

    def _root(self, node: Expr, x: z3.ArithRef) -> z3.ArithRef:
        zero = number(0.0)
        self._hazard("square root of a negative", node, less(x, zero, literal=True))
        value = self._apply("sqrt", x)
        self.side.append(greater_equal(value, zero, literal=True))
        self.side.append(implies(greater_equal(x, zero, literal=True),
                                 equal(multiply(value, value), x)))
        return value

    def _apply(self, name: str, *args: z3.ArithRef) -> z3.ArithRef:
        if len(args) == 1:
            self._applications.setdefault(name, []).append(args[0])
        return applied(_symbols().functions[name], *args)

    def _enclosure(self, value: z3.ArithRef, expr: Expr) -> None:
        found = enclose(expr, self.bounds)
        if found is None:
            return
        if found.lo > -math.inf:
            self.side.append(greater_equal(value, number(found.lo)))
        if found.hi < math.inf:
            self.side.append(less_equal(value, number(found.hi)))

    def _call(self, expr: Call) -> z3.ArithRef:
        name = expr.func
        if name == "select":
            condition = self.boolean(expr.args[0])
            with _Guard(self, condition):
                chosen = self.real(expr.args[1])
            with _Guard(self, negation(condition)):
                otherwise = self.real(expr.args[2])
            return if_then_else(condition, chosen, otherwise)
        args = [self.real(a) for a in expr.args]
        if name in ("min", "max"):
            result = args[0]
            beyond = less if name == "min" else greater
            for a in args[1:]:
                result = if_then_else(beyond(a, result), a, result)
            return result
        if name == "abs":
            zero = number(0.0)
            return if_then_else(less(args[0], zero, literal=True), negative(args[0]), args[0])
        if name == "clamp":
            return clamp(*args)
        if name == "ramp":
            return ramp(*args)
        if name == "floor":
            return z3.ToReal(z3.ToInt(args[0]))
        if name == "ceil":
            return -z3.ToReal(z3.ToInt(-args[0]))
        if name == "sqrt":
            return self._root(expr, args[0])
        self.approximated.add(name)
        # The facts below are the terms the Python operators made with these numbers written
        # in place (`value >= 0`), hence `literal=True` wherever a number stands; each numeral
        # is made where the operator made it, so the terms are numbered in the same order.
        if name == "sigmoid":
            step = ramp(*args)
            value = self._apply("sigmoid", step)
            self.side += [greater_equal(value, number(0.0), literal=True),
                          less_equal(value, number(1.0), literal=True),
                          implies(equal(step, number(0.0), literal=True),
                                  equal(value, number(0.0), literal=True)),
                          implies(equal(step, number(1.0), literal=True),
                                  equal(value, number(1.0), literal=True))]
            return value
        value = self._apply(name, *args)
        self._enclosure(value, expr)
        x = args[0]
        if name == "exp":
            self.side += [greater(value, number(0.0), literal=True),
                          greater_equal(value, add(number(1.0), x))]
        elif name == "log":
            self._hazard("logarithm of a non-positive number", expr,
                         less_equal(x, number(0.0), literal=True))
            positive = greater(x, number(0.0), literal=True)
            below = subtract(x, number(1.0))
            self.side += [implies(positive, less_equal(value, below)),
                          implies(equal(x, number(1.0), literal=True),
                                  equal(value, number(0.0), literal=True)),
                          implies(positive, greater_equal(multiply(value, x), below))]
        elif name in ("sin", "cos"):
            self.side += [greater_equal(value, number(-1.0), literal=True),
                          less_equal(value, number(1.0), literal=True)]
            if name == "sin":
                self.side += [implies(greater_equal(x, number(0.0), literal=True),
                                      less_equal(value, x)),
                              implies(less_equal(x, number(0.0), literal=True),
                                      greater_equal(value, x))]
            else:
                half_square = divide(multiply(x, x), number(2.0))
                self.side.append(greater_equal(value, subtract(number(1.0), half_square)))
        elif name == "tan":
            self.side.append(implies(equal(x, number(0.0), literal=True),
                                     equal(value, number(0.0), literal=True)))
        elif name in ("atan2", "wrap_angle"):
            pi = _symbols()
            self.side += [value >= -pi.pi_bound, value <= pi.pi_bound]
            if name == "wrap_angle":
                self.side.append(z3.Implies(z3.And(x > -pi.pi_down, x <= pi.pi_down), value == x))
        elif name == "hypot":
            y = args[1]
            self.side += [greater_equal(value, number(0.0), literal=True),
                          equal(multiply(value, value), add(multiply(x, x), multiply(y, y)))]
        return value


class _Guard:
    """Adds a condition to the encoder's path while a branch is encoded."""

    def __init__(self, encoder: Encoder, condition: z3.BoolRef) -> None:
        self.encoder = encoder
        self.condition = condition

    def __enter__(self) -> None:
        self.encoder._path.append(self.condition)

    def __exit__(self, *exc: object) -> None:
        self.encoder._path.pop()


_NUMBERS: dict[int, tuple[z3.Context, dict[float, z3.ArithRef]]] = {}
_NUMBERS_KEPT = 65_536
"""Numerals kept per context: the composed networks write a few hundred distinct numbers
thousands of times each (168 000 numerals for the activity flow of 10000 behaviours)."""


_COMPARISONS = {"<": less, "<=": less_equal, ">": greater, ">=": greater_equal, "==": equal,
                "!=": unequal}


def number(value: float) -> z3.ArithRef:
    """The rational a float literal denotes, written as its shortest decimal.

    Inside `own_default_context` the numeral of each value is made once and kept: z3 makes
    one term per value anyway, and `RealVal` parses the decimal each time. Terms made there
    reach a solver only translated into another context, which numbers them by their
    structure alone.

    >>> number(0.1)
    1/10
    """
    value = float(value)
    context = z3.main_ctx()
    kept = _NUMBERS.get(id(context))
    if kept is None or kept[0] is not context:
        # z3's own default context is numbered as it always was: its queries (proofs,
        # hazards) are solved in it directly, and kept numerals would shift the numbering.
        return z3.RealVal(repr(value))
    numbers = kept[1]
    found = numbers.get(value)
    if found is None:
        if len(numbers) >= _NUMBERS_KEPT:
            numbers.clear()
        found = numbers[value] = z3.RealVal(repr(value))
    return found


def rational(value: float) -> z3.ArithRef:
    """The exact rational of a float (not its shortest decimal, as `number`), as one numeral.

    `z3.Q` makes the same numeral through a division and two calls of `simplify`, about ten
    times slower.

    >>> rational(0.1)
    3602879701896397/36028797018963968
    """
    numerator, denominator = float(value).as_integer_ratio()
    return z3.RealVal(f"{numerator}/{denominator}")


def within(term: z3.ArithRef, lo: float, hi: float) -> list[z3.BoolRef]:
    """Facts `lo ≤ term ≤ hi` with the ends' exact rationals (an infinite end: no fact).

    >>> within(z3.Real("x"), -0.5, 2.0)
    [-1/2 <= x, 2 >= x]
    """
    facts = []
    if lo > -math.inf:
        facts.append(greater_equal(term, rational(lo)))
    if hi < math.inf:
        facts.append(less_equal(term, rational(hi)))
    return facts


def clamp(x: z3.ArithRef, lo: z3.ArithRef, hi: z3.ArithRef) -> z3.ArithRef:
    """min(max(x, lo), hi), as `ib2c.library.mathfn.clamp`.

    >>> z3.simplify(clamp(z3.RealVal(3), z3.RealVal(0), z3.RealVal(1)))
    1
    """
    low = if_then_else(greater(x, lo), x, lo)
    return if_then_else(less(low, hi), low, hi)


def ramp(x: z3.ArithRef, x0: z3.ArithRef, x1: z3.ArithRef) -> z3.ArithRef:
    """clamp((x − x0)/(x1 − x0), 0, 1); for x0 = x1 a step (0 below x0, 1 from x0 on).

    >>> z3.simplify(ramp(z3.RealVal("0.65"), z3.RealVal(1), z3.RealVal("0.3")))
    1/2
    """
    zero, one = number(0.0), number(1.0)
    sloped = clamp(divide(subtract(x, x0), subtract(x1, x0)), zero, one)
    return if_then_else(equal(x0, x1), if_then_else(less(x, x0), zero, one), sloped)


def meta(raw: z3.ArithRef) -> z3.ArithRef:
    """The meta value the runtime uses: the raw value inside [0, 1], else 0.

    >>> z3.simplify(meta(z3.RealVal(2)))
    0
    """
    zero = number(0.0)
    within_unit = conjunction(greater_equal(raw, zero, literal=True),
                              less_equal(raw, number(1.0), literal=True))
    return if_then_else(within_unit, raw, zero)


def value_of(model: z3.ModelRef, term: z3.ArithRef) -> float:
    """The float nearest to a term's value in a model (algebraic numbers are approximated).

    >>> x = z3.Real("x"); s = z3.Solver(); s.add(x * x == 2, x > 0); _ = s.check()
    >>> round(value_of(s.model(), x), 12)
    1.414213562373
    """
    value = model.eval(term, model_completion=True)
    if z3.is_rational_value(value):
        return value.numerator_as_long() / value.denominator_as_long()
    if z3.is_algebraic_value(value):
        # `approx(n)` is within 10**-n of the value: 340 digits reach the nearest double
        # however small the value (20 gave 1.41448e-21 for √(2·10⁻⁴²) = 1.41421e-21).
        approx = value.approx(340)
        return approx.numerator_as_long() / approx.denominator_as_long()
    try:
        return float(value.as_decimal(20).rstrip("?"))
    except (AttributeError, ValueError):
        return math.nan


def one_shot_solver(context: z3.Context | None = None) -> z3.Solver:
    """A solver for a single `check()`: z3's default strategy alone, without its SMT core.

    `z3.Solver()` is a combined solver: every assertion goes to its strategy (the tactics
    chosen for the logic, nlsat for nonlinear reals) and to an incremental SMT core, which
    rewrites it at once. A first `check()` without push or assumptions answers with the
    strategy alone, so the core's work is wasted there: a third of the activity-flow rule's
    time at 10 000 behaviours went to those rewrites and to freeing the core
    (bench/README.md, "Check time"). This solver runs the same strategy (the `default`
    tactic) and keeps nothing else.

    >>> x = z3.Real("x"); s = one_shot_solver(); s.add(x * x == 2, x > 1); s.check()
    sat
    """
    return z3.Tactic("default", context or z3.main_ctx()).solver()


@contextmanager
def own_default_context() -> Iterator[z3.Context]:
    """Make z3's default context a fresh one for the duration (terms made inside live there).

    z3 numbers terms in creation order and orders the arguments of simplified terms, and breaks
    ties in a search, by those numbers; queries with a resource limit can therefore decide
    differently after unrelated work in the same process. A rule whose verdicts must not
    depend on what ran before builds its terms inside this block. Terms made inside must not
    be used after it, nor terms from outside inside it.
    """
    saved = z3.z3._main_ctx
    fresh = z3.Context()
    z3.z3._main_ctx = fresh
    _NUMBERS[id(fresh)] = (fresh, {})
    try:
        yield fresh
    finally:
        z3.z3._main_ctx = saved
        _SYMBOLS.pop(id(fresh), None)
        _NUMBERS.pop(id(fresh), None)

"""Affine forms: enclosures that keep the correlations of their inputs.

An `Affine` value is x₀ + Σ cᵢ·εᵢ ± e: each noise symbol εᵢ ranges over [−1, 1] and stands
for one source of uncertainty (an input, or the result of a nonlinear step), and e ≥ 0 holds
every error not tied to a symbol. Two values that read the same input share its symbol, so
`x − x` is exactly 0 and `iota · (1 − rating)` with `rating` near 1 stays near 0, where plain
intervals (`intervals.py`) forget that both ends come from the same input.

Soundness: every float operation on a coefficient adds a bound of its own rounding error to
e (the exact error of a sum by TwoSum, an ulp of a product or quotient), and e itself is
rounded upward, so the real value of the expression always lies in `range()`. `evaluate`
also adds a bound of the runtime's own rounding at each step (`Affine.rounded`), so the
double the runtime computes lies there too: `(a - b) * c + b * c - a * c` is 0 over the
reals, but 5e-324 in doubles at a = 5e-324, b = 1, c = −1. Steps the
forms do not follow (a function, a division by a non-constant, a `select` the forms do not
decide) fall back to `intervals.enclose` over the ranges of their arguments and start a fresh
symbol. Unbounded inputs have no form; the evaluation then gives None and the caller keeps its
interval.

>>> from ib2c.designer.expressions import parse, resolve, Symbol
>>> tree, _ = resolve(parse("x - x * 1"), lambda n: Symbol("input", n))
>>> noise = Noise()
>>> x = noise.of(Interval(-2.0, 3.0))
>>> evaluate(tree, {Symbol("input", "x"): x}.get, noise).range()
Interval(lo=0.0, hi=0.0)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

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
from ib2c.designer.intervals import INF, Interval, apply
from ib2c.designer.intervals import enclose as enclose_interval

_UNITS = (0.0, 1.0, -1.0)
_NORMAL = 2.2250738585072014e-308
_SMALLEST = 5e-324
_HALF_ULP = 2.0 ** -53  # the unit roundoff of a double


def _up(value: float) -> float:
    return math.nextafter(value, INF) if value > 0 else value


def _sum_error(a: float, b: float) -> tuple[float, float]:
    """The float a + b and the exact magnitude of its rounding error (TwoSum)."""
    total = a + b
    back = total - a
    return total, abs((a - (total - back)) + (b - back))


def _sum(a: float, b: float, toward: float) -> float:
    """The float a + b, one ulp toward `toward` unless it is exact."""
    total, error = _sum_error(a, b)
    return total if error == 0 or math.isinf(total) else math.nextafter(total, toward)


def _product_error(a: float, b: float) -> tuple[float, float]:
    """The float a · b and a bound of its rounding error (none for a factor 0 or ±1)."""
    product = a * b
    if a in _UNITS or b in _UNITS or _power_of_two(b) and abs(product) >= _NORMAL:
        return product, 0.0
    return product, math.ulp(product)


def _power_of_two(x: float) -> bool:
    return math.isfinite(x) and abs(math.frexp(x)[0]) == 0.5


def _finite(form: Affine) -> Affine | None:
    """The form, or None when a step overflowed (the value is then unbounded here)."""
    if math.isfinite(form.center) and math.isfinite(form.error) \
            and all(math.isfinite(c) for c in form.terms.values()) \
            and math.isfinite(form.radius()):
        return form
    return None


@dataclass
class Affine:
    """x₀ + Σ cᵢ·εᵢ ± error, every εᵢ in [−1, 1].

    Attributes:
        center: x₀.
        terms: cᵢ by noise symbol.
        error: a bound of everything not tied to a symbol (≥ 0).
    """

    center: float
    terms: dict[int, float] = field(default_factory=dict)
    error: float = 0.0

    def radius(self) -> float:
        """An upper bound of Σ|cᵢ| + error."""
        total = self.error
        for c in self.terms.values():
            total = _sum(total, abs(c), INF)
        return total

    def range(self) -> Interval:
        """The interval of every value the form can take, rounded outward where inexact."""
        r = self.radius()
        return Interval(_sum(self.center, -r, -INF), _sum(self.center, r, INF))

    def rounded(self, product: bool) -> Affine:
        """The form widened by the rounding of the runtime step that computed it.

        The double the runtime makes of a sum or product of its doubles is within u·|x| of the
        real result x (u = 2⁻⁵³), which lies in `range()`; a product or quotient below the
        normal range may be off by up to 2⁻¹⁰⁷⁵ more (a sum there is exact). A constant's
        centre is the runtime's own double of the same operation, and 0 is exact.
        """
        if not self.terms:
            return self
        box = self.range()
        magnitude = max(abs(box.lo), abs(box.hi))
        if magnitude == 0:
            return self
        widened = _up(_up(_HALF_ULP * magnitude) + self.error)
        near_zero = box.lo <= 0 <= box.hi or min(abs(box.lo), abs(box.hi)) < _NORMAL
        if product and near_zero:
            widened = _up(widened + _SMALLEST)
        return Affine(self.center, self.terms, widened)

    def __add__(self, other: Affine) -> Affine:
        center, error = _sum_error(self.center, other.center)
        terms = dict(self.terms)
        for k, c in other.terms.items():
            if k in terms:
                terms[k], slack = _sum_error(terms[k], c)
                error += slack
            else:
                terms[k] = c
        return Affine(center, terms, _up(error + self.error + other.error))

    def __neg__(self) -> Affine:
        return Affine(-self.center, {k: -c for k, c in self.terms.items()}, self.error)

    def __sub__(self, other: Affine) -> Affine:
        return self + (-other)

    def scaled(self, factor: float) -> Affine:
        """The form times an exact number."""
        if factor == 0:
            return Affine(0.0)
        center, error = _product_error(self.center, factor)
        terms = {}
        for k, c in self.terms.items():
            terms[k], slack = _product_error(c, factor)
            error += slack
        return Affine(center, terms, _up(error + self.error * abs(factor)))

    def divided(self, divisor: float) -> Affine:
        """The form divided by an exact nonzero number."""
        center, error = self.center / divisor, 0.0
        error += math.ulp(center)
        terms = {}
        for k, c in self.terms.items():
            terms[k] = c / divisor
            error += math.ulp(terms[k])
        return Affine(center, terms, _up(error + _up(self.error / abs(divisor))))

    def __mul__(self, other: Affine) -> Affine:
        if not other.terms and not other.error:
            return self.scaled(other.center)
        if not self.terms and not self.error:
            return other.scaled(self.center)
        # x·y = x₀y₀ + x₀·Σyᵢεᵢ + y₀·Σxᵢεᵢ + (the rest)·(the rest), the last part bounded by
        # the product of the radii (and the errors by the centres) and kept as error.
        linear = self.scaled(other.center) + other.scaled(self.center) - \
            Affine(self.center).scaled(other.center)
        quadratic = _up(_up(self.radius() * other.radius()))
        return Affine(linear.center, linear.terms, _up(linear.error + quadratic))


@dataclass
class Noise:
    """Hands out fresh noise symbols."""

    count: int = 0

    def of(self, box: Interval) -> Affine | None:
        """A form with a symbol of its own over `box` (None when it is unbounded)."""
        if not (-INF < box.lo and box.hi < INF):
            return None
        if box.lo == box.hi:
            return Affine(box.lo)
        center = 0.5 * box.lo + 0.5 * box.hi
        # Rounded up, the radius reaches both ends from whatever double the centre is.
        radius = max(_sum(box.hi, -center, INF), _sum(center, -box.lo, INF))
        self.count += 1
        return Affine(center, {self.count: radius})


def evaluate(expr: Expr, forms: Callable[[Symbol], Affine | None], noise: Noise
             ) -> Affine | None:
    """The affine form of `expr` over the forms of its symbols (None: unbounded somewhere).

    Like `intervals.enclose`, it encloses the defined values only: hazard points are
    reported on their own.
    """
    if isinstance(expr, Number):
        return Affine(expr.value)
    if isinstance(expr, Name):
        return forms(expr.symbol) if expr.symbol is not None else None
    if isinstance(expr, Unary) and expr.op in ("-", "+"):
        inner = evaluate(expr.operand, forms, noise)
        return None if inner is None else (-inner if expr.op == "-" else inner)
    if isinstance(expr, Binary) and expr.op in ("+", "-", "*", "/"):
        left, right = evaluate(expr.left, forms, noise), evaluate(expr.right, forms, noise)
        if left is not None and right is not None:
            if expr.op == "/":
                if left == right and not left.error:
                    return Affine(1.0)  # x / x where defined, whatever x is
                found = left.divided(right.center).rounded(True) if not right.terms \
                    and not right.error and right.center != 0 \
                    else noise.of(left.range() / right.range())
            elif expr.op == "*":
                found = (left * right).rounded(True) if not _exact_factor(left, right) \
                    else left * right
            else:
                subtrahend = -right if expr.op == "+" else right
                found = left + right if expr.op == "+" else left - right
                if not _exact_difference(left, subtrahend):
                    found = found.rounded(False)
            found = _finite(found) if found is not None else None
            if found is not None:
                return found
    if isinstance(expr, Call):
        args = [evaluate(a, forms, noise) if not isinstance(a, Compare | Logic) else None
                for a in expr.args]
        if expr.func in _FOLLOWED:
            found = _FOLLOWED[expr.func](expr, args, forms, noise)
            if found is not None:
                return found
        if expr.func == "select" and args[1] is not None and args[2] is not None:
            return noise.of(args[1].range().hull(args[2].range()))
        known = [a for a in args if a is not None]
        if expr.func != "select" and len(known) == len(args):
            return noise.of(apply(expr.func, [a.range() for a in known]))
    return _fresh(expr, forms, noise)


def _constant(form: Affine) -> float | None:
    return form.center if not form.terms and not form.error else None


def _exact_difference(x: Affine, z: Affine) -> bool:
    """Whether the runtime's x − z is exact: one of them 0, or Sterbenz's lemma.

    Of two doubles of one sign with z/2 ≤ x ≤ 2z the difference is a double; the forms
    tell it where the values move together (2a − a is exact, a of [0.5, 1.5]).
    """
    if _constant(x) == 0 or _constant(z) == 0:
        return True
    if x.range().hi <= 0 and z.range().hi <= 0:
        x, z = -x, -z
    if x.range().lo < 0 or z.range().lo < 0:
        return False
    return (x - z.scaled(0.5)).range().lo >= 0 and (z.scaled(2.0) - x).range().lo >= 0


def _exact_factor(a: Affine, b: Affine) -> bool:
    """Whether the runtime's product is exact: a factor of 0 or ±1, or a power of two.

    A power of two at least 1 scales exactly (short of overflow, which makes the form
    unbounded); a smaller one exactly unless the product falls below the normal range.
    """
    for factor, other in ((_constant(a), b), (_constant(b), a)):
        if factor is None:
            continue
        if factor in _UNITS or _power_of_two(factor) and (abs(factor) >= 1 or min(
                abs(other.range().lo), abs(other.range().hi)) * abs(factor) >= _NORMAL
                and not other.range().lo <= 0 <= other.range().hi):
            return True
    return False


def decide(condition: Expr, forms: Callable[[Symbol], Affine | None], noise: Noise
           ) -> bool | None:
    """The value of a condition when the forms decide it, else None."""
    if isinstance(condition, Unary) and condition.op == "not":
        inner = decide(condition.operand, forms, noise)
        return None if inner is None else not inner
    if isinstance(condition, Logic):
        left, right = decide(condition.left, forms, noise), decide(condition.right, forms, noise)
        if condition.op == "and":
            return False if False in (left, right) else (True if left and right else None)
        return True if True in (left, right) else (False if left is right is False else None)
    if not isinstance(condition, Compare):
        return None
    first = evaluate(condition.left, forms, noise)
    second = evaluate(condition.right, forms, noise)
    if first is None or second is None:
        return None
    # The sign of the difference, whose shared symbols cancel.
    difference = (first - second).range()
    below, above = difference.hi < 0, difference.lo > 0
    at_most, at_least = difference.hi <= 0, difference.lo >= 0
    verdicts = {"<": (below, at_least), "<=": (at_most, above), ">": (above, at_most),
                ">=": (at_least, below), "==": (False, below or above),
                "!=": (below or above, False)}
    true, false = verdicts[condition.op]
    return True if true else (False if false else None)


def _fresh(expr: Expr, forms: Callable[[Symbol], Affine | None], noise: Noise
           ) -> Affine | None:
    def bounds(symbol: Symbol) -> Interval | None:
        form = forms(symbol)
        return form.range() if form is not None else None

    box = enclose_interval(expr, bounds)
    return noise.of(box) if box is not None else None


def _select(expr: Call, args, forms, noise) -> Affine | None:
    verdict = decide(expr.args[0], forms, noise)
    return None if verdict is None else args[1] if verdict else args[2]


def _extreme(pick_max: bool):
    def chosen(expr: Call, args, forms, noise) -> Affine | None:
        if any(a is None for a in args):
            return None
        # One argument that is at least (at most) every other one is the result.
        for a in args:
            if all(a is b or ((a - b).range().lo >= 0 if pick_max else (a - b).range().hi <= 0)
                   for b in args):
                return a
        return None
    return chosen


def _clamp(expr: Call, args, forms, noise) -> Affine | None:
    x, lo, hi = args
    if x is None or lo is None or hi is None:
        return None
    if (x - lo).range().lo >= 0 and (hi - x).range().lo >= 0:
        return x
    return None


def _abs(expr: Call, args, forms, noise) -> Affine | None:
    (x,) = args
    if x is None:
        return None
    box = x.range()
    return x if box.lo >= 0 else -x if box.hi <= 0 else None


_FOLLOWED = {"select": _select, "max": _extreme(True), "min": _extreme(False),
             "clamp": _clamp, "abs": _abs}
"""Calls whose result is one of their arguments' forms when the forms tell which."""

"""Sound interval enclosures of expressions over declared ranges.

An `Interval` is a closed range of reals, possibly unbounded; `enclose(expr, bounds)` gives an
interval that contains every real value the expression can take when each symbol lies in its
bounds. It is used where a cheap, sound answer pays: to rule out IEEE hazards without a solver
(a denominator whose interval excludes 0 can never be 0) and to bound transcendental
functions in the SMT encoding. Endpoints are rounded outward by one ulp after every operation,
so float rounding of the bounds themselves never makes an enclosure too tight.

Points where the expression is undefined (a division by zero, the root of a negative) are left
out: those are reported separately as hazards, so an enclosure describes the defined values.

>>> from ib2c.designer.expressions import parse, resolve, Symbol
>>> tree, _ = resolve(parse("ramp(d, 1, 0.3) * 2 + x / 4"), lambda n: Symbol("input", n))
>>> box = {Symbol("input", "d"): Interval(0, 5), Symbol("input", "x"): Interval(-4, 4)}
>>> i = enclose(tree, box.get)
>>> i.lo <= -1 and 3 <= i.hi < 3.0001
True
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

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

INF = math.inf
_UNITS = (0.0, 1.0, -1.0)
PI_UP = math.nextafter(math.pi, INF)
"""An upper bound of the real π (the double `math.pi` lies just below it)."""


@dataclass(frozen=True)
class Interval:
    """A closed interval [lo, hi] of reals; ±inf for an unbounded side.

    Examples:
        >>> s = Interval(1, 2) + Interval(-1, 1)
        >>> s.contains(0.0) and s.contains(3.0) and not s.contains(3.001)
        True
    """

    lo: float
    hi: float

    @staticmethod
    def point(value: float) -> Interval:
        """The interval holding one number."""
        return Interval(value, value)

    @staticmethod
    def everything() -> Interval:
        """The whole real line."""
        return Interval(-INF, INF)

    def contains(self, value: float) -> bool:
        """Tell whether `value` lies in the interval."""
        return self.lo <= value <= self.hi

    def at_least(self, lo: float) -> Interval:
        """The interval with both ends raised to at least `lo`."""
        return Interval(max(self.lo, lo), max(self.hi, lo))

    def hull(self, other: Interval) -> Interval:
        """The smallest interval holding both."""
        return Interval(min(self.lo, other.lo), max(self.hi, other.hi))

    def __add__(self, other: Interval) -> Interval:
        # An endpoint whose float sum is exact (1 - 1, 1 + 0) is not widened, so that an
        # activation of 1 · (1 - 1) is provably 0.
        return Interval(_sum(self.lo, other.lo, -INF), _sum(self.hi, other.hi, INF))

    def __neg__(self) -> Interval:
        return Interval(-self.hi, -self.lo)

    def __sub__(self, other: Interval) -> Interval:
        return self + (-other)

    def __mul__(self, other: Interval) -> Interval:
        if self.lo == self.hi == 0 or other.lo == other.hi == 0:
            return Interval.point(0.0)  # exactly 0 times any real
        products = [(_times(a, b), a in _UNITS or b in _UNITS)
                    for a in (self.lo, self.hi) for b in (other.lo, other.hi)]
        lo, lo_exact = min(products)
        hi, hi_exact = max(products, key=lambda p: (p[0], not p[1]))
        widened = _outward(lo, hi)
        # A product with a factor 0 or ±1 is exact and is not widened.
        return Interval(lo if lo_exact else widened.lo, hi if hi_exact else widened.hi)

    def reciprocal(self) -> Interval:
        """1/x over the interval, leaving out x = 0 (the whole line if 0 is inside)."""
        if self.lo > 0 or self.hi < 0:
            return _outward(1.0 / self.hi if self.hi != 0 else -INF,
                            1.0 / self.lo if self.lo != 0 else INF)
        if self.lo == 0 and self.hi > 0:
            return _outward(1.0 / self.hi if self.hi < INF else 0.0, INF)
        if self.hi == 0 and self.lo < 0:
            return _outward(-INF, 1.0 / self.lo if self.lo > -INF else 0.0)
        return Interval.everything()

    def __truediv__(self, other: Interval) -> Interval:
        if self.lo == self.hi == 0:
            return Interval.point(0.0)
        # Widened even where the float quotient is exact: z3 reads the decimal literals
        # exactly, and 0.11 / 1.5, exact in doubles, is not the real 11/150 (an exact end
        # made a cut cone's facts contradictory at 10000 behaviours).
        return self * other.reciprocal()


def _times(a: float, b: float) -> float:
    # 0 · inf is 0 for interval bounds: the bound is approached, never reached.
    if a == 0 or b == 0:
        return 0.0
    return a * b


def _sum(a: float, b: float, toward: float) -> float:
    """The float a + b, one ulp toward `toward` unless it is exact (TwoSum error 0)."""
    total = a + b
    if math.isnan(total):
        return toward
    if math.isinf(total):
        return total if math.isinf(a) or math.isinf(b) or total == toward \
            else math.nextafter(total, toward)
    back = total - a
    if (a - (total - back)) + (b - back) == 0:
        return total
    return math.nextafter(total, toward)


def _outward(lo: float, hi: float) -> Interval:
    if math.isnan(lo):
        lo = -INF
    if math.isnan(hi):
        hi = INF
    return Interval(math.nextafter(lo, -INF) if lo > -INF else lo,
                    math.nextafter(hi, INF) if hi < INF else hi)


def _monotone(function: Callable[[float], float], x: Interval, lo_default: float,
              hi_default: float) -> Interval:
    lo = function(x.lo) if x.lo > -INF else lo_default
    hi = function(x.hi) if x.hi < INF else hi_default
    return _outward(lo, hi)


def _clip(x: Interval, lo: float, hi: float) -> Interval:
    return Interval(min(max(x.lo, lo), hi), max(min(x.hi, hi), lo))


def _periodic(x: Interval, function: Callable[[float], float], peaks: tuple[float, float]
              ) -> Interval:
    """Sine or cosine: the end values, widened to ±1 where a peak lies inside."""
    if not (x.hi - x.lo < 2 * math.pi):
        return Interval(-1.0, 1.0)
    values = [function(x.lo), function(x.hi)]
    top, bottom = peaks
    lo, hi = min(values), max(values)
    if _contains_phase(x, top):
        hi = 1.0
    if _contains_phase(x, bottom):
        lo = -1.0
    widened = _outward(lo, hi)
    return Interval(max(widened.lo, -1.0), min(widened.hi, 1.0))


def _contains_phase(x: Interval, phase: float) -> bool:
    # Is some phase + 2πk within [lo, hi] (checked with a small margin, to stay sound)?
    k = math.ceil((x.lo - phase) / (2 * math.pi) - 1e-9)
    return phase + 2 * math.pi * k <= x.hi + 1e-9


def _ramp(x: Interval, x0: Interval, x1: Interval) -> Interval:
    if x0.lo == x0.hi and x1.lo == x1.hi and x0.lo != x1.lo:
        a, b = x0.lo, x1.lo
        # Wholly at or past one end, the ramp is exactly 0 or 1: the rounded quotient would
        # leave an ulp of doubt (sigmoid(0, 0, 1) is then provably 0).
        if (x.hi <= a) if a < b else (x.lo >= a):
            return Interval.point(0.0)
        if (x.lo >= b) if a < b else (x.hi <= b):
            return Interval.point(1.0)
        ends = [(x.lo - a) / (b - a), (x.hi - a) / (b - a)]
        ends = [e if not math.isnan(e) else 0.0 for e in ends]
        widened = _outward(min(ends), max(ends))
        return _clip(widened, 0.0, 1.0)
    if x0.lo == x0.hi == x1.lo == x1.hi:  # a step: 0 below x0, 1 from x0 on
        if x.hi < x0.lo:
            return Interval.point(0.0)
        if x.lo >= x0.lo:
            return Interval.point(1.0)
    return Interval(0.0, 1.0)


_SIGMOID_SLACK = 1e-15
"""Bounds the float error of 0.5 − 0.5 · cos(π · s) against the real value (the slope is at
most π/2, and π, the product and the cosine are each within an ulp or two)."""


def _sigmoid(step: Interval) -> Interval:
    """0.5 − 0.5 · cos(π · s) over an enclosure of the step s in [0, 1]: increasing in s."""
    if step in (Interval(0.0, 0.0), Interval(1.0, 1.0)):
        return step  # 0.5 − 0.5 cos(π s) is exactly s there
    lo, hi = (0.5 - 0.5 * math.cos(math.pi * s) for s in (step.lo, step.hi))
    return Interval(max(0.0, lo - _SIGMOID_SLACK), min(1.0, hi + _SIGMOID_SLACK))


def _power(base: Interval, exponent: Interval) -> Interval:
    if exponent.lo == exponent.hi and float(exponent.lo).is_integer() and abs(exponent.lo) <= 64:
        n = int(exponent.lo)
        if n == 0:
            return Interval.point(1.0)
        result = base
        for _ in range(abs(n) - 1):
            result = result * base
        if n % 2 == 0:  # an even power is never negative, whatever the product bounds say
            result = Interval(max(result.lo, 0.0), result.hi)
            if base.contains(0.0):
                result = Interval(0.0, result.hi)
        return result if n > 0 else result.reciprocal()
    if exponent.lo == exponent.hi and base.lo >= 0 and (exponent.lo > 0 or base.lo > 0):
        # x ** y for one y is monotone in x ≥ 0 (rising for y > 0, falling for y < 0).
        y = exponent.lo
        rising = _monotone(lambda x: _safe_power(x, y), base, 0.0, INF)
        if y > 0:
            return rising.at_least(0.0)
        falling = _monotone(lambda x: _safe_power(x, y), Interval(base.hi, base.lo), 0.0, INF)
        return Interval(falling.lo, falling.hi).at_least(0.0)
    if base.lo >= 0:  # 0 ** y is 0 or 1 (or a hazard, for y < 0)
        return Interval(0.0, INF)
    return Interval.everything()


def _call(name: str, args: list[Interval | None]) -> Interval:
    reals = [a if a is not None else Interval.everything() for a in args]
    if name in ("min", "max"):
        pick = min if name == "min" else max
        return Interval(pick(a.lo for a in reals), pick(a.hi for a in reals))
    if name == "abs":
        (x,) = reals
        if x.lo >= 0:
            return x
        if x.hi <= 0:
            return -x
        return Interval(0.0, max(-x.lo, x.hi))
    if name == "clamp":
        x, lo, hi = reals
        return Interval(min(max(x.lo, lo.lo), hi.lo), max(min(x.hi, hi.hi), lo.hi))
    if name == "ramp":
        return _ramp(*reals)
    if name == "sigmoid":
        return _sigmoid(_ramp(*reals))
    if name == "sqrt":
        (x,) = reals
        if x.hi <= 0:
            # Defined at 0 alone, where it is exactly 0; the hazard is reported elsewhere.
            return Interval.point(0.0)
        return _monotone(math.sqrt, Interval(max(x.lo, 0.0), x.hi), 0.0, INF).at_least(0.0)
    if name == "exp":
        (x,) = reals
        if x == Interval.point(0.0):
            return Interval.point(1.0)  # exactly, where the float exp would get an ulp of doubt
        return _monotone(_safe_exp, x, 0.0, INF).at_least(0.0)
    if name == "log":
        (x,) = reals
        if x.hi <= 0:
            return Interval.point(0.0)
        if x == Interval.point(1.0):
            return Interval.point(0.0)
        if x.lo > 0:
            return _monotone(math.log, x, -INF, INF)
        return Interval(-INF, math.nextafter(math.log(x.hi), INF) if x.hi < INF else INF)
    if name == "sin":
        return _periodic(reals[0], math.sin, (math.pi / 2, -math.pi / 2))
    if name == "cos":
        return _periodic(reals[0], math.cos, (0.0, math.pi))
    if name == "tan":
        (x,) = reals
        if -1.5707963 <= x.lo and x.hi <= 1.5707963:  # inside (-π/2, π/2), ends included
            return _monotone(math.tan, x, -INF, INF)
        return Interval.everything()
    if name in ("atan2", "wrap_angle"):
        if name == "wrap_angle" and -3.14159265 < reals[0].lo and reals[0].hi <= 3.14159265:
            # Computed as fmod(x + π, 2π) − π: the identity up to the rounding of x + π and of
            # the subtraction, two ulps of 2π at most.
            slack = 2.0 * math.ulp(2.0 * math.pi)
            return _outward(reals[0].lo - slack, reals[0].hi + slack)
        return Interval(-PI_UP, PI_UP)
    if name == "hypot":
        x, y = (abs_interval(a) for a in reals)
        return _monotone(math.sqrt, (x * x + y * y).at_least(0.0), 0.0, INF).at_least(0.0)
    if name in ("floor", "ceil"):
        (x,) = reals
        f = math.floor if name == "floor" else math.ceil
        return Interval(float(f(x.lo)) if x.lo > -INF else -INF,
                        float(f(x.hi)) if x.hi < INF else INF)
    return Interval.everything()


def apply(name: str, args: list[Interval]) -> Interval:
    """The enclosure of the function `name` over enclosures of its arguments.

    >>> apply("max", [Interval(0, 1), Interval(2, 3)])
    Interval(lo=2, hi=3)
    """
    return _call(name, list(args))


def abs_interval(x: Interval) -> Interval:
    """|x| over the interval.

    >>> abs_interval(Interval(-3, 2))
    Interval(lo=0.0, hi=3)
    """
    return _call("abs", [x])


def _safe_power(x: float, y: float) -> float:
    try:
        return math.pow(x, y)
    except OverflowError:
        return INF


def _safe_exp(x: float) -> float:
    # Overflow, not a cut-off below it: exp(709.78) is still a double, and a lower end of +inf
    # would leave the true value out.
    try:
        return math.exp(x)
    except OverflowError:
        return INF


def enclose(expr: Expr, bounds: Callable[[Symbol], Interval | None]) -> Interval | None:
    """An interval holding every defined real value of `expr` (None for a condition).

    Args:
        expr: a resolved expression.
        bounds: the interval of each symbol, or None when it is unbounded.

    Returns:
        The enclosure, or None when the expression is a condition.

    Examples:
        >>> from ib2c.designer.expressions import parse, resolve
        >>> tree, _ = resolve(parse("sin(x) * 2"), lambda n: Symbol("input", n))
        >>> enclose(tree, lambda s: Interval(0.0, 0.5)).hi < 0.96
        True
    """
    if isinstance(expr, Number):
        return Interval.point(expr.value)
    if isinstance(expr, Name):
        found = bounds(expr.symbol) if expr.symbol is not None else None
        return found if found is not None else Interval.everything()
    if isinstance(expr, Unary):
        inner = enclose(expr.operand, bounds)
        if expr.op == "not":
            return None
        assert inner is not None
        return -inner if expr.op == "-" else inner
    if isinstance(expr, Binary):
        left, right = enclose(expr.left, bounds), enclose(expr.right, bounds)
        assert left is not None and right is not None
        if expr.op == "+":
            return left + right
        if expr.op == "-":
            return left - right
        if expr.op == "*":
            return left * right
        if expr.op == "/":
            return left / right
        return _power(left, right)
    if isinstance(expr, Compare | Logic):
        return None
    if isinstance(expr, Call):
        args = [enclose(a, bounds) for a in expr.args]
        if expr.func == "select":
            chosen, otherwise = args[1], args[2]
            assert chosen is not None and otherwise is not None
            return chosen.hull(otherwise)
        return _call(expr.func, args)
    raise TypeError(f"not an expression node: {expr!r}")

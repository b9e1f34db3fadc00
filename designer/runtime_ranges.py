"""Ranges that hold at run time whatever the inputs are: which meta values need no guard.

A meta value that is NaN or outside [0, 1] is replaced by 0 (spec §2). Generated code tests
every rating, activity and derived activity for that — unless the value cannot leave [0, 1]
for any run-time inputs, including NaN and infinite sensor values and live-tuned params. This
module decides that: an interval analysis over the typed expression in which only values the
framework itself keeps in [0, 1] are bounded — ι, the rating and activity just computed,
other behaviours' (sanitised) activities, derived activities and target ratings, activity
inputs (sanitised at the start of the cycle) and literals; sensor values, outputs, params and
state are unbounded and may be NaN.

The bounds are sound for double and for float builds: every bound that an operation rounds is
widened outward to the float grid (which lies in the double grid), and a bound computed
exactly is only rounded outward to that grid, so `iota * rating` stays within [0, 1] (its
real bounds 0 and 1 are representable), while `0.5 * rating + 0.6 * iota` does not.

>>> from ib2c.designer.expressions import parse, resolve
>>> def typed(text):
...     return resolve(parse(text), lambda name: Symbol("input", name), known_names=[])[0]
>>> meta = lambda symbol: UNIT
>>> guard_kind(typed("0.5 * min(1, 2 * x)"), meta), guard_kind(typed("x + y"), meta)
('', 'range')
>>> guard_kind(typed("x * y"), lambda symbol: None)
'range'
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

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

LIMIT = 1e30
"""Largest magnitude a bounded value may reach: far from overflow in float and double."""


@dataclass(frozen=True)
class Range:
    """Every value an expression can take at run time lies in [lo, hi], or is NaN if `nan`."""

    lo: float
    hi: float
    nan: bool = False

    @property
    def limited(self) -> bool:
        """Finite and far from overflow when not NaN."""
        return -LIMIT <= self.lo and self.hi <= LIMIT

    @property
    def bounded(self) -> bool:
        """Finite, never NaN, and far from overflow."""
        return not self.nan and self.limited

    @property
    def meta(self) -> bool:
        """Always a valid meta value: never NaN and within [0, 1]."""
        return not self.nan and self.lo >= 0.0 and self.hi <= 1.0


ANY = Range(-math.inf, math.inf, True)
UNIT = Range(0.0, 1.0)

SymbolRange = Callable[[Symbol], Range | None]


def _float_down(x: float) -> float:
    f = float(np.float32(x))
    return f if f <= x else float(np.nextafter(np.float32(x), np.float32(-np.inf)))


def _float_up(x: float) -> float:
    f = float(np.float32(x))
    return f if f >= x else float(np.nextafter(np.float32(x), np.float32(np.inf)))


def _rounded(op: Callable[[float, float], float], exact: Callable[[Fraction, Fraction], Fraction],
             a: float, b: float) -> tuple[float, float]:
    """A lower and an upper bound on the rounded result of `a op b` in float and double."""
    value = op(a, b)
    if Fraction(value) == exact(Fraction(a), Fraction(b)):
        return _float_down(value), _float_up(value)
    return _float_down(math.nextafter(value, -math.inf)), _float_up(math.nextafter(value, math.inf))


_OPS = {
    "+": (lambda a, b: a + b, lambda a, b: a + b),
    "-": (lambda a, b: a - b, lambda a, b: a - b),
    "*": (lambda a, b: a * b, lambda a, b: a * b),
    "/": (lambda a, b: a / b, lambda a, b: a / b),
}


def _arithmetic(op: str, a: Range, b: Range) -> Range:
    # NaN operands give NaN and nothing else; bounds hold for the others.
    if not (a.limited and b.limited) or op not in _OPS:
        return ANY
    if op == "/" and b.lo <= 0.0 <= b.hi:
        return ANY
    if op == "+":
        corners = [(a.lo, b.lo), (a.hi, b.hi)]
    elif op == "-":
        corners = [(a.lo, b.hi), (a.hi, b.lo)]
    else:
        corners = [(x, y) for x in (a.lo, a.hi) for y in (b.lo, b.hi)]
    function, exact = _OPS[op]
    bounds = [_rounded(function, exact, x, y) for x, y in corners]
    result = Range(min(lo for lo, _ in bounds), max(hi for _, hi in bounds), a.nan or b.nan)
    return result if result.limited else ANY


def _call(func: str, args: list[Range]) -> Range:
    nan = any(a.nan for a in args)
    if func in ("min", "max") and args:
        pick = min if func == "min" else max
        return Range(pick(a.lo for a in args), pick(a.hi for a in args), nan)
    if func == "abs" and len(args) == 1:
        (a,) = args
        low = 0.0 if a.lo <= 0.0 <= a.hi else min(abs(a.lo), abs(a.hi))
        return Range(low, max(abs(a.lo), abs(a.hi)), a.nan)
    if func == "clamp" and len(args) == 3:
        x, lo, hi = args  # minimum(maximum(x, lo), hi)
        return Range(min(max(x.lo, lo.lo), hi.lo), min(max(x.hi, lo.hi), hi.hi), nan)
    if func in ("ramp", "sigmoid") and len(args) == 3:
        return UNIT if all(a.bounded for a in args) else Range(0.0, 1.0, True)
    if func == "select" and len(args) == 3:
        _, a, b = args
        return Range(min(a.lo, b.lo), max(a.hi, b.hi), a.nan or b.nan)
    return ANY


def runtime_range(expr: Expr, symbol_range: SymbolRange) -> Range:
    """The range of `expr` at run time; `symbol_range` bounds the names (None: unbounded)."""
    if isinstance(expr, Number):
        return Range(_float_down(expr.value), _float_up(expr.value))
    if isinstance(expr, Name):
        found = symbol_range(expr.symbol) if expr.symbol is not None else None
        return ANY if found is None else found
    if isinstance(expr, Unary):
        inner = runtime_range(expr.operand, symbol_range)
        return inner if expr.op == "+" else Range(-inner.hi, -inner.lo, inner.nan)
    if isinstance(expr, Binary):
        return _arithmetic(expr.op, runtime_range(expr.left, symbol_range),
                           runtime_range(expr.right, symbol_range))
    if isinstance(expr, Compare | Logic):
        return ANY  # a condition, only ever an argument of select
    assert isinstance(expr, Call)
    return _call(expr.func, [runtime_range(a, symbol_range) for a in expr.args])


def guard_kind(expr: Expr, symbol_range: SymbolRange) -> str:
    """The test a meta value computed by `expr` needs.

    `range` (it may be NaN or leave [0, 1]), `nan` (it stays in [0, 1] unless NaN, as a ramp
    of a sensor value does) or `` (none).

    >>> from ib2c.designer.expressions import parse
    >>> [guard_kind(parse(text), lambda symbol: None) for text in ("ramp(x, 0, 1)", "x", "0.5")]
    ['nan', 'range', '']
    """
    found = runtime_range(expr, symbol_range)
    if found.meta:
        return ""
    return "nan" if found.lo >= 0.0 and found.hi <= 1.0 else "range"

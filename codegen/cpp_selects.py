"""Cheaper exact forms of `min`, `max` and `clamp` in generated C++, where an operand allows.

`ib2c::math::minimum` and `maximum` give NaN for a NaN operand and order signed zeros (-0
below +0); in general that takes two selects and the combination of their bits. When one
operand is never NaN and can never tie the other as a zero of the opposite sign — a literal
other than that zero, or a value whose run-time range (`ib2c.designer.runtime_ranges`)
excludes zero and NaN — a single select with that operand first gives the same value
(`minimum_with_number`, `maximum_with_number`). A clamp to literal limits is two of them, and
`clamp(x, 0, 1)` the ramp's own limits (`unit_interval`).

>>> from ib2c.designer.expressions import Symbol, parse, resolve
>>> def typed(text):
...     return resolve(parse(text), lambda name: Symbol("input", name), known_names=[])[0]
>>> no_range = lambda symbol: None
>>> [call_form(typed(text), no_range) for text in ("min(x, 1)", "max(0, x)", "min(x, y)")]
[('minimum_with_number', (0, 1)), None, None]
>>> call_form(typed("max(-0.5, x)"), no_range), call_form(typed("clamp(x, 0, 1)"), no_range)
(('maximum_with_number', (1, 0)), ('unit_interval', (0,)))
"""

from __future__ import annotations

import math

from ib2c.designer.expressions import Call, Expr, Number, Unary
from ib2c.designer.runtime_ranges import SymbolRange, runtime_range

_FUNCTION = {"min": "minimum_with_number", "max": "maximum_with_number"}
# The zero a select cannot order against the other zero: min(+0, -0) must be -0, but
# `-0 < +0 ? -0 : +0` is +0; max(-0, +0) must be +0.
_AWKWARD_ZERO = {"min": -1.0, "max": 1.0}


def _constant(expr: Expr) -> float | None:
    """The value of a literal, also negated (`-0.4` is a negation of 0.4), else None."""
    if isinstance(expr, Number):
        return float(expr.value)
    if isinstance(expr, Unary) and expr.op in "+-" and isinstance(expr.operand, Number):
        value = float(expr.operand.value)
        return -value if expr.op == "-" else value
    return None


def _number(expr: Expr, func: str, symbol_range: SymbolRange) -> bool:
    """Whether `expr` is never NaN and never the zero `func` cannot order by one select."""
    value = _constant(expr)
    if value is not None:
        return value == value and not (value == 0.0
                                       and math.copysign(1.0, value) == _AWKWARD_ZERO[func])
    found = runtime_range(expr, symbol_range)
    return not found.nan and (found.lo > 0.0 or found.hi < 0.0)


def _literal(expr: Expr, value: float) -> bool:
    found = _constant(expr)
    return (found is not None and found == value
            and math.copysign(1.0, found) == math.copysign(1.0, value))


def call_form(call: Call, symbol_range: SymbolRange) -> tuple[str, tuple[int, ...]] | None:
    """The cheaper function for `call` and its argument indices, or None (see module doc)."""
    if call.func in _FUNCTION and len(call.args) == 2:
        for number, other in ((1, 0), (0, 1)):
            if _number(call.args[number], call.func, symbol_range):
                return _FUNCTION[call.func], (other, number)
        return None
    if call.func == "clamp":
        _, lo, hi = call.args
        if _literal(lo, 0.0) and _literal(hi, 1.0):
            return "unit_interval", (0,)
        if (_constant(lo) is not None and _constant(hi) is not None
                and _number(lo, "max", symbol_range) and _number(hi, "min", symbol_range)):
            return "clamp_with_numbers", (0, 1, 2)
    return None


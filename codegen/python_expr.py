"""Python source for expressions, with the cheap functions inlined bit for bit.

`designer.expressions.to_python` renders every function as a call of `ib2c.library.mathfn`;
in CPython a call costs more than the comparisons inside `minimum` or `ramp`. This renderer
writes the common cases of `min`, `max`, `clamp`, `ramp`, `sigmoid`, `abs` and `/` as
conditional expressions and leaves the rare cases (ties, NaN, zero divisors) to the very
`mathfn` function, so results stay identical to the interpreter's for every float input:

- `minimum(a, b)` is `a if a < b else (b if b < a else ...)`: the function's own first two
  tests, then ties (equal values, signed zeros combined by arithmetic) inline and the
  function for NaN; `maximum` likewise.
- `clamp(x, lo, hi)` is `x if x > lo and x < hi else minimum(maximum(x, lo), hi)`, the latter
  inlined as above (strictly inside the limits both functions return x); with literal limits
  lo < hi it is lo at or below lo, x inside, hi at or above hi (ties and signed zeros as the
  functions give them) and the function for NaN.
- `div(a, b)` is `a / b` when `b` is a nonzero literal, else `a / b if b != 0.0 else div(a, b)`.
- `ramp(x, x0, x1)` is `clamp((x - x0) / (x1 - x0), 0.0, 1.0)` when `x0 != x1` (then
  `x1 - x0` is nonzero or NaN, so `div` is `/`), else the function; with literal bounds the
  denominator is folded (the same IEEE subtraction, done once).
- `sigmoid(x, x0, x1)` is `0.5 - 0.5 * cos(pi * ramp(x, x0, x1))`, its definition, with
  the ramp inlined and the cosine of a zero ramp taken as exactly 1.
- `wrap_angle(x)` is `(x + pi) - pi` when `0 < x + pi < 2 pi`, where `fmod` is exact.
- `abs(x)` is the builtin: for floats it is C's `fabs` like `mathfn.absolute` (the sign bit
  cleared, NaN kept).
- `sqrt`, `exp`, `log`, `sin`, `cos` and `tan` call `math`'s function directly where it
  cannot raise (a non-negative radicand, an exponent below 709, a positive logarithm's
  argument, a finite angle), else the `mathfn` function; `atan2` is `math.atan2`, which
  `mathfn.atan2` calls.
- `1.0 * x` and `x * 1.0` are `x` (IEEE multiplication by one is exact, NaN stays NaN), and
  an expression of literals only is evaluated once, here, with the same `mathfn` functions.

An argument used more than once is evaluated once into a temporary with `:=`; temporaries
are `_t0`, `_t1`, … (generated identifiers never start with `_`). The other functions are
called through module-level aliases (`_sqrt`), bound once when the module is imported.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from ib2c.designer.expressions import Symbol
from ib2c.designer.expressions.ast import (
    Binary,
    Call,
    Compare,
    Expr,
    Logic,
    Name,
    Number,
    Unary,
)
from ib2c.designer.expressions.functions import FUNCTIONS
from ib2c.library import mathfn

ALIASES = tuple(sorted({spec.python_name for spec in FUNCTIONS.values()
                        if spec.python_name is not None} | {"div", "power"}))
"""The `mathfn` functions the generated module binds as `_name = _m.name`."""

# Where `mathfn`'s function is `math`'s for sure: `math.sqrt` raises only below zero (NaN
# fails the test too), `math.exp` overflows only above 709.78, `math.log` raises only at or
# below zero, `math.sin`, `cos` and `tan` only for ±inf (`x - x` is 0 for finite x);
# `mathfn.atan2` is `math.atan2`. Elsewhere the `mathfn` function answers, as before.
_LIBM_TESTS = {"sqrt": "{0} >= 0.0", "exp": "{0} < 709.0", "log": "{0} > 0.0",
               "sin": "{0} - {1} == 0.0", "cos": "{0} - {1} == 0.0", "tan": "{0} - {1} == 0.0"}
LIBM = ("atan2", *sorted(_LIBM_TESTS))
"""The `math` functions the generated module binds as `_libm_name = _math.name`."""

_COMPARE = {"<": float.__lt__, "<=": float.__le__, ">": float.__gt__, ">=": float.__ge__,
            "==": float.__eq__, "!=": float.__ne__}


def literal(value: float) -> str:
    """A float literal that reads back as the same double (negative ones parenthesised).

    >>> literal(-0.5), literal(float("nan")), literal(float("-inf"))
    ('(-0.5)', "float('nan')", "(-float('inf'))")
    """
    value = float(value)
    if value != value:
        return "float('nan')"
    if value in (math.inf, -math.inf):
        return "float('inf')" if value > 0 else "(-float('inf'))"
    text = repr(value)
    return f"({text})" if text.startswith("-") else text


@dataclass(frozen=True)
class _Text:
    """Rendered code; `simple` when it is a name or literal that may be repeated freely."""

    code: str
    simple: bool = False
    value: float | None = None  # the literal's value
    invariant: bool = False  # a literal, a param or a value of params only


class PythonExpressions:
    """Renders resolved expression trees of one controller.

    Args:
        name_of: Python text that reads a symbol (an identifier or a literal).
        constant_of: the value of a symbol known at generation time, or None.
        invariant_of: whether a symbol keeps its value from cycle to cycle until a param
            changes (a param); None: no symbol does.
        hoist: binds code of params and literals only to a name that is computed again
            only after a param changed, and returns the name; None: nothing is hoisted.
    """

    def __init__(self, name_of: Callable[[Symbol], str],
                 constant_of: Callable[[Symbol], float | None],
                 invariant_of: Callable[[Symbol], bool] | None = None,
                 hoist: Callable[[str], str] | None = None) -> None:
        self.name_of = name_of
        self.constant_of = constant_of
        self.invariant_of = invariant_of
        self.hoist = hoist
        self.temporaries = 0

    def render(self, expr: Expr) -> str:
        """One expression (temporaries are numbered afresh: they live within a statement)."""
        self.temporaries = 0
        return self._real(expr).code

    def fold(self, expr: Expr) -> float | bool | None:
        """The value of `expr` when every leaf is known (computed by `mathfn`), else None."""
        return self._fold(expr)

    # -- helpers -------------------------------------------------------------------------

    def _temporary(self) -> str:
        name = f"_t{self.temporaries}"
        self.temporaries += 1
        return name

    def _bind(self, text: _Text) -> tuple[str, str]:
        """(code for the first use, code for later uses) of a value used several times."""
        if text.simple:
            return text.code, text.code
        name = self._temporary()
        return f"({name} := {text.code})", name

    def _constant(self, value: float) -> _Text | None:
        if isinstance(value, bool) or not math.isfinite(value):
            return None
        return _Text(literal(value), True, float(value), True)

    # -- the tree ------------------------------------------------------------------------

    def _real(self, node: Expr) -> _Text:
        folded = self._fold(node)
        if folded is not None and not isinstance(folded, bool):
            constant = self._constant(folded)
            if constant is not None:
                return constant
        if isinstance(node, Number):
            return _Text(literal(node.value), True, node.value, True)
        if isinstance(node, Name):
            assert node.symbol is not None, f"unresolved name {node.id}"
            value = self.constant_of(node.symbol)
            if value is not None and self._constant(value) is not None:
                return self._constant(value)  # type: ignore[return-value]
            return _Text(self.name_of(node.symbol), True,
                         invariant=self._invariant_name(node))
        if self.hoist is not None and self._invariant(node):
            # Params only: the same value every cycle until a param changes.
            hoist, self.hoist = self.hoist, None
            try:
                code = self._real(node).code
            finally:
                self.hoist = hoist
            return _Text(hoist(code), True, invariant=True)
        if isinstance(node, Unary):
            operand = self._real(node.operand)
            return operand if node.op == "+" else _Text(f"(-{operand.code})")
        if isinstance(node, Binary):
            return self._binary(node)
        if isinstance(node, Call):
            return self._call(node)
        raise TypeError(f"not a real-valued expression node: {node!r}")

    def _invariant_name(self, node: Name) -> bool:
        return (self.invariant_of is not None and node.symbol is not None
                and self.invariant_of(node.symbol))

    def _invariant(self, node: Expr) -> bool:
        """Whether every leaf of `node` is a literal or a param."""
        if isinstance(node, Number):
            return True
        if isinstance(node, Name):
            return (node.symbol is not None and self.constant_of(node.symbol) is not None) \
                or self._invariant_name(node)
        if isinstance(node, Unary):
            return self._invariant(node.operand)
        if isinstance(node, Binary | Compare | Logic):
            return self._invariant(node.left) and self._invariant(node.right)
        if isinstance(node, Call):
            return all(self._invariant(arg) for arg in node.args)
        return False

    def _condition(self, node: Expr) -> str:
        folded = self._fold(node)
        if isinstance(folded, bool):
            return repr(folded)
        if isinstance(node, Unary) and node.op == "not":
            return f"(not {self._condition(node.operand)})"
        if isinstance(node, Compare):
            return f"({self._real(node.left).code} {node.op} {self._real(node.right).code})"
        if isinstance(node, Logic):
            return f"({self._condition(node.left)} {node.op} {self._condition(node.right)})"
        raise TypeError(f"not a condition: {node!r}")

    def _binary(self, node: Binary) -> _Text:
        left, right = self._real(node.left), self._real(node.right)
        if node.op == "/":
            return self._divide(left, right)
        if node.op == "**":
            return _Text(f"_power({left.code}, {right.code})")
        if node.op == "*" and left.value == 1.0:
            return right
        if node.op == "*" and right.value == 1.0:
            return left
        return _Text(f"({left.code} {node.op} {right.code})")

    def _divide(self, left: _Text, right: _Text) -> _Text:
        if right.value is not None and right.value != 0.0:
            return _Text(f"({left.code} / {right.code})")
        if right.value is not None:
            return _Text(f"_div({left.code}, {right.code})")
        first, later = self._bind(right)
        return _Text(f"({left.code} / {later} if {first} != 0.0 else _div({left.code}, "
                     f"{later}))")

    def _call(self, node: Call) -> _Text:
        if node.func == "select":
            condition = self._condition(node.args[0])
            yes, no = self._real(node.args[1]), self._real(node.args[2])
            return _Text(f"({yes.code} if {condition} else {no.code})")
        args = [self._real(arg) for arg in node.args]
        if node.func in ("min", "max"):
            text = self._extreme(node.func, args[0], args[1])
            for arg in args[2:]:
                text = self._extreme(node.func, text, arg)
            return text
        if node.func == "clamp":
            return self._clamp(*args)
        if node.func == "abs":
            return _Text(f"abs({args[0].code})")
        if node.func == "ramp":
            return self._ramp(*args)
        if node.func == "sigmoid":
            # cos(±0) is exactly 1: below x0 the cosine is not evaluated (as in C++).
            first, later = self._bind(self._ramp(*args))
            return _Text(f"(0.5 - (0.5 * (1.0 if {first} == 0.0 else "
                         f"_cos((3.141592653589793 * {later})))))")
        if node.func == "wrap_angle":
            # fmod(y, 2π) is y itself for 0 < y < 2π: the common case needs no call.
            first, later = self._bind(args[0])
            shifted = self._temporary()
            return _Text(f"(({shifted} - 3.141592653589793) if 0.0 < ({shifted} := ({first} "
                         f"+ 3.141592653589793)) < 6.283185307179586 else "
                         f"_wrap_angle({later}))")
        name = FUNCTIONS[node.func].python_name
        if node.func == "atan2":
            return _Text(f"_libm_atan2({args[0].code}, {args[1].code})")
        if node.func in _LIBM_TESTS:
            # A call of `math` instead of a call of the `mathfn` function that calls it.
            first, later = self._bind(args[0])
            test = _LIBM_TESTS[node.func].format(first, later)
            return _Text(f"(_libm_{node.func}({later}) if {test} else _{name}({later}))")
        return _Text(f"_{name}({', '.join(arg.code for arg in args)})")

    def _extreme(self, func: str, a: _Text, b: _Text) -> _Text:
        """`minimum(a, b)` (func "min") or `maximum(a, b)` with the ordered cases inline."""
        op, name = ("<", "_minimum") if func == "min" else (">", "_maximum")
        a_first, a_later = self._bind(a)
        b_first, b_later = self._bind(b)
        # A tie of equal nonzero values is either; a tie of zeros is +0 unless both are -0
        # for maximum (their sum), -0 unless both are +0 for minimum; NaN is the function's.
        zeros = (f"{a_later} + {b_later}" if func == "max"
                 else f"-((-{a_later}) - {b_later})")
        tie = f"({a_later} if {a_later} != 0.0 else {zeros})"
        return _Text(f"({a_later} if {a_first} {op} {b_first} else ({b_later} if {b_later} "
                     f"{op} {a_later} else ({tie} if {a_later} == {b_later} else "
                     f"{name}({a_later}, {b_later}))))")

    def _clamp(self, x: _Text, lo: _Text, hi: _Text) -> _Text:
        if not (lo.simple and hi.simple):
            return self._extreme("min", self._extreme("max", x, lo), hi)
        # Inside (lo, hi) both tests of `maximum` and `minimum` pass at once: x itself.
        first, later = self._bind(x)
        if (lo.value is not None and hi.value is not None and lo.value < hi.value
                and not (lo.value == 0.0 and math.copysign(1.0, lo.value) < 0.0)
                and hi.value != 0.0):
            # Literal limits, lo not -0 and hi not zero: at or below lo the result is lo (a
            # -0 or +0 x meets +0 as `maximum` joins them, to +0), at or above hi it is hi;
            # three tests in the order that a saturating ramp passes soonest.
            return _Text(f"({lo.code} if {first} <= {lo.code} else ({later} if {later} < "
                         f"{hi.code} else ({hi.code} if {later} >= {hi.code} else "
                         f"_clamp({later}, {lo.code}, {hi.code}))))")
        if lo.value is not None and hi.value is not None and lo.value < hi.value:
            # Below lo, maximum gives lo and minimum(lo, hi) keeps it; above hi (> lo) it
            # is hi. At a limit that is not zero x is the limit; at a zero limit the signed
            # zeros combine as in `maximum` (x + lo) and `minimum` (-(-x - hi)). NaN goes to
            # the function.
            at_lo = lo.code if lo.value != 0.0 else f"({later} + {lo.code})"
            at_hi = hi.code if hi.value != 0.0 else f"(-((-{later}) - {hi.code}))"
            outside = (f"({lo.code} if {later} < {lo.code} else ({hi.code} if {later} > "
                       f"{hi.code} else ({at_lo} if {later} == {lo.code} else ({at_hi} if "
                       f"{later} == {hi.code} else _clamp({later}, {lo.code}, {hi.code})))))")
        else:
            bound = _Text(later, True, x.value)
            outside = self._extreme("min", self._extreme("max", bound, lo), hi).code
        return _Text(f"({later} if {first} > {lo.code} and {later} < {hi.code} else "
                     f"{outside})")

    def _ramp(self, x: _Text, x0: _Text, x1: _Text) -> _Text:
        zero, one = _Text("0.0", True, 0.0), _Text("1.0", True, 1.0)
        if x0.value is not None and x1.value is not None:
            if x0.value == x1.value:
                first, later = self._bind(x)
                return _Text(f"(0.0 if {first} < {x0.code} else (1.0 if {later} >= {x0.code} "
                             f"else _ramp({later}, {x0.code}, {x1.code})))")
            width = x1.value - x0.value
            if math.isfinite(width):
                quotient = _Text(f"(({x.code} - {x0.code}) / {literal(width)})")
                return self._clamp(quotient, zero, one)
        x0_first, x0_later = self._bind(x0)
        x1_first, x1_later = self._bind(x1)
        span = f"({x1_later} - {x0_later})"
        if x0.invariant and x1.invariant and x0.simple and x1.simple and self.hoist:
            span = self.hoist(span)  # bounds of params: the same subtraction, once
        quotient = _Text(f"(({x.code} - {x0_later}) / {span})")
        inline = self._clamp(quotient, zero, one)
        return _Text(f"({inline.code} if {x0_first} != {x1_first} else "
                     f"_ramp({x.code}, {x0_later}, {x1_later}))")

    # -- generation-time evaluation of literal-only expressions ---------------------------

    def _fold(self, node: Expr) -> float | bool | None:
        """The value of an expression whose leaves are all known, computed by `mathfn`."""
        if isinstance(node, Number):
            return node.value
        if isinstance(node, Name):
            return None if node.symbol is None else self.constant_of(node.symbol)
        if isinstance(node, Unary):
            operand = self._fold(node.operand)
            if operand is None:
                return None
            if node.op == "not":
                return not operand
            return operand if node.op == "+" else -operand
        if isinstance(node, Binary | Compare | Logic):
            left, right = self._fold(node.left), self._fold(node.right)
            if left is None or right is None:
                return None
            return _apply(node.op, left, right)
        if isinstance(node, Call):
            args = [self._fold(arg) for arg in node.args]
            if any(arg is None for arg in args):
                return None
            if node.func == "select":
                return args[1] if args[0] else args[2]
            spec = FUNCTIONS[node.func]
            function = getattr(mathfn, spec.python_name or "")
            if not spec.variadic:
                return function(*args)
            result = function(args[0], args[1])
            for arg in args[2:]:  # min and max fold left
                result = function(result, arg)
            return result
        return None


def _apply(op: str, left, right):
    if op == "and":
        return left and right
    if op == "or":
        return left or right
    if op in _COMPARE:
        return _COMPARE[op](float(left), float(right))
    if op == "/":
        return mathfn.div(left, right)
    if op == "**":
        return mathfn.power(left, right)
    if op == "+":
        return left + right
    if op == "-":
        return left - right
    return left * right

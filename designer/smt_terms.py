"""Real and boolean z3 terms made through z3's C API, the very terms z3's operators make.

z3's Python operators check and coerce the sorts of their operands on every call: `x + y` took
about 25 µs and `If(c, x, y)` 44 µs on the loaded bench machine, most of the time the checks
spent composing a network's terms. The encoders' operands are already terms of sort Real (or
Bool, for conditions) of one context, so these functions skip the coercion and make the same
application: `add(x, y)` is the term `x + y` is, and a solver sees no difference.

Operands must be z3 terms of one context: reals for arithmetic and comparisons, booleans for
conditions (no Python numbers; `smt.number` makes a numeral). A comparison makes the term
Python's dispatch makes: with a numeral right of another term, the numeral's reflected
operator (`x >= number(1.0)` is `1 <= x`); `literal=True` when the operator had a Python
number there (`x >= 1` is `x >= 1`).

>>> import z3
>>> x, y = z3.Reals("x y")
>>> add(x, y).eq(x + y), if_then_else(greater(x, y), x, y).eq(z3.If(x > y, x, y))
(True, True)
>>> one = z3.RealVal(1)
>>> greater_equal(x, one), greater_equal(x, one, literal=True), x >= one, x >= 1
(1 <= x, x >= 1, 1 <= x, x >= 1)
"""

from __future__ import annotations

import z3
from z3.z3core import (
    Z3_mk_add,
    Z3_mk_and,
    Z3_mk_app,
    Z3_mk_distinct,
    Z3_mk_div,
    Z3_mk_eq,
    Z3_mk_ge,
    Z3_mk_gt,
    Z3_mk_implies,
    Z3_mk_ite,
    Z3_mk_le,
    Z3_mk_lt,
    Z3_mk_mul,
    Z3_mk_not,
    Z3_mk_sub,
    Z3_mk_unary_minus,
)
from z3.z3types import Ast

_Pair = Ast * 2


def _pair(a: z3.ExprRef, b: z3.ExprRef):
    return _Pair(a.as_ast(), b.as_ast())


def add(a: z3.ArithRef, b: z3.ArithRef) -> z3.ArithRef:
    """`a + b`."""
    return z3.ArithRef(Z3_mk_add(a.ctx.ref(), 2, _pair(a, b)), a.ctx)


def subtract(a: z3.ArithRef, b: z3.ArithRef) -> z3.ArithRef:
    """`a - b`."""
    return z3.ArithRef(Z3_mk_sub(a.ctx.ref(), 2, _pair(a, b)), a.ctx)


def multiply(a: z3.ArithRef, b: z3.ArithRef) -> z3.ArithRef:
    """`a * b`."""
    return z3.ArithRef(Z3_mk_mul(a.ctx.ref(), 2, _pair(a, b)), a.ctx)


def divide(a: z3.ArithRef, b: z3.ArithRef) -> z3.ArithRef:
    """`a / b` (over the reals)."""
    return z3.ArithRef(Z3_mk_div(a.ctx.ref(), a.as_ast(), b.as_ast()), a.ctx)


def negative(a: z3.ArithRef) -> z3.ArithRef:
    """`-a`."""
    return z3.ArithRef(Z3_mk_unary_minus(a.ctx.ref(), a.as_ast()), a.ctx)


def if_then_else(condition: z3.BoolRef, a: z3.ArithRef, b: z3.ArithRef) -> z3.ArithRef:
    """`z3.If(condition, a, b)` of two reals."""
    return z3.ArithRef(Z3_mk_ite(a.ctx.ref(), condition.as_ast(), a.as_ast(), b.as_ast()),
                       a.ctx)


def _swapped(a: z3.ExprRef, b: z3.ExprRef, literal: bool) -> bool:
    # Python asks the right operand of a comparison first when its class is a strict subclass
    # of the left's: `x >= number(1.0)` (a numeral, RatNumRef, right of an ArithRef) is the
    # term `1 <= x`. A Python number written in the operator (`x >= 1`) is never asked.
    return not literal and type(b) is not type(a) and isinstance(b, type(a))


def _compared(make, swapped_make, a: z3.ArithRef, b: z3.ArithRef, literal: bool) -> z3.BoolRef:
    if _swapped(a, b, literal):
        a, b, make = b, a, swapped_make
    return z3.BoolRef(make(a.ctx.ref(), a.as_ast(), b.as_ast()), a.ctx)


def less(a: z3.ArithRef, b: z3.ArithRef, literal: bool = False) -> z3.BoolRef:
    """`a < b`; `literal`: `b` stands for a Python number written there (`x < 0`)."""
    return _compared(Z3_mk_lt, Z3_mk_gt, a, b, literal)


def less_equal(a: z3.ArithRef, b: z3.ArithRef, literal: bool = False) -> z3.BoolRef:
    """`a <= b`; `literal` as for `less`."""
    return _compared(Z3_mk_le, Z3_mk_ge, a, b, literal)


def greater(a: z3.ArithRef, b: z3.ArithRef, literal: bool = False) -> z3.BoolRef:
    """`a > b`; `literal` as for `less`."""
    return _compared(Z3_mk_gt, Z3_mk_lt, a, b, literal)


def greater_equal(a: z3.ArithRef, b: z3.ArithRef, literal: bool = False) -> z3.BoolRef:
    """`a >= b`; `literal` as for `less`."""
    return _compared(Z3_mk_ge, Z3_mk_le, a, b, literal)


def equal(a: z3.ArithRef, b: z3.ArithRef, literal: bool = False) -> z3.BoolRef:
    """`a == b`; `literal` as for `less`."""
    return _compared(Z3_mk_eq, Z3_mk_eq, a, b, literal)


def unequal(a: z3.ArithRef, b: z3.ArithRef) -> z3.BoolRef:
    """`a != b` (z3's `Distinct(a, b)`)."""
    if _swapped(a, b, False):
        a, b = b, a
    return z3.BoolRef(Z3_mk_distinct(a.ctx.ref(), 2, _pair(a, b)), a.ctx)


def conjunction(*terms: z3.BoolRef) -> z3.BoolRef:
    """`z3.And(*terms)` of two or more conditions."""
    arguments = (Ast * len(terms))(*(t.as_ast() for t in terms))
    return z3.BoolRef(Z3_mk_and(terms[0].ctx.ref(), len(terms), arguments), terms[0].ctx)


def implies(a: z3.BoolRef, b: z3.BoolRef) -> z3.BoolRef:
    """`z3.Implies(a, b)`."""
    return z3.BoolRef(Z3_mk_implies(a.ctx.ref(), a.as_ast(), b.as_ast()), a.ctx)


def applied(function: z3.FuncDeclRef, *arguments: z3.ArithRef) -> z3.ArithRef:
    """`function(*arguments)` of a function from reals to a real."""
    array = (Ast * len(arguments))(*(a.as_ast() for a in arguments))
    return z3.ArithRef(Z3_mk_app(function.ctx.ref(), function.ast, len(arguments), array),
                       function.ctx)


def negation(a: z3.BoolRef) -> z3.BoolRef:
    """`z3.Not(a)`."""
    return z3.BoolRef(Z3_mk_not(a.ctx.ref(), a.as_ast()), a.ctx)

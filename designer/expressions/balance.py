"""Variadic `min` and `max` as balanced trees of two-argument calls.

`min(a, b, c, d)` folds left in the language's definition; `minimum` and `maximum` are
associative — NaN propagates from any argument, −0 wins a tie of zeros in `min` and +0 in
`max` — so any bracketing gives the same value. A balanced one keeps generated code shallow:
a call of a thousand arguments nests ten levels deep instead of a thousand, well inside what
Python's parser and C++ compilers accept.

>>> from ib2c.designer.expressions import parse, to_source
>>> to_source(balance(parse("min(a, b, c, d, e)")))
'min(min(a, b), min(c, min(d, e)))'
"""

from __future__ import annotations

import dataclasses

from ib2c.designer.expressions.ast import (
    Binary,
    Call,
    Compare,
    Expr,
    Logic,
    Reduce,
    Unary,
    rebuilt,
)
from ib2c.designer.expressions.functions import FUNCTIONS


def balance(expr: Expr) -> Expr:
    """The tree with every variadic call of more than two arguments split in halves."""
    if isinstance(expr, Unary):
        return rebuilt(expr, operand=balance(expr.operand))
    if isinstance(expr, Binary | Compare | Logic):
        return rebuilt(expr, left=balance(expr.left), right=balance(expr.right))
    if isinstance(expr, Reduce):
        return expr
    if isinstance(expr, Call):
        args = tuple(balance(arg) for arg in expr.args)
        spec = FUNCTIONS.get(expr.func)
        if spec is None or not spec.variadic or len(args) <= 2:
            return rebuilt(expr, args=args)
        return _halves(expr, args)
    return expr


def _halves(call: Call, args: tuple[Expr, ...]) -> Expr:
    if len(args) == 1:
        return args[0]
    half = len(args) // 2
    return dataclasses.replace(call, args=(_halves(call, args[:half]), _halves(call, args[half:])))

"""Compile an expression tree into nested closures for the interpreter (no eval, no exec).

The closures call the `ib2c.library.mathfn` functions in exactly the order the source from
`to_python` does, so interpreted and generated Python controllers agree bit for bit.
"""

from __future__ import annotations

import operator
from collections.abc import Callable

from ib2c.designer.expressions import (
    FUNCTIONS,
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
from ib2c.library import mathfn

Evaluator = Callable[[list[float]], float]

_ARITHMETIC = {"+": operator.add, "-": operator.sub, "*": operator.mul,
               "/": mathfn.div, "**": mathfn.power}
_COMPARISON = {"<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge,
               "==": operator.eq, "!=": operator.ne}


def compile_expression(expr: Expr, slot_of: Callable[[Symbol], int]) -> Evaluator:
    """Build a function of the value list that evaluates a resolved, well-typed tree.

    Args:
        expr: resolved tree (every Name has a symbol).
        slot_of: the index in the value list where a symbol's current value is.

    Returns:
        A callable taking the flat value list and returning a float (a bool for a condition).

    Raises:
        ValueError: if a name is unresolved.

    Examples:
        >>> from ib2c.designer.expressions import parse, resolve
        >>> slots = {"d": 0, "d_stop": 1}
        >>> tree, _ = resolve(parse("ramp(d, 1, d_stop) / 0"), lambda n: Symbol("input", n))
        >>> evaluate = compile_expression(tree, lambda symbol: slots[symbol.key])
        >>> evaluate([0.65, 0.3]), evaluate([2.0, 0.3])
        (inf, nan)
    """
    if isinstance(expr, Number):
        return _constant(float(expr.value))
    if isinstance(expr, Name):
        if expr.symbol is None:
            raise ValueError(f"name '{expr.id}' is unresolved; call resolve() first")
        return _slot(slot_of(expr.symbol))
    if isinstance(expr, Unary):
        operand = compile_expression(expr.operand, slot_of)
        if expr.op == "+":
            return operand
        if expr.op == "-":
            return lambda values: -operand(values)
        return lambda values: not operand(values)
    if isinstance(expr, Binary):
        return _binary(_ARITHMETIC[expr.op], compile_expression(expr.left, slot_of),
                       compile_expression(expr.right, slot_of))
    if isinstance(expr, Compare):
        return _binary(_COMPARISON[expr.op], compile_expression(expr.left, slot_of),
                       compile_expression(expr.right, slot_of))
    if isinstance(expr, Logic):
        return _logic(expr.op, compile_expression(expr.left, slot_of),
                      compile_expression(expr.right, slot_of))
    if isinstance(expr, Call):
        return _call(expr, [compile_expression(arg, slot_of) for arg in expr.args])
    raise TypeError(f"not an expression node: {expr!r}")


class _Leaf:
    """A slot read (`index` ≥ 0) or a constant (`index` −1): callers read it in place."""

    __slots__ = ("index", "value")

    def __init__(self, index: int = -1, value: float = 0.0) -> None:
        self.index = index
        self.value = value

    def __call__(self, values: list[float]) -> float:
        return self.value if self.index < 0 else values[self.index]


def _constant(value: float) -> Evaluator:
    return _Leaf(value=value)


def _slot(index: int) -> Evaluator:
    return _Leaf(index=index)


def _binary(function: Callable[[float, float], float], left: Evaluator, right: Evaluator
            ) -> Evaluator:
    # Leaves are read in place: the same operations in the same order, fewer calls a cycle.
    if isinstance(left, _Leaf) and isinstance(right, _Leaf):
        i, j, a, b = left.index, right.index, left.value, right.value
        if i >= 0 and j >= 0:
            return lambda values: function(values[i], values[j])
        if i >= 0:
            return lambda values: function(values[i], b)
        if j >= 0:
            return lambda values: function(a, values[j])
    elif isinstance(left, _Leaf):
        i, a = left.index, left.value
        if i >= 0:
            return lambda values: function(values[i], right(values))
        return lambda values: function(a, right(values))
    elif isinstance(right, _Leaf):
        j, b = right.index, right.value
        if j >= 0:
            return lambda values: function(left(values), values[j])
        return lambda values: function(left(values), b)
    return lambda values: function(left(values), right(values))


def _ternary(function: Callable[[float, float, float], float], first: Evaluator,
             second: Evaluator, third: Evaluator) -> Evaluator:
    if isinstance(first, _Leaf) and first.index >= 0 and isinstance(second, _Leaf) \
            and isinstance(third, _Leaf):
        i, j, k = first.index, second.index, third.index
        b, c = second.value, third.value
        if j >= 0 and k >= 0:
            return lambda values: function(values[i], values[j], values[k])
        if j < 0 and k < 0:
            return lambda values: function(values[i], b, c)
    return lambda values: function(first(values), second(values), third(values))


def _logic(op: str, left: Evaluator, right: Evaluator) -> Evaluator:
    if op == "and":
        return lambda values: left(values) and right(values)
    return lambda values: left(values) or right(values)


def _call(expr: Call, args: list[Evaluator]) -> Evaluator:
    if expr.func == "select":
        condition, chosen, otherwise = args
        return lambda values: chosen(values) if condition(values) else otherwise(values)
    spec = FUNCTIONS[expr.func]
    function = getattr(mathfn, spec.python_name or "")
    if spec.variadic:
        # min and max fold left, as the rendered source does.
        result = _binary(function, args[0], args[1])
        for arg in args[2:]:
            result = _binary(function, result, arg)
        return result
    if len(args) == 1:
        (only,) = args
        if isinstance(only, _Leaf) and only.index >= 0:
            index = only.index
            return lambda values: function(values[index])
        return lambda values: function(only(values))
    if len(args) == 2:
        return _binary(function, args[0], args[1])
    return _ternary(function, *args)

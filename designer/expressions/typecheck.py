"""Type checking: reals and bools in the right places, calls with the right arguments."""

from __future__ import annotations

from ib2c.designer.expressions.ast import (
    Binary,
    Call,
    Compare,
    Expr,
    Logic,
    Name,
    Number,
    Reduce,
    Subscript,
    Type,
    Unary,
)
from ib2c.designer.expressions.errors import TYPE_ERROR, UNKNOWN_FUNCTION, ExpressionError
from ib2c.designer.expressions.functions import FUNCTIONS

_WORD = {Type.REAL: "a number", Type.BOOL: "a condition"}
_MAKE_NUMBER = "use select(cond, 1, 0) to turn a condition into a number"
_MAKE_CONDITION = "compare it, e.g. 'x > 0'"


def typecheck(expr: Expr, expected: Type | None = None) -> tuple[Type, list[ExpressionError]]:
    """Infer the type of an expression and collect every type error in it.

    Comparisons give BOOL; `and`, `or`, `not` need BOOL operands; `select` needs a BOOL
    condition and REAL branches; everything else takes and gives REAL. After an error the
    check goes on with the type the context expected, so one mistake is reported once.

    Args:
        expr: the tree (resolved or not: names are always REAL).
        expected: the type the context needs, e.g. REAL for an output, rating, activity or
            state update; None to accept either.

    Returns:
        The expression's type and the errors (E207 type, E209 unknown function or arity).

    Examples:
        >>> from ib2c.designer.expressions.parser import parse
        >>> typecheck(parse("select(d < 0.5, 1, 0)"))
        (<Type.REAL: 'real'>, [])
        >>> kind, errors = typecheck(parse("d < 0.5"), expected=Type.REAL)
        >>> kind, errors[0].message, errors[0].code
        (<Type.BOOL: 'bool'>, 'expected a number, got a condition', 'E207')
    """
    errors: list[ExpressionError] = []
    result = _check(expr, errors)
    if expected is not None and result is not expected:
        hint = _MAKE_NUMBER if expected is Type.REAL else _MAKE_CONDITION
        errors.append(ExpressionError(
            f"expected {_WORD[expected]}, got {_WORD[result]}", expr.start, expr.end,
            TYPE_ERROR, hint))
    return result, errors


def _require(expr: Expr, wanted: Type, errors: list[ExpressionError], what: str,
             *parts: object) -> None:
    # `what` is a str.format template of `parts`, filled in only for an error: nearly every
    # operand has the type wanted, and formatting each one's description cost more than the
    # check.
    found = _check(expr, errors)
    if found is not wanted:
        hint = _MAKE_NUMBER if wanted is Type.REAL else _MAKE_CONDITION
        errors.append(ExpressionError(
            f"{what.format(*parts)} must be {_WORD[wanted]}, got {_WORD[found]}", expr.start,
            expr.end, TYPE_ERROR, hint))


def _check(expr: Expr, errors: list[ExpressionError]) -> Type:
    if isinstance(expr, Number | Name):
        return Type.REAL
    if isinstance(expr, Unary):
        if expr.op == "not":
            _require(expr.operand, Type.BOOL, errors, "the operand of 'not'")
            return Type.BOOL
        _require(expr.operand, Type.REAL, errors, "the operand of unary '{}'", expr.op)
        return Type.REAL
    if isinstance(expr, Binary):
        _require(expr.left, Type.REAL, errors, "the left operand of '{}'", expr.op)
        _require(expr.right, Type.REAL, errors, "the right operand of '{}'", expr.op)
        return Type.REAL
    if isinstance(expr, Compare):
        _require(expr.left, Type.REAL, errors, "the left side of '{}'", expr.op)
        _require(expr.right, Type.REAL, errors, "the right side of '{}'", expr.op)
        return Type.BOOL
    if isinstance(expr, Logic):
        _require(expr.left, Type.BOOL, errors, "the left operand of '{}'", expr.op)
        _require(expr.right, Type.BOOL, errors, "the right operand of '{}'", expr.op)
        return Type.BOOL
    if isinstance(expr, Call):
        return _check_call(expr, errors)
    if isinstance(expr, Subscript | Reduce):
        # Vector uses checked by `ib2c.designer.vectors.bind` carry the vector's symbol and
        # are numbers; anything else subscripts a name that is not a vector input.
        vector = expr.value if isinstance(expr, Subscript) else expr.operand
        if isinstance(vector, Subscript):
            vector = vector.value
        if vector.symbol is not None:
            return Type.REAL
        errors.append(ExpressionError(
            f"'{expr.value.id if isinstance(expr, Subscript) else expr.func}': vectors are "
            "read only through a behaviour's vector inputs", expr.start, expr.end, "E213"))
        return Type.REAL
    raise TypeError(f"not an expression node: {expr!r}")


def _check_call(expr: Call, errors: list[ExpressionError]) -> Type:
    spec = FUNCTIONS.get(expr.func)
    if spec is None:
        errors.append(ExpressionError(f"unknown function '{expr.func}'", expr.start, expr.end,
                                      UNKNOWN_FUNCTION))
        for arg in expr.args:
            _check(arg, errors)
        return Type.REAL
    if not spec.accepts(len(expr.args)):
        errors.append(ExpressionError(
            f"{expr.func} takes {spec.arity_text()}, got {len(expr.args)}", expr.start,
            expr.end, UNKNOWN_FUNCTION, f"write {spec.signature()}"))
    for index, arg in enumerate(expr.args):
        parameter = spec.parameters[index] if index < len(spec.parameters) else "..."
        _require(arg, spec.argument_type(index), errors, "argument {} ({}) of {}", index + 1,
                 parameter, expr.func)
    return spec.result

"""Renderers: canonical expression text, Python source and C++ source.

The Python and C++ renderings call the same scalar functions (`ib2c.library.mathfn` and
`ib2c::math`) in the same order for everything whose IEEE-754 result Python's operators would
not give (division, powers, every function), and use the languages' own operators for
`+ - *`, negation, comparisons and logic, where both already agree bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Callable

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
    Symbol,
    Unary,
)
from ib2c.designer.expressions.functions import CONSTANTS, DIVISION, FUNCTIONS, POWER

# Binding strength of each node form, as the parser sees it (higher binds tighter).
_ATOM = 9
_PRECEDENCE = {
    "or": 1, "and": 2, "not": 3, "<": 4, "<=": 4, ">": 4, ">=": 4, "==": 4, "!=": 4,
    "+": 5, "-": 5, "*": 6, "/": 6, "**": 8,
}
_UNARY_SIGN = 7
_CONSTANT_NAMES = {value: name for name, value in CONSTANTS.items()}


def _precedence(expr: Expr) -> int:
    if isinstance(expr, Unary):
        return _PRECEDENCE["not"] if expr.op == "not" else _UNARY_SIGN
    if isinstance(expr, Binary | Compare | Logic):
        return _PRECEDENCE[expr.op]
    return _ATOM  # negative literals are rendered in parentheses


def _wrap(text: str, needed: bool) -> str:
    return f"({text})" if needed else text


def _literal(value: float) -> str:
    if value in _CONSTANT_NAMES:
        return _CONSTANT_NAMES[value]
    if value.is_integer() and abs(value) < 1e16:
        text = str(int(value)) if value != 0.0 or math.copysign(1.0, value) > 0.0 else "-0"
    else:
        text = repr(float(value))
    return f"({text})" if text.startswith("-") else text


def to_source(expr: Expr) -> str:
    """Canonical text with the fewest parentheses; parsing it gives an equal tree.

    Args:
        expr: any tree (names print as written).

    Returns:
        The text, usable as a cache key and in messages.

    Examples:
        >>> from ib2c.designer.expressions.parser import parse
        >>> to_source(parse("((a + b)) * -(c ** 2) ** d"))
        '(a + b) * -(c ** 2) ** d'
        >>> to_source(parse("2 ** -x ** 0.5 - (a - b) - c"))
        '2 ** -x ** 0.5 - (a - b) - c'
        >>> to_source(parse("not (x<1) and (y>=2 or z==3)"))
        'not x < 1 and (y >= 2 or z == 3)'
    """
    if isinstance(expr, Number):
        return _literal(expr.value)
    if isinstance(expr, Name):
        return expr.id
    if isinstance(expr, Unary):
        if expr.op == "not":
            return "not " + _wrap(to_source(expr.operand), _precedence(expr.operand) < 3)
        operand = _wrap(to_source(expr.operand), _precedence(expr.operand) < _UNARY_SIGN)
        return expr.op + (" " if operand[0] in "+-" else "") + operand
    if isinstance(expr, Binary | Compare | Logic):
        own = _PRECEDENCE[expr.op]
        left, right = _precedence(expr.left), _precedence(expr.right)
        if expr.op == "**":
            left_parens, right_parens = left <= own, right < _UNARY_SIGN
        elif isinstance(expr, Compare):
            left_parens, right_parens = left <= own, right <= own
        else:
            left_parens, right_parens = left < own, right <= own
        return (f"{_wrap(to_source(expr.left), left_parens)} {expr.op} "
                f"{_wrap(to_source(expr.right), right_parens)}")
    if isinstance(expr, Call):
        return f"{expr.func}({', '.join(to_source(arg) for arg in expr.args)})"
    if isinstance(expr, Subscript):
        first = "" if expr.first is None else to_source(expr.first)
        if not expr.is_slice:
            return f"{expr.value.id}[{first}]"
        last = "" if expr.last is None else to_source(expr.last)
        return f"{expr.value.id}[{first}:{last}]"
    if isinstance(expr, Reduce):
        return f"{expr.func}({to_source(expr.operand)})"
    raise TypeError(f"not an expression node: {expr!r}")


def _symbol(expr: Name) -> Symbol:
    if expr.symbol is None:
        raise ValueError(f"name '{expr.id}' is unresolved; call resolve() first")
    return expr.symbol


def to_python(expr: Expr, name_of: Callable[[Symbol], str], module: str = "_m") -> str:
    """Python source for a resolved, well-typed tree, fully parenthesised.

    Args:
        expr: resolved tree.
        name_of: Python text that reads a symbol's value, e.g. `lambda s: "p_" + s.key`.
        module: the name under which `ib2c.library.mathfn` is imported in the generated code.

    Returns:
        A Python expression.

    Raises:
        ValueError: if a name is unresolved.

    Examples:
        >>> from ib2c.designer.expressions.parser import parse
        >>> from ib2c.designer.expressions.resolve import resolve
        >>> tree, _ = resolve(parse("select(d < 0.5, -x / 2, min(x, 1, d))"),
        ...                   lambda n: Symbol("input", n))
        >>> to_python(tree, lambda s: s.key)
        '(_m.div((-x), 2.0) if (d < 0.5) else _m.minimum(_m.minimum(x, 1.0), d))'
    """
    def render(node: Expr) -> str:
        if isinstance(node, Number):
            text = repr(float(node.value))
            return f"({text})" if text.startswith("-") else text
        if isinstance(node, Name):
            return name_of(_symbol(node))
        if isinstance(node, Unary):
            operand = render(node.operand)
            if node.op == "+":
                return operand
            return f"({'not ' if node.op == 'not' else '-'}{operand})"
        if isinstance(node, Binary):
            left, right = render(node.left), render(node.right)
            if node.op == "/":
                return f"{module}.{DIVISION}({left}, {right})"
            if node.op == "**":
                return f"{module}.{POWER}({left}, {right})"
            return f"({left} {node.op} {right})"
        if isinstance(node, Compare | Logic):
            return f"({render(node.left)} {node.op} {render(node.right)})"
        if isinstance(node, Call):
            args = [render(arg) for arg in node.args]
            if node.func == "select":
                return f"({args[1]} if {args[0]} else {args[2]})"
            spec = FUNCTIONS[node.func]
            function = f"{module}.{spec.python_name}"
            if spec.variadic:
                # min and max fold left: min(a, b, c) is minimum(minimum(a, b), c).
                text = f"{function}({args[0]}, {args[1]})"
                for arg in args[2:]:
                    text = f"{function}({text}, {arg})"
                return text
            return f"{function}({', '.join(args)})"
        raise TypeError(f"not an expression node: {node!r}")

    return render(expr)


_CPP_OPERATORS = {"and": "&&", "or": "||"}


CallForm = Callable[[Call], tuple[str, tuple[int, ...]] | None]
"""For a call, another `ib2c::math` function computing the same value and the arguments it
takes (their indices, in order), or None for the call's own function."""


def to_cpp(expr: Expr, name_of: Callable[[Symbol], str], scalar: str = "T",
           form: CallForm | None = None,
           hoist: Callable[[Expr], str | None] | None = None) -> str:
    """C++ source for a resolved, well-typed tree, for any floating type `scalar`.

    Literals are written `T(0.5)` with round-trip precision and library calls name the
    template argument (`ib2c::math::div<T>(a, b)`), so the text compiles for double and float.

    Args:
        expr: resolved tree.
        name_of: C++ text that reads a symbol's value.
        scalar: the C++ floating type or template parameter.
        form: chooses, per call, a cheaper function that gives the same value for the
            arguments the caller knows of (ranges, literals); None keeps every call's own.
        hoist: the C++ text that reads a subtree's value computed elsewhere (a value of
            params only, say), or None to render the subtree in place; asked from the root
            down, so the largest such subtree is the one taken.

    Returns:
        A C++ expression of type `scalar` (or bool for conditions).

    Raises:
        ValueError: if a name is unresolved.

    Examples:
        >>> from ib2c.designer.expressions.parser import parse
        >>> from ib2c.designer.expressions.resolve import resolve
        >>> tree, _ = resolve(parse("select(not d < 0.5, ramp(d, 1, 0.3), 0)"),
        ...                   lambda n: Symbol("input", n))
        >>> to_cpp(tree, lambda s: "in." + s.key)
        '((!(in.d < T(0.5))) ? ib2c::math::ramp<T>(in.d, T(1.0), T(0.3)) : T(0.0))'
    """
    def call(name: str, args: list[str]) -> str:
        return f"ib2c::math::{name}<{scalar}>({', '.join(args)})"

    def render(node: Expr) -> str:
        if isinstance(node, Number):
            return f"{scalar}({node.value!r})"
        if isinstance(node, Name):
            return name_of(_symbol(node))
        if hoist is not None and (elsewhere := hoist(node)) is not None:
            return elsewhere
        if isinstance(node, Unary):
            operand = render(node.operand)
            if node.op == "+":
                return operand
            return f"({'!' if node.op == 'not' else '-'}{operand})"
        if isinstance(node, Binary):
            left, right = render(node.left), render(node.right)
            if node.op == "/":
                return call(DIVISION, [left, right])
            if node.op == "**":
                return call(POWER, [left, right])
            return f"({left} {node.op} {right})"
        if isinstance(node, Compare | Logic):
            operator = _CPP_OPERATORS.get(node.op, node.op)
            return f"({render(node.left)} {operator} {render(node.right)})"
        if isinstance(node, Call):
            args = [render(arg) for arg in node.args]
            if node.func == "select":
                return f"({args[0]} ? {args[1]} : {args[2]})"
            if form is not None and (chosen := form(node)) is not None:
                return call(chosen[0], [args[k] for k in chosen[1]])
            spec = FUNCTIONS[node.func]
            name = spec.python_name
            assert name is not None
            if spec.variadic:
                text = call(name, args[:2])
                for arg in args[2:]:
                    text = call(name, [text, arg])
                return text
            return call(name, args)
        raise TypeError(f"not an expression node: {node!r}")

    return render(expr)

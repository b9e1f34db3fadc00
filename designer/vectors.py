"""Vectors in behaviour expressions: constant subscripts and reductions, expanded to scalars.

A behaviour's local input may read a vector (`inputs: {scan: laser}`). Its expressions may use
one element with a constant index (`scan[90]`) or reduce the whole vector or a slice
(`min_of(scan)`, `max_of(scan[0:30])`, `mean_of(scan[80:101])`). `bind` checks those uses and
gives the vector names their symbols, so units can be inferred on the tree as written; `expand`
then replaces every element by a scalar name of its own and every reduction by a tree of
scalar operations, so everything after resolution — proofs, interpreter, generated code — sees
only scalars:

- `min_of`, `max_of`: a balanced tree of `min` / `max` of the elements (the language's `min`
  and `max` are associative, ties and signed zeros included, so the value is the one a left
  fold gives);
- `mean_of`: the pairwise sum — a run of n elements is split after its first ⌊n/2⌋ and the
  halves' sums are added — divided by n.

>>> from ib2c.designer.expressions import Name, Number, Symbol, parse, to_source
>>> scan = Symbol("input", "b.input.scan")
>>> tree, errors = bind(parse("mean_of(scan[1:4]) + scan[0]"), {"scan": (scan, 5)},
...                     lambda bound: (int(bound.value), None))
>>> errors
[]
>>> to_source(expand(tree, lambda symbol, k: Name(f"scan[{k}]")))
'(scan[1] + (scan[2] + scan[3])) / 3 + scan[0]'
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from ib2c.designer.expressions import (
    Binary,
    Call,
    Compare,
    Expr,
    ExpressionError,
    Logic,
    Name,
    Number,
    Symbol,
    Unary,
)
from ib2c.designer.expressions.ast import Reduce, Subscript, rebuilt

SHAPE = "E213"
INDEX = "E214"

Vectors = dict[str, tuple[Symbol, int]]
"""Local vector name → (its symbol, its length)."""

IndexOf = Callable[[Number | Name], tuple[int | None, str | None]]
"""A subscript bound → (its whole-number value, or None and why not)."""


def bind(expr: Expr, vectors: Vectors, index_of: IndexOf) -> tuple[Expr, list[ExpressionError]]:
    """Check the vector uses of a tree and give vector names their symbols.

    Bounds become whole-number literals; a slice's omitted bounds are filled in. A vector name
    used as a number, a slice outside a reduction, a subscript of a name that is not a vector
    and indices outside the vector are errors (E213, E214).

    Args:
        expr: a parsed tree.
        vectors: the behaviour's vector inputs.
        index_of: evaluates a bound written as a literal or a param name.

    Returns:
        The tree with bound vector uses, and the errors in source order.
    """
    errors: list[ExpressionError] = []

    def bound(node: Number | Name | None, default: int) -> int | None:
        if node is None:
            return default
        value, problem = index_of(node)
        if value is None:
            errors.append(ExpressionError(problem or "not a whole number", node.start, node.end,
                                          INDEX))
        return value

    def subscript(node: Subscript, in_reduction: bool) -> Subscript | None:
        name = node.value.id
        if name not in vectors:
            errors.append(ExpressionError(f"'{name}' is not a vector input of this behaviour",
                                          node.start, node.end, SHAPE,
                                          f"connect a vector to it: `inputs: {{{name}: V}}`"))
            return None
        symbol, length = vectors[name]
        value = dataclasses.replace(node.value, symbol=symbol)
        if not node.is_slice:
            index = bound(node.first, 0)
            if index is None:
                return None
            if index >= length:
                errors.append(ExpressionError(
                    f"index {index} is outside '{name}', which has {length} elements "
                    f"(0 … {length - 1})", node.start, node.end, INDEX))
                return None
            return dataclasses.replace(node, value=value, first=Number(float(index)))
        if not in_reduction:
            errors.append(ExpressionError(
                f"the slice of '{name}' is a vector, not a number", node.start, node.end, SHAPE,
                "reduce it with min_of, max_of or mean_of"))
            return None
        first, last = bound(node.first, 0), bound(node.last, length)
        if first is None or last is None:
            return None
        if not 0 <= first < last <= length:
            errors.append(ExpressionError(
                f"slice [{first}:{last}] of '{name}' is empty or outside its {length} elements",
                node.start, node.end, INDEX))
            return None
        return dataclasses.replace(node, value=value, first=Number(float(first)),
                                   last=Number(float(last)))

    def visit(node: Expr) -> Expr:
        if isinstance(node, Name):
            if node.id in vectors and node.symbol is None:
                errors.append(ExpressionError(
                    f"'{node.id}' is a vector of {vectors[node.id][1]}, not a number",
                    node.start, node.end, SHAPE,
                    f"use one element, {node.id}[k], or min_of({node.id}), max_of, mean_of"))
            return node
        if isinstance(node, Subscript):
            return subscript(node, False) or node
        if isinstance(node, Reduce):
            operand = node.operand
            if isinstance(operand, Name):
                if operand.id not in vectors:
                    errors.append(ExpressionError(
                        f"{node.func} needs a vector, and '{operand.id}' is not a vector input "
                        "of this behaviour", operand.start, operand.end, SHAPE))
                    return node
                symbol, length = vectors[operand.id]
                whole = Subscript(dataclasses.replace(operand, symbol=symbol), Number(0.0),
                                  Number(float(length)), True, start=operand.start,
                                  end=operand.end)
                return dataclasses.replace(node, operand=whole)
            checked = subscript(operand, True)
            if checked is not None and not checked.is_slice:
                errors.append(ExpressionError(
                    f"{node.func} needs a vector; '{operand.value.id}[k]' is one element",
                    operand.start, operand.end, SHAPE, "write a slice v[i:j]"))
                return node
            return dataclasses.replace(node, operand=checked) if checked else node
        if isinstance(node, Unary):
            return rebuilt(node, operand=visit(node.operand))
        if isinstance(node, Binary | Compare | Logic):
            return rebuilt(node, left=visit(node.left), right=visit(node.right))
        if isinstance(node, Call):
            return rebuilt(node, args=tuple(visit(a) for a in node.args))
        return node

    result = visit(expr)
    errors.sort(key=lambda e: e.start)
    return result, errors


def expand(expr: Expr, element: Callable[[Symbol, int], Name]) -> Expr:
    """Replace bound subscripts and reductions by scalar names and scalar operations.

    Args:
        expr: a tree after `bind` (without errors).
        element: the scalar name of element k of the vector with symbol s.
    """

    def elements(node: Subscript) -> list[Expr]:
        assert node.value.symbol is not None and isinstance(node.first, Number)
        assert isinstance(node.last, Number)
        first, last = int(node.first.value), int(node.last.value)
        return [_at(element(node.value.symbol, k), node) for k in range(first, last)]

    def visit(node: Expr) -> Expr:
        if isinstance(node, Subscript):
            assert node.value.symbol is not None and isinstance(node.first, Number)
            return _at(element(node.value.symbol, int(node.first.value)), node)
        if isinstance(node, Reduce):
            assert isinstance(node.operand, Subscript)
            items = elements(node.operand)
            if node.func == "mean_of":
                return Binary("/", _pairwise(items, "+", node), Number(float(len(items))),
                              start=node.start, end=node.end)
            return _pairwise(items, "min" if node.func == "min_of" else "max", node)
        if isinstance(node, Unary):
            return rebuilt(node, operand=visit(node.operand))
        if isinstance(node, Binary | Compare | Logic):
            return rebuilt(node, left=visit(node.left), right=visit(node.right))
        if isinstance(node, Call):
            return rebuilt(node, args=tuple(visit(a) for a in node.args))
        return node

    return visit(expr)


def _at(node: Expr, where: Expr) -> Expr:
    """`node` with the source span of `where`, so diagnostics point at what was written."""
    return dataclasses.replace(node, start=where.start, end=where.end)


def _pairwise(items: list[Expr], operation: str, where: Expr) -> Expr:
    """A balanced tree combining `items`: split after the first ⌊n/2⌋, combine the halves."""
    if len(items) == 1:
        return items[0]
    half = len(items) // 2
    left, right = _pairwise(items[:half], operation, where), _pairwise(items[half:],
                                                                        operation, where)
    span = {"start": where.start, "end": where.end}
    if operation == "+":
        return Binary("+", left, right, **span)
    return Call(operation, (left, right), **span)

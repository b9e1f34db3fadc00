"""Name resolution: attach the caller's Symbol to every name, report unknown ones."""

from __future__ import annotations

import difflib
from collections.abc import Callable, Iterable

from ib2c.designer.expressions.ast import (
    Binary,
    Call,
    Compare,
    Expr,
    Logic,
    Name,
    Symbol,
    Unary,
    rebuilt,
)
from ib2c.designer.expressions.errors import UNKNOWN_NAME, ExpressionError


def resolve(
    expr: Expr, lookup: Callable[[str], Symbol | None], known_names: Iterable[str] = ()
) -> tuple[Expr, list[ExpressionError]]:
    """Return the tree with its names carrying the symbols `lookup` gives them.

    Names that already have a symbol are kept. A name `lookup` does not know stays
    unresolved and gives an E206 error with a "did you mean" hint drawn from `known_names`.

    Args:
        expr: the parsed tree.
        lookup: maps a name as written to its Symbol, or None when there is no such name.
        known_names: the names that would have been accepted, for suggestions.

    Returns:
        The resolved tree and the errors, one per unknown occurrence, in source order.

    Examples:
        >>> from ib2c.designer.expressions.parser import parse
        >>> table = {"beta": Symbol("input", "turn.beta")}
        >>> tree, errors = resolve(parse("beta / bta"), table.get, table)
        >>> tree.left.symbol, errors[0].message, errors[0].hint
        (Symbol(kind='input', key='turn.beta'), "unknown name 'bta'", "did you mean 'beta'?")
    """
    candidates = list(dict.fromkeys(known_names))
    errors: list[ExpressionError] = []

    def visit(node: Expr) -> Expr:
        if isinstance(node, Name):
            if node.symbol is not None:
                return node
            symbol = lookup(node.id)
            if symbol is None:
                close = difflib.get_close_matches(node.id, candidates, n=1)
                hint = f"did you mean '{close[0]}'?" if close else None
                errors.append(ExpressionError(f"unknown name '{node.id}'", node.start,
                                              node.end, UNKNOWN_NAME, hint))
                return node
            return Name(node.id, symbol, start=node.start, end=node.end)
        # A subtree without names to resolve is handed on, not copied (the trees are
        # immutable, and one parsed tree serves every field of the same text).
        if isinstance(node, Unary):
            return rebuilt(node, operand=visit(node.operand))
        if isinstance(node, Binary | Compare | Logic):
            left = visit(node.left)
            return rebuilt(node, left=left, right=visit(node.right))
        if isinstance(node, Call):
            return rebuilt(node, args=tuple(visit(arg) for arg in node.args))
        return node  # numbers; vector subscripts and reductions are typecheck's to report

    return visit(expr), errors


def free_symbols(expr: Expr) -> frozenset[Symbol]:
    """The symbols a resolved tree reads (names left unresolved are skipped).

    Args:
        expr: a tree after `resolve`.

    Returns:
        The set of symbols.

    Examples:
        >>> from ib2c.designer.expressions.parser import parse
        >>> table = {"d": Symbol("input", "stop.d"), "d_stop": Symbol("param", "stop.d_stop")}
        >>> tree, _ = resolve(parse("ramp(d, 1, d_stop) * d"), table.get)
        >>> sorted(symbol.key for symbol in free_symbols(tree))
        ['stop.d', 'stop.d_stop']
    """
    found: set[Symbol] = set()
    pending = [expr]
    while pending:
        node = pending.pop()
        if isinstance(node, Name):
            if node.symbol is not None:
                found.add(node.symbol)
        elif isinstance(node, Unary):
            pending.append(node.operand)
        elif isinstance(node, Binary | Compare | Logic):
            pending.extend((node.left, node.right))
        elif isinstance(node, Call):
            pending.extend(node.args)
    return frozenset(found)

"""The expression language of network files: parse, resolve, type-check and render.

Typical use by a loader::

    tree = parse(text)                                 # raises ExpressionError (E110, E209)
    tree, errors = resolve(tree, lookup, known_names)  # E206 for unknown names
    kind, more = typecheck(tree, expected=Type.REAL)   # E207 and E209
    python_text = to_python(tree, name_of)
"""

from ib2c.designer.expressions.ast import (
    Binary,
    Call,
    Compare,
    Expr,
    Logic,
    Name,
    Number,
    Symbol,
    Type,
    Unary,
    children,
)
from ib2c.designer.expressions.errors import ExpressionError
from ib2c.designer.expressions.functions import FUNCTIONS, FunctionSpec
from ib2c.designer.expressions.parser import MAX_DEPTH, parse
from ib2c.designer.expressions.render import to_cpp, to_python, to_source
from ib2c.designer.expressions.resolve import free_symbols, resolve
from ib2c.designer.expressions.typecheck import typecheck

__all__ = [
    "Binary", "Call", "Compare", "Expr", "ExpressionError", "FUNCTIONS", "FunctionSpec", "Logic",
    "MAX_DEPTH", "Name", "Number", "Symbol", "Type", "Unary", "children", "free_symbols",
    "parse", "resolve", "to_cpp", "to_python", "to_source", "typecheck",
]

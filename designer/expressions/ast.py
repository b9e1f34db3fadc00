"""Typed syntax tree of the expression language: immutable nodes with source offsets.

Offsets (`start`, `end`) take no part in equality or hashing, so two trees compare equal when
they mean the same expression, wherever it was written; this makes trees usable as cache keys.
"""

from __future__ import annotations

import dataclasses
import enum
import functools
import math
from dataclasses import dataclass, field
from typing import Union


class Type(enum.Enum):
    """The two value types of the language."""

    REAL = "real"
    BOOL = "bool"


UNARY_OPERATORS = ("-", "+", "not")
ARITHMETIC_OPERATORS = ("+", "-", "*", "/", "**")
COMPARISON_OPERATORS = ("<", "<=", ">", ">=", "==", "!=")
LOGIC_OPERATORS = ("and", "or")
SYMBOL_KINDS = frozenset({"input", "param", "state", "iota", "rating", "activity", "dt"})


@dataclass(frozen=True)
class Symbol:
    """What a name in an expression refers to, as decided by the caller's lookup.

    Attributes:
        kind: one of "input", "param", "state", "iota", "rating", "activity", "dt".
        key: unique qualified identifier chosen by the caller, e.g. "turn_to_target.beta".

    Examples:
        >>> Symbol("param", "stop.d_stop")
        Symbol(kind='param', key='stop.d_stop')
    """

    kind: str
    key: str

    def __post_init__(self) -> None:
        if self.kind not in SYMBOL_KINDS:
            raise ValueError(f"unknown symbol kind {self.kind!r}")


@dataclass(frozen=True)
class Node:
    """Common part of all nodes: where in the source text the node was written."""

    start: int = field(default=0, compare=False, repr=False, kw_only=True)
    end: int = field(default=0, compare=False, repr=False, kw_only=True)


@dataclass(frozen=True)
class Number(Node):
    """A finite float literal; `pi` parses to Number(math.pi).

    Examples:
        >>> Number(0.5) == Number(0.5, start=3, end=6)
        True
    """

    value: float

    def __post_init__(self) -> None:
        if not math.isfinite(self.value):
            raise ValueError(f"a literal must be finite, not {self.value!r}")


@dataclass(frozen=True)
class Name(Node):
    """A name; `symbol` is None until `resolve` has looked it up."""

    id: str
    symbol: Symbol | None = None


@dataclass(frozen=True)
class Unary(Node):
    """Prefix operator: "-", "+" (on reals) or "not" (on bools)."""

    op: str
    operand: Expr

    def __post_init__(self) -> None:
        if self.op not in UNARY_OPERATORS:
            raise ValueError(f"unknown unary operator {self.op!r}")


@dataclass(frozen=True)
class Binary(Node):
    """Arithmetic: "+", "-", "*", "/", "**"."""

    op: str
    left: Expr
    right: Expr

    def __post_init__(self) -> None:
        if self.op not in ARITHMETIC_OPERATORS:
            raise ValueError(f"unknown arithmetic operator {self.op!r}")


@dataclass(frozen=True)
class Compare(Node):
    """Comparison of two reals giving a bool: "<", "<=", ">", ">=", "==", "!="."""

    op: str
    left: Expr
    right: Expr

    def __post_init__(self) -> None:
        if self.op not in COMPARISON_OPERATORS:
            raise ValueError(f"unknown comparison operator {self.op!r}")


@dataclass(frozen=True)
class Logic(Node):
    """Conjunction or disjunction of two bools: "and", "or"."""

    op: str
    left: Expr
    right: Expr

    def __post_init__(self) -> None:
        if self.op not in LOGIC_OPERATORS:
            raise ValueError(f"unknown logic operator {self.op!r}")


@dataclass(frozen=True)
class Call(Node):
    """Call of a catalogue function; `select(c, a, b)` is Call("select", (c, a, b))."""

    func: str
    args: tuple[Expr, ...]


@dataclass(frozen=True)
class Subscript(Node):
    """An element `v[k]` or a slice `v[i:j]` of a vector name; bounds are literals or names.

    Vector expressions exist only until the resolver of behaviours replaces them by scalar
    names (one per element) and reductions by trees of `min`, `max`, `+` (see
    `ib2c.designer.vectors`); every later stage sees scalars only.
    """

    value: Name
    first: Number | Name | None
    last: Number | Name | None = None
    is_slice: bool = False


@dataclass(frozen=True)
class Reduce(Node):
    """`min_of(v)`, `max_of(v)` or `mean_of(v)` of a vector name or slice."""

    func: str
    operand: Name | Subscript


Expr = Union[Number, Name, Unary, Binary, Compare, Logic, Call, Subscript, Reduce]  # noqa: UP007

def children(expr: Expr) -> tuple[Expr, ...]:
    """The direct sub-expressions of a node, left to right.

    Args:
        expr: any node.

    Returns:
        Its operands or arguments (empty for leaves).

    Examples:
        >>> children(Binary("+", Number(1.0), Name("x")))
        (Number(value=1.0), Name(id='x', symbol=None))
    """
    if isinstance(expr, Unary):
        return (expr.operand,)
    if isinstance(expr, Binary | Compare | Logic):
        return (expr.left, expr.right)
    if isinstance(expr, Call):
        return expr.args
    if isinstance(expr, Reduce):
        return (expr.operand,)
    return ()


def rebuilt(node: Expr, **parts: Expr | tuple[Expr, ...]) -> Expr:
    """`node` with the given operands or arguments, itself when each is already its own.

    The trees are immutable, so a pass that changes nothing below a node can hand the node on
    instead of copying it (a copy per node was a tenth of building a 2000-behaviour network).

    Args:
        node: any node.
        parts: new values of its fields (`operand`, `left`, `right`, `args`).

    Returns:
        The node, or a copy with the new parts.

    Examples:
        >>> x = Name("x")
        >>> tree = Binary("+", x, Number(1.0))
        >>> rebuilt(tree, left=x) is tree, rebuilt(tree, left=Name("y")) == tree
        (True, False)
    """
    for name, part in parts.items():
        current = getattr(node, name)
        if part is current:
            continue
        if not isinstance(part, tuple) or len(part) != len(current) \
                or any(a is not b for a, b in zip(part, current, strict=True)):
            # What dataclasses.replace does, without looking the fields up for every copy.
            kind: type = type(node)
            arguments = {name: getattr(node, name) for name in _init_fields(kind)}
            arguments.update(parts)
            return kind(**arguments)
    return node


@functools.cache
def _init_fields(kind: type) -> tuple[str, ...]:
    """The names of the fields a node class's constructor takes."""
    return tuple(item.name for item in dataclasses.fields(kind) if item.init)

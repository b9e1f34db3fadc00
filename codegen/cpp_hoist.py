"""Values of params and literals only in generated C++, computed when the params change.

A subexpression whose every leaf is a literal or a param, with at least one param
(`hypot(k0, 0.18)`, `tan(clamp(k1, -1, 1))`, `abs(k1 / k0) / k1`), has the same value in
every cycle until a param changes. The controller computes each such value once into a
member of `Hoisted<T>` (`hoist()`), and `step()` computes them again when the bytes of
`params` differ from those they were computed from (one `memcmp` a cycle, since `params` is
written directly between cycles). The statements are the expressions' own text, rendered
exactly as they would be in place, so every value has the same bits; subexpressions of
literals only are left in place, where the compiler folds them, and so are the ones that
would be no cheaper as a member (`-k0`).

>>> from ib2c.designer.expressions import Symbol, parse, resolve
>>> def typed(text):
...     return resolve(parse(text), lambda name: Symbol("param" if name.startswith("k")
...                                                     else "input", name), known_names=[])[0]
>>> place = lambda symbol: symbol.kind
>>> [params_only(typed(text), place) for text in ("k0 * 2", "-k0", "x * k0", "1.5 * 2")]
[True, False, False, False]
"""

from __future__ import annotations

from collections.abc import Callable

from ib2c.designer.expressions import (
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

PlaceOf = Callable[[Symbol], str]
"""Where a symbol's value lives: "param", "constant" (known when generated), or elsewhere."""


def _leaves(node: Expr, place_of: PlaceOf) -> tuple[bool, bool]:
    """(every leaf is a literal or a param, some leaf is a param)."""
    if isinstance(node, Number):
        return True, False
    if isinstance(node, Name):
        place = place_of(node.symbol) if node.symbol is not None else ""
        return place in ("param", "constant"), place == "param"
    if isinstance(node, Unary):
        return _leaves(node.operand, place_of)
    if isinstance(node, Binary | Compare | Logic):
        children = (node.left, node.right)
    elif isinstance(node, Call):
        children = tuple(node.args)
    else:
        return False, False  # vector forms are gone by now; nothing else is hoisted
    results = [_leaves(child, place_of) for child in children]
    return all(only for only, _ in results), any(param for _, param in results)


def params_only(node: Expr, place_of: PlaceOf) -> bool:
    """Whether `node` is a real value worth a member: params and literals, some param."""
    if isinstance(node, Unary):
        if node.op != "-" or isinstance(node.operand, Name | Number):
            return False  # a negated name costs one instruction in place, as a load does
    elif isinstance(node, Call):
        if node.func == "select":
            return False  # its branches may be conditions; the branches themselves qualify
    elif not isinstance(node, Binary):
        return False
    only, param = _leaves(node, place_of)
    return only and param


class CppHoist:
    """The hoisted values of one controller: C++ code → member of `Hoisted<T>`."""

    def __init__(self) -> None:
        self.members: dict[str, str] = {}

    def member(self, code: str) -> str:
        """The member holding the value of `code` (one per distinct text), as `h.NAME`."""
        if code not in self.members:
            self.members[code] = f"h{len(self.members)}"
        return f"h.{self.members[code]}"

    def statements(self) -> tuple[str, ...]:
        """The statements of `hoist()`, in the order the values were first met."""
        return tuple(f"h.{ident} = {code};" for code, ident in self.members.items())

    def idents(self) -> tuple[str, ...]:
        """The members of `Hoisted<T>`."""
        return tuple(self.members.values())

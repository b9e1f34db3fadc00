"""Values of params and literals only in generated C++, computed when the params change.

A subexpression whose every leaf is a literal or a param, with at least one param
(`hypot(k0, 0.18)`, `tan(clamp(k1, -1, 1))`, `abs(k1 / k0) / k1`), has the same value in
every cycle until a param changes. The controller computes each such value once into a
member of `Hoisted<T>` (`hoist()`), and `step()` computes them again when the bytes of
`params` differ from those they were computed from (one `memcmp` a cycle, since `params` is
written directly between cycles). The statements are the expressions' own text, rendered
exactly as they would be in place, so every value has the same bits; subexpressions of
literals only are left in place, where the compiler folds them. A network whose values of
params only are all sums, differences and products hoists none: they cost an instruction or
two in place, less than the check of the params and the members' storage (RAM on a
microcontroller). Where some value is dearer (a call, a division, a power), the cheap ones
are hoisted too: with only the dear ones hoisted the typical mix at 100 behaviours ran 611–627
ns a cycle against 488–498 with all of them, at the same instruction count within 1 %.

>>> from ib2c.designer.expressions import Symbol, parse, resolve
>>> def typed(text):
...     return resolve(parse(text), lambda name: Symbol("param" if name.startswith("k")
...                                                     else "input", name), known_names=[])[0]
>>> place = lambda symbol: symbol.kind
>>> [hoisting(typed(text), place) for text in ("cos(k0)", "k0 * 2 + k1", "-k0", "x / k0", "2 / 3")]
['dear', 'cheap', None, None, None]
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


def _leaves(node: Expr, place_of: PlaceOf) -> tuple[bool, bool, bool]:
    """What the leaves and operations of `node` are.

    Returns:
        (every leaf is a literal or a param, some leaf is a param, some operation costs
        more than a load: a call, a division or a power).
    """
    if isinstance(node, Number):
        return True, False, False
    if isinstance(node, Name):
        place = place_of(node.symbol) if node.symbol is not None else ""
        return place in ("param", "constant"), place == "param", False
    if isinstance(node, Unary):
        return _leaves(node.operand, place_of)
    if isinstance(node, Binary | Compare | Logic):
        children = (node.left, node.right)
        dear = isinstance(node, Binary) and node.op in ("/", "**")
    elif isinstance(node, Call):
        children, dear = tuple(node.args), True
    else:
        return False, False, False  # vector forms are gone by now; nothing else is hoisted
    results = [_leaves(child, place_of) for child in children]
    return (all(only for only, _, _ in results), any(param for _, param, _ in results),
            dear or any(costly for _, _, costly in results))


def hoisting(node: Expr, place_of: PlaceOf) -> str | None:
    """Whether `node` is a value to hoist: None, "cheap" or "dear".

    It is one when its leaves are params and literals, some of them a param (not a bare
    `-k0`, nor a `select`, whose branches may be conditions; the branches themselves may
    be). It is "dear" when a call, a division or a power is among its operations, "cheap"
    when it is a sum or product only.
    """
    if isinstance(node, Call) and node.func == "select":
        return None
    if isinstance(node, Unary) and (node.op != "-" or isinstance(node.operand, Name | Number)):
        return None  # a negated name costs one instruction in place, as a load does
    if not isinstance(node, Unary | Binary | Call):
        return None
    only, param, dear = _leaves(node, place_of)
    if not (only and param):
        return None
    return "dear" if dear else "cheap"


class CppHoist:
    """The hoisted values of one controller: C++ code → member of `Hoisted<T>`."""

    def __init__(self) -> None:
        self.members: dict[str, str] = {}
        self.dear = False  # some value has a call, a division or a power

    def member(self, code: str, kind: str) -> str:
        """The member holding the value of `code` (one per distinct text), as `h.NAME`."""
        self.dear = self.dear or kind == "dear"
        if code not in self.members:
            self.members[code] = f"h{len(self.members)}"
        return f"h.{self.members[code]}"

    def statements(self) -> tuple[str, ...]:
        """The statements of `hoist()`, in the order the values were first met."""
        return tuple(f"h.{ident} = {code};" for code, ident in self.members.items())

    def idents(self) -> tuple[str, ...]:
        """The members of `Hoisted<T>`."""
        return tuple(self.members.values())

"""Units through expressions: the unit each expression has, and where two units collide.

Units of network inputs, declared params, skill ports and `dt` [s] are known; meta signals are
dimensionless. An angle in rad is a pure number, as in SI, so [rad] and [1] agree wherever they
meet, but the factor is carried along: `beta / dt` is in [rad/s], and an angle handed to a value
declared in [m] is caught. A literal takes the unit its context needs: `d - 0.3` with `d` in m
reads 0.3 m, and `d / 5` reads 5 m, so a product with a literal has whatever unit its context
needs. An unknown unit makes everything it touches unknown, so only expressions whose units are
all declared are checked: sums, differences, comparisons and the arguments of `min`, `max`,
`clamp`, `select`, `ramp`, `sigmoid`, `hypot` and `atan2` must agree; `sin`, `cos`, `tan` and
`wrap_angle` take an angle (or a pure number); `atan2` gives one, `wrap_angle` keeps its
argument's unit. `exp` and `log` are not asked
for pure numbers: `exp(-d)` reads `-d` as scaled.

>>> from ib2c.designer.expressions import parse, resolve
>>> units = {"d": "m", "t": "s", "w": "rad", "r": "1"}
>>> def infer_text(text):
...     tree, _ = resolve(parse(text), lambda n: Symbol("input", n))
...     unit, problems = infer(tree, lambda s: units.get(s.key))
...     return format_unit(unit), [p[1] for p in problems]
>>> infer_text("(d - 0.5) / t")
('m/s', [])
>>> infer_text("d + t")
(None, ['`d + t` adds [m] and [s]'])
>>> infer_text("ramp(d, 0.2, 1) * sin(w)")
('1', [])
>>> infer_text("max(d / 5, t)")
('s', [])
>>> infer_text("min(d, w)")
(None, ['`min(d, w)` mixes [m] and [rad]'])
>>> infer_text("w / t"), infer_text("atan2(d, 2 * d)"), infer_text("min(w, r)")
(('rad/s', []), ('rad', []), ('rad', []))
>>> infer_text("cos(d)")
(None, ['`cos(d)` takes an angle, not [m]'])
"""

from __future__ import annotations

import functools
from collections.abc import Callable

from ib2c.designer.expressions import (
    Binary,
    Call,
    Compare,
    Logic,
    Name,
    Number,
    Symbol,
    Unary,
    to_source,
)
from ib2c.designer.expressions.ast import Reduce, Subscript
from ib2c.designer.units import _factors

Factors = tuple[tuple[str, int], ...]
ANY = "any"  # a literal: adopts the unit its context needs
Unit = Factors | str | None  # factors, ANY, or None for unknown
Problem = tuple[object, str]  # (node, message)

DIMENSIONLESS: Factors = ()
RADIAN: Factors = (("rad", 1),)
_SAME = ("min", "max", "clamp", "abs", "floor", "ceil", "hypot")


@functools.lru_cache(maxsize=4096)
def parse_unit(text: str | None) -> Unit:
    """Factors of a unit string (rad kept, though it is a pure number), or None."""
    # Cached: every name of every expression asks for the unit of its symbol, and a network
    # writes a few dozen distinct units; the factors are an immutable tuple.
    if text is None:
        return None
    return tuple(sorted(_factors(text).items()))


def _pure(unit: Factors) -> Factors:
    """The factors without rad: what decides whether two units agree."""
    return tuple((b, p) for b, p in unit if b != "rad")


def format_unit(unit: Unit) -> str | None:
    """`m/s`-style text of known factors; None for unknown or literal-only units."""
    if unit is None or unit == ANY:
        return None
    assert not isinstance(unit, str)
    up = [f"{b}^{p}" if p != 1 else b for b, p in unit if p > 0]
    down = [f"{b}^{-p}" if p != -1 else b for b, p in unit if p < 0]
    text = " ".join(up) or "1"
    return text + ("/" + " ".join(down) if down else "")


def handed_on(unit: Unit) -> Unit:
    """The unit a behaviour output carries to its readers: physical, or an angle; else None.

    A pure number (`ramp(...)`, `1 / (1 + abs(atan2(y, x)))`) is mostly a normalisation that
    a gain downstream makes physical, so it is left unchecked.

    >>> [format_unit(handed_on(parse_unit(u))) for u in ("m/s", "rad", "rad/s", "1", "1/rad")]
    ['m/s', 'rad', 'rad/s', None, None]
    """
    if not isinstance(unit, tuple) or not (_pure(unit) or unit == RADIAN):
        return None
    return unit


def infer(expr, unit_of: Callable[[Symbol], str | None]) -> tuple[Unit, list[Problem]]:
    """The unit of a resolved expression and every collision found in it."""
    problems: list[Problem] = []
    return _Inference(unit_of, problems).unit(expr), problems


class _Inference:
    def __init__(self, unit_of: Callable[[Symbol], str | None], problems: list[Problem]):
        self.unit_of = unit_of
        self.problems = problems

    def unit(self, node) -> Unit:
        if isinstance(node, Number):
            return ANY
        if isinstance(node, Name):
            return parse_unit(self.unit_of(node.symbol)) if node.symbol is not None else None
        if isinstance(node, Unary):
            inner = self.unit(node.operand)
            return None if node.op == "not" else inner
        if isinstance(node, Binary):
            return self.binary(node)
        if isinstance(node, Compare):
            self.same(node, [node.left, node.right], "compares")
            return None
        if isinstance(node, Logic):
            self.unit(node.left)
            self.unit(node.right)
            return None
        if isinstance(node, Call):
            return self.call(node)
        if isinstance(node, Subscript):  # an element has its vector's unit
            return self.unit(node.value)
        if isinstance(node, Reduce):  # the least, greatest or mean element: the same unit
            return self.unit(node.operand)
        return None

    def same(self, node, operands, verb: str) -> Unit:
        units = [self.unit(o) for o in operands]
        known = [u for u in units if isinstance(u, tuple)]
        if any(u is None for u in units):
            return None
        if not known:
            return ANY
        if any(_pure(u) != _pure(known[0]) for u in known[1:]):
            shown = " and ".join(f"[{format_unit(u)}]" for u in dict.fromkeys(known))
            self.problems.append((node, f"`{to_source(node)}` {verb} {shown}"))
            return None
        return max(known, key=len)  # [rad] rather than [1]: the angle is what is carried

    def binary(self, node: Binary) -> Unit:
        if node.op in ("+", "-"):
            return self.same(node, [node.left, node.right],
                             "adds" if node.op == "+" else "subtracts")
        left, right = self.unit(node.left), self.unit(node.right)
        if not isinstance(left, tuple):  # unknown, or a literal
            return left if node.op == "**" or left is None else (
                None if right is None else ANY)
        if node.op == "**":
            if isinstance(node.right, Number) and float(node.right.value).is_integer():
                power = int(node.right.value)
                return tuple((b, p * power) for b, p in left if p * power)
            return left if left == DIMENSIONLESS else None
        if not isinstance(right, tuple):
            return right if right is None else ANY
        sign = 1 if node.op == "*" else -1
        total = dict(left)
        for base, power in right:
            total[base] = total.get(base, 0) + sign * power
        return tuple(sorted((b, p) for b, p in total.items() if p))

    def call(self, node: Call) -> Unit:
        name, args = node.func, node.args
        if name in _SAME:
            return self.same(node, list(args), "mixes")
        if name == "select":
            self.unit(args[0])
            return self.same(node, list(args[1:]), "chooses between")
        if name in ("ramp", "sigmoid"):
            self.same(node, list(args), "mixes")
            return DIMENSIONLESS
        if name == "sqrt":
            unit = self.unit(args[0])
            if unit in (None, ANY) or isinstance(unit, str):
                return unit
            if all(p % 2 == 0 for _, p in unit):
                return tuple((b, p // 2) for b, p in unit)
            return None
        if name in ("sin", "cos", "tan", "wrap_angle"):
            unit = self.unit(args[0])
            if isinstance(unit, tuple) and _pure(unit):
                self.problems.append((node, f"`{to_source(node)}` takes an angle, not "
                                            f"[{format_unit(unit)}]"))
                return None
            return DIMENSIONLESS if name != "wrap_angle" else unit
        if name in ("exp", "log"):
            self.unit(args[0])
            return DIMENSIONLESS
        if name == "atan2":
            self.same(node, list(args), "mixes")
            return RADIAN
        for argument in args:
            self.unit(argument)
        return None

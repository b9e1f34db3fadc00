"""IEEE-754 hazards of an expression over the declared ranges (spec §3.1).

A division whose denominator can be 0, a square root whose argument can be negative, a logarithm
whose argument can be 0 or negative, or a power with no real value can give ±inf or NaN at run
time. Each site is first ruled out cheaply by interval enclosure; what remains is asked of z3
(with the site's path condition, so `select(d > 0, 1 / d, 0)` is safe). A possible hazard comes
with values that reach it.

>>> from ib2c.designer.check import check_network
>>> from ib2c.designer.proofs_model import describe
>>> ir = check_network("tests/fixtures/turn_and_stop.yaml").ir
>>> problem, _ = describe(ir.node("turn_to_target"), ir)
>>> hazards(problem, problem.outputs[0])
()
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import z3

from ib2c.designer.expressions import Binary, Call, Expr, Number, Symbol, children
from ib2c.designer.expressions.evaluate import compile_expression
from ib2c.designer.intervals import enclose
from ib2c.designer.proofs import TIMEOUT_MS
from ib2c.designer.proofs_model import Problem, World, evaluate
from ib2c.designer.smt import Encoder, one_shot_solver


@dataclass(frozen=True)
class HazardSite:
    """A possible hazard: what, where in the expression text, and values that reach it.

    Attributes:
        kind: e.g. `division by zero`.
        start: offset of the sub-expression in the expression text.
        end: end offset of the sub-expression.
        values: (variable index or -1 for ι, value) reaching it; none when the solver could
            neither find such values nor rule them out, or found values only through an
            over-approximated function (sin, exp, …) at which the runtime's does not reach it.
    """

    kind: str
    start: int
    end: int
    values: tuple[tuple[int, float], ...]


def _operand(node: Expr) -> Expr | None:
    if isinstance(node, Binary) and node.op == "/":
        return node.right
    if isinstance(node, Call) and node.func in ("sqrt", "log"):
        return node.args[0]
    if isinstance(node, Binary) and node.op == "**":
        return node.left
    return None


def _walk(expr: Expr):
    yield expr
    for child in children(expr):
        yield from _walk(child)


def _excluded(node: Expr, bounds) -> bool:
    """Interval arithmetic shows the site's hazard cannot happen."""
    operand = _operand(node)
    if isinstance(node, Binary) and node.op == "**" and isinstance(node.right, Number) \
            and node.right.value.is_integer() and node.right.value >= 0:
        return True  # a non-negative integer power is always defined
    found = enclose(operand, bounds) if operand is not None else None
    if found is None:
        return False
    if isinstance(node, Binary) and node.op == "/":
        return found.lo > 0 or found.hi < 0
    if isinstance(node, Call) and node.func == "sqrt":
        return found.lo >= 0
    if isinstance(node, Binary) and node.op == "**" and isinstance(node.right, Number) \
            and node.right.value > 0:
        return found.lo >= 0  # 0 ** y is 0 for y > 0: only a negative base has no value
    return found.lo > 0


def hazard_free(expr: Expr, bounds) -> bool:
    """Interval arithmetic shows that no hazard site of `expr` is reached within `bounds`.

    Examples:
        >>> from ib2c.designer.expressions import parse, resolve
        >>> from ib2c.designer.intervals import Interval
        >>> tree, _ = resolve(parse("1 / x"), lambda n: Symbol("input", n))
        >>> hazard_free(tree, lambda s: Interval(1, 2)), hazard_free(tree, lambda s: Interval(0, 1))
        (True, False)
    """
    return all(_excluded(n, bounds) for n in _walk(expr) if _operand(n) is not None)


@functools.lru_cache(maxsize=16384)
def hazards(problem: Problem, expr: Expr, timeout_ms: int = TIMEOUT_MS
            ) -> tuple[HazardSite, ...]:
    """The hazard sites of `expr` (one of the problem's expressions) that can be reached."""
    from ib2c.designer.proofs import _bounds_of

    bounds = _bounds_of(problem)
    suspects = {(n.start, n.end) for n in _walk(expr)
                if _operand(n) is not None and not _excluded(n, bounds)}
    if not suspects:
        return ()
    world = World(Problem(problem.variables, problem.iota, problem.sources, problem.rating,
                          problem.activity), "")
    encoder = Encoder(world._variable, world._bounds)
    encoder.real(expr)
    found = []
    for hazard in encoder.hazards:
        if (hazard.node.start, hazard.node.end) not in suspects:
            continue
        solver = one_shot_solver()
        solver.set("timeout", timeout_ms)
        # The world's r and a may hold this very site: their absence of hazards is not assumed.
        solver.add(*world.constraints(hazard_free=False), *encoder.side, hazard.condition)
        answer = solver.check()
        if answer == z3.unsat:
            continue
        if answer == z3.unknown:
            # Not ruled out is not excluded: the site is reported, without values that reach it.
            found.append(HazardSite(hazard.kind, hazard.node.start, hazard.node.end, ()))
            continue
        values, iota = world.values(solver.model())
        # The model is exact over the reals; rounding (or an over-approximated function) may keep
        # the runtime's doubles off the site at its values, though doubles a few ulps away reach it.
        witness = _double_witness(problem, hazard.node, values, iota)
        reached = (*enumerate(witness), (-1, iota)) if witness is not None else ()
        found.append(HazardSite(hazard.kind, hazard.node.start, hazard.node.end, reached))
    return tuple(found)


_WITNESS_ULPS = 8  # how far from the model's value a double witness is looked for [ulp]


def _double_witness(problem: Problem, node: Expr, values: list[float], iota: float
                    ) -> list[float] | None:
    """Values at which the runtime's doubles reach the hazard of `node`, near the model's.

    The model's values themselves if they reach it; otherwise each variable moved alone by up to
    `_WITNESS_ULPS` steps between neighbouring doubles either way (a literal such as 0.2 is
    exact over the reals but not as a double); None when none of these reaches it (the site is
    then reported without values).
    """
    if _reaches(problem, node, values, iota):
        return values
    for index, value in enumerate(values):
        lo, hi = problem.variables[index][1] or (-math.inf, math.inf)
        for direction in (math.inf, -math.inf):
            moved = value
            for _ in range(_WITNESS_ULPS):
                moved = math.nextafter(moved, direction)
                if not lo <= moved <= hi:
                    break  # a witness stays within the variable's declared range
                candidate = [*values[:index], moved, *values[index + 1:]]
                if _reaches(problem, node, candidate, iota):
                    return candidate
    return None


def _reaches(problem: Problem, node: Expr, values: list[float], iota: float) -> bool:
    """Whether the hazard of `node` happens at these values with the runtime's functions."""
    count = len(values)
    offsets = {"iota": 0, "rating": 1, "activity": 2}

    def slot(symbol: Symbol) -> int:
        offset = offsets.get(symbol.kind)
        return count + offset if offset is not None else int(symbol.key[1:])

    e = evaluate(problem, values, iota)
    slots = [*values, iota, e.rating, e.activity]
    x = compile_expression(_operand(node), slot)(slots)
    if isinstance(node, Binary) and node.op == "/":
        return x == 0
    if isinstance(node, Call):
        return x < 0 if node.func == "sqrt" else x <= 0
    exponent = compile_expression(node.right, slot)(slots)
    return x < 0 and not float(exponent).is_integer() or x == 0 and exponent < 0

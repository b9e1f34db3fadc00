"""Interval enclosures of every behaviour's ι, r and a, propagated through the schedule.

`MetaRanges(ir).activity(name)` encloses every value a behaviour's activity takes over the
declared input ranges, under the assumptions of the composed network (`NetworkModel`): the
same terms, each bounded by interval arithmetic instead of a solver. Expression behaviours
enclose their expressions over the enclosures of what they read; fusion behaviours bound the
fused activity by ι · min(1, Σ a_c), which every mode respects (maximum: ι · max a_c;
weighted average: ι · Σa_c²/Σa_c ≤ ι · max a_c; weighted sum: ι · min(1, Σa_c²/max a_c)); a
group takes its characteristic member's; a skill is in [0, ι] when it declares principle 1.
What the model makes a fresh variable (a delayed value, state, a module output) gets its
declared range. An enclosure whose upper end is 0 proves that the value is always 0 without a
solver; any other enclosure proves nothing (it is wider than the values taken).

Hazard points (a division by zero) are left out of the enclosures, as the model assumes the
domain facts: hazards are warned about on their own.

>>> from ib2c.designer.check import check_network
>>> ranges = MetaRanges(check_network("tests/fixtures/turn_and_stop.yaml").ir)
>>> ranges.activity("stop").lo >= 0 and ranges.activity("stop").hi <= 1
True
"""

from __future__ import annotations

from collections.abc import Callable

from ib2c.designer.expressions import Call, Compare, Expr, Logic, Symbol, Unary, children
from ib2c.designer.expressions.ast import rebuilt
from ib2c.designer.intervals import Interval
from ib2c.designer.intervals import enclose as enclose_any
from ib2c.designer.ir import (
    ExpressionBehaviour,
    FusionBehaviour,
    GroupNode,
    ModuleIR,
    NetworkIR,
    Ref,
    SignalKind,
    SkillBehaviour,
)
from ib2c.designer.proofs_model import ACTIVITY, IOTA, RATING, Problem, describe, ref_bounds
from ib2c.library import registry

_ZERO = Interval.point(0.0)
_UNIT = Interval(0.0, 1.0)


def enclose(expr: Expr, bounds: Callable[[Symbol], Interval | None]) -> Interval | None:
    """`intervals.enclose` after taking the branch of every `select` its condition decides.

    Examples:
        >>> from ib2c.designer.expressions import parse, resolve
        >>> tree, _ = resolve(parse("select(x > 1, 0, x)"), lambda n: Symbol("input", n))
        >>> enclose(tree, lambda s: Interval(2.0, 3.0))
        Interval(lo=0.0, hi=0.0)
    """
    return enclose_any(_decided(expr, bounds), bounds)


def _decided(expr: Expr, bounds: Callable[[Symbol], Interval | None]) -> Expr:
    parts = children(expr)
    if not parts:
        return expr
    if isinstance(expr, Call) and expr.func == "select":
        verdict = _condition(expr.args[0], bounds)
        if verdict is not None:
            return _decided(expr.args[1] if verdict else expr.args[2], bounds)
    replaced = tuple(_decided(p, bounds) for p in parts)
    if hasattr(expr, "args"):
        return rebuilt(expr, args=replaced)
    if hasattr(expr, "operand"):
        return rebuilt(expr, operand=replaced[0])
    return rebuilt(expr, left=replaced[0], right=replaced[1])


def _condition(expr: Expr, bounds: Callable[[Symbol], Interval | None]) -> bool | None:
    """The value of a condition when the enclosures decide it, else None."""
    if isinstance(expr, Unary) and expr.op == "not":
        inner = _condition(expr.operand, bounds)
        return None if inner is None else not inner
    if isinstance(expr, Logic):
        left, right = _condition(expr.left, bounds), _condition(expr.right, bounds)
        if expr.op == "and":
            return False if False in (left, right) else (True if left and right else None)
        return True if True in (left, right) else (False if left is right is False else None)
    if not isinstance(expr, Compare):
        return None
    left, right = enclose(expr.left, bounds), enclose(expr.right, bounds)
    if left is None or right is None:
        return None
    below, above = left.hi < right.lo, left.lo > right.hi
    at_most, at_least = left.hi <= right.lo, left.lo >= right.hi
    verdicts = {"<": (below, at_least), "<=": (at_most, above), ">": (above, at_most),
                ">=": (at_least, below), "==": (False, below or above),
                "!=": (below or above, False)}
    true, false = verdicts[expr.op]
    return True if true else (False if false else None)


def meta_interval(raw: Interval) -> Interval:
    """The enclosure of the meta value the runtime makes of a raw one (outside [0, 1]: 0).

    Examples:
        >>> meta_interval(Interval(0.2, 0.5)), meta_interval(Interval(-1.0, 0.5))
        (Interval(lo=0.2, hi=0.5), Interval(lo=0.0, hi=0.5))
        >>> meta_interval(Interval(1.5, 2.0))
        Interval(lo=0.0, hi=0.0)
    """
    if raw.lo >= 0 and raw.hi <= 1:
        return raw
    if raw.hi < 0 or raw.lo > 1:
        return _ZERO
    return Interval(0.0, min(raw.hi, 1.0))


class MetaRanges:
    """Enclosures of ι, r and a of every behaviour, computed on demand and kept.

    Args:
        ir: the network.
    """

    def __init__(self, ir: NetworkIR) -> None:
        self.ir = ir
        self._inputs = {i.name for i in ir.inputs}
        self._meta: dict[str, tuple[Interval, Interval, Interval]] = {}
        self._values: dict[str, Interval] = {}
        self._busy: set[str] = set()
        for name in ir.order:  # in evaluation order, so that few reads recurse
            if not isinstance(ir.node(name), ModuleIR):
                self.meta(name)

    def iota(self, name: str) -> Interval:
        """The enclosure of a behaviour's activation."""
        return self.meta(name)[0]

    def rating(self, name: str) -> Interval:
        """The enclosure of a behaviour's target rating."""
        return self.meta(name)[1]

    def activity(self, name: str) -> Interval:
        """The enclosure of a behaviour's activity."""
        return self.meta(name)[2]

    def port(self, name: str, port: str) -> Interval:
        """The enclosure of a behaviour's value by port (`activity`, `derived.x`, an output)."""
        iota, rating, activity = self.meta(name)
        known = {"iota": iota, "target_rating": rating, "activity": activity}
        return known[port] if port in known else self._values[f"{name}.{port}"]

    def signal(self, ref: Ref) -> Interval:
        """The enclosure of a referenced value."""
        if ref.kind is SignalKind.CONSTANT:
            return Interval.point(ref.constant or 0.0)
        if not ref.delay and ref.node is not None and ref.node not in self._busy \
                and not isinstance(self.ir.node(ref.node), ModuleIR):
            if ref.port in ("activity", "target_rating", "iota"):
                iota, rating, activity = self.meta(ref.node)
                return {"activity": activity, "target_rating": rating, "iota": iota}[ref.port]
            self.meta(ref.node)
            if ref.key in self._values:
                return self._values[ref.key]
        bounds = ref_bounds(ref, self.ir)
        return Interval(*bounds) if bounds is not None else Interval.everything()

    def meta(self, name: str) -> tuple[Interval, Interval, Interval]:
        """(ι, r, a) of a behaviour; what is not yet known reads its declared range."""
        if name in self._meta:
            return self._meta[name]
        self._busy.add(name)
        node = self.ir.node(name)
        inhibition = _ZERO  # the model's running If(term > inhibition, term, inhibition)
        for ref in node.inhibition:
            term = self.signal(ref)
            inhibition = Interval(max(inhibition.lo, term.lo), max(inhibition.hi, term.hi))
        iota = self.signal(node.stimulation) * (Interval.point(1.0) - inhibition)
        if isinstance(node, ExpressionBehaviour):
            result = self._expression(node, iota)
        elif isinstance(node, FusionBehaviour):
            total = _ZERO
            for channel in node.channels:
                total = total + self.signal(channel.activity)
            result = (iota, _UNIT, iota * Interval(0.0, min(1.0, total.hi)))
        elif isinstance(node, GroupNode):
            _, rating, activity = self.meta(node.characteristic)
            result = (iota, rating, activity)
        else:
            result = (iota, _UNIT, self._skill(node, iota))
        self._meta[name] = result
        self._busy.discard(name)
        return result

    def _expression(self, node: ExpressionBehaviour, iota: Interval):
        problem, names = describe(node, self.ir)
        by_name = {local.name: local.ref for local in node.inputs}
        boxes: dict[Symbol, Interval] = {IOTA: iota}
        for k, (kind, bounds) in enumerate(problem.variables):
            if kind == "input" and names.variables[k] in by_name:
                box = self.signal(by_name[names.variables[k]])
            else:
                box = Interval(*bounds) if bounds is not None else Interval.everything()
            boxes[Symbol("input", f"v{k}")] = box
        rating = meta_interval(enclose(problem.rating, boxes.get) or _UNIT)
        boxes[RATING] = rating
        activity = meta_interval(enclose(problem.activity, boxes.get) or _UNIT)
        boxes[ACTIVITY] = activity
        for derived, expr in zip(node.derived_names, problem.derived, strict=True):
            self._values[f"{node.name}.derived.{derived}"] = meta_interval(
                enclose(expr, boxes.get) or _UNIT)
        for (output, _), expr in zip(node.outputs, problem.outputs, strict=True):
            self._values[f"{node.name}.{output}"] = enclose(expr, boxes.get) \
                or Interval.everything()
        return iota, rating, activity

    def _skill(self, node: SkillBehaviour, iota: Interval) -> Interval:
        signature = registry.signature(node.skill)
        if signature is not None and "P1" in signature.properties:
            return Interval(0.0, min(1.0, iota.hi))
        return _UNIT



def local_activity(problem: Problem) -> Interval:
    """The enclosure of a behaviour's activity over its own declared ranges alone.

    Examples:
        >>> from ib2c.designer.check import check_network
        >>> ir = check_network("tests/fixtures/turn_and_stop.yaml").ir
        >>> local_activity(describe(ir.node("cruise"), ir)[0])
        Interval(lo=0.0, hi=1.0)
    """
    return local_meta(problem, _own_ranges(problem), Interval(*problem.iota))[ACTIVITY]


def resting_activity(problem: Problem) -> Interval:
    """The enclosure of a behaviour's activity when ι is 0, over its own declared ranges.

    An upper end of 0 shows that the activity follows ι to 0, so a behaviour proved never
    stimulated or always fully inhibited is proved silent too.

    Examples:
        >>> from ib2c.designer.check import check_network
        >>> ir = check_network("tests/fixtures/turn_and_stop.yaml").ir
        >>> resting_activity(describe(ir.node("cruise"), ir)[0])
        Interval(lo=0.0, hi=0.0)
    """
    boxes = _own_ranges(problem)
    boxes[IOTA] = _ZERO
    boxes[RATING] = meta_interval(enclose(problem.rating, boxes.get) or _UNIT)
    return meta_interval(enclose(problem.activity, boxes.get) or _UNIT)


def _own_ranges(problem: Problem) -> dict[Symbol, Interval]:
    """The declared range of each of v0, v1, … (the whole line where none is declared)."""
    return {Symbol("input", f"v{k}"): Interval(*bounds) if bounds is not None
            else Interval.everything() for k, (_, bounds) in enumerate(problem.variables)}


def local_meta(problem: Problem, boxes: dict[Symbol, Interval], iota: Interval
               ) -> dict[Symbol, Interval]:
    """`boxes` (the enclosures of v0, v1, …) with the enclosures of ι, r and a added.

    Args:
        problem: the behaviour's problem.
        boxes: an enclosure of each variable, by its canonical symbol.
        iota: the enclosure of ι when the problem has no sources (else ι is computed).

    Examples:
        >>> from ib2c.designer.check import check_network
        >>> ir = check_network("tests/fixtures/turn_and_stop.yaml").ir
        >>> problem = describe(ir.node("stop"), ir)[0]
        >>> found = local_meta(problem, {Symbol("input", "v0"): Interval.point(0.2)},
        ...                    Interval.point(1.0))
        >>> found[ACTIVITY].lo > 0
        True
    """
    boxes = dict(boxes)
    if problem.sources is not None:
        stimulation, inhibitions = problem.sources
        inhibition = _ZERO
        for item in inhibitions:
            term = _item(boxes, item)
            inhibition = Interval(max(inhibition.lo, term.lo), max(inhibition.hi, term.hi))
        iota = _item(boxes, stimulation) * (Interval.point(1.0) - inhibition)
    boxes[IOTA] = iota
    boxes[RATING] = meta_interval(enclose(problem.rating, boxes.get) or _UNIT)
    boxes[ACTIVITY] = meta_interval(enclose(problem.activity, boxes.get) or _UNIT)
    return boxes


def _item(boxes: dict[Symbol, Interval], item: int | float) -> Interval:
    return boxes[Symbol("input", f"v{item}")] if isinstance(item, int) else Interval.point(item)

"""Which meta values of an expression behaviour generated code must sanitise.

Binds the names of a behaviour's expressions to the ranges `ib2c.designer.runtime_ranges`
reasons with: ι, the rating and the activity are in [0, 1]; a local input is in [0, 1] when it
reads a value the framework sanitises (an activity, derived activity, target rating or
activity input, or a delayed copy of one whose initial value is in [0, 1]); constants and `dt`
are themselves; everything else is unbounded.
"""

from __future__ import annotations

from ib2c.designer.expressions import Expr, Symbol
from ib2c.designer.ir import ExpressionBehaviour, Ref, SignalKind
from ib2c.designer.runtime_ranges import UNIT, Range, guard_kind

_SANITISED = frozenset({SignalKind.ACTIVITY, SignalKind.DERIVED, SignalKind.TARGET_RATING,
                        SignalKind.ACTIVITY_INPUT})


def ref_range(ref: Ref) -> Range | None:
    """What a reference can read at run time, or None if it is unbounded."""
    if ref.kind is SignalKind.CONSTANT and ref.constant is not None:
        return Range(float(ref.constant), float(ref.constant))
    if ref.kind not in _SANITISED:
        return None
    return UNIT if not ref.delay or 0.0 <= ref.init <= 1.0 else None


def _iota_range(node: ExpressionBehaviour) -> Range | None:
    stimulation = ref_range(node.stimulation)
    if stimulation is None or not stimulation.meta:
        return None
    if not node.inhibition:
        return stimulation
    inhibitions = [ref_range(ref) for ref in node.inhibition]
    return UNIT if all(r is not None and r.meta for r in inhibitions) else None


class GuardPlan:
    """Answers, for one behaviour, whether a meta expression needs its run-time guard."""

    def __init__(self, node: ExpressionBehaviour, dt: float) -> None:
        self.ranges: dict[Symbol, Range | None] = {
            local.symbol: ref_range(local.ref) for local in node.inputs}
        for name, symbol in node.symbols:
            if name == "iota":
                self.ranges[symbol] = _iota_range(node)
            elif name in ("rating", "activity"):
                self.ranges[symbol] = UNIT
            elif name == "dt":
                self.ranges[symbol] = Range(float(dt), float(dt))

    def needed(self, expr: Expr) -> str:
        """The test `expr` needs: `range` (NaN or outside [0, 1]), `nan` (NaN only) or ``."""
        return guard_kind(expr, self.ranges.get)

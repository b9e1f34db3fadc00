"""Principle 5: only activities and derived activities feed stimulation and inhibition.

Allowed sources are a behaviour's activity (`B`), a derived activity (`B.derived.NAME`), an
activity input, a constant in [0, 1] for stimulation, and `group`. A target rating, an
activation, a control value or sensor data is refuted with `P501` (stimulation) or `P502`
(inhibition) at the reference.
"""

from __future__ import annotations

from collections.abc import Iterator

from ib2c.designer.diagnostics import Diagnostic
from ib2c.designer.ir import META_KINDS, BehaviourBase, Ref, SignalKind

_WHAT = {
    SignalKind.TARGET_RATING: "a target rating",
    SignalKind.ACTIVATION: "an activation",
    SignalKind.CONTROL: "a control value",
    SignalKind.SENSOR: "sensor data",
    SignalKind.ACTUATION: "an actuation value",
}


def check(context) -> Iterator[Diagnostic]:
    """Yield a P5 error for every stimulation or inhibition fed by something else."""
    seen: set[tuple] = set()
    for node in context.ir.behaviours:
        if not isinstance(node, BehaviourBase):
            continue
        refs = [("P501", "stimulation", node.stimulation)]
        refs += [("P502", "inhibition", r) for r in node.inhibition]
        for code, role, ref in refs:
            if ref.kind in META_KINDS:
                continue
            key = (ref.pos.file, ref.pos.line, ref.pos.column)
            if key in seen:  # inherited group stimulation or inhibition: report once
                continue
            seen.add(key)
            yield _refuted(code, role, node.name, ref)


def _refuted(code: str, role: str, behaviour: str, ref: Ref) -> Diagnostic:
    what = _WHAT.get(ref.kind, ref.kind.value)
    return ref.pos.diagnostic(
        code, f"{role} of `{behaviour}` comes from {what} (`{ref.text}`); principle 5 allows "
        "only activities and derived activities",
        hint=f"use the activity `{ref.node}`" if ref.node else
        "declare the input as `{kind: activity}` if it is an activity")

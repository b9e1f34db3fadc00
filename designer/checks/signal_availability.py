"""Principle 6, behaviour-signal availability: control values travel with activity and rating.

- `P601` (warning): a behaviour reads another behaviour's output without also receiving that
  behaviour's activity (as stimulation, inhibition or an input); its own activity and rating
  then stand for the value (spec §4).
- `P602` (error): a network output that does not come from a behaviour output and is no
  module's output either — a network input passed through, a constant — so no activity and
  rating ever accompanied it.
- `W414` (warning): a network output that is sensor data — the output of a sensing module, or
  of an actuation module fed by no behaviour. Sensor data needs no meta signals (spec §1):
  a pose estimate handed out as telemetry, or a module run on its own to test it, is
  legitimate; an actuator commanded this way would bypass every behaviour, hence the warning.
"""

from __future__ import annotations

from collections.abc import Iterator

from ib2c.designer.diagnostics import Diagnostic, Severity
from ib2c.designer.ir import (
    ExpressionBehaviour,
    ModuleIR,
    NetworkIR,
    Ref,
    SignalKind,
    SkillBehaviour,
)

_ACTIVITY = (SignalKind.ACTIVITY, SignalKind.DERIVED)
_META = frozenset({SignalKind.ACTIVITY, SignalKind.DERIVED, SignalKind.TARGET_RATING,
                   SignalKind.ACTIVATION, SignalKind.ACTIVITY_INPUT})


def check(context) -> Iterator[Diagnostic]:
    """Yield P601 warnings and P602 errors."""
    ir: NetworkIR = context.ir
    behaviours = {b.name for b in ir.behaviours}
    seen: set[tuple] = set()
    for node in ir.behaviours:
        if isinstance(node, ExpressionBehaviour):
            refs = [local.ref for local in node.inputs]
        elif isinstance(node, SkillBehaviour):
            refs = [ref for _, ref in node.inputs]
        else:
            continue
        received = {r.node for r in (node.stimulation, *node.inhibition, *refs)
                    if r.kind in _ACTIVITY}
        for ref in refs:
            if ref.kind is not SignalKind.CONTROL or ref.node not in behaviours:
                continue
            if ref.node in received:
                continue
            key = (ref.pos.file, ref.pos.line, ref.pos.column, node.name)
            if key in seen:
                continue
            seen.add(key)
            yield ref.pos.diagnostic(
                "P601", f"`{node.name}` reads the control value `{ref.text}` without the "
                f"activity of `{ref.node}`; its own activity and rating stand for it",
                severity=Severity.WARNING,
                hint=f"also receive `{ref.node}` (as stimulation, inhibition or an input), "
                     "or fuse the value")
    for output in ir.outputs:
        problem = _unaccompanied(output.ref, ir, behaviours)
        if problem and problem.startswith(_SENSOR_DATA):
            yield output.ref.pos.diagnostic(
                "W414", f"network output `{output.name}` is {problem}: sensor data, which "
                "carries no activity or target rating", severity=Severity.WARNING,
                hint="fine for telemetry or a module tested alone; let behaviours (and a "
                     "fusion behaviour) produce what drives an actuator")
        elif problem:
            yield output.ref.pos.diagnostic(
                "P602", f"network output `{output.name}` is {problem}, so no activity and "
                "target rating accompany it (principle 6)",
                hint="let a behaviour produce the value (and a fusion behaviour coordinate it)")


_SENSOR_DATA = ("the output of", "computed by")


def _unaccompanied(ref: Ref, ir: NetworkIR, behaviours: set[str]) -> str | None:
    if ref.kind in _META:
        return None
    if ref.kind is SignalKind.CONSTANT:
        return "a constant"
    if ref.kind is SignalKind.CONTROL and ref.node in behaviours:
        return None
    if ref.node is None:
        return f"the network input `{ref.port}`"
    node = ir.node(ref.node)
    if isinstance(node, ModuleIR) and node.section == "actuation":
        if any(r.kind is SignalKind.CONTROL and r.node in behaviours
               or r.kind is SignalKind.ACTUATION for _, r in node.inputs):
            return None
        return f"computed by actuation module `{node.name}` from no behaviour output"
    return f"the output of {getattr(node, 'section', 'module')} module `{node.name}`"

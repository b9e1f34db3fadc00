"""Skill behaviours written out as expressions, so generated code evaluates them inline.

A stateless behaviour skill whose signature gives its transfer function, target rating and
activity as formulas of the expression language (`Signature.transfer`, `rating`, `activity`)
is, for a generated controller, the same as an expression behaviour: the formulas repeat the
implementation's operations in the same order, so the values agree bit for bit with the
reference interpreter, which calls the skill itself (the differential tests hold both to it).
Inline, a skill costs what an expression does — no call into the library, no buffers — and
its params are the controller's params like any other.
"""

from __future__ import annotations

from ib2c.designer.expressions import Symbol, Type, parse, resolve, typecheck
from ib2c.designer.ir import ExpressionBehaviour, ExprField, LocalInput, SkillBehaviour
from ib2c.library import registry
from ib2c.library.skill import BehaviourSkill


def closed_form(node: SkillBehaviour) -> ExpressionBehaviour | None:
    """`node` as an expression behaviour, or None when its skill keeps state or has no formulas.

    >>> from ib2c.designer.ir import ParamIR, Ref, SignalKind
    >>> from ib2c.designer.diagnostics import SourcePosition
    >>> at = SourcePosition("net.yaml", 1, 1)
    >>> node = SkillBehaviour(
    ...     name="stop", pos=at, group=None, doc="",
    ...     stimulation=Ref(None, "", SignalKind.CONSTANT, at, "1", constant=1.0),
    ...     inhibition=(), skill="behaviour.stop_at_distance",
    ...     inputs=(("distance", Ref(None, "front", SignalKind.SENSOR, at, "front")),),
    ...     params=(ParamIR("stop.d_stop", "d_stop", 0.3, None, at),
    ...             ParamIR("stop.d_slow", "d_slow", 1.0, None, at)),
    ...     outputs=("v",), derived=())
    >>> inline = closed_form(node)
    >>> inline.rating.text, [name for name, _ in inline.outputs]
    ('ramp(distance, d_slow, d_stop)', ['v'])
    """
    cls = registry.lookup(node.skill)
    if cls is None or not issubclass(cls, BehaviourSkill) or cls.signature is None:
        return None
    signature = cls.signature
    if (cls.commit is not BehaviourSkill.commit or signature.derived or node.derived
            or len(signature.transfer) != len(node.outputs) or not signature.rating
            or not signature.activity):
        return None
    q = node.name
    inputs = tuple(LocalInput(port, ref, Symbol("input", f"{q}.input.{port}"))
                   for port, ref in node.inputs)
    names = {local.name: local.symbol for local in inputs}
    params = {p.name: p for p in node.params}
    for param in signature.params:
        if param.name not in params:  # every param of a resolved skill node is listed
            return None
        names[param.name] = Symbol("param", params[param.name].key)
    iota = Symbol("iota", f"{q}.iota")
    rating_symbol = Symbol("rating", f"{q}.target_rating")
    activity_symbol = Symbol("activity", f"{q}.activity")
    dt = Symbol("dt", "dt")
    base = {**names, "iota": iota, "dt": dt}

    def field(text: str, visible: dict[str, Symbol]) -> ExprField:
        resolved, errors = resolve(parse(text), visible.get, known_names=sorted(visible))
        kind, type_errors = typecheck(resolved)
        if errors or type_errors or kind is not Type.REAL:
            raise ValueError(f"formula of skill `{node.skill}` does not type-check: {text!r}")
        return ExprField(resolved, text, node.pos)

    outputs = tuple((name, field(text, base))
                    for name, text in zip(node.outputs, signature.transfer, strict=True))
    return ExpressionBehaviour(
        name=node.name, pos=node.pos, group=node.group, doc=node.doc,
        stimulation=node.stimulation, inhibition=node.inhibition, inputs=inputs,
        params=node.params, outputs=outputs, rating=field(signature.rating, base),
        activity=field(signature.activity, {**base, "rating": rating_symbol}), derived=(),
        state=(), symbols=(("iota", iota), ("rating", rating_symbol),
                           ("activity", activity_symbol), ("dt", dt)))

"""The Python view-model: every statement of the generated controller, rendered in order.

The generated `step_values` is straight-line code in the interpreter's evaluation order
(`ib2c.runtime.nodes`): per-cycle values are local variables, params and persistent values
(state, delayed copies, module outputs) are unpacked from preallocated lists at the start and
stored back at the end. Expressions call `ib2c.library.mathfn` through `to_python`, fusion calls
`ib2c.library.fusion`, skills are the library's classes, so results agree bit for bit with the
interpreter. Meta values are sanitised inline with exactly `meta_value`'s test.
"""

from __future__ import annotations

from dataclasses import dataclass

from ib2c.codegen.naming import Namer
from ib2c.codegen.plan import Plan, Read, build_plan
from ib2c.designer.expressions import to_python
from ib2c.designer.ir import (
    BehaviourBase,
    ExpressionBehaviour,
    FusionBehaviour,
    GroupNode,
    ModuleIR,
    NetworkIR,
    Ref,
    SkillBehaviour,
)
from ib2c.library import registry


@dataclass(frozen=True)
class Block:
    """The statements of one node, each line indented relative to the step body."""

    comment: str
    lines: tuple[str, ...]


@dataclass(frozen=True)
class Skill:
    """A library skill object the controller owns, with its preallocated buffers."""

    attribute: str
    alias: str
    params: str  # dict literal
    inputs: int
    outputs: int
    derived: int


@dataclass(frozen=True)
class PythonModel:
    """Everything the Python template prints."""

    provenance: tuple[str, ...]
    network: str
    doc: str
    imports: tuple[tuple[str, str, str], ...]  # (module, class, alias)
    input_names: str
    output_names: str
    columns: str
    behaviour_columns: str  # ((name, ((label, index), ...)), ...)
    param_keys: str
    param_values: str
    skill_params: str  # {key: (attribute, name)}
    skills: tuple[Skill, ...]
    buffers: tuple[tuple[str, int], ...]  # fusion buffers: (attribute, size)
    persistent_idents: str
    persistent_initial: str
    has_persistent: bool
    param_unpack: str
    input_unpack: str
    guards: tuple[str, ...]
    blocks: tuple[Block, ...]
    delays: tuple[str, ...]
    stores: tuple[str, ...]
    row: str
    outputs_count: int
    monitors: bool


def literal(value: float) -> str:
    """A float literal that reads back as the same double."""
    text = repr(float(value))
    return f"({text})" if text.startswith("-") else text


class _Builder:
    def __init__(self, ir: NetworkIR, monitors: bool) -> None:
        self.ir = ir
        self.monitors = monitors
        self.plan: Plan = build_plan(ir, Namer())
        self.skills: list[Skill] = []
        self.imports: dict[str, tuple[str, str, str]] = {}
        self.skill_params: list[str] = []
        self.buffers: list[tuple[str, int]] = []

    def read(self, where: Read) -> str:
        return literal(where.value) if where.place == "constant" else where.ident

    def ref(self, ref: Ref) -> str:
        return self.read(self.plan.read(ref))

    def meta(self, node: str, what: str, target: str, value: str) -> list[str]:
        if self.monitors:
            return [f"_v = {value}", f"{target} = _mon.meta(cycle, {node!r}, {what!r}, _v)"]
        return [f"_v = {value}", f"{target} = _v if 0.0 <= _v <= 1.0 else 0.0"]

    def activation(self, node: BehaviourBase) -> list[str]:
        iota = self.plan.by_key[f"{node.name}.iota"].ident
        stimulation = self.ref(node.stimulation)
        if not node.inhibition:
            return [f"{iota} = {stimulation}"]
        lines = ["_i = 0.0"]
        for ref in node.inhibition:
            value = self.ref(ref)
            lines.append(f"if {value} > _i: _i = {value}")
        return lines + [f"{iota} = {stimulation} * (1.0 - _i)"]

    def names(self, node: BehaviourBase) -> tuple[str, str, str]:
        by_key = self.plan.by_key
        return (by_key[f"{node.name}.iota"].ident, by_key[f"{node.name}.target_rating"].ident,
                by_key[f"{node.name}.activity"].ident)

    def finish(self, node: BehaviourBase) -> list[str]:
        if not self.monitors:
            return []
        iota, rating, activity = self.names(node)
        return [f"_mon.activity(cycle, {node.name!r}, {iota}, {activity}, {rating})"]

    def finite(self, node: str, output: str, ident: str) -> list[str]:
        return [f"_mon.finite(cycle, {node!r}, {output!r}, {ident})"] if self.monitors else []

    def expression(self, node: ExpressionBehaviour) -> list[str]:
        locals_ = {local.symbol: self.ref(local.ref) for local in node.inputs}

        def name_of(symbol) -> str:
            if symbol in locals_:
                return locals_[symbol]
            return self.read(self.plan.symbol(symbol))

        def render(field) -> str:
            return to_python(field.expr, name_of)

        iota, rating, activity = self.names(node)
        lines = self.activation(node)
        for name, field in node.outputs:
            ident = self.plan.by_key[f"{node.name}.{name}"].ident
            lines.append(f"{ident} = {render(field)}")
            lines += self.finite(node.name, name, ident)
        lines += self.meta(node.name, "target rating", rating, render(node.rating))
        lines += self.meta(node.name, "activity", activity, render(node.activity))
        lines += self.finish(node)
        for name, field in node.derived:
            ident = self.plan.by_key[f"{node.name}.derived.{name}"].ident
            lines += self.meta(node.name, f"derived activity {name}", ident, render(field))
            if self.monitors:
                lines.append(f"_mon.derived(cycle, {node.name!r}, {name!r}, {ident}, "
                             f"{activity})")
        for k, state in enumerate(node.state):
            lines.append(f"_n{k} = {render(state.next)}")
        for k, state in enumerate(node.state):
            lines.append(f"{self.plan.by_key[f'state:{state.symbol.key}'].ident} = _n{k}")
        return lines

    def skill_object(self, node: SkillBehaviour | ModuleIR) -> str:
        cls = registry.lookup(node.skill)
        assert cls is not None, node.skill
        module, class_name = cls.signature.python.split(":")
        alias = self.imports.setdefault(node.skill, (module, class_name,
                                                     f"_Skill{len(self.imports)}"))[2]
        attribute = f"_skill{len(self.skills)}"
        params = "{" + ", ".join(f"{p.name!r}: {literal(p.value)}" for p in node.params) + "}"
        derived = len(node.derived) if isinstance(node, SkillBehaviour) else 0
        self.skills.append(Skill(attribute, alias, params, len(node.inputs), len(node.outputs),
                                 derived))
        for p in node.params:
            self.skill_params.append(f"{p.key!r}: ({attribute!r}, {p.name!r})")
        return attribute

    def skill(self, node: SkillBehaviour) -> list[str]:
        attribute = self.skill_object(node)
        iota, rating, activity = self.names(node)
        dt = literal(self.ir.dt)
        lines = self.activation(node)
        lines += [f"_sk = self.{attribute}", f"_si = self.{attribute}_in",
                  f"_so = self.{attribute}_out"]
        lines += [f"_si[{k}] = {self.ref(ref)}" for k, (_, ref) in enumerate(node.inputs)]
        lines.append(f"_sk.transfer(_si, {iota}, {dt}, _so)")
        for k, name in enumerate(node.outputs):
            ident = self.plan.by_key[f"{node.name}.{name}"].ident
            lines.append(f"{ident} = _so[{k}]")
            lines += self.finite(node.name, name, ident)
        lines += self.meta(node.name, "target rating", rating, "_sk.target_rating(_si)")
        lines += self.meta(node.name, "activity", activity,
                           f"_sk.activity(_si, {iota}, {rating})")
        lines += self.finish(node)
        if node.derived:
            lines += [f"_sd = self.{attribute}_derived",
                      f"_sk.derived(_si, {iota}, {rating}, {activity}, _sd)"]
            for k, name in enumerate(node.derived):
                ident = self.plan.by_key[f"{node.name}.derived.{name}"].ident
                lines += self.meta(node.name, f"derived activity {name}", ident, f"_sd[{k}]")
                if self.monitors:
                    lines.append(f"_mon.derived(cycle, {node.name!r}, {name!r}, {ident}, "
                                 f"{activity})")
        lines.append(f"_sk.commit(_si, {iota}, {dt})")
        return lines

    def fusion(self, node: FusionBehaviour) -> list[str]:
        iota, rating, activity = self.names(node)
        p, n = len(node.channels), len(node.fuse)
        base = f"_fusion{len(self.buffers) // 4}"
        for suffix, size in (("_a", p), ("_r", p), ("_v", p * n), ("_out", 2 + n)):
            self.buffers.append((base + suffix, size))
        lines = self.activation(node)
        lines += [f"_fa = self.{base}_a", f"_fr = self.{base}_r", f"_fv = self.{base}_v",
                  f"_fo = self.{base}_out"]
        for c, channel in enumerate(node.channels):
            lines.append(f"_fa[{c}] = {self.ref(channel.activity)}")
            lines.append(f"_fr[{c}] = {self.ref(channel.rating)}")
            lines += [f"_fv[{c * n + j}] = {self.ref(v)}" for j, v in enumerate(channel.values)]
        lines.append(f"_fusion.fuse_{node.mode}(_fa, _fr, _fv, {n}, {iota}, _fo)")
        for j, name in enumerate(node.fuse):
            lines.append(f"{self.plan.by_key[f'{node.name}.{name}'].ident} = _fo[{2 + j}]")
        lines += self.meta(node.name, "target rating", rating, "_fo[1]")
        lines += self.meta(node.name, "activity", activity, "_fo[0]")
        return lines + self.finish(node)

    def group(self, node: GroupNode) -> list[str]:
        iota, rating, activity = self.names(node)
        by_key = self.plan.by_key
        lines = self.activation(node)
        for name, ref in node.outputs:
            lines.append(f"{by_key[f'{node.name}.{name}'].ident} = {self.ref(ref)}")
        lines.append(f"{rating} = {by_key[f'{node.characteristic}.target_rating'].ident}")
        lines.append(f"{activity} = {by_key[f'{node.characteristic}.activity'].ident}")
        return lines + self.finish(node)

    def module(self, node: ModuleIR) -> list[str]:
        attribute = self.skill_object(node)
        body = [f"_mi = self.{attribute}_in", f"_mo = self.{attribute}_out"]
        body += [f"_mi[{k}] = {self.ref(ref)}" for k, (_, ref) in enumerate(node.inputs)]
        body.append(f"self.{attribute}.step(_mi, {literal(self.ir.dt * node.every)}, _mo)")
        body += [f"{self.plan.by_key[f'{node.name}.{o}'].ident} = _mo[{k}]"
                 for k, o in enumerate(node.outputs)]
        if node.every == 1:
            return body
        return [f"if cycle % {node.every} == 0:"] + ["    " + line for line in body]

    def block(self, name: str) -> Block:
        node = self.ir.node(name)
        if isinstance(node, ExpressionBehaviour):
            return Block(f"{name}: expression behaviour", tuple(self.expression(node)))
        if isinstance(node, SkillBehaviour):
            return Block(f"{name}: skill {node.skill}", tuple(self.skill(node)))
        if isinstance(node, FusionBehaviour):
            return Block(f"{name}: {node.mode} fusion", tuple(self.fusion(node)))
        if isinstance(node, GroupNode):
            return Block(f"{name}: group {node.source}", tuple(self.group(node)))
        assert isinstance(node, ModuleIR)
        return Block(f"{name}: {node.section} module {node.skill}", tuple(self.module(node)))


def _tuple(items: list[str]) -> str:
    if not items:
        return "()"
    return "(" + ", ".join(items) + ("," if len(items) == 1 else "") + ")"


def _unpack(idents: list[str], source: str) -> str:
    if not idents:
        return ""
    return ", ".join(idents) + ("," if len(idents) == 1 else "") + f" = {source}"


def python_model(ir: NetworkIR, provenance: tuple[str, ...], monitors: bool = False
                 ) -> PythonModel:
    """The view-model of the Python controller of `ir`."""
    builder = _Builder(ir, monitors)
    plan = builder.plan
    blocks = tuple(builder.block(name) for name in ir.order)
    modules_outputs = [plan.by_key[f"{m.name}.{o}"].ident for m in ir.modules for o in m.outputs]
    persistent = ([v.ident for v in plan.states] + [d.variable.ident for d in plan.delays]
                  + modules_outputs)
    initial = ([literal(v.initial) for v in plan.states]
               + [literal(d.variable.initial) for d in plan.delays]
               + ["0.0"] * len(modules_outputs))
    guards = []
    for k in plan.activity_inputs:
        ident = plan.inputs[k].ident
        if monitors:
            guards.append(f"{ident} = _mon.meta(cycle, {ir.inputs[k].name!r}, "
                          f"'activity input', {ident})")
        else:
            guards.append(f"if not 0.0 <= {ident} <= 1.0: {ident} = 0.0")
    columns = [c for c, _ in plan.columns]
    behaviour_columns = []
    for b in ir.behaviours:
        labels = ["iota", "activity", "target_rating"] + [f"derived.{d}" for d in b.derived_names]
        entries = [f"({label!r}, {columns.index(f'{b.name}.{label}')})" for label in labels]
        behaviour_columns.append(f"({b.name!r}, {_tuple(entries)})")
    return PythonModel(
        provenance=provenance, network=ir.name, doc=ir.doc or f"The {ir.name} network.",
        imports=tuple(builder.imports.values()),
        input_names=_tuple([repr(v.key) for v in plan.inputs]),
        output_names=_tuple([repr(o.name) for o in ir.outputs]),
        columns=_tuple([repr(c) for c in columns]),
        behaviour_columns=_tuple(behaviour_columns),
        param_keys=_tuple([repr(v.key) for v in plan.params]),
        param_values="[" + ", ".join(literal(v.initial) for v in plan.params) + "]",
        skill_params="{" + ", ".join(builder.skill_params) + "}",
        skills=tuple(builder.skills), buffers=tuple(builder.buffers),
        persistent_idents=", ".join(persistent), persistent_initial=", ".join(initial),
        has_persistent=bool(persistent),
        param_unpack=_unpack([v.ident for v in plan.params], "self._params"),
        input_unpack=_unpack([v.ident for v in plan.inputs], "inputs"),
        guards=tuple(guards), blocks=blocks,
        delays=tuple(f"{d.variable.ident} = {builder.ref(_undelayed(d.source))}"
                     for d in plan.delays),
        stores=tuple(f"_p[{k}] = {ident}" for k, ident in enumerate(persistent)),
        row=_tuple([builder.read(r) for _, r in plan.columns]),
        outputs_count=len(ir.outputs), monitors=monitors)


def _undelayed(ref: Ref) -> Ref:
    return Ref(ref.node, ref.port, ref.kind, ref.pos, ref.text)

"""The Python view-model: every statement of the generated controller, rendered in order.

The generated controller runs its cycles in a generator (`_run`), one loop pass per
`step_values`: straight-line code in the interpreter's evaluation order
(`ib2c.designer.execution.nodes`) in which every value is a local of the generator's frame.
Persistent values (state, delayed copies, module outputs) simply stay in that frame between cycles,
params are unpacked again only after `set_param`; each pass yields the network outputs, and
builds the trace row only once a caller has asked for one. Expressions are rendered by
`ib2c.codegen.python_expr`, which inlines the cheap `ib2c.library.mathfn` functions and
calls the others; fusion is unrolled by
`ib2c.codegen.python_fusion` with the additions of `ib2c.library.fusion` in the same order;
skills are the library's classes, or their formulas inline where a stateless skill declares
them (`ib2c.codegen.closed_form`). So results agree bit for bit with the interpreter. Meta
values are sanitised inline with exactly `meta_value`'s test. Values of params and literals
only are computed with the params' unpacking, once per `set_param` (`hoist`). With
`vectorise` the expression behaviours of each schedule level are laid out phase by phase
and same-shaped statements may run as numpy arrays (`ib2c.codegen.python_vector`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

from ib2c.codegen.closed_form import closed_form
from ib2c.codegen.errors import CodegenError
from ib2c.codegen.guards import GuardPlan
from ib2c.codegen.line_wrap import LIMIT
from ib2c.codegen.naming import Namer
from ib2c.codegen.plan import Plan, Read, build_plan
from ib2c.codegen.python_expr import ALIASES, LIBM, PythonExpressions, literal
from ib2c.codegen.python_fusion import fusion_lines
from ib2c.codegen.python_vector import Part, level_lines
from ib2c.codegen.source_notes import source_notes
from ib2c.codegen.text import comment_safe, python_docstring, python_string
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

NOTE_WIDTH = 100 - len(" " * 12 + "# ")
"""Columns of a source note after a block's indentation in the step loop and `# `."""


@dataclass(frozen=True)
class Block:
    """The statements of one node, each line indented relative to the step body."""

    comment: str
    lines: tuple[str, ...]
    notes: tuple[str, ...] = ()  # source_notes: comment_text already, wrapped

    def __post_init__(self) -> None:
        comment_safe(self.comment)


@dataclass(frozen=True)
class Skill:
    """A library skill object the controller owns, with its preallocated buffers."""

    attribute: str
    alias: str
    params: str  # dict literal
    inputs: str  # list display: 0.0 per scalar port, a numpy array per vector port
    outputs: str
    derived: int


@dataclass(frozen=True)
class PythonModel:
    """Everything the Python template prints."""

    provenance: tuple[str, ...]  # comment lines
    network: str
    docstring: str  # the module docstring, a literal
    sources: str  # ((file name, sha256), ...), a tuple display
    imports: tuple[tuple[str, str, str], ...]  # (module, class, alias)
    aliases: tuple[str, ...]  # mathfn functions bound as `_name`
    libm: tuple[str, ...]  # math functions bound as `_libm_name`
    behaviour_skills: tuple[str, ...]  # class aliases whose `commit` may be overridden
    input_names: str
    input_columns: str
    input_shapes: str
    output_names: str
    output_shapes: str
    columns: str
    behaviour_columns: str  # ((name, ((label, index), ...)), ...)
    param_keys: str
    param_values: str
    skill_params: str  # {key: (attribute, name)}
    skills: tuple[Skill, ...]
    persistent_idents: str
    persistent_initial: str
    has_persistent: bool
    param_unpack: str
    invariants: tuple[str, ...]  # locals of params only, assigned after the params' unpacking
    input_unpack: str
    guards: tuple[str, ...]
    blocks: tuple[Block, ...]
    refresh: tuple[str, ...]  # delayed copies take their sources' values after the cycle
    row: str  # the trace row from the generator frame's locals `L`, a list display
    row_tuple: str  # the trace row inside the cycle loop, a tuple display
    outputs_tuple: str  # the network outputs inside the cycle loop, a tuple display
    monitors: bool
    numpy_import: str  # the import of numpy when a module has vector ports, else empty
    bound_names: str  # the skill objects, methods and buffers as step_values' locals
    bound_values: str  # what `__init__` binds them to, a tuple display


class _Builder:
    def __init__(self, ir: NetworkIR, monitors: bool) -> None:
        self.ir = ir
        self.monitors = monitors
        self.plan: Plan = build_plan(ir, Namer())
        self.skills: list[Skill] = []
        self.imports: dict[str, tuple[str, str, str]] = {}
        self.skill_params: list[str] = []
        self.committing: dict[str, None] = {}  # aliases of behaviour-skill classes
        # Locals of the cycle loop bound once: a local read is one instruction, an attribute
        # or method lookup on `self` and on the skill several, per call.
        self.bound: list[tuple[str, str]] = []
        self.lengths = {v.key: v.length for v in (*self.plan.inputs, *self.plan.signals)}
        # Values of params only (code → local), computed when the params are unpacked.
        self.invariants: dict[str, str] = {}

    def bind(self, local: str, value: str) -> str:
        self.bound.append((local, value))
        return local

    def read(self, where: Read) -> str:
        if where.place == "constant":
            return literal(where.value)
        return where.ident if where.index is None else f"{where.ident}[{where.index}]"

    def vector(self, ref: Ref) -> str:
        """A list holding the elements a vector reference reads."""
        whole, first, last = self.plan.vector(ref)
        if (first, last) == (0, self.length_of(whole)):
            return whole.ident
        return f"{whole.ident}[{first}:{last}]"

    def length_of(self, whole: Read) -> int:
        key = next(k for k, r in self.plan.by_key.items() if r == whole)
        return self.lengths[key]

    def ref(self, ref: Ref) -> str:
        return self.read(self.plan.read(ref))

    def meta(self, node: str, what: str, target: str, value: str, guard: str = "range"
             ) -> list[str]:
        if self.monitors:
            call = f"_mon.meta(cycle, {python_string(node)}, {python_string(what)}, _v)"
            return [f"_v = {value}", f"{target} = {call}"]
        # What the value can be whatever the inputs decides the test (`ib2c.codegen.guards`).
        if not guard:
            return [f"{target} = {value}"]
        if guard == "nan":
            return [f"{target} = {value}", f"if {target} != {target}: {target} = 0.0"]
        # Two fused compare-and-jumps: cheaper in CPython than a chained comparison.
        return [f"{target} = {value}",
                f"if not ({target} >= 0.0 and {target} <= 1.0): {target} = 0.0"]

    def activation(self, node: BehaviourBase) -> list[str]:
        iota = self.plan.by_key[f"{node.name}.iota"].ident
        stimulation = self.ref(node.stimulation)
        if not node.inhibition:
            return [f"{iota} = {stimulation}"]
        # The interpreter's running maximum from 0.0, as one expression: each step is
        # `v if v > max_so_far else max_so_far`.
        strongest = "0.0"
        for ref in node.inhibition:
            value = self.ref(ref)
            if strongest == "0.0":
                strongest = f"({value} if {value} > 0.0 else 0.0)"
            else:
                strongest = f"({value} if {value} > (_i := {strongest}) else _i)"
        if node.stimulation.constant == 1.0:  # 1.0 * x is x
            return [f"{iota} = (1.0 - {strongest})"]
        return [f"{iota} = {stimulation} * (1.0 - {strongest})"]

    def names(self, node: BehaviourBase) -> tuple[str, str, str]:
        by_key = self.plan.by_key
        return (by_key[f"{node.name}.iota"].ident, by_key[f"{node.name}.target_rating"].ident,
                by_key[f"{node.name}.activity"].ident)

    def finish(self, node: BehaviourBase) -> list[str]:
        if not self.monitors:
            return []
        iota, rating, activity = self.names(node)
        # Principle 2 is checked on behaviours with an activity function of their own.
        derived = isinstance(node, FusionBehaviour | GroupNode)
        flag = ", False" if derived else ""
        return [f"_mon.activity(cycle, {python_string(node.name)}, {iota}, {activity}, "
                f"{rating}{flag})"]

    def finite(self, node: str, output: str, ident: str) -> list[str]:
        if not self.monitors:
            return []
        return [f"_mon.finite(cycle, {python_string(node)}, {python_string(output)}, {ident})"]

    def constant_iota(self, node: BehaviourBase) -> float | None:
        """ι when it is known at generation time: constant stimulation, no inhibition."""
        if node.inhibition or node.stimulation.constant is None:
            return None
        return float(node.stimulation.constant)

    def renderer(self, node: ExpressionBehaviour) -> PythonExpressions:
        """Renders the expressions of `node`, whose names read its locals, params and state."""
        locals_ = {local.symbol: local.ref for local in node.inputs}
        iota_symbol = dict(node.symbols).get("iota")
        iota_value = self.constant_iota(node)

        def name_of(symbol) -> str:
            if symbol in locals_:
                return self.ref(locals_[symbol])
            return self.read(self.plan.symbol(symbol))

        def where_of(symbol) -> Read | None:
            if symbol in locals_:
                return self.plan.read(locals_[symbol])
            return None if symbol == iota_symbol else self.plan.symbol(symbol)

        def constant_of(symbol) -> float | None:
            if symbol == iota_symbol and symbol not in locals_:
                return iota_value
            where = where_of(symbol)
            return where.value if where is not None and where.place == "constant" else None

        def invariant_of(symbol) -> bool:
            where = where_of(symbol)
            return where is not None and where.place == "param"

        return PythonExpressions(name_of, constant_of, invariant_of, self.hoist)

    def hoist(self, code: str) -> str:
        """A local computed from params and literals only, again only after `set_param`."""
        if code not in self.invariants:
            self.invariants[code] = f"_h{len(self.invariants)}"
        return self.invariants[code]

    def leaf(self, ref: Ref) -> tuple[str, float | None, bool]:
        """What a reference reads: its text, its value if a constant, whether params only."""
        where = self.plan.read(ref)
        constant = where.place == "constant"
        return (self.read(where), where.value if constant else None,
                constant or where.place == "param")

    def expression(self, node: ExpressionBehaviour) -> list[str]:
        return [line for part in self.expression_parts(node) for line in part.lines]

    def expression_parts(self, node: ExpressionBehaviour, phased: bool = False) -> list[Part]:
        """The statements of an expression behaviour, one part per value it computes.

        `phased`: the parts of a level's behaviours are laid out phase by phase
        (`ib2c.codegen.python_vector`), so each next state gets a temporary of its own.
        """
        renderer = self.renderer(node)
        iota, rating, activity = self.names(node)
        guards = GuardPlan(node, self.ir.dt)
        leaves = ((self.leaf(node.stimulation), *(self.leaf(r) for r in node.inhibition))
                  if node.inhibition else ())
        parts = [Part((0, 0), tuple(self.activation(node)), iota, activation=leaves)]
        for j, (name, field) in enumerate(node.outputs):
            ident = self.plan.by_key[f"{node.name}.{name}"].ident
            parts.append(Part((1, j), (f"{ident} = {renderer.render(field.expr)}",
                                       *self.finite(node.name, name, ident)),
                              ident, field.expr, renderer=renderer))
        for stage, label, target, expr in (((2, 0), "target rating", rating, node.rating.expr),
                                           ((3, 0), "activity", activity, node.activity.expr)):
            guard = guards.needed(expr)
            lines = self.meta(node.name, label, target, renderer.render(expr), guard)
            parts.append(Part(stage, tuple(lines + (self.finish(node) if stage == (3, 0)
                                                    else [])),
                              target, expr, guard, renderer))
        for j, (name, field) in enumerate(node.derived):
            ident = self.plan.by_key[f"{node.name}.derived.{name}"].ident
            guard = guards.needed(field.expr)
            lines = self.meta(node.name, f"derived activity {name}", ident,
                              renderer.render(field.expr), guard)
            if self.monitors:
                lines.append(f"_mon.derived(cycle, {python_string(node.name)}, "
                             f"{python_string(name)}, {ident}, {activity})")
            parts.append(Part((4, j), tuple(lines), ident, field.expr, guard, renderer))
        states = [self.plan.by_key[f"state:{state.symbol.key}"].ident for state in node.state]
        nexts = [f"_n_{ident}" if phased else f"_n{k}" for k, ident in enumerate(states)]
        for k, state in enumerate(node.state):
            parts.append(Part((5, k), (f"{nexts[k]} = {renderer.render(state.next.expr)}",),
                              nexts[k], state.next.expr, renderer=renderer))
        for k, ident in enumerate(states):
            parts.append(Part((6, k), (f"{ident} = {nexts[k]}",)))
        return parts

    def skill_object(self, node: SkillBehaviour | ModuleIR) -> str:
        cls = registry.lookup(node.skill)
        assert cls is not None, node.skill
        module, class_name = cls.signature.python.split(":")
        alias = self.imports.setdefault(node.skill, (module, class_name,
                                                     f"_Skill{len(self.imports)}"))[2]
        attribute = f"_skill{len(self.skills)}"
        entries: dict[str, list[str] | str] = {}
        for p in node.params:
            if p.element is None:
                entries[p.name] = literal(p.value)
            else:
                entries.setdefault(p.name, []).append(literal(p.value))  # type: ignore[union-attr]
        entries.update({name: repr(value) for name, value in node.sizes})
        params = "{" + ", ".join(
            f"{python_string(name)}: {'[' + ', '.join(v) + ']' if isinstance(v, list) else v}"
            for name, v in entries.items()) + "}"
        derived = len(node.derived) if isinstance(node, SkillBehaviour) else 0
        arrays = cls.numpy_ports
        inputs = _buffers([ref.length if ref.shape else 0 for _, ref in node.inputs], arrays)
        if isinstance(node, ModuleIR):
            outputs = _buffers([node.output_shape(o)[0] if node.output_shape(o) else 0
                                for o in node.outputs], arrays)
        else:
            outputs = _buffers([0] * len(node.outputs), arrays)
        self.skills.append(Skill(attribute, alias, params, inputs, outputs, derived))
        for p in node.params:
            element = "" if p.element is None else f", {p.element}"
            self.skill_params.append(f"{python_string(p.key)}: ({python_string(attribute)}, "
                                     f"{python_string(p.name)}{element})")
        return attribute

    def skill(self, node: SkillBehaviour) -> list[str]:
        attribute = self.skill_object(node)
        iota, rating, activity = self.names(node)
        dt = literal(self.ir.dt)
        lines = self.activation(node)
        sk = self.bind(attribute, f"self.{attribute}")
        si = self.bind(f"{attribute}_in", f"self.{attribute}_in")
        so = self.bind(f"{attribute}_out", f"self.{attribute}_out")
        transfer = self.bind(f"{attribute}_transfer", f"self.{attribute}.transfer")
        target_rating = self.bind(f"{attribute}_rating", f"self.{attribute}.target_rating")
        activity_of = self.bind(f"{attribute}_activity", f"self.{attribute}.activity")
        lines += [f"{si}[{k}][:] = {self.vector(ref)}" if ref.shape else
                  f"{si}[{k}] = {self.ref(ref)}" for k, (_, ref) in enumerate(node.inputs)]
        lines.append(f"{transfer}({si}, {iota}, {dt}, {so})")
        for k, name in enumerate(node.outputs):
            ident = self.plan.by_key[f"{node.name}.{name}"].ident
            lines.append(f"{ident} = {so}[{k}]")
            lines += self.finite(node.name, name, ident)
        lines += self.meta(node.name, "target rating", rating, f"{target_rating}({si})")
        lines += self.meta(node.name, "activity", activity,
                           f"{activity_of}({si}, {iota}, {rating})")
        lines += self.finish(node)
        if node.derived:
            sd = self.bind(f"{attribute}_derived", f"self.{attribute}_derived")
            lines += [f"{sk}.derived({si}, {iota}, {rating}, {activity}, {sd})"]
            for k, name in enumerate(node.derived):
                ident = self.plan.by_key[f"{node.name}.derived.{name}"].ident
                lines += self.meta(node.name, f"derived activity {name}", ident, f"{sd}[{k}]")
                if self.monitors:
                    lines.append(f"_mon.derived(cycle, {python_string(node.name)}, "
                                 f"{python_string(name)}, {ident}, {activity})")
        # The interpreter calls commit on every skill; the base class's is empty, and the
        # module checks once, at import, whether this skill's class overrides it.
        alias = self.imports[node.skill][2]
        self.committing.setdefault(alias, None)
        lines.append(f"if {alias}_commits: {sk}.commit({si}, {iota}, {dt})")
        return lines

    def fusion(self, node: FusionBehaviour) -> list[str]:
        iota, rating, activity = self.names(node)
        targets = [self.plan.by_key[f"{node.name}.{name}"].ident for name in node.fuse]
        lines = self.activation(node)
        lines += fusion_lines(node.mode, iota, [self.ref(c.activity) for c in node.channels],
                              [self.ref(c.rating) for c in node.channels],
                              [[self.ref(v) for v in c.values] for c in node.channels],
                              targets)
        lines += self.meta(node.name, "target rating", rating, "_fr")
        lines += self.meta(node.name, "activity", activity, "_fa")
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
        arrays = registry.lookup(node.skill).numpy_ports  # type: ignore[union-attr]
        mi = self.bind(f"{attribute}_in", f"self.{attribute}_in")
        mo = self.bind(f"{attribute}_out", f"self.{attribute}_out")
        step = self.bind(f"{attribute}_step", f"self.{attribute}.step")
        body = []
        for k, (_, ref) in enumerate(node.inputs):
            if ref.shape:
                body.append(f"{mi}[{k}][:] = {self.vector(ref)}")
            else:
                body.append(f"{mi}[{k}] = {self.ref(ref)}")
        body.append(f"{step}({mi}, {literal(self.ir.dt * node.every)}, {mo})")
        for k, o in enumerate(node.outputs):
            ident = self.plan.by_key[f'{node.name}.{o}'].ident
            if node.output_shape(o):
                # a copy either way: the buffer is overwritten by the module's next step
                copy = ".tolist()" if arrays else "[:]"
                body.append(f"{ident} = {mo}[{k}]{copy}")
            else:
                body.append(f"{ident} = float({mo}[{k}])")
        if node.every == 1:
            return body
        return [f"if cycle % {node.every} == 0:"] + ["    " + line for line in body]

    def block(self, name: str) -> Block:
        block = self._block(name)
        return dataclasses.replace(block, notes=source_notes(self.ir.node(name), NOTE_WIDTH))

    def _block(self, name: str) -> Block:
        node = self.ir.node(name)
        if isinstance(node, ExpressionBehaviour):
            return Block(f"{name}: expression behaviour", tuple(self.expression(node)))
        if isinstance(node, SkillBehaviour):
            inline = closed_form(node)
            if inline is not None:
                return Block(f"{name}: skill {node.skill}, inline",
                             tuple(self.expression(inline)))
            return Block(f"{name}: skill {node.skill}", tuple(self.skill(node)))
        if isinstance(node, FusionBehaviour):
            return Block(f"{name}: {node.mode} fusion", tuple(self.fusion(node)))
        if isinstance(node, GroupNode):
            return Block(f"{name}: group", tuple(self.group(node)))
        assert isinstance(node, ModuleIR)
        return Block(f"{name}: {node.section} module {node.skill}", tuple(self.module(node)))

    def level_blocks(self, level: int, names: tuple[str, ...]) -> list[Block]:
        """The blocks of one schedule level, its expression behaviours phase by phase."""
        blocks, parts, count = [], [], 0
        notes: list[str] = []
        for name in names:
            node = self.ir.node(name)
            inline = closed_form(node) if isinstance(node, SkillBehaviour) else None
            expression = node if isinstance(node, ExpressionBehaviour) else inline
            if expression is None:
                blocks.append(self.block(name))
                continue
            parts += self.expression_parts(expression, phased=True)
            notes += (f"{name}: {line}" if k == 0 else line
                      for k, line in enumerate(source_notes(node, NOTE_WIDTH)))
            count += 1
        if parts:
            lines, vectorised = level_lines(parts, self.hoist)
            blocks.append(Block(f"schedule level {level}: {count} expression behaviours, "
                                f"{vectorised} of their statements as array operations",
                                tuple(lines), tuple(notes)))
        return blocks


def _buffers(lengths: list[int], arrays: bool) -> str:
    """A list display of port buffers: 0.0 for a scalar, a numpy array or a list for a vector.

    Args:
        lengths: the length of every port, 0 for a scalar.
        arrays: numpy arrays for the vectors (the skill's `numpy_ports`), else lists.
    """
    vector = "_np.zeros({})" if arrays else "[0.0] * {}"
    return "[" + ", ".join(vector.format(n) if n else "0.0" for n in lengths) + "]"


def _input_unpack(plan: Plan) -> str:
    """The statement binding every input's local from the flat `inputs` list."""
    if not plan.inputs:
        return ""
    if all(not v.length for v in plan.inputs):
        return _unpack([v.ident for v in plan.inputs], "inputs")
    if len(plan.inputs) == 1:
        return f"{plan.inputs[0].ident} = inputs[0:{plan.inputs[0].length}]"
    parts, offset = [], 0
    for v in plan.inputs:
        if v.length:
            parts.append(f"inputs[{offset}:{offset + v.length}]")
            offset += v.length
        else:
            parts.append(f"inputs[{offset}]")
            offset += 1
    return _unpack([v.ident for v in plan.inputs], ", ".join(parts))


def _tuple(items: list[str]) -> str:
    if not items:
        return "()"
    return "(" + ", ".join(items) + ("," if len(items) == 1 else "") + ")"


def _unpack(idents: list[str], source: str) -> str:
    if not idents:
        return ""
    return ", ".join(idents) + ("," if len(idents) == 1 else "") + f" = {source}"


def python_model(ir: NetworkIR, provenance: tuple[str, ...], monitors: bool = False,
                 vectorise: bool = False) -> PythonModel:
    """The view-model of the Python controller of `ir`.

    `vectorise`: same-shaped statements of each schedule level run as numpy array
    operations (`ib2c.codegen.python_vector`).

    Raises:
        CodegenError: `vectorise` with `monitors` (the monitors check behaviour by behaviour).
    """
    if vectorise and monitors:
        raise CodegenError("--vectorise cannot be combined with --monitors: the monitors "
                           "check each behaviour's values one by one")
    builder = _Builder(ir, monitors)
    plan = builder.plan
    if vectorise:
        blocks = tuple(block for level, names in enumerate(ir.schedule)
                       for block in builder.level_blocks(level, names))
    else:
        blocks = tuple(builder.block(name) for name in ir.order)
    modules_outputs = [(plan.by_key[f"{m.name}.{o}"].ident, m.output_shape(o))
                       for m in ir.modules for o in m.outputs]
    persistent = ([v.ident for v in plan.states] + [d.variable.ident for d in plan.delays]
                  + [ident for ident, _ in modules_outputs])
    initial = ([literal(v.initial) for v in plan.states]
               + [literal(d.variable.initial) for d in plan.delays]
               + [f"[0.0] * {shape[0]}" if shape else "0.0" for _, shape in modules_outputs])
    # After the cycle a delayed copy holds its source's value. No source is itself a delayed
    # copy, so the copies can be refreshed one after the other.
    refresh = tuple(f"{d.variable.ident} = {builder.ref(_undelayed(d.source))}"
                    for d in plan.delays)
    guards = []
    for k in plan.activity_inputs:
        ident = plan.inputs[k].ident
        if monitors:
            guards.append(f"{ident} = _mon.meta(cycle, {python_string(ir.inputs[k].name)}, "
                          f"'activity input', {ident})")
        else:
            guards.append(f"if not ({ident} >= 0.0 and {ident} <= 1.0): {ident} = 0.0")
    columns = [c for c, _ in plan.columns]
    behaviour_columns = []
    for b in ir.behaviours:
        labels = ["iota", "activity", "target_rating"] + [f"derived.{d}" for d in b.derived_names]
        entries = [f"({python_string(label)}, {columns.index(f'{b.name}.{label}')})"
                   for label in labels]
        behaviour_columns.append(f"({python_string(b.name)}, {_tuple(entries)})")
    return PythonModel(
        provenance=provenance, network=ir.name, docstring=_docstring(ir),
        sources=_tuple([f"({python_string(Path(path).name)}, {python_string(digest)})"
                        for path, digest in ir.sources]),
        imports=tuple(builder.imports.values()), aliases=ALIASES, libm=LIBM,
        behaviour_skills=tuple(builder.committing),
        input_names=_tuple([python_string(v.key) for v in plan.inputs]),
        input_columns=_tuple([python_string(c) for c in ir.input_columns()]),
        input_shapes=_tuple([repr(i.shape) for i in ir.inputs]),
        output_names=_tuple([python_string(o.name) for o in ir.outputs]),
        output_shapes=_tuple([repr(o.ref.shape) for o in ir.outputs]),
        columns=_tuple([python_string(c) for c in columns]),
        behaviour_columns=_tuple(behaviour_columns),
        param_keys=_tuple([python_string(v.key) for v in plan.params]),
        param_values="[" + ", ".join(literal(v.initial) for v in plan.params) + "]",
        skill_params="{" + ", ".join(builder.skill_params) + "}",
        skills=tuple(builder.skills),
        persistent_idents=", ".join(persistent), persistent_initial=", ".join(initial),
        has_persistent=bool(persistent),
        param_unpack=_unpack([v.ident for v in plan.params], "self._params"),
        invariants=_invariants(builder.invariants),
        input_unpack=_input_unpack(plan),
        guards=tuple(guards), blocks=blocks,
        refresh=refresh,
        row="[" + ", ".join(_frame_read(builder, r) for _, r in plan.columns) + "]",
        row_tuple=_tuple([builder.read(r) for _, r in plan.columns]),
        outputs_tuple=_tuple([builder.vector(o.ref) if o.ref.shape else builder.ref(o.ref)
                              for o in ir.outputs]),
        monitors=monitors,
        numpy_import="\nimport numpy as _np\n" if vectorise or any(
            "_np." in s.inputs + s.outputs for s in builder.skills) else "",
        bound_names=", ".join(local for local, _ in builder.bound),
        bound_values=_tuple([value for _, value in builder.bound]))


def _invariants(hoisted: dict[str, str]) -> tuple[str, ...]:
    """The statements of the hoisted values; numpy's (`vectorise`) without its warnings."""
    lines = tuple(f"{name} = {code}" for code, name in hoisted.items())
    if not any("_np." in code for code in hoisted):
        return lines
    return ('with _np.errstate(all="ignore"):', *(f"    {line}" for line in lines))


def _docstring(ir: NetworkIR) -> str:
    """The module docstring: the network's doc is free text, so it is escaped as a literal."""
    doc = ir.doc or f"The {ir.name} network."
    text = python_docstring(
        f"Controller of the `{ir.name}` network: {doc}\n\nUse `Controller().step({{input: value, "
        "...})`, or run this file as a script to turn an input\ntrace (CSV on stdin) into an "
        "output trace (CSV on stdout).\n")
    return "\n".join(_continued(line) for line in text.split("\n"))


def _continued(line: str) -> str:
    r"""A docstring line longer than LIMIT as lines joined by `\` (the value stays one line).

    It is broken after a space once escaped: an escape holds no space, so none is cut.
    """
    pieces = []
    while len(line) > LIMIT:
        space = line.rfind(" ", 0, LIMIT - 1)
        if space <= 0:
            break
        pieces.append(line[:space + 1] + "\\")
        line = line[space + 1:]
    return "\n".join([*pieces, line])


def _frame_read(builder: _Builder, read: Read) -> str:
    """How `row()` reads a value from the cycle loop's frame locals `L`."""
    if read.place == "constant":
        return builder.read(read)
    element = "" if read.index is None else f"[{read.index}]"
    return f"L[{python_string(read.ident)}]{element}"


def _undelayed(ref: Ref) -> Ref:
    return dataclasses.replace(ref, delay=0, init=0.0)

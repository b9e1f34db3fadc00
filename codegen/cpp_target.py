"""The C++ view-model: structs, skill members and every statement of `step`, rendered in order.

Values live in plain structs (`Inputs`, `Outputs`, `Params`, `Signals`, `State`) templated on
the scalar type. `step` runs the nodes in the interpreter's order (`ib2c.designer.execution.nodes`),
split into member functions of at most `PART_SIZE` nodes, `UNIT_SIZE` of them to a
translation unit (`NETWORK_part0.cpp`, ...): the compiler then optimises many small functions
instead of one huge one, compile time grows linearly with the network, and a parallel build
compiles the units side by side. Statements repeat the interpreter's operations in the same
order, through `ib2c::math` and `ib2c::meta_value` (stateless skills that declare formulas
inline, `ib2c.codegen.closed_form`), with fusion unrolled by
`ib2c.codegen.cpp_fusion`; nothing allocates or throws.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

from ib2c.codegen.abi import ABI_VERSION
from ib2c.codegen.closed_form import closed_form
from ib2c.codegen.cpp_fusion import cpp_fusion_lines
from ib2c.codegen.cpp_hoist import CppHoist, hoisting
from ib2c.codegen.cpp_selects import call_form
from ib2c.codegen.guards import GuardPlan
from ib2c.codegen.naming import RESERVED, Namer, cpp_file_base, sanitise
from ib2c.codegen.plan import Plan, Read, build_plan
from ib2c.codegen.source_notes import source_notes
from ib2c.codegen.text import c_string
from ib2c.codegen.writer import CodegenError
from ib2c.designer.expressions import to_cpp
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

PART_SIZE = 10
"""Nodes per generated member function."""

UNIT_SIZE = 50
"""Member functions per translation unit (500 nodes: every unit reads the whole header first,
about 0.25 s; at 2000 behaviours units of 500 instead of 250 nodes took the build from 9.5 to
8.3 s of CPU, and four of them still keep two cores busy)."""
NOTE_WIDTH = 100 - len("  // ")
"""Columns of a source note after a block's indentation in a part function and `// `."""

BLOCK_SIZE = 400
"""Members per base struct of `Signals` (GCC's time for a class template grows with the square
of its member count: 4000 members take it 0.5 s in every translation unit)."""

_PLACES = {"input": "in", "param": "p", "signal": "s", "state": "x", "delayed": "x"}


@dataclass(frozen=True)
class Field:
    """A struct member with its initial value and the key it stands for.

    `length` is 0 for a scalar `T`, N for a `std::array<T, N>` (every element 0).
    """

    ident: str
    initial: str
    key: str
    length: int = 0
    note: tuple[str, ...] = ()  # comment lines: unit, range, doc, source line

    @property
    def declaration(self) -> str:
        """The member declaration, e.g. `T front = T(0.0)` or `std::array<T, 181> laser{}`."""
        if self.length:
            return f"std::array<T, {self.length}> {self.ident}{{}}"
        return f"T {self.ident} = {self.initial}"

    @property
    def c_declaration(self) -> str:
        """The member of the plain C struct, e.g. `double laser[181]`."""
        return f"double {self.ident}" + (f"[{self.length}]" if self.length else "")


@dataclass(frozen=True)
class SkillMember:
    """A library skill object the controller owns.

    `configure` sets its params from the controller's before `reset()`, so a skill whose
    initial state comes from a param (a start heading, say) starts from the value in force.
    """

    ident: str
    type: str
    configure: tuple[str, ...] = ()


@dataclass(frozen=True)
class Part:
    """One member function of `step`: its name and statements."""

    name: str
    lines: tuple[str, ...]


@dataclass(frozen=True)
class Unit:
    """A translation unit defining some of the member functions of `step`."""

    file: str
    parts: tuple[Part, ...]


@dataclass(frozen=True)
class CppModel:
    """Everything the C++ templates print."""

    provenance: tuple[str, ...]  # comment lines
    network: str
    file_base: str  # of BASE.hpp, BASE_c.h, BASE.cpp, BASE_partK.cpp
    description: str  # the network's doc, a string literal
    source_table: tuple[tuple[str, str], ...]  # (file name, sha256) of every source, literals
    input_literals: tuple[str, ...]  # the C ABI's names, as string literals
    output_literals: tuple[str, ...]
    column_literals: tuple[str, ...]
    param_literals: tuple[str, ...]
    namespace: str
    prefix: str  # of the C ABI functions
    guard: str
    headers: tuple[str, ...]
    inputs: tuple[Field, ...]
    outputs: tuple[Field, ...]
    input_columns: tuple[str, ...]  # every input element, flat, as the C ABI takes them
    output_columns: tuple[str, ...]
    abi_inputs: tuple[str, ...]  # statements copying the flat C array into Inputs<double>
    abi_outputs: tuple[str, ...]  # statements copying Outputs<double> into the flat C array
    c_inputs: tuple[str, ...]  # members of the plain C input struct
    c_outputs: tuple[str, ...]
    struct_inputs: tuple[str, ...]  # statements copying the C input struct into Inputs<double>
    struct_outputs: tuple[str, ...]
    params: tuple[Field, ...]
    signals: tuple[Field, ...]
    signal_blocks: tuple[tuple[Field, ...], ...]  # Signals derives from one struct per block
    state: tuple[Field, ...]
    skills: tuple[SkillMember, ...]
    guards: tuple[str, ...]
    parts: tuple[Part, ...]
    units: tuple[Unit, ...]
    finish: tuple[str, ...]
    columns: tuple[tuple[str, str], ...]  # (column name, read)
    column_table: tuple[tuple[int, str], ...]  # per column: (struct index, offsetof(...))
    column_constants: tuple[tuple[int, str], ...]  # (column index, literal)
    signal_offset: int  # first behaviour column in the row
    hoisted: tuple[str, ...]  # members of Hoisted<T>: values of params only (cpp_hoist)
    hoist: tuple[str, ...]  # the statements of hoist() that compute them
    behaviours: int
    monitors: bool
    sources: tuple[str, ...]  # the controller's translation units with the double C ABI
    dt: float  # the cycle period [s] the network was proven for
    abi_version: int = ABI_VERSION  # of the runtime headers the code is generated for


def literal(value: float) -> str:
    """A `T(...)` literal that reads back as the same double; NaN and infinities by name.

    >>> literal(0.25), literal(float("nan"))
    ('T(0.25)', 'std::numeric_limits<T>::quiet_NaN()')
    """
    value = float(value)
    if value != value:
        return "std::numeric_limits<T>::quiet_NaN()"
    if value in (math.inf, -math.inf):
        return ("" if value > 0 else "-") + "std::numeric_limits<T>::infinity()"
    return f"T({value!r})"


class _Builder:
    def __init__(self, ir: NetworkIR, monitors: bool, hoist: bool = True) -> None:
        self.ir = ir
        self.monitors = monitors
        self.namer = Namer()
        self.plan: Plan = build_plan(ir, self.namer)
        self.skills: list[SkillMember] = []
        self.headers: list[str] = []
        self.history: dict[str, int] = {b.name: k for k, b in enumerate(ir.behaviours)}
        self.hoisted = CppHoist()
        self.hoist = hoist

    def read(self, where: Read) -> str:
        if where.place == "constant":
            return literal(where.value)
        element = "" if where.index is None else f"[{where.index}]"
        return f"{_PLACES[where.place]}.{where.ident}{element}"

    def ref(self, ref: Ref) -> str:
        return self.read(self.plan.read(ref))

    def signal(self, key: str) -> str:
        return self.read(self.plan.by_key[key])

    def meta(self, node: str, what: str, target: str, value: str, guard: str = "range") -> str:
        if self.monitors:
            return f"{target} = monitor_.meta(cycle_, {c_string(node)}, {c_string(what)}, {value});"
        # What the value can be whatever the inputs decides the test (`ib2c.codegen.guards`).
        if not guard:
            return f"{target} = {value};"
        if guard == "nan":
            return f"{target} = ib2c::meta_nan<T>({value});"
        return f"{target} = ib2c::meta_value<T>({value});"

    def activation(self, node: BehaviourBase) -> list[str]:
        iota = self.signal(f"{node.name}.iota")
        stimulation = self.ref(node.stimulation)
        if not node.inhibition:
            return [f"{iota} = {stimulation};"]
        lines = ["T _i = T(0);"]
        for ref in node.inhibition:
            # `value > _i ? value : _i`, the interpreter's test, as one select.
            lines.append(f"_i = ib2c::math::maximum_with_number<T>(_i, {self.ref(ref)});")
        return lines + [f"{iota} = {stimulation} * (T(1) - _i);"]

    def names(self, node: BehaviourBase) -> tuple[str, str, str]:
        return (self.signal(f"{node.name}.iota"), self.signal(f"{node.name}.target_rating"),
                self.signal(f"{node.name}.activity"))

    def finish_node(self, node: BehaviourBase) -> list[str]:
        if not self.monitors:
            return []
        iota, rating, activity = self.names(node)
        k = self.history[node.name]
        # Principle 2 is checked on behaviours with an activity function of their own.
        flag = ", false" if isinstance(node, FusionBehaviour | GroupNode) else ""
        return [f"monitor_.activity(cycle_, {c_string(node.name)}, {iota}, {activity}, {rating}, "
                f"history_[{k}], seen_[{k}]{flag});"]

    def finite(self, node: str, name: str, target: str) -> list[str]:
        if not self.monitors:
            return []
        return [f"monitor_.finite(cycle_, {c_string(node)}, {c_string(name)}, {target});"]

    def derived_check(self, node: str, name: str, target: str, activity: str) -> list[str]:
        if not self.monitors:
            return []
        return [f"monitor_.derived(cycle_, {c_string(node)}, {c_string(name)}, {target}, "
                f"{activity});"]

    def expression(self, node: ExpressionBehaviour) -> list[str]:
        reads = {local.symbol: self.plan.read(local.ref) for local in node.inputs}

        def where_of(symbol) -> Read:
            return reads[symbol] if symbol in reads else self.plan.symbol(symbol)

        def name_of(symbol) -> str:
            return self.read(where_of(symbol))

        guards = GuardPlan(node, self.ir.dt)

        def form(call):
            return call_form(call, guards.ranges.get)

        def hoist(subtree) -> str | None:
            kind = self.hoist and hoisting(subtree, lambda symbol: where_of(symbol).place)
            if not kind:
                return None
            return self.hoisted.member(to_cpp(subtree, name_of, form=form), kind)

        def render(field) -> str:
            return to_cpp(field.expr, name_of, form=form, hoist=hoist)

        iota, rating, activity = self.names(node)
        lines = self.activation(node)
        for name, field in node.outputs:
            target = self.signal(f"{node.name}.{name}")
            lines.append(f"{target} = {render(field)};")
            lines += self.finite(node.name, name, target)
        lines.append(self.meta(node.name, "target rating", rating, render(node.rating),
                               guards.needed(node.rating.expr)))
        lines.append(self.meta(node.name, "activity", activity, render(node.activity),
                               guards.needed(node.activity.expr)))
        lines += self.finish_node(node)
        for name, field in node.derived:
            target = self.signal(f"{node.name}.derived.{name}")
            lines.append(self.meta(node.name, f"derived activity {name}", target, render(field),
                                   guards.needed(field.expr)))
            lines += self.derived_check(node.name, name, target, activity)
        for k, state in enumerate(node.state):
            lines.append(f"const T _n{k} = {render(state.next)};")
        for k, state in enumerate(node.state):
            lines.append(f"{self.read(self.plan.by_key[f'state:{state.symbol.key}'])} = _n{k};")
        return lines

    def skill_member(self, node: SkillBehaviour | ModuleIR) -> tuple[str, str]:
        signature = registry.signature(node.skill)
        assert signature is not None, node.skill
        if not signature.cpp_class or not signature.cpp_header:
            raise CodegenError(f"skill `{node.skill}` (used by `{node.name}`) has no C++ "
                               "counterpart; generate Python instead or implement it")
        if signature.cpp_header not in self.headers:
            self.headers.append(signature.cpp_header)
        ident = self.namer.fresh(f"{node.name}_skill")
        sizes = "".join(f", {value}" for _, value in getattr(node, "sizes", ()))
        cls = f"{signature.cpp_class}<T{sizes}>"
        configure = []
        for p in node.params:
            element = "" if p.element is None else f"[{p.element}]"
            configure.append(f"{ident}.params.{p.name}{element} = "
                             f"params.{self.plan.by_key[f'param:{p.key}'].ident};")
        self.skills.append(SkillMember(ident, cls, tuple(configure)))
        return ident, cls

    def skill_body(self, node: SkillBehaviour | ModuleIR, ident: str, cls: str) -> list[str]:
        lines = [f"auto& _sk = {ident};"]
        for p in node.params:
            element = "" if p.element is None else f"[{p.element}]"
            lines.append(f"_sk.params.{p.name}{element} = "
                         f"{self.read(self.plan.by_key[f'param:{p.key}'])};")
        lines.append(f"typename {cls}::Inputs _si{{}};")
        offset = 0
        for _, ref in node.inputs:
            if ref.shape:
                whole, first, _ = self.plan.vector(ref)
                lines.append(f"for (std::size_t _k = 0; _k < {ref.length}u; ++_k) "
                             f"_si[{offset}u + _k] = {self.read(whole)}[{first}u + _k];")
                offset += ref.length
            else:
                lines.append(f"_si[{offset}] = {self.ref(ref)};")
                offset += 1
        lines.append(f"typename {cls}::Outputs _so{{}};")
        return lines

    def skill(self, node: SkillBehaviour) -> list[str]:
        ident, cls = self.skill_member(node)
        iota, rating, activity = self.names(node)
        dt = "period"
        lines = self.activation(node) + self.skill_body(node, ident, cls)
        lines.append(f"_sk.transfer(_si, {iota}, {dt}, _so);")
        for k, name in enumerate(node.outputs):
            target = self.signal(f"{node.name}.{name}")
            lines.append(f"{target} = _so[{k}];")
            lines += self.finite(node.name, name, target)
        lines.append(self.meta(node.name, "target rating", rating, "_sk.target_rating(_si)"))
        lines.append(self.meta(node.name, "activity", activity,
                               f"_sk.activity(_si, {iota}, {rating})"))
        lines += self.finish_node(node)
        if node.derived:
            lines.append(f"std::array<T, {len(node.derived)}> _sd{{}};")
            lines.append(f"_sk.derived(_si, {iota}, {rating}, {activity}, _sd);")
            for k, name in enumerate(node.derived):
                target = self.signal(f"{node.name}.derived.{name}")
                lines.append(self.meta(node.name, f"derived activity {name}", target,
                                       f"_sd[{k}]"))
                lines += self.derived_check(node.name, name, target, activity)
        lines.append(f"ib2c::commit_skill(_sk, _si, {iota}, {dt});")
        return lines

    def fusion(self, node: FusionBehaviour) -> list[str]:
        iota, rating, activity = self.names(node)
        lines = self.activation(node)
        lines += cpp_fusion_lines(node.mode, iota, [self.ref(c.activity) for c in node.channels],
                                  [self.ref(c.rating) for c in node.channels],
                                  [[self.ref(v) for v in c.values] for c in node.channels],
                                  [self.signal(f"{node.name}.{name}") for name in node.fuse])
        lines.append(self.meta(node.name, "target rating", rating, "_fr"))
        lines.append(self.meta(node.name, "activity", activity, "_fa"))
        return lines + self.finish_node(node)

    def group(self, node: GroupNode) -> list[str]:
        _, rating, activity = self.names(node)
        lines = self.activation(node)
        for name, ref in node.outputs:
            lines.append(f"{self.signal(f'{node.name}.{name}')} = {self.ref(ref)};")
        lines.append(f"{rating} = {self.signal(f'{node.characteristic}.target_rating')};")
        lines.append(f"{activity} = {self.signal(f'{node.characteristic}.activity')};")
        return lines + self.finish_node(node)

    def module(self, node: ModuleIR) -> list[str]:
        ident, cls = self.skill_member(node)
        lines = self.skill_body(node, ident, cls)
        # period * every is the interpreter's dt * every, the same double operation
        dt = "period" if node.every == 1 else f"period * T({node.every})"
        lines.append(f"_sk.step(_si, {dt}, _so);")
        offset = 0
        for o in node.outputs:
            target = self.signal(f"{node.name}.{o}")
            shape = node.output_shape(o)
            if shape:
                lines.append(f"for (std::size_t _k = 0; _k < {shape[0]}u; ++_k) "
                             f"{target}[_k] = _so[{offset}u + _k];")
                offset += shape[0]
            else:
                lines.append(f"{target} = _so[{offset}];")
                offset += 1
        if node.every == 1:
            return lines
        return [f"if (cycle_ % {node.every}u == 0) {{"] + ["  " + line for line in lines] + ["}"]

    def block(self, name: str) -> list[str]:
        node = self.ir.node(name)
        if isinstance(node, ExpressionBehaviour):
            body, what = self.expression(node), "expression behaviour"
        elif isinstance(node, SkillBehaviour) and (inline := closed_form(node)) is not None:
            body, what = self.expression(inline), f"skill {node.skill}, inline"
        elif isinstance(node, SkillBehaviour):
            body, what = self.skill(node), f"skill {node.skill}"
        elif isinstance(node, FusionBehaviour):
            body, what = self.fusion(node), f"{node.mode} fusion"
        elif isinstance(node, GroupNode):
            body, what = self.group(node), "group"
        else:
            assert isinstance(node, ModuleIR)
            body, what = self.module(node), f"{node.section} module {node.skill}"
        notes = [f"// {line}" for line in source_notes(node, NOTE_WIDTH)]
        return [f"// {name}: {what}", *notes, "{"] + ["  " + line for line in body] + ["}"]


def _parts(builder: _Builder) -> list[Part]:
    """The member functions of `step`, `PART_SIZE` nodes each, in the interpreter's order."""
    order = builder.ir.order
    parts = []
    for start in range(0, len(order), PART_SIZE):
        lines = []
        for name in order[start:start + PART_SIZE]:
            lines += builder.block(name)
        parts.append(Part(f"part_{start // PART_SIZE}", tuple(lines)))
    return parts


def _fields(variables, initial=None) -> tuple[Field, ...]:
    return tuple(Field(v.ident, literal(v.initial if initial is None else initial), v.key,
                       v.length) for v in variables)


def _abi_copies(fields: tuple[Field, ...], struct: str, array: str, inward: bool
                ) -> tuple[str, ...]:
    """Statements copying between the flat C array and the struct, element by element."""
    lines, offset = [], 0
    for f in fields:
        if f.length:
            member, flat = f"{struct}.{f.ident}[_k]", f"{array}[{offset}u + _k]"
            lines.append(f"for (std::size_t _k = 0; _k < {f.length}u; ++_k) "
                         + (f"{member} = {flat};" if inward else f"{flat} = {member};"))
            offset += f.length
        else:
            member, flat = f"{struct}.{f.ident}", f"{array}[{offset}]"
            lines.append(f"{member} = {flat};" if inward else f"{flat} = {member};")
            offset += 1
    return tuple(lines)


def cpp_model(ir: NetworkIR, provenance: tuple[str, ...], monitors: bool = False) -> CppModel:
    """The view-model of the C++ controller of `ir`."""
    builder = _Builder(ir, monitors)
    parts = _parts(builder)
    if builder.hoisted.members and not builder.hoisted.dear:
        # sums and products of params only: cheaper in place than checked and stored
        builder = _Builder(ir, monitors, hoist=False)
        parts = _parts(builder)
    plan = builder.plan
    file_base = cpp_file_base(ir.name)
    units = tuple(Unit(f"{file_base}_part{k // UNIT_SIZE}.cpp", tuple(parts[k:k + UNIT_SIZE]))
                  for k in range(0, len(parts), UNIT_SIZE))
    signals = _fields(plan.signals)
    blocks = tuple(signals[k:k + BLOCK_SIZE] for k in range(0, len(signals), BLOCK_SIZE)) or ((),)
    block_of = {f.ident: k for k, block in enumerate(blocks) for f in block}
    guards = []
    for k in plan.activity_inputs:
        ident = f"inputs_.{plan.inputs[k].ident}"
        if monitors:
            guards.append(f"{ident} = monitor_.meta(cycle_, {c_string(ir.inputs[k].name)}, "
                          f"\"activity input\", {ident});")
        else:
            guards.append(f"if (!({ident} >= T(0) && {ident} <= T(1))) {ident} = T(0);")
    finish = [f"x.{d.variable.ident} = {builder.ref(_undelayed(d.source))};"
              for d in plan.delays]
    for variable, ref in plan.outputs:
        if ref.shape:
            whole, first, _ = plan.vector(ref)
            finish.append(f"for (std::size_t _k = 0; _k < {ref.length}u; ++_k) "
                          f"outputs_.{variable.ident}[_k] = {builder.read(whole)}[{first}u + _k];")
        else:
            finish.append(f"outputs_.{variable.ident} = {builder.ref(ref)};")
    base = sanitise(ir.name)
    namespace = base + "_" if base in RESERVED else base
    state = _fields(plan.states) + tuple(Field(d.variable.ident, literal(d.variable.initial),
                                               d.variable.key) for d in plan.delays)
    inputs = _fields(plan.inputs)
    outputs = tuple(Field(v.ident, "T(0.0)", v.key, v.length) for v, _ in plan.outputs)
    return CppModel(
        provenance=provenance, network=ir.name, file_base=file_base,
        description=c_string(ir.doc or f"The {ir.name} network."),
        source_table=tuple((c_string(Path(path).name), c_string(digest))
                           for path, digest in ir.sources),
        input_literals=tuple(c_string(c) for c in ir.input_columns()),
        output_literals=tuple(c_string(c) for c in ir.output_columns()),
        column_literals=tuple(c_string(name) for name, _ in plan.columns),
        param_literals=tuple(c_string(v.key) for v in plan.params),
        namespace=namespace, prefix=f"ib2c_{base}", guard=f"IB2C_GENERATED_{base.upper()}_HPP",
        headers=tuple(builder.headers), inputs=inputs, outputs=outputs,
        input_columns=ir.input_columns(), output_columns=ir.output_columns(),
        abi_inputs=_abi_copies(inputs, "in", "inputs", True),
        abi_outputs=_abi_copies(outputs, "out", "outputs", False),
        c_inputs=tuple(f.c_declaration for f in inputs) or ("char empty_",),
        c_outputs=tuple(f.c_declaration for f in outputs) or ("char empty_",),
        struct_inputs=_struct_copies(inputs, "in", "inputs->", True),
        struct_outputs=_struct_copies(outputs, "out", "outputs->", False),
        params=_fields(plan.params), signals=signals, state=state,
        skills=tuple(builder.skills), guards=tuple(guards), parts=tuple(parts), units=units,
        finish=tuple(finish),
        columns=tuple((name, builder.read(read)) for name, read in plan.columns),
        signal_blocks=blocks,
        column_table=tuple(_column_entry(read, block_of, len(blocks)) for _, read in plan.columns),
        column_constants=tuple((k, literal(read.value)) for k, (_, read) in enumerate(plan.columns)
                               if read.place == "constant"),
        signal_offset=len(ir.output_columns()), behaviours=len(ir.behaviours), monitors=monitors,
        hoisted=builder.hoisted.idents(), hoist=builder.hoisted.statements(),
        sources=(f"{file_base}.cpp", f"{file_base}_c.cpp", *(unit.file for unit in units)),
        dt=float(ir.dt))


# row() copies the columns through a table of (struct, offset): as 3000 assignments it
# would take GCC seconds to compile (its alias walk is quadratic in a function's stores).
# The structs are the signal blocks, then inputs, state and params.
_STRUCTS = {"input": (0, "Inputs"), "state": (1, "State"), "delayed": (1, "State"),
            "param": (2, "Params")}


def _struct_copies(fields: tuple[Field, ...], struct: str, pointer: str, inward: bool
                   ) -> tuple[str, ...]:
    """Statements copying between a plain C struct and the C++ struct, member by member."""
    lines = []
    for f in fields:
        member, plain = f"{struct}.{f.ident}", f"{pointer}{f.ident}"
        if f.length:
            member, plain = member + "[_k]", plain + "[_k]"
        copy = f"{member} = {plain};" if inward else f"{plain} = {member};"
        lines.append(f"for (std::size_t _k = 0; _k < {f.length}u; ++_k) {copy}" if f.length
                     else copy)
    return tuple(lines)


def _column_entry(read: Read, block_of: dict[str, int], blocks: int) -> tuple[int, str]:
    if read.place == "constant":
        return 255, "0"  # written after the loop
    element = "" if read.index is None else f" + {read.index} * sizeof(T)"
    if read.place == "signal":
        block = block_of[read.ident]
        return block, f"offsetof(SignalBlock{block}<T>, {read.ident}){element}"
    index, struct = _STRUCTS[read.place]
    return blocks + index, f"offsetof({struct}<T>, {read.ident}){element}"


def _undelayed(ref: Ref) -> Ref:
    return dataclasses.replace(ref, delay=0, init=0.0)

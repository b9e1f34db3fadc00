"""The storage plan shared by every target: where each value of a cycle lives and its name.

The reference interpreter keeps every value in one slot list
(`ib2c.designer.execution.slots`); generated code keeps the same values in named variables
instead. The plan decides, once for all targets,
which values exist, which persist between cycles (state, delayed copies, module outputs, which
hold between the cycles a module runs), their identifiers and initial values, and what a
reference reads. Walking the IR in declaration order keeps the names deterministic.
"""

from __future__ import annotations

from dataclasses import dataclass

from ib2c.codegen.naming import Namer
from ib2c.designer.expressions import Symbol
from ib2c.designer.ir import (
    ExpressionBehaviour,
    ModuleIR,
    NetworkIR,
    Ref,
    SignalKind,
)


@dataclass(frozen=True)
class Variable:
    """A named value.

    Attributes:
        key: the IR signal key (`stop.activity`), param key, state key or delayed key.
        ident: the identifier in generated code.
        initial: its value before the first cycle (of every element of a vector).
        doc: one line for comments.
        length: 0 for a scalar, N for a vector of N elements (an array in generated code).
    """

    key: str
    ident: str
    initial: float
    doc: str = ""
    length: int = 0


@dataclass(frozen=True)
class Delay:
    """A delayed copy: `target` holds what `source` had at the end of the previous cycle."""

    variable: Variable
    source: Ref


@dataclass(frozen=True)
class Read:
    """What a reference reads.

    Attributes:
        place: `input`, `param`, `signal`, `state`, `delayed` or `constant`.
        ident: the identifier there.
        value: the constant's value.
        index: the element read of the vector `ident`, or None for a scalar (or a whole
            vector).
    """

    place: str
    ident: str = ""
    value: float = 0.0
    index: int | None = None


@dataclass(frozen=True)
class Plan:
    """Every variable of the generated controller, in a deterministic order."""

    ir: NetworkIR
    inputs: tuple[Variable, ...]
    activity_inputs: tuple[int, ...]
    params: tuple[Variable, ...]
    signals: tuple[Variable, ...]  # per-cycle values (module outputs hold between runs)
    states: tuple[Variable, ...]
    delays: tuple[Delay, ...]
    outputs: tuple[tuple[Variable, Ref], ...]
    columns: tuple[tuple[str, Read], ...]  # trace columns after `cycle`
    by_key: dict[str, Read]

    def read(self, ref: Ref) -> Read:
        """What `ref` reads (a scalar: a whole vector is read element by element)."""
        if ref.kind is SignalKind.CONSTANT:
            assert ref.constant is not None
            return Read("constant", value=float(ref.constant))
        if ref.delay:
            return self.by_key[_delayed_key(ref)]
        return self.by_key[ref.key]

    def elements(self, ref: Ref) -> tuple[Read, ...]:
        """What each element of a vector reference reads, in order (one read for a scalar)."""
        if not ref.shape:
            return (self.read(ref),)
        return tuple(self.read(ref.element(k)) for k in range(ref.length))

    def vector(self, ref: Ref) -> tuple[Read, int, int]:
        """The whole vector a vector reference reads from, and the span [first, last) read."""
        whole = self.by_key[ref.base_key]
        first = ref.index or 0
        return whole, first, first + ref.length

    def symbol(self, symbol: Symbol) -> Read:
        """What a name in an expression reads (its local inputs are resolved by the caller)."""
        if symbol.kind == "dt":
            return Read("constant", value=float(self.ir.dt))
        if symbol.kind == "param":
            return self.by_key[f"param:{symbol.key}"]
        if symbol.kind == "state":
            return self.by_key[f"state:{symbol.key}"]
        return self.by_key[symbol.key]  # iota, rating and activity are signal keys


def _delayed_key(ref: Ref) -> str:
    return f"delayed:{ref.key}:{ref.init!r}"


def _node_refs(node) -> list[Ref]:
    from ib2c.designer.schedule import node_refs

    return list(node_refs(node))


def build_plan(ir: NetworkIR, namer: Namer) -> Plan:
    """Name every value of `ir` with `namer`."""
    by_key: dict[str, Read] = {}
    inputs = []
    for spec in ir.inputs:
        length = spec.shape[0] if spec.shape else 0
        variable = Variable(spec.name, namer.name(spec.name), 0.0, spec.doc, length)
        inputs.append(variable)
        by_key[spec.name] = Read("input", variable.ident)
        for k in range(length):
            by_key[f"{spec.name}[{k}]"] = Read("input", variable.ident, index=k)
    activity_inputs = tuple(k for k, spec in enumerate(ir.inputs) if spec.kind == "activity")
    params = []
    for spec in ir.params:
        variable = Variable(spec.key, namer.name(spec.key), float(spec.value))
        params.append(variable)
        by_key[f"param:{spec.key}"] = Read("param", variable.ident)
    signals = []
    states = []

    def signal(key: str, length: int = 0) -> None:
        variable = Variable(key, namer.name(key), 0.0, length=length)
        signals.append(variable)
        by_key[key] = Read("signal", variable.ident)
        for k in range(length):
            by_key[f"{key}[{k}]"] = Read("signal", variable.ident, index=k)

    for node in ir.nodes:
        if isinstance(node, ModuleIR):
            for output in node.outputs:
                shape = node.output_shape(output)
                signal(f"{node.name}.{output}", shape[0] if shape else 0)
            continue
        for port in ("iota", "activity", "target_rating"):
            signal(f"{node.name}.{port}")
        for derived in node.derived_names:
            signal(f"{node.name}.derived.{derived}")
        for output in node.output_names:
            signal(f"{node.name}.{output}")
        if isinstance(node, ExpressionBehaviour):
            for state in node.state:
                key = f"state:{state.symbol.key}"
                variable = Variable(state.symbol.key, namer.name(state.symbol.key),
                                    float(state.init))
                states.append(variable)
                by_key[key] = Read("state", variable.ident)
    delays: list[Delay] = []
    ordered = [ir.node(name) for name in ir.order]
    delayed_refs = [ref for node in ordered for ref in _node_refs(node)]
    delayed_refs += [out.ref for out in ir.outputs]
    for ref in delayed_refs:
        if not ref.delay or ref.kind is SignalKind.CONSTANT:
            continue
        key = _delayed_key(ref)
        if key in by_key:
            continue
        variable = Variable(key, namer.name(key), float(ref.init))
        delays.append(Delay(variable, ref))
        by_key[key] = Read("delayed", variable.ident)
    # Outputs are members of a struct of their own (C++ `Outputs`, the C ABI's outputs), so
    # they keep their YAML names, escaped only where a target reserves the word or two names
    # sanitise alike.
    output_namer = Namer(namer.reserved)
    outputs = tuple((Variable(out.name, output_namer.name(out.name), 0.0,
                              length=out.ref.length if out.ref.shape else 0), out.ref)
                    for out in ir.outputs)
    plan = Plan(ir, tuple(inputs), activity_inputs, tuple(params), tuple(signals),
                tuple(states), tuple(delays), outputs, (), by_key)
    columns = []
    output_reads = {column: read for out in ir.outputs
                    for column, read in zip(out.columns, plan.elements(out.ref), strict=True)}
    for column in ir.trace_columns()[1:]:
        if column in output_reads:
            columns.append((column, output_reads[column]))
        else:
            columns.append((column, by_key[column]))
    return Plan(ir, tuple(inputs), activity_inputs, tuple(params), tuple(signals),
                tuple(states), tuple(delays), outputs, tuple(columns), by_key)

"""The intermediate representation of a network: the one thing codegen and runtime consume.

A `NetworkIR` is the resolved, flattened network: groups are expanded into their members with
qualified names (`safety.halt`), every reference is resolved to a `Ref` naming the node and port
it reads, params carry their final values, and the evaluation `schedule` is fixed. It is frozen;
every collection in it is a tuple in a deterministic order (declaration order), so anything
rendered from it is the same under any hash seed.

Signal keys name every value of a cycle: a network input is its name (`distance`); a node's
values are `NODE.iota`, `NODE.activity`, `NODE.target_rating`, `NODE.derived.NAME`,
`NODE.stimulation`, `NODE.inhibition` and `NODE.OUTPUT` for its outputs (names of outputs may not
be one of the reserved meta names). Element k of a vector signal `KEY` is the scalar signal
`KEY[k]`; a vector is its elements in order.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from enum import StrEnum
from typing import TYPE_CHECKING

from ib2c.designer.diagnostics import SourcePosition

if TYPE_CHECKING:
    from ib2c.designer.expressions import Expr, Symbol

RESERVED_PORTS = frozenset(
    {"iota", "activity", "target_rating", "derived", "stimulation", "inhibition", "state"}
)


class SignalKind(StrEnum):
    """What a referenced value is, which decides where it may be used (principles 5 and 6)."""

    CONSTANT = "constant"
    ACTIVITY_INPUT = "activity_input"  # network input of kind activity (operator, planner)
    SENSOR = "sensor"  # network input of kind value, or a sensing module output
    ACTIVITY = "activity"
    DERIVED = "derived"
    TARGET_RATING = "target_rating"
    ACTIVATION = "activation"  # a node's iota
    CONTROL = "control"  # an output of a behaviour, fusion or group
    ACTUATION = "actuation"  # an output of an actuation module


META_KINDS = frozenset({SignalKind.ACTIVITY, SignalKind.DERIVED, SignalKind.ACTIVITY_INPUT,
                        SignalKind.CONSTANT})
"""Kinds that may feed stimulation and inhibition (principle 5)."""


@dataclass(frozen=True)
class Ref:
    """A value one node reads.

    Attributes:
        node: qualified name of the node producing it, or None for a network input or constant.
        port: `activity`, `target_rating`, `iota`, `derived.NAME`, an output name, or for a
            network input its name; `""` for a constant.
        kind: what the value is.
        pos: where the reference is written.
        text: the reference as written.
        delay: 1 to read the value at the end of the previous cycle, else 0.
        init: the value read through a delayed edge before the first cycle.
        constant: the number, for kind CONSTANT.
        shape: the shape of the value read: `()` a scalar, `(n,)` a vector of n elements.
        index: for a reference into a vector, the element read (shape `()`) or the first
            element of the slice read (shape `(n,)`); None when the whole value is read.
    """

    node: str | None
    port: str
    kind: SignalKind
    pos: SourcePosition
    text: str
    delay: int = 0
    init: float = 0.0
    constant: float | None = None
    shape: tuple[int, ...] = ()
    index: int | None = None

    @property
    def base_key(self) -> str:
        """The key of the whole signal the reference reads from (empty for constants)."""
        if self.kind is SignalKind.CONSTANT:
            return ""
        return self.port if self.node is None else f"{self.node}.{self.port}"

    @property
    def key(self) -> str:
        """The signal key this reference reads: an element's own key for one element."""
        base = self.base_key
        if self.index is not None and not self.shape and base:
            return f"{base}[{self.index}]"
        return base

    @property
    def length(self) -> int:
        """How many numbers the reference reads."""
        return self.shape[0] if self.shape else 1

    def element_keys(self) -> tuple[str, ...]:
        """The keys of the scalars read, in order (one for a scalar)."""
        if not self.shape:
            return (self.key,)
        first = self.index or 0
        return tuple(f"{self.base_key}[{first + k}]" for k in range(self.shape[0]))

    def element(self, k: int) -> Ref:
        """A reference to element `k` of the vector this reference reads."""
        first = self.index or 0
        return Ref(self.node, self.port, self.kind, self.pos, f"{self.text}[{k}]", self.delay,
                   self.init, self.constant, (), first + k)


@dataclass(frozen=True)
class InputIR:
    """A network input: a value or an activity entering the network each cycle."""

    name: str
    kind: str  # "value" or "activity"
    unit: str | None
    range: tuple[float, float] | None
    pos: SourcePosition
    doc: str = ""
    implicit: bool = False  # the `group` input of a group file checked or run on its own
    shape: tuple[int, ...] = ()

    @property
    def columns(self) -> tuple[str, ...]:
        """The input-trace columns of this input: its name, or `NAME[k]` per element."""
        if not self.shape:
            return (self.name,)
        return tuple(f"{self.name}[{k}]" for k in range(self.shape[0]))

    @property
    def bounds(self) -> tuple[float, float] | None:
        """The range used in proofs: activity inputs are [0, 1]."""
        return (0.0, 1.0) if self.kind == "activity" else self.range


@dataclass(frozen=True)
class ParamIR:
    """A parameter with its final value (after group overrides).

    Attributes:
        key: qualified unique name: `beta_max` (network), `stop.d_stop` (behaviour),
            `safety.d_stop` (group), `safety.halt.k` (behaviour inside a group).
        name: the name as written where it is declared.
        value: the value in force.
        range: the range it may take when tuned live, or None (then it is fixed at `value`).
        pos: where its value is written (the override, if overridden).
        unit: its unit, when declared.
        element: for one element of a skill's vector param, its index (the key is then
            `NAME[k]` qualified, the name the param's); None for a scalar param.
    """

    key: str
    name: str
    value: float
    range: tuple[float, float] | None
    pos: SourcePosition
    unit: str | None = None
    element: int | None = None

    @property
    def bounds(self) -> tuple[float, float]:
        """The range used in proofs: the declared range, else the value itself."""
        return self.range if self.range is not None else (self.value, self.value)


@dataclass(frozen=True)
class ExprField:
    """A resolved, type-checked expression with its source text and position."""

    expr: Expr
    text: str
    pos: SourcePosition


@dataclass(frozen=True)
class LocalInput:
    """A behaviour's local input name bound to the value it reads."""

    name: str
    ref: Ref
    symbol: Symbol


@dataclass(frozen=True)
class StateIR:
    """Internal state of an expression behaviour; `next` is read in the following cycle."""

    name: str
    symbol: Symbol
    init: float
    next: ExprField
    range: tuple[float, float] | None
    pos: SourcePosition


@dataclass(frozen=True)
class NodeBase:
    """What every scheduled node has: a qualified name, a position, its enclosing group."""

    name: str
    pos: SourcePosition
    group: str | None  # qualified name of the enclosing group node, None at top level
    doc: str


@dataclass(frozen=True)
class BehaviourBase(NodeBase):
    """What every behaviour has: one stimulation source and any number of inhibitions."""

    stimulation: Ref
    inhibition: tuple[Ref, ...]

    @property
    def output_names(self) -> tuple[str, ...]:
        """Names of the control outputs."""
        raise NotImplementedError

    @property
    def derived_names(self) -> tuple[str, ...]:
        """Names of the derived activities."""
        return ()


@dataclass(frozen=True)
class ExpressionBehaviour(BehaviourBase):
    """A behaviour written with expressions: transfer function, rating, activity, state."""

    inputs: tuple[LocalInput, ...]
    params: tuple[ParamIR, ...]
    outputs: tuple[tuple[str, ExprField], ...]
    rating: ExprField
    activity: ExprField
    derived: tuple[tuple[str, ExprField], ...]
    state: tuple[StateIR, ...]
    symbols: tuple[tuple[str, Symbol], ...] = field(default=())  # iota, rating, activity, dt

    @property
    def output_names(self) -> tuple[str, ...]:
        """Names of the control outputs."""
        return tuple(name for name, _ in self.outputs)

    @property
    def derived_names(self) -> tuple[str, ...]:
        """Names of the derived activities."""
        return tuple(name for name, _ in self.derived)


@dataclass(frozen=True)
class SkillBehaviour(BehaviourBase):
    """A behaviour module from the library; ports, activity and rating come from its signature."""

    skill: str
    inputs: tuple[tuple[str, Ref], ...]  # in the signature's port order
    params: tuple[ParamIR, ...]  # in the signature's param order
    outputs: tuple[str, ...]
    derived: tuple[str, ...]
    sizes: tuple[tuple[str, int], ...] = ()  # the signature's sizes, in its order

    @property
    def output_names(self) -> tuple[str, ...]:
        """Names of the control outputs."""
        return self.outputs

    @property
    def derived_names(self) -> tuple[str, ...]:
        """Names of the derived activities."""
        return self.derived


@dataclass(frozen=True)
class Channel:
    """One channel of a fusion behaviour.

    Attributes:
        behaviour: qualified name of the channel's behaviour.
        activity: the activity (or derived activity) used as the channel's weight.
        rating: the behaviour's target rating.
        values: for each fused output (in the fusion's `fuse` order), the value read.
    """

    behaviour: str
    activity: Ref
    rating: Ref
    values: tuple[Ref, ...]


@dataclass(frozen=True)
class FusionBehaviour(BehaviourBase):
    """Coordinates channels by their activities (spec §2.1)."""

    mode: str  # "maximum", "weighted_average", "weighted_sum"
    channels: tuple[Channel, ...]
    fuse: tuple[str, ...]

    @property
    def output_names(self) -> tuple[str, ...]:
        """The fused outputs."""
        return self.fuse


@dataclass(frozen=True)
class GroupNode(BehaviourBase):
    """A group used as one behaviour; its members are separate nodes named `GROUP.MEMBER`.

    The node computes the group's activation from its stimulation and inhibition and takes its
    activity and target rating from the characteristic member (spec §2.2); its outputs copy the
    values its `outputs` refs name. Members declared `stimulation: group` read the group's
    stimulation source directly and carry the group's inhibitions in their own lists.
    """

    source: str  # path of the group file
    characteristic: str  # qualified name of the characteristic member
    members: tuple[str, ...]  # qualified names of direct members (behaviours and groups)
    outputs: tuple[tuple[str, Ref], ...]

    @property
    def output_names(self) -> tuple[str, ...]:
        """The group's outputs."""
        return tuple(name for name, _ in self.outputs)


@dataclass(frozen=True)
class ModuleIR(NodeBase):
    """A processing module from the library on the sensing or actuation side (no meta signals)."""

    section: str  # "sensing" or "actuation"
    skill: str
    inputs: tuple[tuple[str, Ref], ...]  # in the signature's port order
    params: tuple[ParamIR, ...]  # in the signature's param order, vector params element-wise
    outputs: tuple[str, ...]
    every: int = 1
    output_shapes: tuple[tuple[int, ...], ...] = ()  # per output, () for a scalar
    sizes: tuple[tuple[str, int], ...] = ()  # the signature's sizes, in its order

    def output_shape(self, name: str) -> tuple[int, ...]:
        """The shape of output `name`."""
        return self.output_shapes[self.outputs.index(name)] if self.output_shapes else ()

    def output_keys(self) -> tuple[str, ...]:
        """Every scalar the module writes, element by element, in port order."""
        keys: list[str] = []
        for name, shape in zip(self.outputs, self.output_shapes or ((),) * len(self.outputs),
                               strict=True):
            base = f"{self.name}.{name}"
            keys += [base] if not shape else [f"{base}[{k}]" for k in range(shape[0])]
        return tuple(keys)


Behaviour = ExpressionBehaviour | SkillBehaviour | FusionBehaviour | GroupNode
Node = ExpressionBehaviour | SkillBehaviour | FusionBehaviour | GroupNode | ModuleIR


@dataclass(frozen=True)
class OutputIR:
    """A control value leaving the network."""

    name: str
    ref: Ref
    unit: str | None
    pos: SourcePosition

    @property
    def columns(self) -> tuple[str, ...]:
        """The trace columns of this output: its name, or `NAME[k]` per element."""
        if not self.ref.shape:
            return (self.name,)
        return tuple(f"{self.name}[{k}]" for k in range(self.ref.shape[0]))


@dataclass(frozen=True)
class NetworkIR:
    """The resolved network.

    Attributes:
        name: the network identifier.
        file: path of the root file.
        sha256: sha256 of the root file's bytes, hex.
        sources: (path, sha256) of every file the network was built from, root first.
        dt: cycle period [s].
        inputs: network inputs in declaration order (the implicit `group` input last).
        params: every param, network-level first, then in node order.
        nodes: every node (modules, behaviours, group nodes and their members) in declaration
            order; a group node precedes its members.
        outputs: network outputs in declaration order.
        schedule: topological generations of node names over the non-delayed dependencies,
            each generation in declaration order; concatenated it is the evaluation order.
        doc: the network's description.
        robot: the robot file named by the network, if any.
        snapshots: the modules and skill behaviours, in node order, whose skills build maps
            or plan paths (`ib2c.library.registry.takes_snapshots`); None when not known (an
            IR made without the library at hand).
    """

    name: str
    file: str
    sha256: str
    sources: tuple[tuple[str, str], ...]
    dt: float
    inputs: tuple[InputIR, ...]
    params: tuple[ParamIR, ...]
    nodes: tuple[Node, ...]
    outputs: tuple[OutputIR, ...]
    schedule: tuple[tuple[str, ...], ...]
    doc: str = ""
    robot: str | None = None
    snapshots: tuple[str, ...] | None = None

    @property
    def order(self) -> tuple[str, ...]:
        """Node names in evaluation order."""
        return tuple(name for generation in self.schedule for name in generation)

    def node(self, name: str) -> Node:
        """The node called `name` (KeyError if none)."""
        return self._by_name[name]

    @functools.cached_property
    def memo(self) -> dict[tuple, object]:
        """What analyses derive from the network alone, kept for the next one that asks.

        The IR does not change, so a result derived from it holds for the whole check; each
        analysis keys its entries with a tuple that starts with its own name.
        """
        return {}

    @functools.cached_property
    def _by_name(self) -> dict[str, Node]:
        # Lookups come once per reference: a scan each time made a check quadratic.
        return {n.name: n for n in reversed(self.nodes)}  # reversed: the first one wins

    @property
    def behaviours(self) -> tuple[Behaviour, ...]:
        """Every behaviour-like node (not modules) in declaration order."""
        return tuple(n for n in self.nodes if not isinstance(n, ModuleIR))

    @property
    def modules(self) -> tuple[ModuleIR, ...]:
        """Sensing and actuation modules in declaration order."""
        return tuple(n for n in self.nodes if isinstance(n, ModuleIR))

    def param(self, key: str) -> ParamIR:
        """The param with qualified key `key` (KeyError if none)."""
        return self._param_by_key[key]

    @functools.cached_property
    def _param_by_key(self) -> dict[str, ParamIR]:
        return {p.key: p for p in reversed(self.params)}  # reversed: the first one wins

    def input(self, name: str) -> InputIR:
        """The network input called `name` (KeyError if none)."""
        for i in self.inputs:
            if i.name == name:
                return i
        raise KeyError(name)

    def input_columns(self) -> tuple[str, ...]:
        """Column names of an input trace: each input, a vector element by element."""
        return tuple(c for i in self.inputs for c in i.columns)

    def output_columns(self) -> tuple[str, ...]:
        """The network outputs' columns, a vector element by element."""
        return tuple(c for o in self.outputs for c in o.columns)

    def trace_columns(self) -> tuple[str, ...]:
        """Column names of an output trace (spec §5.1): cycle, outputs, then per behaviour."""
        columns = ["cycle", *self.output_columns()]
        for b in self.behaviours:
            columns += [f"{b.name}.iota", f"{b.name}.activity", f"{b.name}.target_rating"]
            columns += [f"{b.name}.derived.{d}" for d in b.derived_names]
        return tuple(columns)

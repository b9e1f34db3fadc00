"""Executable forms of the IR's nodes: each reads and writes slots of the value list.

One class per node kind; the interpreter calls `run(values, cycle)` in schedule order. The
formulas and their order are those of spec §2 and are shared with generated code through
`ib2c.library.mathfn` and `ib2c.library.fusion`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ib2c.designer.execution.monitors import Monitor
from ib2c.designer.execution.slots import Slots
from ib2c.designer.expressions.evaluate import compile_expression
from ib2c.designer.ir import (
    BehaviourBase,
    ExpressionBehaviour,
    FusionBehaviour,
    GroupNode,
    ModuleIR,
    SkillBehaviour,
)
from ib2c.library import registry
from ib2c.library.fusion import FUSION_MODES, meta_value

Evaluator = Callable[[list[float]], float]


class _Meta:
    """Activation and meta-signal bookkeeping every behaviour shares."""

    def __init__(self, node: BehaviourBase, slots: Slots, monitor: Monitor | None) -> None:
        self.name = node.name
        self.monitor = monitor
        self.stimulation = slots.of(node.stimulation)
        self.inhibition = tuple(slots.of(r) for r in node.inhibition)
        self.iota = slots.slot(f"{node.name}.iota")
        self.activity_slot = slots.slot(f"{node.name}.activity")
        self.rating_slot = slots.slot(f"{node.name}.target_rating")

    def activation(self, values: list[float]) -> float:
        inhibition = 0.0
        for slot in self.inhibition:
            v = values[slot]
            if v > inhibition:
                inhibition = v
        iota = values[self.stimulation] * (1.0 - inhibition)
        values[self.iota] = iota
        return iota

    def sanitise(self, cycle: int, name: str, value: float) -> float:
        if self.monitor is None:
            return meta_value(value)
        return self.monitor.meta(cycle, self.name, name, value)

    def finish(self, values: list[float], cycle: int, iota: float, rating: float,
               activity: float, goal_state: bool = True) -> None:
        values[self.rating_slot] = rating
        values[self.activity_slot] = activity
        if self.monitor is not None:
            self.monitor.activity(cycle, self.name, iota, activity, rating, goal_state)


class ExpressionNode(_Meta):
    """An expression behaviour."""

    def __init__(self, node: ExpressionBehaviour, slots: Slots, monitor: Monitor | None) -> None:
        super().__init__(node, slots, monitor)
        symbol_slot: dict = {}
        for local in node.inputs:
            symbol_slot[local.symbol] = slots.of(local.ref)
        for name, symbol in node.symbols:
            symbol_slot[symbol] = {"iota": self.iota, "rating": self.rating_slot,
                                   "activity": self.activity_slot, "dt": slots.slot("dt")}[name]
        for state in node.state:
            symbol_slot[state.symbol] = slots.slot(f"state:{state.symbol.key}", state.init)

        def slot_of(symbol) -> int:
            if symbol in symbol_slot:
                return symbol_slot[symbol]
            if symbol.kind == "param":
                return slots.slot(f"param:{symbol.key}")
            raise KeyError(symbol)

        self.outputs = tuple((f"{node.name}.{name}", slots.slot(f"{node.name}.{name}"),
                              compile_expression(f.expr, slot_of)) for name, f in node.outputs)
        self.rating = compile_expression(node.rating.expr, slot_of)
        self.activity = compile_expression(node.activity.expr, slot_of)
        self.derived = tuple((name, f"derived activity {name}",
                              slots.slot(f"{node.name}.derived.{name}"),
                              compile_expression(f.expr, slot_of)) for name, f in node.derived)
        self.state = tuple((symbol_slot[s.symbol], compile_expression(s.next.expr, slot_of))
                           for s in node.state)
        self.next_state = [0.0] * len(self.state)

    def run(self, values: list[float], cycle: int) -> None:
        """Evaluate the node for one cycle, reading and writing `values`."""
        iota = self.activation(values)
        for name, slot, evaluate in self.outputs:
            value = evaluate(values)
            values[slot] = value
            if self.monitor is not None:
                self.monitor.finite(cycle, self.name, name, value)
        rating = self.sanitise(cycle, "target rating", self.rating(values))
        values[self.rating_slot] = rating
        activity = self.sanitise(cycle, "activity", self.activity(values))
        self.finish(values, cycle, iota, rating, activity)
        for name, label, slot, evaluate in self.derived:
            value = self.sanitise(cycle, label, evaluate(values))
            values[slot] = value
            if self.monitor is not None:
                self.monitor.derived(cycle, self.name, name, value, activity)
        for k, (_, evaluate) in enumerate(self.state):
            self.next_state[k] = evaluate(values)
        for k, (slot, _) in enumerate(self.state):
            values[slot] = self.next_state[k]


class SkillNode(_Meta):
    """A behaviour skill from the library."""

    def __init__(self, node: SkillBehaviour, slots: Slots, monitor: Monitor | None) -> None:
        super().__init__(node, slots, monitor)
        cls = registry.lookup(node.skill)
        assert cls is not None, node.skill
        self.skill = cls(skill_params(node))
        self.input_slots = tuple(slots.of(r) for _, r in node.inputs if not r.shape)
        self.scalar_ports = tuple(k for k, (_, r) in enumerate(node.inputs) if not r.shape)
        # a vector port is a numpy array the skill reads, as for a module
        self.vector_inputs = tuple(
            (k, _span(tuple(slots.of(r.element(j)) for j in range(r.length))))
            for k, (_, r) in enumerate(node.inputs) if r.shape)
        self.inputs: list = [np.zeros(r.length) if r.shape else 0.0 for _, r in node.inputs]
        self.output_slots = tuple(slots.slot(f"{node.name}.{o}") for o in node.outputs)
        self.output_names = node.outputs
        self.outputs = [0.0] * len(node.outputs)
        self.derived_slots = tuple(slots.slot(f"{node.name}.derived.{d}") for d in node.derived)
        self.derived_names = node.derived
        self.derived_labels = tuple(f"derived activity {d}" for d in node.derived)
        self.derived = [0.0] * len(node.derived)
        self.dt = slots.slot("dt")

    def run(self, values: list[float], cycle: int) -> None:
        """Evaluate the node for one cycle, reading and writing `values`."""
        iota = self.activation(values)
        inputs = self.inputs
        for k, slot in zip(self.scalar_ports, self.input_slots, strict=True):
            inputs[k] = values[slot]
        for k, span in self.vector_inputs:
            inputs[k][:] = values[span] if isinstance(span, slice) else [values[s] for s in span]
        dt = values[self.dt]
        self.skill.transfer(inputs, iota, dt, self.outputs)
        for k, slot in enumerate(self.output_slots):
            values[slot] = self.outputs[k]
            if self.monitor is not None:
                self.monitor.finite(cycle, self.name, self.output_names[k], self.outputs[k])
        rating = self.sanitise(cycle, "target rating", self.skill.target_rating(inputs))
        values[self.rating_slot] = rating
        activity = self.sanitise(cycle, "activity", self.skill.activity(inputs, iota, rating))
        self.finish(values, cycle, iota, rating, activity)
        if self.derived_slots:
            self.skill.derived(inputs, iota, rating, activity, self.derived)
            for k, slot in enumerate(self.derived_slots):
                value = self.sanitise(cycle, self.derived_labels[k], self.derived[k])
                values[slot] = value
                if self.monitor is not None:
                    self.monitor.derived(cycle, self.name, self.derived_names[k], value, activity)
        self.skill.commit(inputs, iota, dt)


class FusionNode(_Meta):
    """A fusion behaviour."""

    def __init__(self, node: FusionBehaviour, slots: Slots, monitor: Monitor | None) -> None:
        super().__init__(node, slots, monitor)
        self.fuse = FUSION_MODES[node.mode]
        self.n = len(node.fuse)
        self.activity_slots = tuple(slots.of(c.activity) for c in node.channels)
        self.rating_slots = tuple(slots.of(c.rating) for c in node.channels)
        self.value_slots = tuple(slots.of(v) for c in node.channels for v in c.values)
        self.output_slots = tuple(slots.slot(f"{node.name}.{f}") for f in node.fuse)
        self.activities = [0.0] * len(node.channels)
        self.ratings = [0.0] * len(node.channels)
        self.values = [0.0] * len(self.value_slots)
        self.out = [0.0] * (2 + self.n)

    def run(self, values: list[float], cycle: int) -> None:
        """Evaluate the node for one cycle, reading and writing `values`."""
        iota = self.activation(values)
        for k, slot in enumerate(self.activity_slots):
            self.activities[k] = values[slot]
        for k, slot in enumerate(self.rating_slots):
            self.ratings[k] = values[slot]
        for k, slot in enumerate(self.value_slots):
            self.values[k] = values[slot]
        out = self.out
        self.fuse(self.activities, self.ratings, self.values, self.n, iota, out)
        for j, slot in enumerate(self.output_slots):
            values[slot] = out[2 + j]
        rating = self.sanitise(cycle, "target rating", out[1])
        activity = self.sanitise(cycle, "activity", out[0])
        self.finish(values, cycle, iota, rating, activity, goal_state=False)


class GroupActivation(_Meta):
    """A group node: its activation, and the characteristic member's activity and rating."""

    def __init__(self, node: GroupNode, slots: Slots, monitor: Monitor | None) -> None:
        super().__init__(node, slots, monitor)
        self.member_activity = slots.slot(f"{node.characteristic}.activity")
        self.member_rating = slots.slot(f"{node.characteristic}.target_rating")
        self.copies = tuple((slots.of(ref), slots.slot(f"{node.name}.{name}"))
                            for name, ref in node.outputs)

    def run(self, values: list[float], cycle: int) -> None:
        """Evaluate the node for one cycle, reading and writing `values`."""
        iota = self.activation(values)
        for source, target in self.copies:
            values[target] = values[source]
        self.finish(values, cycle, iota, values[self.member_rating], values[self.member_activity],
                    goal_state=False)


def skill_params(node: ModuleIR | SkillBehaviour) -> dict:
    """The constructor params of a skill's Python class.

    Scalar params are floats, vector params lists (one entry per element, in order), sizes ints.
    """
    params: dict = {}
    for p in node.params:
        if p.element is None:
            params[p.name] = p.value
        else:
            params.setdefault(p.name, []).append(p.value)
    params.update(dict(node.sizes))
    return params


class ModuleNode:
    """A sensing or actuation module, run every `every` cycles; outputs hold in between.

    A scalar port is a float; a vector port a numpy array the module reads, or fills in place.
    """

    def __init__(self, node: ModuleIR, slots: Slots, monitor: Monitor | None) -> None:
        cls = registry.lookup(node.skill)
        assert cls is not None, node.skill
        self.name = node.name
        self.module = cls(skill_params(node))
        self.every = node.every
        self.scalar_inputs: list[tuple[int, int]] = []  # (port, slot)
        # (port, slots): a slice when the slots are consecutive, else the slots one by one
        self.vector_inputs: list[tuple[int, slice | tuple[int, ...]]] = []
        self.inputs: list = []
        for k, (_, ref) in enumerate(node.inputs):
            if ref.shape:
                self.vector_inputs.append((k, _span(tuple(slots.of(ref.element(j))
                                                          for j in range(ref.length)))))
                self.inputs.append(np.zeros(ref.length))
            else:
                self.scalar_inputs.append((k, slots.of(ref)))
                self.inputs.append(0.0)
        self.scalar_outputs: list[tuple[int, int]] = []
        self.vector_outputs: list[tuple[int, slice | tuple[int, ...]]] = []
        self.outputs: list = []
        shapes = node.output_shapes or ((),) * len(node.outputs)
        for k, (name, shape) in enumerate(zip(node.outputs, shapes, strict=True)):
            if shape:
                self.vector_outputs.append((k, _span(tuple(
                    slots.slot(f"{node.name}.{name}[{j}]") for j in range(shape[0])))))
                self.outputs.append(np.zeros(shape[0]))
            else:
                self.scalar_outputs.append((k, slots.slot(f"{node.name}.{name}")))
                self.outputs.append(0.0)
        self.dt = slots.slot("dt")

    def run(self, values: list[float], cycle: int) -> None:
        """Evaluate the node for one cycle, reading and writing `values`."""
        if cycle % self.every:
            return
        inputs, outputs = self.inputs, self.outputs
        for k, slot in self.scalar_inputs:
            inputs[k] = values[slot]
        for k, span in self.vector_inputs:
            inputs[k][:] = values[span] if isinstance(span, slice) else [values[s] for s in span]
        self.module.step(inputs, values[self.dt] * self.every, outputs)
        for k, slot in self.scalar_outputs:
            values[slot] = float(outputs[k])
        for k, span in self.vector_outputs:
            if isinstance(span, slice):
                values[span] = outputs[k].tolist()
            else:
                for slot, value in zip(span, outputs[k].tolist(), strict=True):
                    values[slot] = value


def _span(slots: tuple[int, ...]) -> slice | tuple[int, ...]:
    """A slice when the slots are consecutive (copies are one operation), else the slots."""
    if slots and all(b == a + 1 for a, b in zip(slots, slots[1:], strict=False)):
        return slice(slots[0], slots[-1] + 1)
    return slots


def executable(node, slots: Slots, monitor: Monitor | None):
    """The executable form of an IR node."""
    kinds = {ExpressionBehaviour: ExpressionNode, SkillBehaviour: SkillNode,
             FusionBehaviour: FusionNode, GroupNode: GroupActivation, ModuleIR: ModuleNode}
    return kinds[type(node)](node, slots, monitor)

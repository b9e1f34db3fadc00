"""The reference interpreter: runs a `NetworkIR` cycle by cycle with the semantics of spec §2.

It is the semantic oracle for generated code. Each cycle: write the network inputs (activity
inputs guarded to [0, 1]), run every node once in schedule order, refresh the delayed values,
read the outputs. A vector input or output is its elements in order: `step_values` takes every
input element flat, in `input_columns` order; `step` takes a sequence for a vector input and
gives a list for a vector output.

>>> from ib2c.designer.resolve import build
>>> net = Interpreter(build("tests/fixtures/turn_and_stop.yaml").ir)
>>> out = net.step({"bearing": 0.4, "distance": 4.0, "go": 1.0})
>>> out["v"], out["rot"]
(0.4, 0.25)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from ib2c.designer.execution.errors import CycleError
from ib2c.designer.execution.monitors import Monitor
from ib2c.designer.execution.nodes import ModuleNode, executable
from ib2c.designer.execution.slots import Slots
from ib2c.designer.ir import NetworkIR

__all__ = ["CycleError", "Interpreter"]


class Interpreter:
    """Executes a network; `step` maps input values to output values.

    Args:
        ir: the resolved network.
        monitor: receives principle and range violations; None switches the checks off
            (meta values are still guarded).
    """

    def __init__(self, ir: NetworkIR, monitor: Monitor | None = None) -> None:
        self.ir = ir
        self.monitor = monitor
        slots = Slots()
        slots.slot("dt", ir.dt)
        for param in ir.params:
            slots.slot(f"param:{param.key}", param.value)
        self.input_names = tuple(i.name for i in ir.inputs)
        self.input_columns = ir.input_columns()
        self.input_shapes = tuple(i.shape for i in ir.inputs)
        self.input_slots = tuple(slots.slot(column) for column in self.input_columns)
        self.activity_inputs = tuple(self.input_columns.index(i.name) for i in ir.inputs
                                     if i.kind == "activity")
        self.steps = [executable(ir.node(name), slots, monitor) for name in ir.order]
        self.output_names = tuple(o.name for o in ir.outputs)
        self.output_slots = tuple(tuple(slots.of(o.ref.element(k)) for k in range(o.ref.length))
                                  if o.ref.shape else slots.of(o.ref) for o in ir.outputs)
        output_columns = dict(zip(ir.output_columns(), (
            slot for o, at in zip(ir.outputs, self.output_slots, strict=True)
            for slot in (at if o.ref.shape else (at,))), strict=True))
        self.columns = ir.trace_columns()[1:]
        self.column_slots = tuple(output_columns[c] if c in output_columns else slots.slot(c)
                                  for c in self.columns)
        self.slots = slots
        self.wired_stimulation: dict[str, int] = {}  # slots of forced behaviours' sources
        self.values: list[float] = []
        self.cycle = 0
        self.reset()

    def reset(self) -> None:
        """Back to the state before the first cycle (params keep their current values)."""
        params = {k: self.values[i] for k, i in self.slots.index.items()
                  if k.startswith("param:")} if self.values else {}
        self.values = list(self.slots.initial)
        for key, value in params.items():
            self.values[self.slots.index[key]] = value
        for target in self._skills():
            target.reset()
        if self.monitor is not None:
            self.monitor.reset()
        self.cycle = 0

    @property
    def params(self) -> dict[str, float]:
        """Current values of every param by qualified key (live-tunable with `set_param`)."""
        return {p.key: self.values[self.slots.index[f"param:{p.key}"]] for p in self.ir.params}

    def set_param(self, key: str, value: float) -> None:
        """Change a param between cycles; KeyError if there is none called `key`.

        An element of a skill's vector param is keyed `NODE.NAME[k]`.
        """
        param = self.ir.param(key)
        self.values[self.slots.index[f"param:{key}"]] = float(value)
        owner = key[:len(key) - len(param.name)
                    - (0 if param.element is None else len(f"[{param.element}]")) - 1]
        for step in self.steps:
            target = _skill_of(step)
            if target is None or step.name != owner:
                continue
            if param.element is None:
                target.params[param.name] = float(value)
            else:
                target.params[param.name][param.element] = float(value)

    def force_stimulation(self, behaviour: str, value: float | None) -> None:
        """From the next cycle on, stimulate a behaviour with `value` instead of its source.

        finstruct's stimulation modes: enabled (1.0), disabled (0.0) and auto (None: the
        wired source again). KeyError if there is no behaviour called `behaviour`.
        """
        step = next((s for s in self.steps if s.name == behaviour and hasattr(s, "stimulation")),
                    None)
        if step is None:
            raise KeyError(behaviour)
        wired = self.wired_stimulation.setdefault(behaviour, step.stimulation)
        if value is None:
            step.stimulation = wired
            return
        # a constant's slot is never written, so a new one only needs its value
        slot = self.slots.slot(f"const:{float(value)!r}", float(value))
        if slot == len(self.values):
            self.values.append(float(value))
        step.stimulation = slot

    def map_images(self) -> dict:
        """The current map of every module that builds one (`map_image()`), by module name."""
        return {step.name: step.module.map_image() for step in self.steps
                if isinstance(step, ModuleNode) and hasattr(step.module, "map_image")}

    def plans(self) -> dict:
        """The current plan of every module that plans a path (`plan_points()`), by name."""
        return {step.name: step.module.plan_points() for step in self.steps
                if isinstance(step, ModuleNode) and hasattr(step.module, "plan_points")}

    def _skills(self) -> list:
        return [t for t in (_skill_of(step) for step in self.steps) if t is not None]

    def run_only(self, names: set[str]) -> None:
        """From the next cycle on, run only the nodes named, in schedule order.

        For callers that read only some signals (the design checks' sampling): when `names`
        holds every node any of them reads, delayed or not (`schedule.read_closure`), their
        values are those of a run of the whole network; the others' values go stale.
        """
        self.steps = [step for step in self.steps if step.name in names]

    def step_values(self, inputs: Sequence[float]) -> None:
        """Run one cycle with inputs in `input_names` order (the fast path)."""
        values = self.values
        cycle = self.cycle
        for slot, value in zip(self.input_slots, inputs, strict=True):
            values[slot] = value
        for k in self.activity_inputs:
            slot = self.input_slots[k]
            v = values[slot]
            if not 0.0 <= v <= 1.0:
                if self.monitor is not None:
                    self.monitor.meta(cycle, self.input_names[k], "activity input", v)
                values[slot] = 0.0
        k = 0
        try:
            for k, step in enumerate(self.steps):  # noqa: B007 - k names the failing node
                step.run(values, cycle)
        except Exception as exc:
            raise CycleError(cycle, self.steps[k].name, exc) from exc
        for source, delayed in self.slots.delays:
            values[delayed] = values[source]
        self.cycle = cycle + 1

    def step(self, inputs: Mapping[str, float | Sequence[float]]) -> dict:
        """Run one cycle; KeyError names a missing input, ValueError a vector's wrong length."""
        self.step_values(flatten_inputs(self.input_names, self.input_shapes, inputs))
        return self.outputs

    @property
    def outputs(self) -> dict:
        """The network outputs of the last cycle (a list of floats for a vector output)."""
        values = self.values
        result: dict = {}
        for name, slots in zip(self.output_names, self.output_slots, strict=True):
            result[name] = [values[k] for k in slots] if isinstance(slots, tuple) \
                else values[slots]
        return result

    def signal(self, key: str) -> float:
        """Any signal of the last cycle by key, e.g. `stop.activity`."""
        return self.values[self.slots.index[key]]

    @property
    def signals(self) -> dict[str, dict[str, float]]:
        """ι, a, r and derived activities of every behaviour after the last cycle."""
        result: dict[str, dict[str, float]] = {}
        for b in self.ir.behaviours:
            entry = {m: self.signal(f"{b.name}.{m}") for m in ("iota", "activity",
                                                                "target_rating")}
            for d in b.derived_names:
                entry[f"derived.{d}"] = self.signal(f"{b.name}.derived.{d}")
            result[b.name] = entry
        return result

    def row(self) -> list[float]:
        """The last cycle's trace row (spec §5.1) without the cycle column."""
        values = self.values
        return [values[s] for s in self.column_slots]


def flatten_inputs(names: Sequence[str], shapes: Sequence[tuple[int, ...]],
                   inputs: Mapping[str, float | Sequence[float]]) -> list[float]:
    """Input values by name → the flat list `step_values` takes (vectors element by element).

    >>> flatten_inputs(("a", "v"), ((), (2,)), {"a": 1, "v": [2.0, 3.0]})
    [1.0, 2.0, 3.0]
    """
    flat: list[float] = []
    for name, shape in zip(names, shapes, strict=True):
        value = inputs[name]
        if not shape:
            flat.append(float(value))  # type: ignore[arg-type]
            continue
        elements = [float(v) for v in value]  # type: ignore[union-attr]
        if len(elements) != shape[0]:
            raise ValueError(f"input `{name}` has {shape[0]} elements, got {len(elements)}")
        flat += elements
    return flat


def _skill_of(step):
    if isinstance(step, ModuleNode):
        return step.module
    return getattr(step, "skill", None)

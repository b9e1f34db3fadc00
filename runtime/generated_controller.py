"""The generated Python controller of a network, run in the simulation loop.

`GeneratedController(ir)` renders the network's Python controller (`ib2c.codegen`), loads it
as a module without writing a file, and offers what `ib2c.runtime.simulation.Simulation` asks
of a controller, as the reference interpreter does: `input_names`, `input_shapes`,
`output_names`, `reset`, `set_param`, `step_values`, `outputs`, `row`, `signal` (any signal of
the last cycle, for the pose estimates), `map_images` and `plans`. Its trace equals the
interpreter's (the generated code evaluates the same formulas in the same order), only faster.
"""

from __future__ import annotations

import types
from typing import Any

from ib2c.codegen.naming import Namer, python_file_base
from ib2c.codegen.plan import build_plan
from ib2c.codegen.writer import render
from ib2c.designer.ir import ModuleIR, NetworkIR, SkillBehaviour


class GeneratedController:
    """The generated Python controller of `ir`, shaped like the interpreter.

    Args:
        ir: the network.
    """

    def __init__(self, ir: NetworkIR) -> None:
        (source,) = render(ir, "python").values()
        name = f"ib2c_generated_{python_file_base(ir.name)}"
        module = types.ModuleType(name)
        # The controller's own generated source, rendered just now from the checked network.
        exec(compile(source, f"<{name}>", "exec"), module.__dict__)  # noqa: S102
        self.controller: Any = module.Controller()
        self.input_names = tuple(i.name for i in ir.inputs)
        self.input_shapes = tuple(module.INPUT_SHAPES)
        self.output_names = tuple(module.OUTPUT_NAMES)
        plan = build_plan(ir, Namer())
        self.locals = {key: (read.ident, read.index) for key, read in plan.by_key.items()}
        # Skill objects are numbered in schedule order over modules and behaviour skills.
        owners = [n for n in ir.order if isinstance(ir.node(n), ModuleIR | SkillBehaviour)]
        self.skills = {n: getattr(self.controller, f"_skill{k}") for k, n in enumerate(owners)}
        self.frame: dict[str, Any] = {}
        self.frame_cycle = -1

    def reset(self) -> None:
        """Back to the state before the first cycle."""
        self.controller.reset()
        self.frame_cycle = -1

    def set_param(self, key: str, value: float) -> None:
        """Change a param between cycles; KeyError if there is none called `key`."""
        self.controller.set_param(key, value)

    def step_values(self, inputs: list[float]) -> None:
        """Run one cycle with inputs in input-column order (vectors element by element)."""
        self.controller.step_values(inputs)

    @property
    def outputs(self) -> dict:
        """The network outputs of the last cycle."""
        return self.controller.outputs

    def row(self) -> list[float]:
        """The last cycle's trace row without the cycle column."""
        return self.controller.row()

    def signal(self, key: str) -> float:
        """Any signal of the last cycle by key, e.g. `pose.x`: a local of the cycle loop."""
        if self.frame_cycle != self.controller.cycle:
            # One snapshot of the loop's locals per cycle, however many signals are read.
            self.frame = self.controller._cycles.gi_frame.f_locals
            self.frame_cycle = self.controller.cycle
        ident, index = self.locals[key]
        value = self.frame[ident]
        return value if index is None else value[index]

    def map_images(self) -> dict:
        """The current map of every module that builds one, by module name."""
        return {name: skill.map_image() for name, skill in self.skills.items()
                if hasattr(skill, "map_image")}

    def plans(self) -> dict:
        """The current plan of every module that plans a path, by module name."""
        return {name: skill.plan_points() for name, skill in self.skills.items()
                if hasattr(skill, "plan_points")}

"""Shared helpers of the tests of the chapter 8 idiom rungs (examples 10-14).

A rung runs in the pymunk simulation under the reference interpreter; `cpp_replay_mismatches`
feeds the inputs that run recorded to the rung's compiled C++ controller and lists where its
trace leaves the interpreter's. Columns of a trace are found by name (spec §5.1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.ir import NetworkIR
from ib2c.designer.robot_description import RobotSpec, load_robot
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.simulation import Simulation, SimulationResult
from ib2c.runtime.world_description import WorldSpec, load_world
from tests.test_codegen_support import ROOT, CppController, close, load_ir

EXAMPLES = ROOT / "examples"


@dataclass
class Run:
    """One simulated run of a rung.

    Attributes:
        ir: the network.
        robot: the robot it drove.
        world: the world it drove in.
        result: what the run recorded.
    """

    ir: NetworkIR
    robot: RobotSpec
    world: WorldSpec
    result: SimulationResult

    def column(self, name: str) -> np.ndarray:
        """One trace column (`v`, `B.activity`, …) over the run's cycles."""
        index = self.ir.trace_columns().index(name) - 1  # the rows carry no cycle column
        return np.array([row[index] for row in self.result.trace])

    def input(self, name: str) -> np.ndarray:
        """One input column over the run's cycles."""
        index = self.result.input_columns.index(name)
        return np.array([row[index] for row in self.result.inputs])

    def param(self, key: str) -> float:
        """The value of the param with the qualified key `key` (`stop.d_stop`)."""
        return next(p.value for p in self.ir.params if p.key == key)

    @property
    def pose(self) -> np.ndarray:
        """(cycles, 4) time [s], x [m], y [m], heading [rad] at each cycle's readings."""
        return np.array(self.result.pose)


def simulate(rung: str, robot: str, world: str, seconds: float,
             start: tuple[float, float, float] | None = None,
             until_goals: bool = False) -> Run:
    """Run `examples/RUNG/network.yaml` on `robot` in `world` (paths below `examples/`)."""
    ir = load_ir(EXAMPLES / rung / "network.yaml")
    robot_spec = load_robot(EXAMPLES / robot)
    world_spec = load_world(EXAMPLES / world)
    sim = Simulation(Interpreter(ir), make_backend("pymunk", robot_spec, world_spec, ir.dt),
                     trace_columns=ir.trace_columns(), network=ir.name)
    result = sim.run(seconds, seed=1, start=start, stop_when_done=until_goals)
    return Run(ir, robot_spec, world_spec, result)


def cpp_replay_mismatches(run: Run) -> list[tuple[int, str, float, float]]:
    """(cycle, column, interpreter, C++) wherever the compiled controller's trace differs.

    The C++ controller is stepped with the inputs the interpreter saw; values agree within
    1e-12, relative beyond magnitude 1 (the bound of the differential tests).
    """
    cpp = CppController(run.ir)
    columns = run.ir.trace_columns()[1:]
    mismatches = []
    try:
        for cycle, (values, expected) in enumerate(zip(run.result.inputs, run.result.trace,
                                                       strict=True)):
            cpp.step_values(values)
            mismatches += [(cycle, column, a, b) for column, a, b in
                           zip(columns, expected, cpp.row(), strict=True) if not close(a, b)]
    finally:
        cpp.close()
    return mismatches

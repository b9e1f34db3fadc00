"""What the tests of the vehicle rungs 16–18 share: a run, the obstacles' outline, the C++ trace.

Each rung is run with the reference interpreter on one backend; the judgement of a run reads
the world file (its walls, boxes, cylinders and goals) and the robot file (its body), never the
network's own readings.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ib2c.cli.main import main
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.resolve import build
from ib2c.designer.robot_description import load_robot
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.simulation import Simulation, SimulationResult
from ib2c.runtime.world_description import load_world

ROOT = Path(__file__).resolve().parent.parent
CONTROLLER_CACHE = ROOT / ".build" / "controller-cache"  # kept between runs (test_sim_compiled)
TRACE_FILES = ("trace.mcap", "trace.csv", "inputs.csv", "trajectory.csv")
OUTLINE_STEP = 0.01  # spacing of the sampled obstacle outlines [m]


def run(network: str, robot: str, world: str, backend: str, seconds: float
        ) -> SimulationResult:
    """The rung's run of `seconds` on `backend`, seed 1, with the interpreter."""
    ir = build(network).ir
    assert ir is not None
    sim = Simulation(Interpreter(ir), make_backend(backend, load_robot(robot),
                                                   load_world(world), ir.dt),
                     trace_columns=ir.trace_columns(), network=ir.name)
    return sim.run(seconds, seed=1)


def poses(result: SimulationResult) -> np.ndarray:
    """(n, 4) rows of time [s], x [m], y [m], heading [rad] of the kinematic centre."""
    return np.array(result.pose)


def obstacle_outline(world: str) -> np.ndarray:
    """Points every OUTLINE_STEP along the outline of every wall, box and cylinder [m]."""
    geometry = load_world(world).geometry()
    points = []
    for polygon in geometry.polygons:
        corners = np.asarray(polygon, dtype=float)
        for start, end in zip(corners, np.roll(corners, -1, axis=0), strict=True):
            count = max(int(np.ceil(np.hypot(*(end - start)) / OUTLINE_STEP)), 1)
            points.append(start + np.linspace(0.0, 1.0, count, endpoint=False)[:, None]
                          * (end - start))
    for x, y, radius in geometry.circles:
        count = max(int(np.ceil(2.0 * np.pi * radius / OUTLINE_STEP)), 8)
        angles = np.linspace(0.0, 2.0 * np.pi, count, endpoint=False)
        points.append(np.column_stack([x + radius * np.cos(angles),
                                       y + radius * np.sin(angles)]))
    return np.vstack(points)


def compiled_trace_differences(tmp_path: Path, network: str, world: str, seconds: float
                               ) -> list[str]:
    """The files of `ib2c sim` in which the C++ controller's run differs from the interpreter's."""
    args = ["sim", network, "--world", world, "--seconds", f"{seconds:g}", "--no-plots"]
    for controller in ("interpreter", "cpp"):
        assert main([*args, "--controller", controller, "-o", str(tmp_path / controller)]) == 0
    return [name for name in TRACE_FILES
            if (tmp_path / "interpreter" / name).read_bytes()
            != (tmp_path / "cpp" / name).read_bytes()]

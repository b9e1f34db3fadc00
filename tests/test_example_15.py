"""Example 15: a deadlock between two pillars, detected from behaviour signals and escaped.

What the robot can and cannot do is judged from the world (the pillars' gap against the body's
diameter, the goal and its tolerance) and the simulator's true pose, not from the network's own
readings; the moment the supervisor fires is read from its target rating in the trace.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.designer.check import check_network
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.ir import SkillBehaviour
from ib2c.designer.resolve import build
from ib2c.designer.robot_description import load_robot
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.simulation import Simulation
from ib2c.runtime.world_description import load_world
from tests.cpp_support import have_compiler
from tests.test_codegen_support import CppController, close

NETWORK = "examples/15_supervision/network.yaml"
ROBOT = "examples/15_supervision/robot.yaml"
WORLD = "examples/worlds/twin_pillars.yaml"
STANDING = 0.01  # [m] a robot that moves less than this over a stretch stands still


def _detector() -> SkillBehaviour:
    ir = build(NETWORK).ir
    return next(n for n in ir.nodes if isinstance(n, SkillBehaviour)
                and n.skill == "behaviour.deadlock_detection")


def run(seconds: float, react: float):
    ir = build(NETWORK).ir
    controller = Interpreter(ir)
    controller.set_param("react", react)
    sim = Simulation(controller, make_backend("pymunk", load_robot(ROBOT), load_world(WORLD),
                                              ir.dt),
                     trace_columns=ir.trace_columns(), network=ir.name)
    return sim.run(seconds, seed=1, stop_when_done=True)


def _column(result, name: str) -> np.ndarray:
    return np.array([row[result.trace_columns.index(name) - 1] for row in result.trace])


@pytest.fixture(scope="module")
def supervised():
    return run(45.0, 1.0)


@pytest.fixture(scope="module")
def watched_only():
    return run(30.0, 0.0)


def test_network_checks_clean_and_the_trap_is_too_narrow():
    result = check_network(NETWORK)
    assert result.ir is not None and result.diagnostics == []
    world, robot = load_world(WORLD), load_robot(ROBOT)
    first, second = world.cylinders
    gap = math.dist(first.center, second.center) - first.radius - second.radius
    assert gap < 2 * robot.body.radius  # the robot cannot pass between the pillars
    # the pillars lie symmetric about the line from the start to the goal
    start, goal = world.start, world.goals[0]
    assert start[1] == goal[1] == 0.5 * (first.center[1] + second.center[1])


def _pillar_x() -> tuple[float, float]:
    """The pillars' near and far x [m]."""
    pillar = load_world(WORLD).cylinders[0]
    return pillar.center[0] - pillar.radius, pillar.center[0] + pillar.radius


def test_without_the_reaction_the_robot_stays_stuck_before_the_pillars(watched_only):
    pose = np.array(watched_only.pose)
    near, _ = _pillar_x()
    assert watched_only.goals_reached == 0 and watched_only.collisions == 0
    assert pose[:, 1].max() < near  # never got past the pillars' near side
    last = pose[:, 0] >= pose[-1, 0] - 10.0
    assert np.ptp(pose[last, 1]) < STANDING and np.ptp(pose[last, 2]) < STANDING
    # the detector saw the deadlock all the same: its rating reached 1
    assert _column(watched_only, "deadlock.target_rating").max() == 1.0
    assert _column(watched_only, "detour.activity").max() == 0.0


def test_the_supervisor_fires_after_standing_and_the_robot_reaches_the_goal(supervised):
    detector = _detector()
    detection = next(p.value for p in detector.params if p.name == "detection_time")
    pose = np.array(supervised.pose)
    rating = _column(supervised, "deadlock.target_rating")
    fired = int(np.argmax(rating == 1.0))
    assert rating[fired] == 1.0
    time = pose[fired, 0]
    before = (pose[:, 0] >= time - detection) & (pose[:, 0] <= time)
    assert np.ptp(pose[before, 1]) < STANDING and np.ptp(pose[before, 2]) < STANDING
    assert _column(supervised, "detour.activity")[fired + 1:].max() > 0.9
    # out of the trap: round a pillar and on to the goal, within the world's tolerance
    _, far = _pillar_x()
    world = load_world(WORLD)
    assert supervised.collisions == 0
    assert pose[:, 1].max() > far
    assert supervised.goals_reached == len(world.goals)
    final = (pose[-1, 1], pose[-1, 2])
    # the last recorded pose is the one before the last command: within one cycle's travel
    assert math.dist(final, world.goals[0]) <= world.goal_tolerance + 0.01


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_generated_cpp_reproduces_the_interpreters_trace(supervised):
    """The run's recorded inputs replayed through the interpreter and the compiled C++."""
    ir = build(NETWORK).ir
    interpreter, cpp = Interpreter(ir), CppController(ir)
    columns = ir.trace_columns()[1:]
    try:
        for cycle, values in enumerate(supervised.inputs):
            interpreter.step_values(list(values))
            cpp.step_values(list(values))
            expected = interpreter.row()
            assert expected == pytest.approx(supervised.trace[cycle], nan_ok=True)
            for column, a, b in zip(columns, expected, cpp.row(), strict=True):
                assert close(a, b), (cycle, column, a, b)
    finally:
        cpp.close()

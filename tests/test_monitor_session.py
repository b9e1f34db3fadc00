"""The live monitor's loop side without a browser: coalescing, commands, refusals, breakpoints."""

from __future__ import annotations

import threading

import pytest

from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.resolve import build
from ib2c.designer.robot_description import load_robot
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.monitor_session import CommandRefused, MonitorSession
from ib2c.runtime.simulation import Simulation
from ib2c.runtime.world_description import load_world

NETWORK = "tests/networks/monitor/tunable_cruise.yaml"
ROBOT = "examples/01_turn_and_stop/robot.yaml"
WORLD = "examples/worlds/corridor.yaml"


def simulate(seconds, session_of=None):
    """Run the tunable network; `session_of(ir, controller)` makes the observer."""
    ir = build(NETWORK).ir
    controller = Interpreter(ir)
    backend = make_backend("pymunk", load_robot(ROBOT), load_world(WORLD), ir.dt)
    session = session_of(ir, controller) if session_of else None
    try:
        simulation = Simulation(controller, backend, trace_columns=ir.trace_columns(),
                                network=ir.name)
        return simulation.run(seconds, on_cycle=session), session
    finally:
        backend.close()


class StepClock:
    """A wall clock that advances by `step` seconds at every read."""

    def __init__(self, step):
        self.now, self.step = 0.0, step

    def __call__(self):
        self.now += self.step
        return self.now


def test_frames_are_coalesced_to_the_display_rate_and_carry_the_trace():
    # 1 ms of wall time per cycle and 25 frames a second: one frame every 40 cycles
    published = []
    result, session = simulate(2.0, lambda ir, c: MonitorSession(
        ir, c, publish=published.append, clock=StepClock(0.001)))
    frames = [m for m in published if m["type"] == "frame"]
    assert [f["cycle"] for f in frames] == list(range(0, 100, 40))
    column = result.trace_columns.index("cruise.activity") - 1
    k = session.behaviours.index("cruise")
    for frame in frames:
        assert frame["meta"][k][1] == result.trace[frame["cycle"]][column]
    assert session.frames() == frames


def test_a_param_outside_its_declared_range_or_without_one_is_refused():
    ir = build(NETWORK).ir
    session = MonitorSession(ir, Interpreter(ir))
    with pytest.raises(CommandRefused, match=r"outside its declared range \[0.1, 0.5\]"):
        session.submit({"command": "param", "key": "v_cruise", "value": 0.6})
    with pytest.raises(CommandRefused, match="declares no range"):
        session.submit({"command": "param", "key": "beta_max", "value": 0.5})
    with pytest.raises(CommandRefused, match="mode `sometimes`"):
        session.submit({"command": "stimulation", "behaviour": "cruise", "mode": "sometimes"})
    session.submit({"command": "param", "key": "v_cruise", "value": 0.5})  # the bound itself


def test_commands_change_the_controller_between_cycles():
    ir = build(NETWORK).ir
    columns = ir.trace_columns()[1:]
    v, cruise = columns.index("v"), columns.index("cruise.activity")

    def tuned(ir, controller):
        session = MonitorSession(ir, controller)
        session.submit({"command": "param", "key": "v_cruise", "value": 0.2})
        session.submit({"command": "stimulation", "behaviour": "turn_to_target",
                        "mode": "disabled"})
        return session

    result, session = simulate(1.0, tuned)
    reference, _ = simulate(1.0)
    # applied after cycle 0: from cycle 1 on the cruising speed is the tuned one
    assert reference.trace[5][v] == 0.4 and reference.trace[5][cruise] > 0
    assert all(row[v] == 0.2 for row in result.trace[1:] if row[cruise] == 1.0)
    turn = columns.index("turn_to_target.activity")
    assert all(row[turn] == 0.0 for row in result.trace[1:])
    assert session.status()["modes"]["turn_to_target"] == "disabled"
    assert session.controller.params["v_cruise"] == 0.2


def test_step_runs_one_cycle_and_a_breakpoint_pauses_where_a_behaviour_becomes_active():
    reference, _ = simulate(8.0)
    columns = reference.trace_columns[1:]
    # the first behaviour that is inactive in the first two cycles and active later
    name, first_active = next(
        (c[:-len(".activity")], k) for c in columns if c.endswith(".activity")
        for k in [next((k for k, row in enumerate(reference.trace)
                        if row[columns.index(c)] > 0.0), 0)] if k > 1)
    sessions = []

    def paused(ir, controller):
        sessions.append(MonitorSession(ir, controller, paused=True))
        return sessions[0]

    runner = threading.Thread(target=simulate, args=(8.0, paused), daemon=True)
    runner.start()
    while not sessions or sessions[0].cycle < 0:
        threading.Event().wait(0.01)
    session = sessions[0]
    session.submit({"command": "breakpoint", "behaviour": name, "on": True})
    session.submit({"command": "step"})
    _wait(lambda: session.cycle == 1 and session.paused)
    session.submit({"command": "resume"})
    _wait(lambda: session.stopped_at == name)
    assert session.cycle == first_active and session.paused
    session.close()
    runner.join(30)
    assert not runner.is_alive()


def _wait(condition, timeout=30.0):
    done = threading.Event()
    for _ in range(int(timeout / 0.01)):
        if condition():
            return
        done.wait(0.01)
    raise AssertionError("condition not met in time")


def test_a_robot_on_hardware_is_not_paused():
    ir = build(NETWORK).ir
    session = MonitorSession(ir, Interpreter(ir), paused=True, pausable=False)
    assert not session.paused and session.status()["pausable"] is False
    for command in ({"command": "pause"}, {"command": "step"},
                    {"command": "breakpoint", "behaviour": "stop", "on": True}):
        with pytest.raises(CommandRefused, match="not paused"):
            session.submit(command)
    session.submit({"command": "stimulation", "behaviour": "cruise", "mode": "enabled"})

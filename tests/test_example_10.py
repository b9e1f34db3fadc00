"""Example 10: state-based arbitration switches from the outbound to the inbound leg.

The moment of the switch is derived from the world (its goal) and the network's `arrive`
param against the simulator's true pose, not from a recorded run.
"""

import numpy as np
import pytest

from tests.idiom_runs import cpp_replay_mismatches, simulate

RUNG = "10_state_arbitration"
LATENCY = 2  # cycles: one of the delayed rating feedback, one of the evaluation's state


@pytest.fixture(scope="module")
def state():
    return simulate(RUNG, "robots/diff_small.yaml", "worlds/open_box.yaml", 25.0)


def test_evaluation_switches_the_active_behaviour_when_the_goal_is_reached(state):
    pose = state.pose
    goal = np.array(state.world.goals[0])
    start = np.array(state.world.start[:2])
    to_goal = np.hypot(*(pose[:, 1:3] - goal).T)
    arrived = int(np.argmax(to_goal <= state.param("arrive")))
    assert to_goal[arrived] <= state.param("arrive") and arrived > 0
    inbound = state.column("evaluate.derived.inbound")
    outbound = state.column("evaluate.derived.outbound")
    switch = arrived + LATENCY
    assert np.all(inbound[:switch] == 0.0) and np.all(outbound[:switch] == 1.0)
    assert np.all(inbound[switch:] == 1.0) and np.all(outbound[switch:] == 0.0)
    # The maximum fusion forwards the stimulated behaviour: its activity is the arbiter's.
    arbiter = state.column("arbiter.activity")
    assert np.array_equal(arbiter[:switch], state.column("outbound.activity")[:switch])
    assert np.array_equal(arbiter[switch:], state.column("inbound.activity")[switch:])
    # Out to the goal, then home: the run ends near the start, and never collides.
    to_start = np.hypot(*(pose[:, 1:3] - start).T)
    assert to_start[arrived] > 2.0
    assert to_start[-1] < state.param("arrive")
    assert state.result.collisions == 0


def test_compiled_controller_reproduces_the_interpreters_trace(state):
    assert cpp_replay_mismatches(state) == []

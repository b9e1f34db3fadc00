"""Example 14: the tactile creep touches at creep speed, backs off and creeps on.

Where the robot touches is derived from the corridor's end wall and the body radius; the
speeds and the back-off from the network's params.
"""

import numpy as np
import pytest

from tests.idiom_runs import cpp_replay_mismatches, simulate

RUNG = "14_tactile_creep"
SECONDS = 30.0


@pytest.fixture(scope="module")
def state():
    return simulate(RUNG, "robots/diff_small.yaml", "worlds/corridor.yaml", SECONDS)


def touching_x(state) -> float:
    """The x [m] of the body centre when the body touches the end wall."""
    end = next(w for w in state.world.walls if w.start[0] == w.end[0] > 0)
    return end.start[0] - 0.5 * end.thickness - state.robot.body.radius


def contacts(state) -> list[int]:
    """The cycles at which the bumper closes."""
    bump = state.input("bump") > 0.5
    return [int(k) for k in np.flatnonzero(bump[1:] & ~bump[:-1]) + 1]


def test_creeps_to_the_wall_backs_off_and_creeps_on(state):
    x = state.pose[:, 1]
    speed = np.gradient(x, state.pose[:, 0])
    v_creep, v_back = state.param("v_creep"), state.param("bw_back_off.v_back")
    touches = contacts(state)
    assert len(touches) >= 2
    second = int(1.0 / state.ir.dt)
    # Down the corridor it never halts: slowing down hands over to creeping.
    assert float(speed[second:touches[0] - 2].min()) > 0.8 * v_creep
    for number, touch in enumerate(touches):
        assert abs(x[touch] - touching_x(state)) < 0.02
        assert float(speed[touch - second:touch - 2].max()) < 1.2 * v_creep  # a gentle touch
        # It backs off by at least v_back·back_time, then creeps on to touch again.
        following = touches[number + 1] if number + 1 < len(touches) else len(x)
        lowest = int(np.argmin(x[touch:following])) + touch
        assert touching_x(state) - x[lowest] > 0.9 * v_back * state.param("bw_back_off.back_time")
        assert np.all(state.column("v")[touch:touch + 3] == -v_back)
        if following < len(x):
            assert float(speed[lowest + second:following - 2].min()) > 0.8 * v_creep


def test_the_tactile_creep_inhibits_slowing_down(state):
    creep = state.column("fw_tactile_creep.activity")
    assert np.any(creep == 1.0)
    assert np.all(state.column("fw_slow_down.iota")[creep == 1.0] == 0.0)
    assert np.all(state.column("fw_limit_creep_vel.iota") == creep)


def test_compiled_controller_reproduces_the_interpreters_trace(state):
    assert cpp_replay_mismatches(state) == []

"""Example 12: voting, the commanded direction is the one with the most weighted votes.

The votes are computed here from each cycle's inputs by the voters' formulas and params and
weighed by the voters' activities (book eq. 8.15); the mapping behaviour's command must be the
direction whose weighted vote is the largest. The pillar is judged from the world file.
"""

import math

import numpy as np
import pytest

from tests.idiom_runs import cpp_replay_mismatches, simulate

RUNG = "12_voting"
SECTORS = ("right_60", "right_30", "ahead", "left_30", "left_60")


@pytest.fixture(scope="module")
def state():
    return simulate(RUNG, "12_voting/robot.yaml", "worlds/pillar_ahead.yaml", 30.0,
                    until_goals=True)


def ramp(x, x0, x1):
    return np.clip((x - x0) / (x1 - x0), 0.0, 1.0)


def weighted_votes(state) -> np.ndarray:
    """(cycles, 5) the weighted vote of every direction at every cycle."""
    directions = np.array([state.param(f"direction_{k}") for k in range(5)])
    bearing = state.input("goal_bearing")[:, None]
    goal_votes = np.maximum(np.cos(bearing - directions[None]), 0.0)
    clearance = np.stack([state.input(name) for name in SECTORS], axis=1)
    # a direction is as free as its own sector and its neighbours
    widened = np.stack([clearance[:, max(k - 1, 0):k + 2].min(axis=1) for k in range(5)], axis=1)
    free_votes = ramp(widened, state.param("avoid.near"), state.param("avoid.far"))
    a_goal = state.column("seek_goal.activity")[:, None]
    a_free = state.column("avoid.activity")[:, None]
    return (a_goal * goal_votes + a_free * free_votes) / (a_goal + a_free)


def test_the_direction_with_the_most_weighted_votes_is_commanded(state):
    votes = weighted_votes(state)
    directions = np.array([state.param(f"direction_{k}") for k in range(5)])
    omega = state.column("omega")
    chosen = np.array([int(np.argmin(np.abs(directions * state.param("steer.turn_gain") - w)))
                       for w in omega])
    assert np.allclose(directions[chosen] * state.param("steer.turn_gain"), omega, atol=1e-12)
    assert np.allclose(votes[np.arange(len(chosen)), chosen], votes.max(axis=1), atol=1e-12)
    # The avoidance outvotes the goal's favourite: straight on while the goal is straight
    # ahead, until the pillar blocks that way.
    ahead = np.abs(state.input("goal_bearing")) < math.radians(15)
    assert np.any(ahead & (chosen != 2)) and np.any(ahead & (chosen == 2))


def test_leaves_the_line_around_the_pillar_and_reaches_the_goal(state):
    pillar = state.world.cylinders[0]
    reach = pillar.radius + state.robot.body.radius
    pose = state.pose
    gap = np.hypot(pose[:, 1] - pillar.center[0], pose[:, 2] - pillar.center[1]) - reach
    assert float(gap.min()) > 0.2
    assert float(np.abs(pose[:, 2]).max()) > reach  # it left the straight line start–goal
    assert state.result.goals_reached == 1 and state.result.collisions == 0


def test_compiled_controller_reproduces_the_interpreters_trace(state):
    assert cpp_replay_mismatches(state) == []

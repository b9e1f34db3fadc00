"""Example 13: superposition, the command follows the activity-weighted sum of the vectors.

The vectors and their scales are computed here from each cycle's inputs by the behaviours'
formulas and params, summed by the weighted sum of book eq. 8.18, and turned into a command
as the `follow` behaviour documents; the pillar is judged from the world file.
"""

import numpy as np
import pytest

from tests.idiom_runs import cpp_replay_mismatches, simulate

RUNG = "13_superposition"


@pytest.fixture(scope="module")
def state():
    return simulate(RUNG, "13_superposition/robot.yaml", "worlds/pillar_ahead.yaml", 30.0,
                    until_goals=True)


def ramp(x, x0, x1):
    return np.clip((x - x0) / (x1 - x0), 0.0, 1.0)


def superposed(state) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per cycle the summed vector (ux, uy) and how many vectors had a say."""
    bearing = state.input("goal_bearing")
    scales = [np.full_like(bearing, 0.5)]
    vectors = [np.stack([np.cos(bearing), np.sin(bearing)], axis=1)]
    near, far = state.param("near"), state.param("far")
    for reading, push, side in (("ahead_left", "ahead_push", -1), ("ahead_right", "ahead_push", 1),
                                ("front_left", "side_push", -1), ("front_right", "side_push", 1)):
        angle = side * state.param(push)
        scales.append(ramp(state.input(reading), far, near))
        vectors.append(np.tile([np.cos(angle), np.sin(angle)], (len(bearing), 1)))
    a = np.stack(scales, axis=1)
    u = np.stack(vectors, axis=1)
    total = (a[..., None] * u).sum(axis=1) / a.max(axis=1)[:, None]
    return total[:, 0], total[:, 1], (a > 0).sum(axis=1)


def test_the_command_follows_the_weighted_sum_of_the_vectors(state):
    ux, uy, say = superposed(state)
    omega_max = state.param("follow.omega_max")
    omega = np.clip(state.param("follow.turn_gain") * np.arctan2(uy, ux), -omega_max, omega_max)
    v = (state.param("follow.v_max") * np.clip(ux, 0.0, 1.0)
         * ramp(state.input("goal_distance"), state.param("follow.arrive"),
                state.param("follow.slow")))
    assert np.allclose(state.column("omega"), omega, atol=1e-9)
    assert np.allclose(state.column("v"), v, atol=1e-9)
    # Attraction and repulsion add up, over a stretch of the run, rather than take turns.
    assert int((say >= 2).sum()) * state.ir.dt > 2.0


def test_passes_the_pillar_and_reaches_the_goal(state):
    pillar = state.world.cylinders[0]
    reach = pillar.radius + state.robot.body.radius
    pose = state.pose
    gap = np.hypot(pose[:, 1] - pillar.center[0], pose[:, 2] - pillar.center[1]) - reach
    assert float(gap.min()) > 0.2
    assert state.result.goals_reached == 1 and state.result.collisions == 0


def test_compiled_controller_reproduces_the_interpreters_trace(state):
    assert cpp_replay_mismatches(state) == []

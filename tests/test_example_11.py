"""Example 11: winner takes all, the most attractive target wins, not the nearest.

Each target's attraction, value·reach/(reach + max(d − arrive, 0)), is computed here from the
true pose and the network's params; the maximum fusion must follow its largest at every cycle,
and the robot must end at the target that wins from its start.
"""

import numpy as np
import pytest

from tests.idiom_runs import cpp_replay_mismatches, simulate

RUNG = "11_winner_takes_all"
TARGETS = ("to_south_east", "to_south_west", "to_north_west")
STARTS = ((0.0, 0.0, 0.0), (1.5, -0.5, 1.0))


def run(start):
    return simulate(RUNG, "robots/diff_small.yaml", "worlds/empty_box.yaml", 20.0, start=start)


@pytest.fixture(scope="module")
def runs():
    return {start: run(start) for start in STARTS}


def targets(state) -> np.ndarray:
    """(3, 2) the targets' positions [m], in the order of TARGETS."""
    return np.array([[state.param(f"{t}.target_x"), state.param(f"{t}.target_y")]
                     for t in TARGETS])


def attractions(state) -> np.ndarray:
    """(cycles, 3) every target's attraction at each cycle's true pose."""
    where = state.pose[:, None, 1:3] - targets(state)[None]
    distance = np.hypot(where[..., 0], where[..., 1])
    value = np.array([state.param(f"{t}.value") for t in TARGETS])
    reach = np.array([state.param(f"{t}.reach") for t in TARGETS])
    arrive = np.array([state.param(f"{t}.arrive") for t in TARGETS])
    return value * reach / (reach + np.maximum(distance - arrive, 0.0))


@pytest.mark.parametrize("start", STARTS)
def test_the_most_attractive_target_wins_and_is_reached(runs, start):
    state = runs[start]
    expected = attractions(state)
    activities = np.stack([state.column(f"{t}.activity") for t in TARGETS], axis=1)
    assert np.allclose(activities, expected, atol=1e-9)
    winner = np.argmax(expected, axis=1)
    assert np.all(winner == winner[0])  # approaching the winner only strengthens it
    assert np.array_equal(state.column("arbiter.activity"), activities.max(axis=1))
    end = state.pose[-1, 1:3]
    assert float(np.hypot(*(end - targets(state)[winner[0]]))) < 0.1
    assert state.result.collisions == 0


def test_the_winner_is_not_always_the_nearest(runs):
    winners, nearest = [], []
    for start in STARTS:
        state = runs[start]
        winners.append(int(np.argmax(attractions(state)[0])))
        nearest.append(int(np.argmin(np.hypot(*(targets(state) - start[:2]).T))))
    assert len(set(winners)) == 2  # the two starts pick different targets
    assert winners[0] != nearest[0]  # from the first, the nearest target loses


def test_compiled_controller_reproduces_the_interpreters_trace(runs):
    assert cpp_replay_mismatches(runs[STARTS[0]]) == []

from pathlib import Path

import pytest

from ib2c.cli.main import main
from ib2c.designer.check import check_network
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.resolve import build
from ib2c.designer.robot_description import load_robot
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.simulation import Simulation
from ib2c.runtime.world_description import load_world

FLAGSHIP = "examples/05_flagship_explorer/network.yaml"
EXAMPLES = sorted(str(p) for p in Path("examples").glob("[0-9]*/network.yaml"))


def test_the_ladder_has_every_rung():
    numbers = [Path(p).parent.name[:2] for p in EXAMPLES]
    # one rung per number, none missing from 01 on, at least the nineteen of the ladder so far
    assert numbers == [f"{k:02d}" for k in range(1, len(numbers) + 1)]
    assert len(numbers) >= 19


@pytest.mark.parametrize("path", EXAMPLES)
def test_examples_check_clean(path):
    result = check_network(path)
    assert result.ir is not None and not result.errors


def flagship_run(seconds, seed, start=None):
    ir = build(FLAGSHIP).ir
    robot = load_robot("examples/robots/diff_explorer.yaml")
    world = load_world("examples/worlds/two_rooms.yaml")
    sim = Simulation(Interpreter(ir), make_backend("pymunk", robot, world, ir.dt),
                     trace_columns=ir.trace_columns(), network=ir.name,
                     estimate=("pose.x", "pose.y", "pose.theta"))
    return sim.run(seconds, seed=seed, start=start, stop_when_done=True)


@pytest.mark.parametrize("seed,start", [(1, None), (2, (2.5, 5.0, -1.5)), (3, (6.0, 4.0, 3.0))])
def test_flagship_never_collides(seed, start):
    result = flagship_run(25.0, seed, start)
    path = result.trajectory[:, :2]
    assert result.collisions == 0
    assert float(abs(path[1:] - path[:-1]).sum()) > 2.0  # it explored rather than froze


@pytest.mark.parametrize("start", [
    (3.7, 2.75, 3.0),   # at goal 1, come from the right rooms: goal 2 lies behind, past a jamb
    (4.96, 3.79, 1.3),  # upper right room: goal 1 lies beyond the corner of two walls
])
def test_flagship_leaves_the_reactive_traps_of_two_rooms(start):
    """Each start once ended in a standstill the avoidance and the goal seeking balanced: at the
    jamb, or after following the middle wall north into the corner (3.6, 5.7), or boxed in the
    corner the goal lies beyond; in 40 s the robot now gets past goal 2 either way."""
    result = flagship_run(40.0, 1, start)
    assert result.collisions == 0
    assert result.goals_reached >= 3


def test_flagship_tour_completes_without_collision(tmp_path, capsys):
    """The whole controller runs in the network: no reading comes from the simulator's truth."""
    ir = build(FLAGSHIP).ir
    oracles = {"x", "y", "theta", "goal_distance", "goal_bearing", "bearing", "front", "left",
               "right", "rear", "front_left", "front_right", "clearance", "heading"}
    assert not oracles & {i.name for i in ir.inputs}
    assert main(["sim", FLAGSHIP, "--world", "examples/worlds/two_rooms.yaml", "--seconds",
                 "150", "--until-goals", "--max-collisions", "0", "--no-plots",
                 "-o", str(tmp_path)]) == 0
    report = capsys.readouterr().out
    assert "13/13 goals reached" in report and "0 collisions" in report
    assert "localization (`pose` against the true pose): position error mean" in report
    result = flagship_run(150.0, 0)
    assert result.collisions == 0 and result.goals_reached == 13
    position, heading = result.localization_errors()
    assert len(position) == len(result.pose)
    assert float(position.mean()) < 0.05 and float(position.max()) < 0.15
    assert float(heading.max()) < 0.1


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(10, 20))
def test_flagship_soak_from_random_starts(seed):
    import numpy as np

    rng = np.random.default_rng(seed)
    free = [(1.0, 1.0), (3.0, 1.0), (1.0, 3.0), (2.5, 5.3), (5.0, 2.0), (7.2, 1.5), (5.0, 5.3),
            (7.3, 4.0)]
    x, y = free[int(rng.integers(len(free)))]
    result = flagship_run(200.0, seed, (x, y, float(rng.uniform(-3.1, 3.1))))
    assert result.collisions == 0

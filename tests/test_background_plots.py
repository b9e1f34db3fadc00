"""The plots drawn in a forked child are the ones drawn in the process, and errors come back."""

from __future__ import annotations

import dataclasses
import os

import pytest

from ib2c.designer.resolve import build
from ib2c.designer.robot_description import load_robot
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.background_plots import BackgroundPlots
from ib2c.runtime.generated_controller import GeneratedController
from ib2c.runtime.plots import write_plots
from ib2c.runtime.run_feed import RunFeed
from ib2c.runtime.simulation import Simulation
from ib2c.runtime.world_description import load_world

NETWORK = "examples/01_turn_and_stop/network.yaml"


@pytest.fixture(scope="module")
def run():
    ir = build(NETWORK).ir
    assert ir is not None
    robot = load_robot("examples/01_turn_and_stop/robot.yaml")
    world = load_world("examples/worlds/corridor.yaml")
    backend = make_backend("pymunk", robot, world, ir.dt)
    result = Simulation(GeneratedController(ir), backend, trace_columns=ir.trace_columns(),
                        network=ir.name).run(2.0)
    return result, robot, world


def test_the_child_draws_the_same_pngs(tmp_path, run):
    inline = write_plots(*run, tmp_path / "inline")
    (tmp_path / "child").mkdir()
    feed = RunFeed(batch=7)
    plots = BackgroundPlots(feed).start()  # before the run, as `ib2c sim` starts it
    assert plots.child is not None or not hasattr(os, "fork")
    result, robot, world = run
    feed.begin(robot=robot, world=world, directory=tmp_path / "child")
    for cycles in range(1, len(result.pose) + 1):  # the cycles as the run records them
        feed(dataclasses.replace(result, **{name: getattr(result, name)[:cycles]
                                            for name in ("pose", "trace", "inputs",
                                                         "commands", "reading_rows")}))
    feed.end(result)
    drawn = plots.wait(result)
    assert [p.name for p in drawn] == [p.name for p in inline]
    for a, b in zip(inline, drawn, strict=True):
        assert a.read_bytes() == b.read_bytes(), a.name


def test_an_unwritable_folder_comes_back_as_os_error(tmp_path, run):
    blocked = tmp_path / "file"
    blocked.write_text("not a folder")
    feed = RunFeed()
    plots = BackgroundPlots(feed).start()
    feed.begin(robot=run[1], world=run[2], directory=blocked / "plots")
    feed.end(run[0])
    with pytest.raises(OSError):
        plots.wait(run[0])


def test_with_another_thread_running_the_plots_are_drawn_in_place(tmp_path, run):
    import threading

    inline = write_plots(*run, tmp_path / "inline")
    (tmp_path / "threaded").mkdir()
    stop = threading.Event()
    server = threading.Thread(target=stop.wait)  # as the live monitor's server runs
    server.start()
    try:
        feed = RunFeed()
        plots = BackgroundPlots(feed).start()
        assert plots.child is None  # a fork would inherit the thread's locks
    finally:
        stop.set()
        server.join()
    feed.begin(robot=run[1], world=run[2], directory=tmp_path / "threaded")
    drawn = plots.wait(run[0])
    assert [a.read_bytes() for a in inline] == [b.read_bytes() for b in drawn]


def test_a_cancelled_child_ends_without_drawing():
    plots = BackgroundPlots(RunFeed()).start()
    if plots.child is None:
        pytest.skip("no fork")
    child = plots.child
    plots.cancel()
    assert plots.child is None
    with pytest.raises(ChildProcessError):  # reaped: no such child any more
        os.waitpid(child, os.WNOHANG)


def test_an_aborted_feed_ends_the_child_without_drawing(tmp_path, run):
    feed = RunFeed()
    plots = BackgroundPlots(feed).start()
    if plots.child is None:
        pytest.skip("no fork")
    feed.begin(robot=run[1], world=run[2], directory=tmp_path)
    feed(run[0])
    feed.abort()
    assert plots.wait(run[0]) == [] and list(tmp_path.iterdir()) == []


def test_the_robot_and_world_go_through_the_feed(run):
    import pickle

    _, robot, world = run
    assert pickle.loads(pickle.dumps(robot)) == robot
    assert pickle.loads(pickle.dumps(world)) == world

"""The trace files written by a child fed during the run are `write_run`'s, and a fault keeps
the cycles recorded before it."""

from __future__ import annotations

import csv
import dataclasses
import os
import signal
import subprocess
import sys
import time

import pytest
from mcap.reader import make_reader

from ib2c.designer.resolve import build
from ib2c.designer.robot_description import load_robot
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.background_writer import BackgroundWriter, write_following
from ib2c.runtime.generated_controller import GeneratedController
from ib2c.runtime.mcap_trace import CSV_FILES, write_run
from ib2c.runtime.run_description import RunDescription
from ib2c.runtime.run_feed import RunFeed
from ib2c.runtime.simulation import Simulation
from ib2c.runtime.world_description import load_world

NETWORK = "examples/01_turn_and_stop/network.yaml"
FILES = ("trace.mcap", *CSV_FILES)
needs_fork = pytest.mark.skipif(not hasattr(os, "fork"), reason="no fork")


def _simulation():
    ir = build(NETWORK).ir
    assert ir is not None
    robot = load_robot("examples/01_turn_and_stop/robot.yaml")
    world = load_world("examples/worlds/corridor.yaml")
    backend = make_backend("pymunk", robot, world, ir.dt)
    simulation = Simulation(GeneratedController(ir), backend, trace_columns=ir.trace_columns(),
                            network=ir.name)
    return simulation, RunDescription(robot=robot, world=world, seed=3)


def _bytes(folder):
    return {name: (folder / name).read_bytes() for name in FILES}


@needs_fork
@pytest.mark.parametrize("batch", [1, 7, 10_000])
def test_the_child_writes_the_bytes_of_write_run(tmp_path, batch):
    simulation, description = _simulation()
    feed = RunFeed(batch)
    writer = BackgroundWriter(feed).start()  # before the check, as `ib2c sim` starts it
    assert writer.child is not None and feed.readers == 1
    feed.begin(directory=tmp_path / "child", description=description)
    result = simulation.run(2.0, seed=3, on_cycle=feed)
    written = writer.finish(result)
    assert [p.name for p in written] == list(FILES)
    expected = write_run(result, tmp_path / "whole", description)
    assert len(result.pose) == 100 and [p.name for p in expected] == list(FILES)
    assert _bytes(tmp_path / "child") == _bytes(tmp_path / "whole")


def test_with_another_thread_running_the_files_are_written_in_place(tmp_path):
    import threading

    simulation, description = _simulation()
    stop = threading.Event()
    server = threading.Thread(target=stop.wait)  # as the live monitor's server runs
    server.start()
    try:
        feed = RunFeed()
        writer = BackgroundWriter(feed).start()
        assert writer.child is None and feed.readers == 0
        feed.begin(directory=tmp_path / "threaded", description=description)
        result = simulation.run(1.0, on_cycle=feed)
        writer.finish(result)
    finally:
        stop.set()
        server.join()
    write_run(result, tmp_path / "whole", description)
    assert _bytes(tmp_path / "threaded") == _bytes(tmp_path / "whole")


class _Fault(Exception):
    pass


@needs_fork
def test_a_fault_in_the_loop_keeps_every_cycle_before_it(tmp_path):
    simulation, description = _simulation()
    feed = RunFeed(8)
    writer = BackgroundWriter(feed).start()
    feed.begin(directory=tmp_path / "child", description=description)
    kept = []

    def on_cycle(result):
        feed(result)
        if len(result.pose) == 37:
            kept.append(dataclasses.replace(result))
            raise _Fault

    with pytest.raises(_Fault):
        simulation.run(2.0, on_cycle=on_cycle)
    writer.abort()
    assert writer.child is None
    write_run(kept[0], tmp_path / "whole", description)
    assert _bytes(tmp_path / "child") == _bytes(tmp_path / "whole")
    with open(tmp_path / "child" / "trace.csv", newline="") as stream:
        assert len(list(csv.reader(stream))) == 1 + 37


def test_a_child_whose_parent_died_finishes_the_files(tmp_path):
    simulation, description = _simulation()
    result = simulation.run(0.5)
    feed = RunFeed(batch=10)
    feed.readers = 1  # as if a child followed it
    feed.begin(directory=tmp_path / "orphan", description=description)
    feed(result)
    # No end frame, and `parent` is not this process's parent: the parent died.
    written = write_following(feed.fileno(), os.getppid() + 1)
    feed.close()
    write_run(result, tmp_path / "whole", description)
    assert [p.name for p in written] == list(FILES)
    assert _bytes(tmp_path / "orphan") == _bytes(tmp_path / "whole")


@needs_fork
def test_a_run_that_fails_before_its_first_cycle_writes_nothing(tmp_path):
    _, description = _simulation()
    feed = RunFeed()
    writer = BackgroundWriter(feed).start()
    feed.begin(directory=tmp_path / "out", description=description)
    writer.abort()
    assert writer.child is None and not (tmp_path / "out").exists()
    unused = BackgroundWriter(RunFeed()).start()  # the check failed: no begin at all
    unused.cancel()
    assert unused.child is None


def _sigint_by_default() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_during_ib2c_sim_leaves_a_readable_trace(tmp_path):
    # Ctrl-C as from a terminal (a test run in the background of a shell has SIGINT ignored).
    process = subprocess.Popen(
        [sys.executable, "-m", "ib2c", "sim", "examples/05_flagship_explorer/network.yaml",
         "--world", "examples/worlds/two_rooms.yaml", "--seconds", "1000", "--no-plots",
         "-o", str(tmp_path)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        preexec_fn=_sigint_by_default)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and process.poll() is None:
            trace = tmp_path / "trace.csv"
            if trace.exists() and trace.stat().st_size > 200_000:
                break
            time.sleep(0.05)
        process.send_signal(signal.SIGINT)
        _, error = process.communicate(timeout=60)
    finally:
        process.kill()
    assert process.returncode == 130, error
    assert error.strip().endswith("ib2c: interrupted")
    rows = {}
    for name in CSV_FILES:
        with open(tmp_path / name, newline="") as stream:
            lines = list(csv.reader(stream))
        assert len({len(line) for line in lines[1:]}) == 1, name  # no line cut short
        rows[name] = len(lines) - 1
    assert rows["trace.csv"] > 50 and len(set(rows.values())) == 1
    with open(tmp_path / "trace.mcap", "rb") as stream:
        outputs = sum(1 for _, channel, _ in make_reader(stream).iter_messages()
                      if channel.topic == "/ib2c/outputs")
    assert outputs == rows["trace.csv"]

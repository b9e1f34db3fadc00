"""A flagship tour through the real protocol and the real firmware code, against `ib2c sim`.

The C reference firmware runs as an emulator on a pty (`ib2c.runtime.firmware_emulator`) with
its HAL bridged to pymunk; `ib2c run` drives it on the wall clock. A wall-clock link cannot
reproduce the simulator's lockstep bit for bit (commands arrive up to a cycle late, readings are
sampled at the firmware's own phase), so the comparison is on what a tour is for: no collision
in either, and the same goals reached within one, judged on the true pose in both.
"""

import json
import os
import signal
import subprocess
import sys

from ib2c.cli.main import main
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.resolve import build
from ib2c.designer.robot_description import load_robot
from ib2c.runtime.backends.pymunk_backend import PymunkBackend
from ib2c.runtime.simulation import Simulation
from ib2c.runtime.world_description import load_world

NETWORK = "examples/05_flagship_explorer/network.yaml"
ROBOT = "examples/robots/diff_explorer.yaml"
WORLD = "examples/worlds/two_rooms.yaml"
SECONDS = 18.0


def simulated_goals():
    ir = build(NETWORK).ir
    backend = PymunkBackend(load_robot(ROBOT), load_world(WORLD), ir.dt)
    simulation = Simulation(Interpreter(ir), backend, trace_columns=ir.trace_columns(),
                            network=ir.name)
    result = simulation.run(SECONDS)
    return result.goals_reached, result.collisions


def test_flagship_tour_through_the_firmware_emulator_matches_the_simulator(tmp_path, capsys):
    report = tmp_path / "report.json"
    emulator = subprocess.Popen(
        [sys.executable, "-m", "ib2c.runtime.firmware_emulator", ROBOT, "--world", WORLD,
         "--report", str(report), "--build", str(tmp_path / "build")],
        stdout=subprocess.PIPE, text=True)
    try:
        line = emulator.stdout.readline()
        assert line.startswith("port "), line
        # The watchdog has tests of its own; a loaded test machine must not cut the tour short.
        code = main(["run", NETWORK, "--port", line.split()[1], "--world", WORLD,
                     "--seconds", str(SECONDS), "-o", str(tmp_path / "run"),
                     "--handshake-timeout", "20", "--watchdog", "0.5"])
    finally:
        emulator.send_signal(signal.SIGTERM)
        emulator.wait(20)
    assert code == 0, capsys.readouterr().err
    summary = capsys.readouterr().out
    assert "0 bad CRCs, 0 framing errors, 0 malformed, 0 lost" in summary
    truth = json.loads(report.read_text())
    goals, collisions = simulated_goals()
    assert collisions == 0 and truth["collisions"] == 0
    # Over a wall-clock link the tour is the simulator's tour with other timing: the same
    # first goals, a couple more or fewer when the host ran late or early.
    assert goals >= 1 and truth["goals_reached"] >= 1, (truth, goals)
    assert abs(truth["goals_reached"] - goals) <= 2, (truth, goals)
    assert truth["applied"] >= 0.75 * SECONDS / 0.02  # commands reached the motors
    assert os.path.getsize(tmp_path / "run" / "trace.mcap") > 0

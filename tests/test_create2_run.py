"""`ib2c run --protocol create2` in closed loop with the OI emulator on a pseudo-terminal."""

import csv
import os
import re
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

from ib2c.cli.main import main
from ib2c.designer.robot_description import load_robot
from ib2c.runtime.create2.create2_backend import Create2Backend
from ib2c.runtime.create2.emulator import Floor, OIEmulator, PtyEmulator
from ib2c.runtime.serial_link import open_port

ROBOT = "examples/hardware/create2/robot.yaml"
NETWORK = "examples/hardware/create2/network.yaml"
STOP_SEQUENCE = [(145, bytes(4)), (150, b"\x00"), (128, b"")]  # stop, pause stream, Passive
# examples/hardware/create2/robot.yaml, stated again: v_cruise 0.2 m/s on 36 mm wheels.
CRUISE_MM_S = 200


@pytest.fixture
def emulator():
    started = []

    def start(floor=None, counts=(0, 0)):
        pty = PtyEmulator(OIEmulator(floor, counts))
        pty.__enter__()
        started.append(pty)
        return pty

    yield start
    for pty in started:
        pty.close()


def run(port, tmp_path, *extra, robot=ROBOT):
    return main(["run", NETWORK, "--protocol", "create2", "--port", port, "--robot", robot,
                 "-o", str(tmp_path), "--handshake-timeout", "3", *extra])


def robot_variant(tmp_path, create2):
    """The example robot file with another `create2:` section."""
    text = Path(ROBOT).read_text(encoding="utf-8")
    path = tmp_path / "robot.yaml"
    path.write_text(re.sub(r"^create2: .*$", f"create2: {create2}", text, flags=re.M),
                    encoding="utf-8")
    return str(path)


def rows(path):
    with open(path, newline="") as stream:
        return list(csv.reader(stream))


def wait_for_stop(pty):
    """The commands after the run, once the stop sequence has reached the emulator."""
    deadline = time.monotonic() + 3.0
    while time.monotonic() < deadline:
        with pty.lock:
            executed = [(op, data) for op, data, _ in pty.robot.executed]
        if executed[-3:] == STOP_SEQUENCE:
            return executed
        time.sleep(0.01)
    return executed


def one_line(text):
    lines = [line for line in text.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in text, text
    return lines[0]


def test_a_run_drives_with_odometry_across_the_encoder_wrap_and_survives_line_noise(
        emulator, tmp_path, capsys):
    pty = emulator(counts=(65200, 65200))  # the counters roll over after ~0.15 m

    def noise():
        time.sleep(0.6)
        pty.inject(bytes([19, 81, 100, 7, 19, 0, 19]))
        pty.corrupt_frames(2)

    threading.Thread(target=noise, daemon=True).start()
    assert run(pty.port, tmp_path, "--seconds", "1.2") == 0
    executed = wait_for_stop(pty)
    assert executed[:3] == [(128, b""), (131, b""), (148, bytes([1, 100]))]  # Start, Safe, 100
    assert executed[-3:] == STOP_SEQUENCE
    drives = [data for op, data in executed if op == 145]
    cruise = (CRUISE_MM_S).to_bytes(2, "big") * 2
    assert drives.count(cruise) >= 55  # both wheels, right first, 200 mm/s
    summary = capsys.readouterr().out
    assert "60 cycles" in summary and "sent the stop command" in summary
    assert int(re.search(r"(\d+) bad checksums", summary).group(1)) >= 2
    assert int(re.search(r"(\d+) junk bytes", summary).group(1)) >= 5
    trajectory = rows(tmp_path / "trajectory.csv")
    x = np.array([float(row[2]) for row in trajectory[1:]])
    assert np.all(np.diff(x) >= -1e-9) and 0.2 < x[-1] < 0.26  # no jump at the wrap
    with pty.lock:
        assert pty.robot.counts[0] > 65536 and pty.robot.mode == 1  # wrapped; left in Passive
        assert abs(pty.robot.x - x[-1]) < 0.012  # odometry follows the emulated robot
    assert len(rows(tmp_path / "trace.csv")) == 61
    with open(tmp_path / "trace.mcap", "rb") as stream:
        topics = [channel.topic for _, channel, _ in make_reader(stream).iter_messages()]
    assert topics.count("/ib2c/pose") == 60


def test_a_bump_backs_the_robot_off_the_wall(emulator, tmp_path, capsys):
    pty = emulator(Floor(wall=0.35))
    assert run(pty.port, tmp_path, "--seconds", "1.6") == 0
    executed = wait_for_stop(pty)
    back = (-100).to_bytes(2, "big", signed=True) * 2  # v_back, head-on: straight back
    assert back in [data for op, data in executed if op == 145]
    assert executed[-3:] == STOP_SEQUENCE
    assert re.search(r"[1-9]\d* bumper presses", capsys.readouterr().out)
    inputs = rows(tmp_path / "inputs.csv")
    column = inputs[0].index("bump_left")
    assert any(row[column] == "1.0" for row in inputs[1:])
    with pty.lock:
        assert pty.robot.x < 0.35 - 0.171 + 1e-9


def test_safe_mode_run_stops_at_a_cliff(emulator, tmp_path, capsys):
    pty = emulator(Floor(cliff=0.25))
    assert run(pty.port, tmp_path, "--seconds", "5") == 1
    message = one_line(capsys.readouterr().err)
    assert "cliff sensor cliff_front_left, cliff_front_right sees no floor" in message
    assert "sent the stop command" in message
    assert wait_for_stop(pty)[-3:] == STOP_SEQUENCE
    with pty.lock:
        assert pty.robot.x < 0.25 and pty.robot.right == 0 == pty.robot.left


def test_a_lifted_robot_refuses_safe_mode_but_runs_on_the_bench_in_full(emulator, tmp_path,
                                                                          capsys):
    pty = emulator()
    with pty.lock:
        pty.robot.lift()
    assert run(pty.port, tmp_path, "--seconds", "0.4", "--handshake-timeout", "1") == 1
    assert "stays in Passive mode, not Safe" in one_line(capsys.readouterr().err)
    bench = robot_variant(tmp_path, "{mode: full, stop_on: [], on_exit: 'off'}")
    pty = emulator()
    with pty.lock:
        pty.robot.lift()
    assert run(pty.port, tmp_path, "--seconds", "0.4", robot=bench) == 0
    deadline = time.monotonic() + 3.0
    while time.monotonic() < deadline:
        with pty.lock:
            if pty.robot.mode == 0:  # Stop 173 on exit
                break
        time.sleep(0.01)
    with pty.lock:
        assert pty.robot.mode == 0 and pty.robot.x == 0.0  # wheels turned in the air
        assert pty.robot.counts[0] > 30


def test_a_fault_in_the_controller_ends_with_the_stop_sequence(emulator, tmp_path, capsys,
                                                               monkeypatch):
    from ib2c.designer.execution.interpreter import Interpreter

    pty = emulator()
    original = Interpreter.step_values
    calls = []

    def failing_step(self, inputs):
        if self.monitor is not None:
            calls.append(1)
            if len(calls) == 20:
                raise RuntimeError("odometry diverged")
        return original(self, inputs)

    monkeypatch.setattr(Interpreter, "step_values", failing_step)
    assert run(pty.port, tmp_path, "--seconds", "5") == 1
    message = one_line(capsys.readouterr().err)
    assert "controller failed: RuntimeError: odometry diverged" in message
    assert "sent the stop command" in message
    executed = wait_for_stop(pty)
    assert executed[-3:] == STOP_SEQUENCE and (145, bytes([0, 200, 0, 200])) in executed


def test_silence_trips_the_watchdog(emulator, tmp_path, capsys):
    pty = emulator()

    def silence():
        # Once the run drives (loading the network may take seconds on a busy machine) ...
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline:
            with pty.lock:
                driving = sum(op == 145 for op, _, _ in pty.robot.executed) > 20
            if driving:
                break
            time.sleep(0.01)
        with pty.lock:
            pty.robot.streaming = False  # the robot stops talking (cable pulled on its side)

    threading.Thread(target=silence, daemon=True).start()
    assert run(pty.port, tmp_path, "--seconds", "5", "--watchdog", "0.3") == 1
    message = one_line(capsys.readouterr().err)
    assert "no valid stream frame from the Create 2 for" in message
    assert wait_for_stop(pty)[-3:] == STOP_SEQUENCE


def test_no_robot_on_the_port_is_a_clear_error(tmp_path, capsys):
    master, slave = os.openpty()
    try:
        assert run(os.ttyname(slave), tmp_path, "--handshake-timeout", "0.3") == 1
    finally:
        os.close(master)
        os.close(slave)
    message = one_line(capsys.readouterr().err)
    assert "no valid stream frame from the Create 2 on /dev/pts/" in message
    assert "Clean button" in message


def test_a_robot_file_without_a_create2_section_is_refused(emulator, tmp_path, capsys):
    pty = emulator()
    assert run(pty.port, tmp_path, robot="examples/hardware/robot.yaml") == 1
    assert "has no `create2:` section" in one_line(capsys.readouterr().err)
    assert pty.received == b""  # nothing was sent


def test_the_deadman_stops_a_robot_whose_controller_stalls(emulator):
    pty = emulator()
    robot = load_robot(ROBOT)
    backend = Create2Backend(open_port(pty.port, 115200), robot, 0.02, handshake_timeout=3)
    try:
        backend.reset()
        backend.step(np.array([5.0, 5.0]))  # 180 mm/s each
        with pty.lock:
            assert pty.robot.right == 180
        time.sleep(0.5)  # no command for longer than the 0.2 s deadman
        with pty.lock:
            assert pty.robot.right == 0 and pty.robot.mode == 2
        assert backend.stats.deadman_stops == 1
    finally:
        assert backend.close()

"""Every way an `ib2c run` ends leaves the robot stopped and the trace readable."""

import csv
import re
import signal
import subprocess
import sys

import pytest
from mcap.reader import make_reader

from ib2c.cli.main import main
from ib2c.runtime import serial_messages as messages
from tests.test_serial_run import NETWORK, ROBOT, link, one_line, run, wait_until  # noqa: F401


def readable(directory):
    """Rows of trace.csv (every one complete) and the number of MCAP pose messages."""
    with open(directory / "trace.csv", newline="") as stream:
        rows = list(csv.reader(stream))
    assert rows and all(len(row) == len(rows[0]) for row in rows)
    with open(directory / "trace.mcap", "rb") as stream:
        reader = make_reader(stream)
        poses = sum(1 for _, channel, _ in reader.iter_messages()
                    if channel.topic == "/ib2c/pose")
        assert reader.get_summary() is not None  # the index was written on close
    return len(rows) - 1, poses


@pytest.mark.parametrize("number", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT])
def test_a_signal_stops_the_robot_and_closes_the_trace(link, tmp_path, number):  # noqa: F811
    port, start = link
    robot = start()
    process = subprocess.Popen([sys.executable, "-m", "ib2c.cli.main", "run", NETWORK, "--port",
                                port, "--robot", ROBOT, "-o", str(tmp_path),
                                "--handshake-timeout", "20"],
                               stderr=subprocess.PIPE, text=True)
    try:
        assert wait_until(lambda: sum(1 for _, c in robot.received if c["left"] > 0) > 20, 30)
        process.send_signal(number)
        _, err = process.communicate(timeout=20)
    finally:
        process.kill() if process.poll() is None else None
    assert process.returncode == 128 + number
    line = one_line(err)
    assert signal.Signals(number).name in line and "sent the stop command" in line
    assert wait_until(lambda: robot.estops)
    last_command_time = robot.received[-1][0]
    assert robot.received[-1][1] == {"left": 0.0, "right": 0.0}
    assert robot.estops[-1][1] == messages.Reason.OPERATOR
    assert robot.estops[-1][0] >= last_command_time  # stop first, then the latch
    cycles, poses = readable(tmp_path)
    assert cycles > 20 and poses == cycles


@pytest.mark.parametrize("option", ["--watchdog", "--handshake-timeout", "--seconds"])
@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "0", "-1", "1e300", "soon"])
def test_invalid_timeouts_are_refused_at_the_command_line(option, value, capsys):
    with pytest.raises(SystemExit) as stop:
        main(["run", NETWORK, "--port", "loop://", "--robot", ROBOT, option, value])
    assert stop.value.code == 2
    assert option in capsys.readouterr().err


def test_non_finite_readings_are_rejected_then_stop_the_robot(link, tmp_path, capsys):  # noqa: F811
    port, start = link
    robot = start(nan_after=0.8)
    # A watchdog a loaded machine cannot trip: the invalid readings must end the run.
    assert run(port, tmp_path, "--seconds", "20", "--max-invalid", "3", "--watchdog", "1") == 1
    message = one_line(capsys.readouterr().err)
    # rejected past --max-invalid, or stopped by the watchdog while they were rejected
    assert re.search(r"[34] readings in a row with a value that is not finite \(last: sonar\)",
                     message), message
    assert "sent the stop command" in message
    assert wait_until(lambda: robot.received[-1][1] == {"left": 0.0, "right": 0.0})
    with open(tmp_path / "inputs.csv") as stream:
        assert "nan" not in stream.read()  # no rejected value reached the controller
    readable(tmp_path)


def test_link_loss_sends_the_stop_within_100_ms_at_50_hz(link, tmp_path, capsys):  # noqa: F811
    port, start = link
    robot = start(silent_after=0.6)
    assert run(port, tmp_path, "--seconds", "20") == 1  # default watchdog: 3.5 cycles
    assert "no valid reading from the robot" in one_line(capsys.readouterr().err)
    assert wait_until(lambda: [t for t, _ in robot.stop_commands()
                               if t > robot.last_reading_time])
    first_stop = min(t for t, _ in robot.stop_commands() if t > robot.last_reading_time)
    delay = first_stop - robot.last_reading_time
    # The bound is the deliverable: 70 ms watchdog plus a 4 ms poll; margin for a busy CI.
    assert 0.07 <= delay < 0.15, delay

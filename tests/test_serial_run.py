"""`ib2c run` against a fake robot on a pseudo-terminal that integrates a differential drive."""

import csv
import math
import os
import re
import select
import threading
import time
import tty

import pytest
from cobs import cobs
from mcap.reader import make_reader

from ib2c.cli.main import main
from ib2c.designer.resolve import build
from ib2c.runtime import serial_messages as messages
from ib2c.runtime import serial_protocol as protocol

ROBOT = "examples/hardware/robot.yaml"
NETWORK = "examples/03_grouped_drive/network.yaml"
# examples/hardware/robot.yaml, stated again so the fake robot is independent of the loader.
WHEEL_RADIUS, TRACK_WIDTH, TICKS, BODY_RADIUS, SONAR_X = 0.035, 0.20, 360, 0.12, 0.10
READINGS = ("sonar", "bumper", "wheels.left", "wheels.right")


class FakeRobot(threading.Thread):
    """Speaks protocol v3 on the master side of a pty; drives towards a wall at x = `wall`."""

    def __init__(self, fd, *, wall=2.0, commands=("left", "right"), readings=READINGS,
                 corrupt_every=0, silent_after=None, nan_after=None, counts=None):
        super().__init__(daemon=True)
        self.fd, self.wall = fd, wall
        table = {"sonar": "f", "bumper": "B", "wheels.left": "i", "wheels.right": "i"}
        self.identity = messages.Identity(
            protocol.VERSION, 250, "fake", tuple(messages.Field(n, "f") for n in commands),
            tuple(messages.Field(n, table.get(n, "f"), (counts or {}).get(n, 1))
                  for n in readings))
        self.layout = messages.Layout(self.identity.readings, stamped=True)
        self.command_layout = messages.Layout(self.identity.commands)
        self.corrupt_every, self.silent_after, self.nan_after = (corrupt_every, silent_after,
                                                                 nan_after)
        self.x = self.y = self.theta = 0.0
        self.rates = {"left": 0.0, "right": 0.0}
        self.angles = {"left": 0.0, "right": 0.0}
        self.received = []  # (time, {name: value}) of every command
        self.estops = []
        self.sent_readings, self.corrupted, self.last_reading_time = 0, 0, None
        self.bumped = False
        self.period = None
        self.streaming_since = None
        self.sequence = 0
        self.done = threading.Event()
        self.silence = threading.Event()
        self.decoder = protocol.FrameDecoder()
        self.window = protocol.SequenceWindow()

    def run(self):
        next_send = time.monotonic()
        last = time.monotonic()
        while not self.done.is_set():
            timeout = max(next_send - time.monotonic(), 0.0) if self.period else 0.05
            ready, _, _ = select.select([self.fd], [], [], timeout)
            if ready:
                try:
                    data = os.read(self.fd, 4096)
                except OSError:
                    return
                for frame in self.decoder.feed(data):
                    self.handle(frame)
            now = time.monotonic()
            self.integrate(now - last)
            last = now
            if self.period and now >= next_send:
                next_send = now + self.period
                self.send_reading(now)

    def handle(self, frame):
        if frame.kind == protocol.HELLO:
            self.window.reset()
            self.window.classify(frame.sequence)
            self.period = messages.decode_hello(frame.payload).period_ms / 1000.0
            self.rates = {"left": 0.0, "right": 0.0}
            self.sequence = 0
            self.streaming_since = time.monotonic()
            self.send(protocol.IDENTITY, messages.encode_identity(self.identity))
        elif self.window.classify(frame.sequence) is not protocol.Verdict.NEW:
            return
        elif frame.kind == protocol.COMMAND:
            values = dict(zip((f.name for f in self.identity.commands),
                              self.command_layout.unpack(frame.payload), strict=True))
            self.received.append((time.monotonic(), values))
            self.rates = {side: values.get(side, 0.0) for side in ("left", "right")}
        elif frame.kind == protocol.ESTOP:
            self.estops.append((time.monotonic(), messages.decode_estop(frame.payload)))
            self.rates = {"left": 0.0, "right": 0.0}

    def integrate(self, dt):
        # v = r (ω_r + ω_l) / 2, ω = r (ω_r − ω_l) / b, held against the wall by the bumper.
        v = WHEEL_RADIUS * (self.rates["right"] + self.rates["left"]) / 2.0
        omega = WHEEL_RADIUS * (self.rates["right"] - self.rates["left"]) / TRACK_WIDTH
        x = self.x + v * math.cos(self.theta) * dt
        self.bumped = x >= self.wall - BODY_RADIUS
        if not self.bumped:
            self.x = x
            self.y += v * math.sin(self.theta) * dt
            for side in ("left", "right"):
                self.angles[side] += self.rates[side] * dt
        self.theta += omega * dt

    def send_reading(self, now):
        if self.silent_after is not None and now - self.streaming_since > self.silent_after:
            self.silence.set()
            return
        nan = self.nan_after is not None and now - self.streaming_since > self.nan_after
        values = {"sonar": math.nan if nan else self.wall - self.x - SONAR_X,
                  "bumper": int(self.bumped),
                  "wheels.left": math.floor(self.angles["left"] * TICKS / (2 * math.pi)),
                  "wheels.right": math.floor(self.angles["right"] * TICKS / (2 * math.pi))}
        flat = [int(now * 1000) % 2**32]
        for entry in self.identity.readings:
            flat += [values.get(entry.name, 0.0)] * entry.count
        payload = self.layout.pack(flat)
        wire = protocol.encode_frame(protocol.READINGS, self.sequence, payload)
        if self.corrupt_every and (self.sequence + 1) % self.corrupt_every == 0:
            # A flipped bit in the time stamp under the frame's original CRC: a CRC error.
            raw = protocol.HEADER.pack(protocol.READINGS, self.sequence) + payload
            check = protocol.CRC.pack(protocol.crc32(raw))
            damaged = raw[:3] + bytes([raw[3] ^ 0x10]) + raw[4:]
            wire = cobs.encode(damaged + check) + b"\x00"
            self.corrupted += 1
        self.sequence += 1
        self.write(wire)
        self.sent_readings += 1
        self.last_reading_time = now

    def send(self, kind, payload):
        self.write(protocol.encode_frame(kind, self.sequence, payload))
        self.sequence += 1

    def write(self, data):
        try:
            os.write(self.fd, data)
        except (BlockingIOError, OSError):
            pass  # the host stopped reading; a real robot would drop the bytes too

    def stop_commands(self):
        return [(t, c) for t, c in self.received if c["left"] == 0.0 and c["right"] == 0.0]


@pytest.fixture
def link():
    master, slave = os.openpty()
    tty.setraw(slave)
    os.set_blocking(master, False)
    robots = []

    def start(**options):
        robot = FakeRobot(master, **options)
        robot.start()
        robots.append(robot)
        return robot

    yield os.ttyname(slave), start
    for robot in robots:
        robot.done.set()
        robot.join(5)
    os.close(master)
    os.close(slave)


def run(port, tmp_path, *extra, network=NETWORK, robot=ROBOT):
    return main(["run", network, "--port", port, "--robot", robot, "-o", str(tmp_path),
                 "--handshake-timeout", "10", *extra])


def rows(path):
    with open(path, newline="") as stream:
        return list(csv.reader(stream))


def wait_until(condition, timeout=5.0):
    """Poll `condition` (commands may still be in the pty when `main` returns)."""
    deadline = time.monotonic() + timeout
    while not condition() and time.monotonic() < deadline:
        time.sleep(0.01)
    return condition()


def one_line(text):
    lines = [line for line in text.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in text, text
    return lines[0]


def test_handshake_mismatch_is_a_clear_error(link, tmp_path, capsys):
    port, start = link
    robot = start(commands=("left", "right"), readings=("sonar", "wheels.left", "wheels.right",
                                                        "battery"))
    assert run(port, tmp_path, "--seconds", "1") == 1
    message = one_line(capsys.readouterr().err)
    assert "does not match robot description `diff_serial`" in message
    assert "readings: missing bumper; unexpected battery" in message
    assert not any(c["left"] or c["right"] for _, c in robot.received)  # never moved
    assert not (tmp_path / "trace.csv").exists()


def test_handshake_names_differing_commands(link, tmp_path, capsys):
    port, start = link
    start(commands=("l", "r"))
    assert run(port, tmp_path, "--dry-run") == 1
    assert "commands: missing left, right; unexpected l, r" in one_line(capsys.readouterr().err)


def test_no_answer_times_out_with_a_hint(tmp_path, capsys):
    master, slave = os.openpty()
    try:
        code = main(["run", NETWORK, "--port", os.ttyname(slave), "--robot", ROBOT,
                     "--handshake-timeout", "0.3", "-o", str(tmp_path)])
    finally:
        os.close(master)
        os.close(slave)
    assert code == 1
    assert "no answer to the hello" in one_line(capsys.readouterr().err)


def test_dry_run_prints_the_bindings(link, tmp_path, capsys):
    port, start = link
    start()
    assert run(port, tmp_path, "--dry-run") == 0
    out = capsys.readouterr().out
    assert "robot `fake`" in out and "input front <- front" in out
    assert "input bump <- bump" in out and "body vx <- output v" in out
    assert not (tmp_path / "trace.csv").exists()


def test_run_drives_the_robot_stops_before_the_wall_and_writes_the_trace(link, tmp_path,
                                                                          capsys):
    port, start = link
    robot = start(wall=1.0)
    before = time.time_ns()
    assert run(port, tmp_path, "--seconds", "3") == 0
    after = time.time_ns()
    assert wait_until(lambda: robot.received[-1][1] == {"left": 0.0, "right": 0.0})
    robot.done.set()
    robot.join(5)
    # The safety group stops the robot as the front clearance falls towards d_stop = 0.5 m:
    # it drove, it stands, it never touched the wall.
    clearance = robot.wall - BODY_RADIUS - robot.x
    assert robot.x > 0.05 and 0.3 < clearance < 0.9 and not robot.bumped
    cruising = [c for _, c in robot.received if c["left"] > 0.0]
    # cruise: v = 0.3 m/s → both wheels at v / r (a straight line)
    assert cruising and math.isclose(cruising[0]["left"], 0.3 / WHEEL_RADIUS, rel_tol=1e-7)  # f32
    assert all(math.isclose(c["left"], c["right"]) for c in cruising)
    assert robot.received[-1][1] == {"left": 0.0, "right": 0.0}
    ir = build(NETWORK).ir
    trace = rows(tmp_path / "trace.csv")
    assert tuple(trace[0]) == ir.trace_columns() and len(trace) == 1 + 150  # 3 s / 20 ms
    inputs = rows(tmp_path / "inputs.csv")
    trajectory = rows(tmp_path / "trajectory.csv")
    assert len(inputs) == len(trajectory) == 151
    front = inputs[0].index("front")
    for reading, pose in zip(inputs[1:], trajectory[1:], strict=True):
        # front clearance from the sonar's end point: (x_s + range) − body radius, with the
        # range measured from the true pose; odometry follows it within a few ticks and a cycle.
        assert abs(float(reading[front]) - (robot.wall - BODY_RADIUS - float(pose[2]))) < 0.03
    assert abs(float(trajectory[-1][2]) - robot.x) < 0.01
    with open(tmp_path / "trace.mcap", "rb") as stream:
        logged = [(channel.topic, message.log_time)
                  for _, channel, message in make_reader(stream).iter_messages()]
    assert [topic for topic, _ in logged].count("/ib2c/pose") == 150
    # a run on hardware is stamped with the wall clock
    assert all(before <= stamp <= after for _, stamp in logged)
    summary = capsys.readouterr().out
    assert "150 cycles" in summary and "0 bad CRCs" in summary


def test_corrupted_lines_are_skipped_and_counted(link, tmp_path, capsys):
    port, start = link
    robot = start(corrupt_every=4)
    assert run(port, tmp_path, "--seconds", "1") == 0
    robot.done.set()
    robot.join(5)
    counted = int(re.search(r"(\d+) bad CRCs", capsys.readouterr().out).group(1))
    # the last lines may still be on their way when the host closes the port
    assert robot.corrupted - 3 <= counted <= robot.corrupted and counted >= 5


def test_watchdog_sends_the_stop_command_when_the_robot_goes_silent(link, tmp_path, capsys):
    port, start = link
    robot = start(silent_after=0.6)
    code = run(port, tmp_path, "--seconds", "20", "--watchdog", "0.3")
    assert code == 1
    message = one_line(capsys.readouterr().err)
    assert "no valid reading from the robot" in message and "sent the stop command" in message
    assert robot.silence.wait(5)

    def stops():
        return [t for t, _ in robot.stop_commands() if t > robot.last_reading_time]

    assert wait_until(stops)
    first_stop = min(stops())
    moving = [t for t, c in robot.received if c["left"] > 0.0]
    assert moving and max(moving) < first_stop
    assert 0.3 <= first_stop - robot.last_reading_time < 0.3 + 1.0
    assert robot.received[-1][1] == {"left": 0.0, "right": 0.0}
    assert len(rows(tmp_path / "trace.csv")) > 10  # the cycles before the fault are on disk


@pytest.mark.parametrize("fault, code, text", [
    (RuntimeError("sensor fusion diverged"), 1, "controller failed: RuntimeError: sensor fusion"),
    (KeyboardInterrupt(), 130, "interrupted"),
])
def test_a_fault_in_the_controller_leaves_the_stop_command_last(link, tmp_path, capsys,
                                                                monkeypatch, fault, code, text):
    from ib2c.designer.execution.interpreter import Interpreter

    port, start = link
    robot = start()
    original = Interpreter.step_values
    calls = []

    def failing_step(self, inputs):
        if self.monitor is None:  # the checker's own sampling of the network
            return original(self, inputs)
        calls.append(1)
        if len(calls) == 25:
            raise fault
        return original(self, inputs)

    monkeypatch.setattr(Interpreter, "step_values", failing_step)
    assert run(port, tmp_path, "--seconds", "20") == code
    message = one_line(capsys.readouterr().err)
    assert text in message and "after 24 cycles" in message and "sent the stop command" in message
    assert wait_until(lambda: robot.received[-1][1]["left"] == 0.0)
    assert any(c["left"] > 0.0 for _, c in robot.received)
    assert robot.received[-1][1] == {"left": 0.0, "right": 0.0}
    assert len(rows(tmp_path / "trace.csv")) == 1 + 24

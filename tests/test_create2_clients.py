"""The OI emulator against independent Create 2 clients from the package registry.

pycreate2 polls group 100 with Sensors 142 and drives with Drive Direct; pyroombaadapter drives
with Drive 137 and reads the stream of Stream 148 with its own checksum check. Each test skips
when its client is not installed.
"""

import gc
import math
import time

import pytest

from ib2c.runtime.create2.emulator import OIEmulator, PtyEmulator

MM_PER_COUNT = math.pi * 72.0 / 508.8


@pytest.fixture
def pty():
    emulator = PtyEmulator(OIEmulator())
    with emulator:
        yield emulator


def test_pycreate2_drives_and_reads_group_100(pty):
    create2api = pytest.importorskip("pycreate2.create2api")
    bot = create2api.Create2(pty.port)
    bot.sleep_timer = 0.05  # its half-second pauses after each mode change are not needed here
    bot.start()
    bot.safe()
    bot.drive_direct(100, 200)  # right, left [mm/s]
    time.sleep(0.5)
    sensors = bot.get_sensors()
    assert sensors.open_interface_mode == 2  # Safe
    assert (sensors.velocity_right, sensors.velocity_left) == (100, 200)
    assert sensors.voltage > 10000 and sensors.cliff_left is False
    left, right = sensors.encoder_counts_left, sensors.encoder_counts_right
    assert 0.4 * 200 / MM_PER_COUNT < left < 0.8 * 200 / MM_PER_COUNT
    assert abs(left - 2 * right) <= 3  # the left wheel turns twice as fast
    del bot  # its destructor stops the wheels, clears the LEDs and sends Stop
    gc.collect()
    with pty.lock:
        assert pty.robot.mode == 0 and pty.robot.right == 0
        opcodes = [op for op, _, obeyed in pty.robot.executed if obeyed]
    assert {140, 141, 139, 164} <= set(opcodes) and opcodes[-1] == 173


def test_pyroombaadapter_drives_an_arc_and_reads_the_stream(pty):
    module = pytest.importorskip("pyroombaadapter")
    adapter = module.PyRoombaAdapter(pty.port)  # Start, Safe
    adapter.move(0.2, 0.5)  # Drive 137: 200 mm/s on a 400 mm radius, turning left
    time.sleep(0.3)
    adapter.data_stream_start(["OI Mode", "Requested Velocity", "Requested Radius",
                               "Left Encoder Counts", "Right Encoder Counts"])
    values = []
    deadline = time.monotonic() + 2.0
    while not values and time.monotonic() < deadline:
        values = adapter.data_stream_read()  # [] until it reads from a frame's header
    mode, velocity, radius, left, right = values
    assert (mode, velocity, radius) == (2, 200, 400)
    # wheels at v·(R ± b/2)/R: the right one outside the turn
    assert right / left == pytest.approx((400 + 117.5) / (400 - 117.5), rel=0.05)
    adapter.data_stream_stop()
    adapter.send_drive_direct(0, 0)
    time.sleep(0.05)
    adapter.serial_con.reset_input_buffer()
    assert adapter.request_oi_mode() == 2
    assert adapter.request_voltage() > 10000
    del adapter  # its destructor sends Start: back to Passive
    gc.collect()
    with pty.lock:
        assert pty.robot.mode == 1 and pty.robot.right == 0 and not pty.robot.streaming

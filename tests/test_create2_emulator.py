"""The OI emulator follows the published Create 2 OI specification, byte by byte."""

import math

import pytest

from ib2c.runtime.create2.emulator import Floor, OIEmulator

MM_PER_COUNT = math.pi * 72.0 / 508.8  # the spec's conversion, about 0.4446 mm per count


def query(robot, *packets):
    """Query List 149 of `packets`; the raw reply."""
    robot.receive(bytes([149, len(packets), *packets]))
    return robot.take_output()


def mode(robot):
    return query(robot, 35)[0]


def counts(robot):
    reply = query(robot, 43, 44)
    return int.from_bytes(reply[:2], "big"), int.from_bytes(reply[2:], "big")


def started(*commands, floor=None, start_counts=(0, 0)):
    robot = OIEmulator(floor, start_counts)
    robot.receive(bytes([128, *commands]))
    return robot


def test_off_at_power_on_hears_only_start():
    robot = OIEmulator()
    robot.receive(bytes([142, 35, 131, 145, 0, 100, 0, 100]))
    assert robot.take_output() == b"" and robot.mode == 0  # not even a sensor reply
    robot.receive(bytes([128]))
    assert mode(robot) == 1  # Passive


def test_passive_refuses_to_drive_safe_and_full_obey():
    robot = started()
    robot.receive(bytes([145, 0, 100, 0, 100]))
    robot.advance(0.5)
    assert (robot.right, robot.left) == (0, 0) and counts(robot) == (0, 0)
    robot.receive(bytes([131, 145, 0, 200, 0xFF, 0x38]))  # Safe; right +200, left −200
    assert mode(robot) == 2
    assert query(robot, 41, 42) == bytes([0, 200, 0xFF, 0x38])
    robot.receive(bytes([132]))
    assert mode(robot) == 3 and (robot.right, robot.left) == (200, -200)  # Full keeps driving
    robot.receive(bytes([128]))
    assert mode(robot) == 1 and (robot.right, robot.left) == (0, 0)  # Start: Passive, stopped


def test_stop_and_reset_turn_the_oi_off():
    robot = started(131)
    robot.receive(bytes([173]))
    assert robot.mode == 0 and query(robot, 35) == b""
    robot.receive(bytes([128, 7]))
    assert robot.mode == 0 and b"r3_robot/tags/release-3.3.0" in robot.take_output()


def test_commands_wait_for_their_data_bytes():
    robot = started(131)
    robot.receive(bytes([145, 0, 100]))
    assert robot.right == 0
    robot.receive(bytes([0, 50, 142]))
    assert (robot.right, robot.left) == (100, 50)
    robot.receive(bytes([7]))  # the data byte of Sensors 142: packet 7
    assert robot.take_output() == b"\x00"
    # Song 140: song 0 with 2 notes is 2·2 + 2 data bytes; Full follows and is obeyed.
    robot.receive(bytes([140, 0, 2, 60, 32, 62, 32, 132]))
    assert robot.mode == 3 and robot.songs[0] == bytes([60, 32, 62, 32])


def test_drive_137_radii():
    robot = started(131)
    robot.receive(bytes([137, 0, 100, 0, 1]))  # counter-clockwise in place
    assert (robot.right, robot.left) == (100, -100)
    robot.receive(bytes([137, 0xFF, 0x38, 0x80, 0x00]))  # −200 straight
    assert (robot.right, robot.left) == (-200, -200)
    robot.receive(bytes([137, 0, 200, 0x01, 0xF4]))  # 200 mm/s, 500 mm to the left
    assert robot.right == pytest.approx(200 * (500 + 117.5) / 500)
    assert robot.left == pytest.approx(200 * (500 - 117.5) / 500)
    assert query(robot, 39, 40) == bytes([0, 200, 0x01, 0xF4])


def test_safe_mode_falls_back_to_passive_on_a_wheel_drop_but_full_does_not():
    robot = started(131, 145, 0, 100, 0, 100)
    robot.wheel_drop[0] = True
    robot.advance(0.015)
    assert mode(robot) == 1 and (robot.right, robot.left) == (0, 0)
    assert query(robot, 7)[0] == 0x08  # bit 3: left wheel drop
    robot.receive(bytes([132, 145, 0, 100, 0, 100]))
    robot.advance(0.015)
    assert mode(robot) == 3 and robot.right == 100


def test_safe_mode_stops_at_a_cliff_when_driving_forward_not_when_backing_away():
    robot = started(131, 145, 0, 200, 0, 200, floor=Floor(cliff=0.3))
    for _ in range(200):
        robot.advance(0.01)
        if robot.mode != 2:
            break
    assert mode(robot) == 1 and robot.x < 0.3 - 0.15 + 0.01
    assert query(robot, 9, 10, 11, 12) == bytes([0, 1, 1, 0])  # the front sensors
    robot.receive(bytes([131, 145, 0xFF, 0x38, 0xFF, 0x38]))  # Safe again, straight back
    robot.advance(0.1)
    assert mode(robot) == 2 and query(robot, 10) == b"\x00"


def test_encoders_count_the_wheel_travel_and_wrap_at_16_bits():
    robot = started(131, 145, 0, 200, 0, 100, start_counts=(65500, 65500))
    robot.advance(1.0)
    left, right = counts(robot)
    assert left == math.floor(65500 + 100 / MM_PER_COUNT) - 65536  # rolled over to 0 …
    assert right == math.floor(65500 + 200 / MM_PER_COUNT) - 65536
    robot.receive(bytes([145, 0xFF, 0x38, 0xFF, 0x38]))  # back at 200 mm/s: counts go down
    robot.advance(1.0)
    assert counts(robot)[1] == math.floor(65500 + 200 / MM_PER_COUNT - 200 / MM_PER_COUNT)


def test_distance_and_angle_since_the_last_request():
    robot = started(131, 145, 0, 100, 0xFF, 0x9C)  # right +100, left −100: turning left
    robot.advance(1.0)
    angle = int.from_bytes(query(robot, 20), "big", signed=True)
    assert angle == round(math.degrees(0.2 / 0.235))
    assert query(robot, 20) == b"\x00\x00" and query(robot, 19) == b"\x00\x00"


def test_stream_frames_every_15_ms_with_the_spec_checksum():
    robot = started(148, 2, 29, 13)
    robot.advance(0.010)
    assert robot.take_output() == b""
    robot.advance(0.006)
    frame = robot.take_output()
    assert frame[:3] == bytes([19, 5, 29]) and frame[5] == 13 and len(frame) == 8
    assert sum(frame) % 256 == 0
    robot.receive(bytes([150, 0]))  # pause
    robot.advance(0.05)
    assert robot.take_output() == b""
    robot.receive(bytes([150, 1]))  # resume with the same list
    robot.advance(0.016)
    assert robot.take_output()[:3] == bytes([19, 5, 29])
    robot.receive(bytes([148, 0]))  # an empty list ends the stream
    robot.advance(0.05)
    assert robot.take_output() == b""


def test_sensors_142_answers_groups_without_header():
    robot = started(131)
    assert len(query(robot, 100)) == 80
    robot.receive(bytes([142, 100]))
    data = robot.take_output()
    assert len(data) == 80 and data[40] == 2  # packet 35 (OI mode) at offset 40
    robot.receive(bytes([142, 3]))  # group 3: packets 21–26
    assert len(robot.take_output()) == 10

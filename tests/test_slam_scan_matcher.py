"""slam.scan_matcher against the truth: drifting odometry corrected in a ray-cast room."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.slam.poses import compose, relative_pose
from ib2c.library.slam.skills_scan_matching import ScanMatcher
from tests.slam_scenes import room_scan

BOX = (-3.0, -2.5, 4.0, 2.0)
BEAMS = 360


def _drive(matcher, steps, step, odometry_error, every=1):
    """Drive a circle; return (truth, odometry, corrected) poses at each update."""
    truth = odometry = (-1.0, -0.5, 0.3)
    rows = []
    out = [0.0] * 5
    for k in range(steps):
        if k:
            truth = compose(truth, step)
            odometry = compose(odometry, compose(step, odometry_error))
        if k % every:
            continue
        ranges, _ = room_scan(truth, BEAMS, BOX)
        matcher.step([ranges, *odometry], 0.1, out)
        rows.append((truth, odometry, tuple(out)))
    return rows


def _matcher(**params):
    return ScanMatcher({"beams": BEAMS, "first_angle": -math.pi,
                        "angle_increment": 2 * math.pi / BEAMS, **params})


def test_drift_is_corrected():
    rows = _drive(_matcher(), 40, (0.08, 0.0, 0.04), (0.004, 0.002, 0.006))
    truth, odometry, corrected = rows[-1]
    odometry_position = math.dist(odometry[:2], truth[:2])
    corrected_position = math.dist(corrected[:2], truth[:2])
    assert abs(odometry[2] - truth[2]) > 0.2  # the odometry heading drifted by 0.23 rad
    assert abs(corrected[2] - truth[2]) < 0.25 * abs(odometry[2] - truth[2])
    assert corrected_position < 0.25 * odometry_position
    assert all(row[2][3] < 0.01 and row[2][4] > 0.9 for row in rows[1:])


def test_every_n_covers_the_whole_increment():
    rows = _drive(_matcher(), 40, (0.04, 0.0, 0.02), (0.002, 0.001, 0.003), every=4)
    truth, odometry, corrected = rows[-1]
    assert abs(corrected[2] - truth[2]) < 0.25 * abs(odometry[2] - truth[2])


def test_rejected_matches_pass_the_odometry_increments_through():
    rows = _drive(_matcher(accept_mse=0.0), 10, (0.08, 0.0, 0.04), (0.004, 0.002, 0.006))
    start = rows[0][1]
    for _, odometry, corrected in rows:
        expected = compose(start, relative_pose(start, odometry))
        assert corrected[:3] == pytest.approx(expected, abs=1e-12)


def test_first_update_and_reset():
    matcher = _matcher()
    ranges, _ = room_scan((0.0, 0.0, 0.0), BEAMS, BOX)
    out = [0.0] * 5
    matcher.step([ranges, 1.0, 2.0, 3.0], 0.1, out)
    assert out[:3] == [1.0, 2.0, 3.0] and math.isnan(out[3]) and math.isnan(out[4])
    matcher.step([ranges, 1.0, 2.0, 3.0], 0.1, out)
    assert out[:3] == pytest.approx([1.0, 2.0, 3.0], abs=1e-12) and out[4] == 1.0
    matcher.reset()
    matcher.step([ranges, 5.0, 6.0, 0.5], 0.1, out)
    assert out[:3] == [5.0, 6.0, 0.5] and math.isnan(out[3])


def test_blind_scans_keep_the_prediction():
    matcher = _matcher()
    out = [0.0] * 5
    blind = np.full(BEAMS, np.nan)
    matcher.step([blind, 0.0, 0.0, 0.0], 0.1, out)
    matcher.step([blind, 0.5, 0.0, 0.1], 0.1, out)
    assert out[:3] == [0.5, 0.0, 0.1] and math.isnan(out[3]) and math.isnan(out[4])
    ranges, _ = room_scan((0.0, 0.0, 0.0), BEAMS, BOX)
    matcher.step([ranges, 0.6, 0.0, 0.1], 0.1, out)  # an empty keyframe is replaced at once
    assert matcher.keyframe_size == BEAMS and math.isnan(out[3])


def test_keyframe_is_replaced_after_a_move():
    matcher = _matcher(keyframe_distance=0.25, keyframe_angle=6.0)
    out = [0.0] * 5
    keyframes = []
    for k in range(6):
        ranges, _ = room_scan((0.1 * k, 0.0, 0.0), BEAMS, BOX)
        matcher.step([ranges, 0.1 * k, 0.0, 0.0], 0.1, out)
        keyframes.append(matcher._key_pose[0])
    assert keyframes == pytest.approx([0.0, 0.0, 0.0, 0.3, 0.3, 0.3], abs=0.02)


NETWORK = """ib2c: 1
network: scan_matching
dt: 0.02
inputs:
  laser: {unit: m, shape: [360]}
  v: {unit: m/s}
  omega: {unit: rad/s}
sensing:
  odometry:
    skill: localization.dead_reckoning
    inputs: {v: v, omega: omega}
  matcher:
    skill: slam.scan_matcher
    every: 5
    inputs: {ranges: laser, x: odometry.x, y: odometry.y, theta: odometry.theta}
    params: {first_angle: -3.141592653589793, angle_increment: 0.017453292519943295}
outputs:
  x: matcher.x
  theta: matcher.theta
  mse: matcher.mse
  believed: odometry.theta
"""


def test_in_a_network_every_five_cycles(tmp_path):
    from ib2c.designer.execution.interpreter import Interpreter
    from ib2c.designer.resolve import build

    path = tmp_path / "scan_matching.yaml"
    path.write_text(NETWORK, encoding="utf-8")
    built = build(path)
    assert built.ir is not None, [d.message for d in built.diagnostics if d.is_error]
    interpreter = Interpreter(built.ir)
    ranges, _ = room_scan((0.0, 0.0, 0.0), BEAMS, BOX)
    # the robot stands still while the odometry believes it turns: the scans hold it in place
    thetas = []
    for _ in range(50):
        interpreter.step_values([*ranges, 0.0, 0.2])
        thetas.append(interpreter.outputs["theta"])
    assert interpreter.outputs["believed"] == pytest.approx(0.2 * 0.02 * 49)  # trapezoids
    assert abs(thetas[-1]) < 1e-6 and interpreter.outputs["mse"] < 1e-12
    # the module runs on every fifth cycle only: its output holds in between
    assert thetas[1:5] == [thetas[0]] * 4

"""Acceptance tests: problems a first-time user meets, pinned so they stay fixed."""

from __future__ import annotations

import pytest

from ib2c.cli.main import main
from ib2c.designer.robot_description import RobotSpec
from ib2c.runtime.binding import BindingError, input_sources
from tests.helpers import check_text, write

HAZARD = """
ib2c: 1
network: hazard
inputs:
  front: {unit: m, range: [0, 5]}
behaviours:
  a:
    stimulation: 1
    inputs: {d: front}
    outputs: {z: sqrt(d - 6) / (d - d)}
    rating: 0
    activity: iota
outputs:
  z: {from: a.z, unit: m}
"""


def test_hazard_message_quotes_a_balanced_sub_expression(tmp_path):
    result = check_text(tmp_path, HAZARD)
    messages = [d.message for d in result.diagnostics if d.code == "W410"]
    assert len(messages) == 1
    assert "at `sqrt(d - 6) / (d - d)` over" in messages[0]


def test_unknown_input_source_gives_one_error_not_a_cascade(tmp_path):
    result = check_text(tmp_path, """
        ib2c: 1
        network: typo
        inputs:
          front: {unit: m, range: [0, 5]}
        behaviours:
          a:
            stimulation: 1
            inputs: {d: frnt}
            outputs: {v: 0}
            rating: ramp(d, 1, 0.3)
            activity: iota * rating
        """)
    found = [(d.code, d.line) for d in result.diagnostics if d.severity.value == "error"]
    assert found == [("E201", 8)]


def test_trace_expect_without_output_file_is_refused_before_running(tmp_path, capsys):
    network = write(tmp_path, "net.yaml", HAZARD)
    inputs = write(tmp_path, "in.csv", "front\n1\n2\n")
    expect = write(tmp_path, "expect.csv", "cycle,z\n")
    code = main(["trace", str(network), "--inputs", str(inputs), "--expect", str(expect)])
    captured = capsys.readouterr()
    assert code == 2
    assert captured.out == ""
    assert "--expect needs -o FILE" in captured.err


ROBOT = RobotSpec.model_validate({"robot": "r", "drive": {"kind": "differential",
                                                         "track_width": 0.4,
                                                         "wheel_radius": 0.1},
                                  "body": {"radius": 0.25}})


def test_unbound_input_message_reads_as_a_sentence():
    with pytest.raises(BindingError) as raised:
        input_sources(["ticks"], ["front"], ROBOT, {})
    assert str(raised.value).startswith("network input `ticks` is not a reading of robot `r`;")


def test_wrongly_bound_input_message_names_the_binding():
    with pytest.raises(BindingError) as raised:
        input_sources(["ticks"], ["front"], ROBOT, {"ticks": "wheels.left"})
    assert str(raised.value).startswith(
        "network input `ticks` is bound to `wheels.left`, which is not a reading of robot `r`;")

"""The interpreter's executable nodes on their own: slots wired by hand, values from the formulas.

The interpreter hands a vector port the slots of its elements as one slice when they are
consecutive and one by one otherwise; here the slots are allocated out of order on purpose,
so both ways of copying run, and what the nodes compute is checked against the skills'
formulas worked out by hand.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from ib2c.designer.execution.nodes import _span, executable
from ib2c.designer.execution.slots import Slots
from tests.helpers import HEADER, build_text


def test_span_is_a_slice_exactly_for_consecutive_slots():
    assert _span((3, 4, 5)) == slice(3, 6)
    assert _span((7,)) == slice(7, 8)
    assert _span((3, 5, 6)) == (3, 5, 6)
    assert _span((4, 3)) == (4, 3)
    assert _span(()) == ()


def _wired(tmp_path: Path, text: str, name: str, taken: tuple[str, ...] = ()):
    """The node `name` of `text` with the slots of `taken` allocated first, and its values."""
    ir = build_text(tmp_path, text).ir
    assert ir is not None
    slots = Slots()
    slots.slot("dt", ir.dt)
    for key in taken:
        slots.slot(key)
    node = executable(ir.node(name), slots, None)
    return node, slots.index, list(slots.initial)


POINTS = HEADER + """inputs:
  scan: {unit: m, shape: [3]}
sensing:
  points:
    skill: sensing.scan_points
    inputs: {ranges: scan}
    params: {first_angle: 0, angle_increment: 1.5707963267948966, mount_x: 0.5}
    every: 2
"""

# Scattered slots: scan[2] before scan[0] and scan[1], an output element between the others.
SCATTERED = ("scan[2]", "points.y[1]", "scan[0]", "points.x[1]", "scan[1]", "points.x[0]")


@pytest.mark.parametrize("taken", [(), SCATTERED], ids=["consecutive", "scattered"])
def test_a_module_reads_and_writes_vector_ports_element_by_element(tmp_path, taken):
    node, index, values = _wired(tmp_path, POINTS, "points", taken)
    ranges = (1.0, 2.0, 3.0)
    for k, r in enumerate(ranges):
        values[index[f"scan[{k}]"]] = r

    def points() -> list[tuple[float, float]]:
        return [(round(values[index[f"points.x[{k}]"]], 12),
                 round(values[index[f"points.y[{k}]"]], 12)) for k in range(3)]

    node.run(values, 0)
    # beam k at φ = k·π/2: (0.5 + r cos φ, r sin φ), the mount 0.5 m ahead along body x
    expected = [(0.5 + r * round(math.cos(k * math.pi / 2), 12),
                 r * round(math.sin(k * math.pi / 2), 12)) for k, r in enumerate(ranges)]
    assert points() == expected == [(1.5, 0.0), (0.5, 2.0), (-2.5, 0.0)]
    # `every: 2`: cycle 1 keeps the outputs, cycle 2 reads the new ranges
    for k in range(3):
        values[index[f"scan[{k}]"]] = 1.0
    node.run(values, 1)
    assert points() == expected
    node.run(values, 2)
    assert points() == [(1.5, 0.0), (0.5, 1.0), (-0.5, 0.0)]


CONE = HEADER + """inputs:
  scan: {unit: m, shape: [3]}
  go: {kind: activity}
  v: {unit: m/s}
behaviours:
  cone:
    skill: navigation.safety_cone
    stimulation: go
    inputs: {ranges: scan, v_planned: v, omega_planned: 0}
    params: {first_angle: -1.5707963267948966, angle_increment: 1.5707963267948966}
"""


@pytest.mark.parametrize("taken", [(), ("scan[1]", "go", "scan[0]", "v", "scan[2]")],
                         ids=["consecutive", "scattered"])
def test_a_behaviour_skill_reads_its_vector_port_in_beam_order(tmp_path, taken):
    node, index, values = _wired(tmp_path, CONE, "cone", taken)
    values[index["go"]] = 0.8
    values[index["v"]] = 0.5
    for k, r in enumerate((5.0, 0.8, 5.0)):
        values[index[f"scan[{k}]"]] = r
    node.run(values, 0)
    # Only the middle beam (straight ahead, 0.8 m) lies in the 0.6 m wide corridor, nearer
    # than evade_distance 1.2 and farther than emergency_distance 0.4: the rating is
    # ramp(0.8, 1.2, 0.4) = (0.8 - 1.2) / (0.4 - 1.2) = 0.5 and the activity ι·r = 0.4.
    assert values[index["cone.iota"]] == 0.8
    assert values[index["cone.target_rating"]] == pytest.approx(0.5, abs=1e-12)
    assert values[index["cone.activity"]] == pytest.approx(0.4, abs=1e-12)
    # v = v_planned·(1 − r) = 0.5·0.5; the echo straight ahead (lateral offset 0) turns to
    # the left by turn_gain·(1 − 0.8/1.2) = 1/3 rad/s
    assert values[index["cone.v"]] == pytest.approx(0.25, abs=1e-12)
    assert values[index["cone.omega"]] == pytest.approx(1 / 3, abs=1e-12)
    # a free corridor: the near echo moves to the first beam, at −90°, outside it
    for k, r in enumerate((0.8, 5.0, 5.0)):
        values[index[f"scan[{k}]"]] = r
    node.run(values, 1)
    assert values[index["cone.target_rating"]] == 0.0 == values[index["cone.activity"]]


MEMBERS = HEADER + """inputs:
  s0: {kind: activity}
behaviours:
  c0:
    stimulation: s0
    outputs: {v: 1}
    rating: 0
    activity: iota
  c1:
    stimulation: group
    outputs: {v: 3}
    rating: 0
    activity: iota
  f:
    fusion: weighted_average
    channels: [c0, c1]
    fuse: [v]
    stimulation: group
interface:
  characteristic: f
outputs:
  v: {from: f.v}
"""


def test_a_group_hands_on_its_characteristic_member_without_a_goal_state_check(tmp_path):
    from ib2c.designer.execution.interpreter import Interpreter
    from ib2c.designer.execution.monitors import Monitor
    from tests.helpers import write

    write(tmp_path, "members.yaml", MEMBERS)
    ir = build_text(tmp_path, HEADER + """inputs:
  go: {kind: activity}
behaviours:
  pair:
    group: members.yaml
    stimulation: 1
    inputs: {s0: go}
outputs:
  v: {from: pair.v}
""").ir
    monitor = Monitor()
    net = Interpreter(ir, monitor)
    for a0 in (0.2, 0.5):
        out = net.step({"go": a0})
        # weighted_average (spec §2.1): a = ι·Σa_c²/Σa_c, u = Σa_c·u_c/Σa_c, here ι = 1, a1 = 1
        assert net.signal("pair.activity") == pytest.approx((a0 * a0 + 1) / (a0 + 1), abs=1e-12)
        assert out["v"] == pytest.approx((a0 * 1 + 3) / (a0 + 1), abs=1e-12)
        assert net.signal("pair.target_rating") == 0.0 and net.signal("pair.iota") == 1.0
    # The group's activity changed with r = 0 and ι = 1: its fusion's channels moved, as
    # principle 4 lets them; principle 2 is for a behaviour's own activity function.
    assert not [v for v in monitor.violations if v.behaviour == "pair"]


def test_a_behaviour_skills_derived_activities_are_guarded_and_checked(tmp_path, monkeypatch):
    from dataclasses import replace

    from ib2c.designer.execution import nodes
    from ib2c.designer.execution.monitors import Monitor
    from ib2c.library.navigation.skills_cone import SafetyCone

    class Shares(SafetyCone):
        """The safety cone with two derived activities: half of it, and 1.5 times it."""

        def derived(self, inputs, iota, rating, activity, out):
            out[0] = 0.5 * activity
            out[1] = 1.5 * activity

    # No library skill declares derived activities yet: one is stood in for the cone.
    ir = build_text(tmp_path, CONE).ir
    node = replace(ir.node("cone"), derived=("half", "more"))
    monkeypatch.setattr(nodes.registry, "lookup", lambda name: Shares)
    for monitor in (None, Monitor()):
        slots = Slots()
        slots.slot("dt", ir.dt)
        cone = nodes.executable(node, slots, monitor)
        values = list(slots.initial)
        values[slots.index["go"]] = 0.8
        for k, r in enumerate((5.0, 0.8, 5.0)):
            values[slots.index[f"scan[{k}]"]] = r
        cone.run(values, 0)
        # activity ι·r = 0.8 · 0.5 (as above): the half is 0.2, 1.5 times it 0.6 (in [0, 1])
        assert values[slots.index["cone.derived.half"]] == pytest.approx(0.2, abs=1e-12)
        assert values[slots.index["cone.derived.more"]] == pytest.approx(0.6, abs=1e-12)
        values[slots.index["go"]] = 1.0
        for k, r in enumerate((5.0, 0.4 + 0.8 * 0.25, 5.0)):  # ramp gives 0.75: a = 0.75
            values[slots.index[f"scan[{k}]"]] = r
        cone.run(values, 1)
        # 1.5 · 0.75 = 1.125 leaves [0, 1]: replaced by 0 (spec §2), and reported when monitored
        assert values[slots.index["cone.derived.half"]] == pytest.approx(0.375, abs=1e-12)
        assert values[slots.index["cone.derived.more"]] == 0.0
    assert [(v.cycle, v.behaviour, v.kind) for v in monitor.violations] == [
        (0, "cone", "derived"), (1, "cone", "meta_range")]
    assert "derived activity more" in monitor.violations[1].message


ENCODER = HEADER + """dt: 0.02
inputs:
  ticks: {unit: "1"}
sensing:
  encoder:
    skill: sensing.encoder_speed
    inputs: {ticks: ticks}
    params: {ticks_per_revolution: 4096, wheel_radius: 0.1}
    every: 2
"""


def test_a_module_run_every_second_cycle_is_given_twice_the_period(tmp_path):
    node, index, values = _wired(tmp_path, ENCODER, "encoder")
    values[index["ticks"]] = 0.0
    node.run(values, 0)  # the first count: no speed yet
    values[index["ticks"]] = 1024.0
    node.run(values, 1)  # not this module's cycle: nothing read, nothing written
    assert values[index["encoder.wheel_speed"]] == 0.0
    node.run(values, 2)
    # a quarter turn in 2 · 0.02 s: 2π · 1024 / (4096 · 0.04 s), and the rim 0.1 m out
    wheel_speed = 2 * math.pi * 1024 / (4096 * 0.04)
    assert values[index["encoder.wheel_speed"]] == pytest.approx(wheel_speed, rel=1e-12)
    assert values[index["encoder.speed"]] == pytest.approx(0.1 * wheel_speed, rel=1e-12)


FUSED_PAIR = HEADER + """inputs:
  a0: {kind: activity}
  a1: {kind: activity}
behaviours:
  c0:
    stimulation: a0
    outputs: {v: 10, w: 1}
    rating: 0.1
    activity: iota
  c1:
    stimulation: a1
    outputs: {v: 20, w: 3}
    rating: 0.5
    activity: iota
  f:
    fusion: weighted_average
    channels: [c0, c1]
    fuse: [v, w]
    stimulation: 1
outputs: {v: f.v, w: f.w}
"""


def test_a_fusion_writes_each_fused_value_to_its_own_output(tmp_path):
    from ib2c.designer.execution.interpreter import Interpreter

    net = Interpreter(build_text(tmp_path, FUSED_PAIR).ir)
    out = net.step({"a0": 0.2, "a1": 0.8})
    # spec §2.1's weighted_average example: u = 18, r = 0.42, a = 0.68; the second value
    # (0.2·1 + 0.8·3) / (0.2 + 0.8) = 2.6
    assert out["v"] == pytest.approx(18.0, abs=1e-12)
    assert out["w"] == pytest.approx(2.6, abs=1e-12)
    assert net.signal("f.target_rating") == pytest.approx(0.42, abs=1e-12)
    assert net.signal("f.activity") == pytest.approx(0.68, abs=1e-12)


DERIVED = HEADER + """inputs:
  go: {kind: activity}
behaviours:
  lead:
    stimulation: go
    outputs: {v: 0}
    rating: 0
    activity: iota
    derived: {half: activity / 2, more: 1.5 * activity}
    state:
      a: {init: 1, next: b}
      b: {init: 2, next: a}
outputs: {v: lead.v}
"""


def test_an_expression_behaviour_checks_its_derived_activities_and_swaps_state(tmp_path):
    from ib2c.designer.execution.interpreter import Interpreter
    from ib2c.designer.execution.monitors import Monitor

    ir = build_text(tmp_path, DERIVED).ir
    for monitor in (None, Monitor()):
        net = Interpreter(ir, monitor)
        net.step({"go": 0.4})
        # a_k = a/2 and 1.5·a with a = ι = 0.4: 0.2 and 0.6, the second above a (a_k ≤ a)
        assert net.signal("lead.derived.half") == pytest.approx(0.2, abs=1e-12)
        assert net.signal("lead.derived.more") == pytest.approx(0.6, abs=1e-12)
        # every next value is computed from the old state before any is stored: a swap
        assert (net.signal("state:lead.state.a"), net.signal("state:lead.state.b")) == (2.0, 1.0)
        net.step({"go": 0.4})
        assert (net.signal("state:lead.state.a"), net.signal("state:lead.state.b")) == (1.0, 2.0)
    assert [(v.cycle, v.kind) for v in monitor.violations] == [(0, "derived"), (1, "derived")]
    assert "derived activity more" in monitor.violations[0].message

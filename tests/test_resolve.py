"""Resolution to the IR: groups, params, references, delays, schedule, structural errors."""

from __future__ import annotations

from ib2c.designer.ir import GroupNode, SignalKind
from tests.helpers import FIXTURES, HEADER, build_text, codes, write

SAFETY = FIXTURES / "groups" / "safety.yaml"


def test_grouped_drive_flattens_members(tmp_path):
    from ib2c.designer.resolve import build

    ir = build(FIXTURES / "grouped_drive.yaml").ir
    names = [n.name for n in ir.nodes]
    assert names == ["safety", "safety.halt_on_range", "safety.halt_on_bump", "safety.halt",
                     "cruise", "fuse_v"]
    group = ir.node("safety")
    assert isinstance(group, GroupNode) and group.characteristic == "safety.halt"
    assert ir.param("safety.d_stop").value == 0.5  # overridden from 0.35
    member = ir.node("safety.halt_on_range")
    assert member.stimulation.kind is SignalKind.CONSTANT and member.stimulation.constant == 1.0
    assert [p.key for p in ir.params] == ["safety.d_stop"]
    # the group is scheduled after its characteristic, the members after nothing
    assert ir.order.index("safety") > ir.order.index("safety.halt")
    assert ir.order.index("cruise") > ir.order.index("safety")


def test_group_inhibition_reaches_members(tmp_path):
    write(tmp_path, "g.yaml", HEADER + """
inputs: {x: {range: [0, 1]}}
behaviours:
  inner:
    stimulation: group
    inhibition: [other]
    inputs: {x: x}
    outputs: {v: x}
    rating: 0
    activity: iota
  other:
    stimulation: 1
    outputs: {v: 0}
    rating: 0
    activity: iota
interface: {characteristic: inner}
outputs: {v: inner.v}
""")
    result = build_text(tmp_path, HEADER + """
inputs: {go: {kind: activity}, y: {range: [0, 1]}}
behaviours:
  boss:
    stimulation: 1
    outputs: {v: 0}
    rating: 0
    activity: iota
  g:
    group: g.yaml
    stimulation: go
    inhibition: [boss]
    inputs: {x: y}
outputs: {v: g.v}
""")
    assert result.ok, result.diagnostics
    inner = result.ir.node("g.inner")
    assert inner.stimulation.key == "go"
    assert [r.key for r in inner.inhibition] == ["g.other.activity", "boss.activity"]
    assert result.ir.node("g.other").inhibition == ()
    assert result.ir.node("g.inner").inputs[0].ref.key == "y"
    assert result.ir.outputs[0].ref.key == "g.v"


def test_nested_groups(tmp_path):
    write(tmp_path, "groups/leaf.yaml", HEADER + """
params: {k: 0.5}
behaviours:
  act:
    stimulation: group
    outputs: {v: k}
    rating: 0
    activity: iota
interface: {characteristic: act}
outputs: {v: act.v}
""")
    write(tmp_path, "groups/mid.yaml", HEADER + """
behaviours:
  leaf:
    group: leaf.yaml
    stimulation: group
    params: {k: 0.25}
interface: {characteristic: leaf}
outputs: {v: leaf.v}
""")
    result = build_text(tmp_path, HEADER + """
behaviours:
  mid:
    group: groups/mid.yaml
    stimulation: 1
outputs: {v: mid.v}
""")
    assert result.ok, result.diagnostics
    assert result.ir.param("mid.leaf.k").value == 0.25
    assert [n.name for n in result.ir.nodes] == ["mid", "mid.leaf", "mid.leaf.act"]
    assert result.ir.node("mid.leaf.act").stimulation.constant == 1.0


def test_group_checked_alone_has_implicit_input():
    from ib2c.designer.resolve import build

    ir = build(SAFETY).ir
    assert ir.inputs[-1].name == "group" and ir.inputs[-1].implicit
    assert ir.node("halt").stimulation.key == "group"


def test_group_errors(tmp_path):
    write(tmp_path, "nochar.yaml", HEADER + """
inputs: {x: {}}
behaviours:
  a:
    stimulation: 1
    outputs: {v: 0}
    rating: 0
    activity: iota
interface: {characteristic: a}
""")
    result = build_text(tmp_path, HEADER + """
inputs: {y: {}}
behaviours:
  g:
    group: nochar.yaml
    stimulation: 1
    inputs: {z: y}
    params: {nope: 1}
""")
    found = {code for code, _ in codes(result)}
    assert {"E202", "E305"} <= found


def test_reference_errors(tmp_path):
    result = build_text(tmp_path, HEADER + """
inputs: {d: {unit: m}}
behaviours:
  a:
    stimulation: 1
    inputs: {x: dd, y: b.vv, z: b.derived.nope, w: ghost.v}
    outputs: {v: 0}
    rating: 0
    activity: iota
  b:
    stimulation: 1
    outputs: {v: 0}
    rating: 0
    activity: iota
""")
    got = codes(result)
    assert ("E201", 8) in got and ("E203", 8) in got and ("E211", 8) in got
    hints = {d.hint for d in result.diagnostics}
    assert "did you mean `d`?" in hints and "did you mean `v`?" in hints


def test_fusion_channel_without_fused_output(tmp_path):
    result = build_text(tmp_path, HEADER + """
behaviours:
  a:
    stimulation: 1
    outputs: {v: 0}
    rating: 0
    activity: iota
  b:
    stimulation: 1
    outputs: {w: 0}
    rating: 0
    activity: iota
  f:
    fusion: maximum
    channels: [a, b]
    fuse: [v]
    stimulation: 1
""")
    assert codes(result) == [("E302", 17)]


def test_delayed_edge_breaks_loop(tmp_path):
    result = build_text(tmp_path, HEADER + """
inputs: {x: {range: [0, 1]}}
behaviours:
  a:
    stimulation: 1
    inputs: {x: x, other: {from: b.y, delay: 1, init: 0.5}}
    outputs: {y: 0.5 * (x + other)}
    rating: 0
    activity: iota
  b:
    stimulation: 1
    inputs: {other: a.y}
    outputs: {y: 0.5 * other}
    rating: 0
    activity: iota
outputs: {y: b.y}
""")
    assert result.ok, result.diagnostics
    ref = result.ir.node("a").inputs[1].ref
    assert (ref.delay, ref.init, ref.key) == (1, 0.5, "b.y")
    assert result.ir.order == ("a", "b")


def test_self_loop_is_algebraic(tmp_path):
    result = build_text(tmp_path, HEADER + """
behaviours:
  a:
    stimulation: 1
    inputs: {me: a.y}
    outputs: {y: me}
    rating: 0
    activity: iota
""")
    assert codes(result) == [("E301", 7)]


def test_unit_mismatch(tmp_path):
    result = build_text(tmp_path, HEADER + """
inputs: {d: {unit: m}}
behaviours:
  t:
    skill: behaviour.turn_to_bearing
    stimulation: 1
    inputs: {bearing: d}
outputs: {w: {from: t.omega, unit: m/s}}
""")
    got = codes(result)
    assert ("E208", 9) in got and ("E208", 10) in got


def test_skill_errors(tmp_path):
    result = build_text(tmp_path, HEADER + """
inputs: {b: {unit: rad}}
behaviours:
  t:
    skill: behaviour.turn_to_bering
    stimulation: 1
    inputs: {bearing: b}
  u:
    skill: behaviour.turn_to_bearing
    stimulation: 1
    inputs: {bearingg: b}
    params: {beta_max: 99, nope: 1}
""")
    got = {code for code, _ in codes(result)}
    assert {"E204", "E203", "E202", "E205", "E106"} <= got
    hint = next(d.hint for d in result.diagnostics if d.code == "E204")
    assert hint == "did you mean `behaviour.turn_to_bearing`?"


def test_names_and_types(tmp_path):
    result = build_text(tmp_path, HEADER + """
inputs: {d: {}}
behaviours:
  a:
    stimulation: 1
    inputs: {iota: d, x: d}
    outputs: {activity: 0, v: x < 1}
    rating: activity
    activity: rating
""")
    got = {code for code, _ in codes(result)}
    assert {"E210", "E207", "E206"} <= got


def test_schedule_is_deterministic_generations():
    from ib2c.designer.resolve import build

    ir = build(FIXTURES / "turn_and_stop.yaml").ir
    assert ir.schedule == (("stop",), ("turn_to_target", "cruise"), ("fuse_v", "hold_heading"),
                           ("fuse_rot",))


def test_characteristic_of_a_file_checked_on_its_own(tmp_path):
    result = build_text(tmp_path, HEADER + """
behaviours:
  a:
    stimulation: 1
    outputs: {v: 0}
    rating: 0
    activity: iota
interface: {characteristic: a}
""")
    assert codes(result) == [("E305", 10)]


def test_units_collide_inside_expressions(tmp_path):
    result = build_text(tmp_path, HEADER + """
inputs: {d: {unit: m, range: [0, 5]}, t: {unit: s, range: [0, 1]}, e: {unit: rad}}
params: {gain: {value: 2, unit: m}}
behaviours:
  b:
    stimulation: 1
    inputs: {d: d, t: t, e: e}
    outputs: {sum: d + t, near: "select(d < t, 1, 0)", fine: d - 0.3 + gain, angle: e + 1}
    rating: ramp(d, 0, t)
    activity: iota
outputs: {y: {from: b.fine, unit: rad}, z: {from: b.angle, unit: rad}}
""")
    got = {(d.code, d.line, d.column): d.message for d in result.diagnostics}
    assert got[("E208", 10, 20)] == "unit mismatch: `d + t` adds [m] and [s]"
    assert got[("E208", 10, 41)] == "unit mismatch: `d < t` compares [m] and [s]"  # after the quote
    assert got[("E208", 11, 13)] == "unit mismatch: `ramp(d, 0, t)` mixes [m] and [s]"
    # the inferred [m] of `fine` meets the declared [rad] of the network output
    assert got[("E208", 13, 21)] == ("unit mismatch: `b.fine` is in [m] but network output `y` "
                                     "expects [rad]")
    assert len(got) == 4  # `angle` in rad feeds `z` in rad: angles are pure numbers


def test_literals_take_the_unit_their_context_needs(tmp_path):
    result = build_text(tmp_path, HEADER + """
inputs: {d: {unit: m, range: [0, 5]}, v: {unit: m/s}}
behaviours:
  b:
    stimulation: 1
    inputs: {d: d, v: v}
    outputs: {u: "min(d / 5, 1) + max(v * 0.5, 0.1)", w: exp(-2 * d) + sin(d / 2)}
    rating: clamp(d / 5, 0, 1)
    activity: iota * rating
""")
    assert result.ok, [d.message for d in result.diagnostics]

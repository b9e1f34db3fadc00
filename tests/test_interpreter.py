"""The reference interpreter against spec §2 and §2.1, computed independently of its code."""

from __future__ import annotations

from fractions import Fraction

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.execution.monitors import Monitor
from tests.helpers import FIXTURES, HEADER, build_text


def fusion_network(tmp_path, mode: str, count: int, fused_inputs=True):
    """Channels whose activity, rating and output are network inputs a_c, r_c, u_c."""
    inputs = "\n".join(f"  a{c}: {{kind: activity}}\n  r{c}: {{range: [0, 1]}}\n  u{c}: {{}}"
                       for c in range(count))
    behaviours = "\n".join(f"""
  c{c}:
    stimulation: 1
    inputs: {{a: a{c}, r: r{c}, u: u{c}}}
    outputs: {{u: u}}
    rating: r
    activity: iota * a""" for c in range(count))
    text = HEADER + f"""
inputs:
  go: {{kind: activity}}
{inputs}
behaviours:{behaviours}
  f:
    fusion: {mode}
    channels: [{", ".join(f"c{c}" for c in range(count))}]
    fuse: [u]
    stimulation: go
outputs: {{u: f.u}}
"""
    result = build_text(tmp_path, text)
    assert result.ok, result.diagnostics
    return Interpreter(result.ir, Monitor())


def run_fusion(net, a, r, u, go=1.0):
    values = {"go": go}
    for c in range(len(a)):
        values.update({f"a{c}": a[c], f"r{c}": r[c], f"u{c}": u[c]})
    out = net.step(values)
    return out["u"], net.signal("f.activity"), net.signal("f.target_rating")


def test_spec_maximum_example(tmp_path):
    net = fusion_network(tmp_path, "maximum", 3)
    assert run_fusion(net, [0.2, 0.8, 0.8], [0.1, 0.5, 0.9], [10, 20, 30]) == (20.0, 0.8, 0.5)


def test_spec_weighted_average_example(tmp_path):
    net = fusion_network(tmp_path, "weighted_average", 2)
    u, a, r = run_fusion(net, [0.2, 0.8], [0.1, 0.5], [10, 20])
    assert u == pytest.approx(18, abs=1e-12) and a == pytest.approx(0.68, abs=1e-12)
    assert r == pytest.approx(0.42, abs=1e-12)


def test_all_zero_activity_rules(tmp_path):
    avg = fusion_network(tmp_path / "avg", "weighted_average", 2)
    assert run_fusion(avg, [0, 0], [0.2, 0.6], [1, 4]) == (2.5, 0.0, pytest.approx(0.4))
    wsum = fusion_network(tmp_path / "sum", "weighted_sum", 2)
    assert run_fusion(wsum, [0, 0], [0.2, 0.6], [1, 4]) == (0.0, 0.0, pytest.approx(0.4))
    mx = fusion_network(tmp_path / "max", "maximum", 2)
    assert run_fusion(mx, [0, 0], [0.2, 0.6], [1, 4]) == (1.0, 0.0, 0.2)


def test_weighted_sum_is_not_clipped(tmp_path):
    net = fusion_network(tmp_path, "weighted_sum", 2)
    u, a, r = run_fusion(net, [0.5, 0.5], [0.2, 0.6], [1, 2])
    assert u == 3.0 and a == 1.0 and r == pytest.approx(0.4)
    u, a, _ = run_fusion(net, [0.2, 0.4], [0, 0], [1, 1])
    assert u == pytest.approx(0.6 / 0.4) and a == pytest.approx(0.2 / 0.4)


def test_iota_scales_only_activity(tmp_path):
    net = fusion_network(tmp_path, "weighted_average", 2)
    u1, a1, r1 = run_fusion(net, [0.2, 0.8], [0.1, 0.5], [10, 20], go=1.0)
    u2, a2, r2 = run_fusion(net, [0.2, 0.8], [0.1, 0.5], [10, 20], go=0.25)
    assert (u1, r1) == (u2, r2) and a2 == pytest.approx(0.25 * a1)


def independent(mode, a, r, u, iota):
    """Spec §2.1 written out again in exact rational arithmetic, with no shared code."""
    p = len(a)
    k = max(range(p), key=lambda c: (a[c], -c))
    if mode == "maximum":
        return u[k], iota * a[k], r[k]
    a, r, u = ([Fraction(x) for x in xs] for xs in (a, r, u))
    total = sum(a, Fraction(0))
    if mode == "weighted_average":
        if total == 0:
            return float(sum(u) / p), 0.0, float(sum(r) / p)
        return (float(sum(x * y for x, y in zip(a, u, strict=True)) / total),
                float(Fraction(iota) * sum(x * x for x in a) / total),
                float(sum(x * y for x, y in zip(a, r, strict=True)) / total))
    top = max(a)
    if top == 0:
        return 0.0, 0.0, float(sum(r) / p)
    return (float(sum(x * y for x, y in zip(a, u, strict=True)) / top),
            float(Fraction(iota) * min(Fraction(1), sum(x * x for x in a) / top)),
            float(sum(x * y for x, y in zip(a, r, strict=True)) / total))


unit = st.floats(0, 1)
channels = st.integers(1, 5).flatmap(lambda p: st.tuples(
    st.lists(unit | st.sampled_from([0.0, 0.5, 1.0]), min_size=p, max_size=p),
    st.lists(unit, min_size=p, max_size=p),
    st.lists(st.floats(-100, 100), min_size=p, max_size=p)))


@pytest.mark.parametrize("mode", ["maximum", "weighted_average", "weighted_sum"])
@settings(max_examples=150, deadline=None)
@given(data=channels, iota=unit)
def test_fusion_matches_formulas_and_principle_4(tmp_path_factory, mode, data, iota):
    a, r, u = data
    net = _cached_network(tmp_path_factory, mode, len(a))
    got_u, got_a, got_r = run_fusion(net, a, r, u, go=iota)
    want_u, want_a, want_r = independent(mode, a, r, u, iota)
    assert got_u == pytest.approx(want_u, rel=1e-9, abs=1e-9)
    assert got_a == pytest.approx(want_a, rel=1e-9, abs=1e-12)
    assert got_r == pytest.approx(want_r, rel=1e-9, abs=1e-12)
    # Principle 4: min a_c·ι ≤ a ≤ min(1, Σa_c)·ι and min r_c ≤ r ≤ max r_c.
    eps = 1e-12
    assert min(a) * iota - eps <= got_a <= min(1.0, sum(a)) * iota + eps
    assert min(r) - eps <= got_r <= max(r) + eps


_networks: dict = {}


def _cached_network(factory, mode, count):
    key = (mode, count)
    if key not in _networks:
        _networks[key] = fusion_network(factory.mktemp(f"{mode}{count}"), mode, count)
    net = _networks[key]
    net.reset()
    return net


def test_turn_and_stop_cycle_by_hand():
    from ib2c.designer.resolve import build

    net = Interpreter(build(FIXTURES / "turn_and_stop.yaml").ir, Monitor())
    net.step({"bearing": -0.4, "distance": 0.65, "go": 1.0})
    s = net.signals
    stop_r = (0.65 - 1.0) / (0.3 - 1.0)  # ramp(d, d_slow, d_stop)
    assert s["stop"]["target_rating"] == pytest.approx(stop_r) and stop_r == pytest.approx(0.5)
    assert s["turn_to_target"]["iota"] == pytest.approx(1 - stop_r)
    turn_a = (1 - stop_r) * 0.5
    assert s["turn_to_target"]["activity"] == pytest.approx(turn_a)
    assert s["cruise"]["activity"] == pytest.approx(1 - stop_r)
    assert s["hold_heading"]["iota"] == pytest.approx(1 - turn_a)
    out = net.outputs
    # maximum of stop (0.5) and cruise (0.5): tie → first channel (stop), v = 0
    assert out["v"] == 0.0
    weights = [turn_a, 1 - turn_a]
    assert out["rot"] == pytest.approx((weights[0] * -0.5) / sum(weights))


def test_groups_semantics():
    from ib2c.designer.resolve import build

    net = Interpreter(build(FIXTURES / "grouped_drive.yaml").ir, Monitor())
    out = net.step({"front": 0.75, "bump": 0.0})
    s = net.signals
    assert s["safety.halt_on_range"]["activity"] == pytest.approx(0.5)  # ramp(0.75, 1.0, 0.5)
    assert s["safety"]["activity"] == s["safety.halt"]["activity"] == pytest.approx(0.5)
    assert s["safety"]["iota"] == 1.0
    assert s["cruise"]["iota"] == pytest.approx(0.5)
    assert out["v"] == 0.0  # tie 0.5/0.5 → first channel, the safety group
    out = net.step({"front": 0.75, "bump": 1.0})
    assert out["v"] == -0.05


def test_state_delay_and_init(tmp_path):
    result = build_text(tmp_path, HEADER + """
dt: 0.5
inputs: {x: {range: [0, 10]}}
behaviours:
  integrate:
    stimulation: 1
    inputs: {x: x, last: {from: echo.y, delay: 1, init: 7}}
    state: {total: {init: 1, next: total + x * dt}}
    outputs: {y: total, seen: last}
    rating: 0
    activity: iota
  echo:
    stimulation: 1
    inputs: {y: integrate.y}
    outputs: {y: y}
    rating: 0
    activity: iota
outputs: {y: integrate.y, seen: integrate.seen}
""")
    net = Interpreter(result.ir)
    rows = [net.step({"x": x}) for x in (2, 4, 6)]
    assert [r["y"] for r in rows] == [1.0, 2.0, 4.0]
    assert [r["seen"] for r in rows] == [7.0, 1.0, 2.0]
    net.reset()
    assert net.step({"x": 0})["y"] == 1.0


def test_meta_values_are_guarded_and_reported(tmp_path):
    result = build_text(tmp_path, HEADER + """
inputs: {x: {}, go: {kind: activity}}
behaviours:
  wild:
    stimulation: go
    inputs: {x: x}
    outputs: {v: x / 0}
    rating: x
    activity: iota * 2
    derived: {half: activity}
outputs: {v: wild.v}
""")
    monitor = Monitor()
    net = Interpreter(result.ir, monitor)
    net.step({"x": float("nan"), "go": 0.4})
    s = net.signals["wild"]
    assert s["target_rating"] == 0.0 and s["activity"] == 0.8 and s["iota"] == 0.4
    kinds = sorted(v.kind for v in monitor.violations)
    assert kinds == ["P1", "meta_range", "non_finite"]
    net.step({"x": 0.5, "go": 1.5})
    assert net.signals["wild"]["iota"] == 0.0  # activity input outside [0, 1] → 0
    assert any("activity input" in v.message for v in monitor.violations)


def test_principle_2_monitor(tmp_path):
    result = build_text(tmp_path, HEADER + """
inputs: {x: {range: [0, 1]}}
behaviours:
  drift:
    stimulation: 1
    inputs: {x: x}
    outputs: {v: 0}
    rating: 0
    activity: iota * x
""")
    monitor = Monitor()
    net = Interpreter(result.ir, monitor)
    net.step({"x": 0.2})
    net.step({"x": 0.3})
    assert [v.kind for v in monitor.violations] == ["P2"]
    assert monitor.violations[0].cycle == 1


def test_live_param_and_trace_row():
    from ib2c.designer.resolve import build

    ir = build(FIXTURES / "turn_and_stop.yaml").ir
    net = Interpreter(ir)
    net.set_param("beta_max", 0.4)
    out = net.step({"bearing": 0.2, "distance": 4, "go": 1})
    assert net.signal("turn_to_target.target_rating") == 0.5
    assert len(net.row()) == len(ir.trace_columns()) - 1
    assert net.row()[:2] == [out["v"], out["rot"]]
    net.reset()
    assert net.params["beta_max"] == 0.4


def test_skill_behaviour_runs(tmp_path):
    result = build_text(tmp_path, HEADER + """
inputs: {b: {unit: rad, range: [-3, 3]}}
behaviours:
  turn:
    skill: behaviour.turn_to_bearing
    stimulation: 1
    inputs: {bearing: b}
    params: {beta_max: 0.5}
outputs: {omega: turn.omega}
""")
    assert result.ok, result.diagnostics
    net = Interpreter(result.ir, Monitor())
    net.step({"b": 0.25})
    assert net.signal("turn.target_rating") == pytest.approx(0.5)
    assert net.signal("turn.activity") == pytest.approx(0.5)


def test_language_tour_numbers_by_hand():
    from pathlib import Path

    from ib2c.designer.check import check_network

    result = check_network(Path(__file__).parent / "networks" / "language_tour" / "net.yaml")
    assert not result.errors
    net = Interpreter(result.ir, Monitor())
    out = net.step({"d": 0.5, "op": 1.0})
    # left.m: rating ramp(0.5, 0, 2) = 0.25 = activity, u = 0.2 * 0.5 (gain overridden)
    assert net.signal("left.activity") == 0.25 and net.signal("left.u") == 0.1
    # right is stimulated by last cycle's left activity: 0 before the first cycle
    assert net.signal("right.iota") == 0.0
    # split: rating min(1, 2 * 0.25); select(0.5 < 1 and 0.25 > 0.1, -k, k) = -1
    assert net.signal("split.activity") == 0.5 and out["a"] == -1.0
    # weighted_sum over a = [0.25, 0, 0.25 (split.derived.half)], u = [0.1, 0.25, -1]
    assert out["u"] == pytest.approx((0.25 * 0.1 + 0.25 * -1.0) / 0.25)
    assert net.signal("f.activity") == pytest.approx(min(1, (0.25**2 * 2) / 0.25))
    assert net.signal("f.target_rating") == pytest.approx((0.25 * 0.25 + 0.25 * 0.5) / 0.5)
    net.step({"d": 1.5, "op": 0.5})
    assert net.signal("right.iota") == pytest.approx(0.25 * (1 - 0.375))


def test_a_failing_skill_is_reported_with_cycle_and_node(tmp_path, monkeypatch):
    from ib2c.designer.execution.interpreter import CycleError
    from ib2c.library import registry
    from ib2c.library.signature import Port, Signature, SkillKind
    from ib2c.library.skill import Module

    class Fragile(Module):
        signature = Signature("test.fragile", SkillKind.SENSING, "Fails above 1.",
                              inputs=(Port("x"),), outputs=(Port("y"),))

        def step(self, inputs, dt, outputs):
            if inputs[0] > 1:
                raise ValueError("too large")
            outputs[0] = inputs[0]

    registry.load()
    # Registered for this test only, so no other test sees a skill without vectors.
    monkeypatch.setitem(registry._skills, "test.fragile", Fragile)
    result = build_text(tmp_path, HEADER + """
inputs: {x: {}}
sensing:
  f: {skill: test.fragile, inputs: {x: x}}
behaviours:
  b:
    stimulation: 1
    inputs: {y: f.y}
    outputs: {v: y}
    rating: 0
    activity: iota
outputs: {v: b.v}
""")
    net = Interpreter(result.ir)
    assert net.step({"x": 0.5})["v"] == 0.5
    with pytest.raises(CycleError) as exc:
        net.step({"x": 2.0})
    assert (exc.value.cycle, exc.value.node) == (1, "f") and "too large" in str(exc.value)


@pytest.mark.parametrize("mode", ["weighted_average", "weighted_sum"])
def test_a_subnormal_activity_keeps_the_rating_and_output(tmp_path, mode):
    # a·r = 5e-324 · 0.5 rounds to 0: the unnormalised Σa·r / Σa gave r = 0 ∉ [0.5, 0.5].
    net = fusion_network(tmp_path / "one", mode, 1)
    u, a, r = run_fusion(net, [5e-324], [0.5], [3.0])
    assert (u, a, r) == (3.0, 5e-324, 0.5)
    net = fusion_network(tmp_path / "two", mode, 2)
    u, a, r = run_fusion(net, [5e-324, 5e-324], [0.25, 0.75], [2.0, 4.0])
    assert (u, r) == ((3.0, 0.5) if mode == "weighted_average" else (6.0, 0.5))
    # Σa²/Σa = 5e-324 and min(1, Σa²/max a) = 1e-323; w_c·a_c = 0.5 · 5e-324 may round to 0.
    assert a == 1e-323 if mode == "weighted_sum" else 0.0 <= a <= 5e-324


def test_a_derived_activity_out_of_range_is_reported_by_name(tmp_path):
    result = build_text(tmp_path, HEADER + """
inputs: {go: {kind: activity}}
behaviours:
  lead:
    stimulation: go
    outputs: {v: 0}
    rating: 0
    activity: iota
    derived: {over: 3 * activity}
outputs: {v: lead.v}
""")
    monitor = Monitor()
    net = Interpreter(result.ir, monitor)
    net.step({"go": 0.5})
    assert net.signal("lead.derived.over") == 0.0  # 1.5 is outside [0, 1] → 0
    messages = [v.message for v in monitor.violations if v.kind == "meta_range"]
    assert messages == ["derived activity over 1.5 is outside [0, 1]; replaced by 0"]


def test_principle_2_is_not_applied_to_fusion_behaviours(tmp_path):
    # Both channels sit in their goal state (r = 0) while one's activation changes: the fused
    # activity follows (principle 4) although the fusion's own rating is 0 and its iota fixed.
    net = fusion_network(tmp_path, "weighted_average", 2)
    run_fusion(net, [0.2, 0.8], [0.0, 0.0], [1, 2])
    run_fusion(net, [0.5, 0.8], [0.0, 0.0], [1, 2])
    assert net.signal("f.target_rating") == 0.0 and net.signal("f.iota") == 1.0
    kinds = [(v.behaviour, v.kind) for v in net.monitor.violations]
    assert ("f", "P2") not in kinds
    assert ("c0", "P2") in kinds  # the channel whose activity changed in its goal state


def test_forced_stimulation_enabled_disabled_and_auto(tmp_path):
    result = build_text(tmp_path, HEADER + """
inputs: {go: {kind: activity}, d: {range: [0, 1]}}
behaviours:
  b:
    stimulation: go
    inputs: {d: d}
    outputs: {v: d}
    rating: d
    activity: iota
outputs: {v: b.v}
""")
    assert result.ok, result.diagnostics
    net = Interpreter(result.ir, Monitor())

    def activity() -> float:
        net.step({"go": 0.25, "d": 0.5})
        return net.signal("b.activity")

    assert activity() == 0.25
    net.force_stimulation("b", 1.0)
    assert activity() == 1.0
    net.force_stimulation("b", 0.0)
    assert activity() == 0.0
    net.force_stimulation("b", 0.75)  # a constant no slot holds yet
    assert activity() == 0.75
    net.force_stimulation("b", None)
    assert activity() == 0.25  # the wired source, not the last forced value
    with pytest.raises(KeyError):
        net.force_stimulation("nobody", 1.0)
    assert net.map_images() == {} and net.plans() == {}  # no module maps or plans
    with pytest.raises(ValueError):
        net.step_values([0.25])  # d is missing


@pytest.mark.parametrize("beta_max", [0.25, 1.0])
def test_a_skill_param_set_live_acts_as_if_declared(tmp_path, beta_max: float):
    network = HEADER + """
inputs: {b: {unit: rad, range: [-3, 3]}}
behaviours:
  turn:
    skill: behaviour.turn_to_bearing
    stimulation: 1
    inputs: {bearing: b}
    params: {beta_max: BETA}
outputs: {omega: turn.omega}
"""
    nets = []
    for declared, monitor in ((0.5, None), (beta_max, Monitor())):  # a skill runs unmonitored
        result = build_text(tmp_path / str(declared), network.replace("BETA", str(declared)))
        assert result.ok, result.diagnostics
        nets.append(Interpreter(result.ir, monitor))
    live, fresh = nets
    live.set_param("turn.beta_max", beta_max)
    for net in nets:
        net.step({"b": 0.2})
    for signal in ("turn.target_rating", "turn.activity", "turn.omega"):
        assert live.signal(signal) == fresh.signal(signal), signal

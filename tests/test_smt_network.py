"""The network model's terms are the network's meta signals as the interpreter computes them.

Where a behaviour's cone holds only network inputs, its composed terms must be pinned to the
interpreter's values once the inputs are; where it reads what cannot be composed (a delayed
value, state, a skill), the facts must admit every value the interpreter reaches and state what
the declarations promise (a range, principle 1, a = ι·r).
"""

from __future__ import annotations

import dataclasses
import itertools
from pathlib import Path

import pytest
import z3

from ib2c.designer.check import check_network
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.smt import number
from ib2c.designer.smt_network import NetworkModel
from ib2c.library import registry

TOLERANCE = 1e-9

# Every way one expression behaviour reads another: activity (inhibition), target rating and
# a derived activity (stimulation), an output (an input), and a fusion of a derived channel.
COMPOSED = """ib2c: 1
network: composed
dt: 0.02
inputs:
  d: {unit: m, range: [0, 4]}
  b: {unit: rad, range: [-2, 2]}
  go: {kind: activity}
params:
  gain: 0.5
behaviours:
  near:
    stimulation: go
    inputs: {d: d}
    outputs: {v: 0, w: d * gain}
    rating: ramp(d, 2, 0.5)
    activity: iota * rating
    derived: {half: 0.5 * activity, over: 2 * activity}
  far:
    stimulation: near.target_rating
    inputs: {d: d}
    outputs: {v: 0.4}
    rating: ramp(d, 1, 3)
    activity: iota * rating
  turn:
    stimulation: 1
    inhibition: [near, far]
    inputs: {b: b, w: near.w}
    outputs: {rot: clamp(b * w, -1, 1)}
    rating: min(abs(b) / 2, 1)
    activity: iota * rating
  tied:
    stimulation: near
    inhibition: [far]
    inputs: {a: near, far: d}
    outputs: {v: 0}
    rating: clamp(a + far / 8, 0, 1)
    activity: iota * rating
  echo:
    stimulation: near.derived.half
    outputs: {v: 0.2}
    rating: 0
    activity: iota
  asleep:
    stimulation: 0
    outputs: {v: 0.3}
    rating: 0
    activity: iota
  follow:
    stimulation: near.derived.half
    inhibition: [turn, near.derived.over]
    inputs: {r: turn.rot}
    outputs: {v: 0.1 + 0.1 * r}
    rating: abs(r)
    activity: iota
  fuse_v:
    fusion: maximum
    channels: [near, far, follow, near.derived.half, asleep, echo, tied]
    fuse: [v]
    stimulation: 1
outputs:
  v: {from: fuse_v.v}
  rot: {from: turn.rot}
"""

# What cannot be composed: skills, a delayed activity, state.
CUT = """ib2c: 1
network: cut
dt: 0.02
inputs:
  d: {unit: m, range: [0, 4]}
  go: {kind: activity}
  rate: {unit: rad/s, range: [-1, 1]}
  flight: {unit: s, range: [0, 1e-7]}
sensing:
  gyro:
    skill: sensing.gyro_heading
    inputs: {rate: rate}
  laser:
    skill: sensing.laser_range
    inputs: {time_of_flight: flight}
behaviours:
  steer:
    stimulation: 1
    inputs: {h: gyro.heading, r: laser.range, v: stop.v}
    outputs: {w: 0}
    rating: select(h > 3.2 or h < -3.2 or r < 0, 0, 1) * clamp(v, 0, 1)
    activity: iota
  stop:
    skill: behaviour.stop_at_distance
    stimulation: go
    inputs: {distance: d}
  avoid:
    skill: navigation.avoid_wall
    stimulation: 1
    inhibition: [stop]
    inputs: {distance: d}
  late:
    stimulation: {from: stop, delay: 1}
    inputs: {d: d}
    outputs: {v: 0.2}
    rating: select(count > 3, 0, select(count >= 2, 1, 0.5)) * ramp(d, 0, 4)
    activity: iota * rating
    state: {count: {init: 0, next: min(count + 1, 3), range: [0, 3]}}
  fuse_v:
    fusion: maximum
    channels: [stop, late, avoid]
    fuse: [v]
    stimulation: 1
outputs:
  v: {from: fuse_v.v}
"""

ROOT = Path(__file__).parent


def _ir(tmp_path: Path, text: str):
    path = tmp_path / "network.yaml"
    path.write_text(text)
    return check_network(path).ir


def _near(term: z3.ArithRef, value: float) -> z3.BoolRef:
    margin = TOLERANCE * (1 + abs(value))
    return z3.And(term >= number(value - margin), term <= number(value + margin))


def _check(*facts: z3.BoolRef) -> z3.CheckSatResult:
    solver = z3.Solver()
    solver.set("timeout", 10000)
    solver.add(*facts)
    return solver.check()


def _pinned(model: NetworkModel, point: dict[str, float]) -> list[z3.BoolRef]:
    return [model.inputs[name] == number(value) for name, value in point.items()
            if name in model.inputs]


def _terms(model: NetworkModel, name: str) -> dict[str, z3.ArithRef]:
    model.meta(name)
    return model.terms(name)


def test_composed_terms_are_the_interpreters_values(tmp_path: Path) -> None:
    ir = _ir(tmp_path, COMPOSED)
    model = NetworkModel(ir)
    # Readers first: each reads what it needs before that is composed on its own.
    terms = {name: _terms(model, name)
             for name in ("echo", "fuse_v", "follow", "turn", "far", "near", "asleep",
                          "tied")}
    assert set(terms["near"]) == {"iota", "target_rating", "activity", "derived.half",
                                  "derived.over", "v", "w"}
    interpreter = Interpreter(ir)
    for d, b, go in itertools.product([0.0, 0.25, 1.5, 2.5, 4.0], [-2.0, 1.0], [0.0, 0.5, 1.0]):
        point = {"d": d, "b": b, "go": go}
        interpreter.step(point)
        solver = z3.Solver()
        solver.add(*model.facts, *_pinned(model, point))
        for name, ports in terms.items():
            for port, term in ports.items():
                value = interpreter.signal(f"{name}.{port}")
                solver.push()
                solver.add(z3.Not(_near(term, value)))
                assert solver.check() == z3.unsat, (name, port, point, value)
                solver.pop()


def test_terms_read_past_a_delay_state_or_skill_admit_what_the_interpreter_reaches(
        tmp_path: Path) -> None:
    ir = _ir(tmp_path, CUT)
    model = NetworkModel(ir)
    names = ("stop", "avoid", "late", "steer", "fuse_v")
    terms = {name: _terms(model, name) for name in names}
    interpreter = Interpreter(ir)
    for d, go in [(0.1, 1.0), (3.0, 0.5), (0.5, 0.0), (2.0, 1.0), (0.2, 1.0), (1.0, 1.0)]:
        point = {"d": d, "go": go, "rate": 0.5, "flight": 1e-8}
        interpreter.step(point)
        reached = [_near(term, interpreter.signal(f"{name}.{port}"))
                   for name in names for port, term in terms[name].items()]
        assert _check(*model.facts, *_pinned(model, point), *reached) == z3.sat, point


def test_what_the_declarations_promise_is_proved(tmp_path: Path) -> None:
    model = NetworkModel(_ir(tmp_path, CUT))
    stop, avoid, late = (_terms(model, n) for n in ("stop", "avoid", "late"))

    def proved(claim: z3.BoolRef) -> bool:
        return _check(*model.facts, z3.Not(claim)) == z3.unsat

    # Principle 1 of both skills; a = ι·r only where the signature says so.
    assert proved(stop["activity"] <= stop["iota"])
    assert proved(avoid["activity"] <= avoid["iota"])
    assert proved(stop["activity"] == stop["iota"] * stop["target_rating"])
    assert not proved(avoid["activity"] == avoid["iota"] * avoid["target_rating"])
    for ports in (stop, avoid):
        assert proved(z3.And(ports["target_rating"] >= 0, ports["target_rating"] <= 1,
                             ports["activity"] >= 0))
    # The inhibited skill: ι = 1 − a_stop, which the inputs alone do not fix.
    assert proved(avoid["iota"] == 1 - stop["activity"])
    # The delayed activity is somewhere in [0, 1], not fixed by the inputs of this cycle.
    for value in (0.0, 1.0):
        assert _check(*model.facts, late["iota"] == value) == z3.sat
    assert _check(*model.facts, z3.Or(late["iota"] < 0, late["iota"] > 1)) == z3.unsat


def test_an_input_unbounded_at_one_end_is_bounded_at_the_other(tmp_path: Path) -> None:
    model = NetworkModel(_ir(tmp_path, """ib2c: 1
network: half
inputs:
  low: {unit: m, range: [-.inf, 2]}
  high: {unit: m, range: [-1, .inf]}
behaviours:
  a:
    stimulation: 1
    inputs: {low: low, high: high}
    outputs: {v: 0}
    rating: ramp(low + high, 1, 3)
    activity: iota * rating
outputs:
  v: {from: a.v}
"""))
    model.activity("a")
    low, high = model.inputs["low"], model.inputs["high"]
    for fact, possible in [(low == -1e9, z3.sat), (low == 2, z3.sat), (low > 2, z3.unsat),
                           (high == 1e9, z3.sat), (high == -1, z3.sat), (high < -1, z3.unsat)]:
        assert _check(*model.facts, fact) == possible, fact


@pytest.mark.parametrize("declared", ["nothing", "no signature"])
def test_a_skill_that_declares_no_principle_is_a_meta_signal_and_no_more(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, declared: str) -> None:
    ir = _ir(tmp_path, CUT)
    signature = registry.signature("behaviour.stop_at_distance")
    monkeypatch.setattr(registry, "signature", lambda name: None if declared == "no signature"
                        else dataclasses.replace(signature, properties=frozenset()))
    model = NetworkModel(ir)
    stop = _terms(model, "stop")
    for name in ("activity", "target_rating"):
        # Meta signals are in [0, 1]: both ends are possible, nothing past them.
        for value, possible in [(0, z3.sat), (1, z3.sat), (-0.01, z3.unsat), (1.01, z3.unsat)]:
            assert _check(*model.facts, stop[name] == value) == possible, (name, value)
    # Neither a ≤ ι nor a = ι·r is claimed.
    assert _check(*model.facts, stop["activity"] > stop["iota"]) == z3.sat
    assert _check(*model.facts, stop["activity"] < stop["iota"] * stop["target_rating"]) \
        == z3.sat


def test_a_state_variable_keeps_its_declared_range(tmp_path: Path) -> None:
    model = NetworkModel(_ir(tmp_path, CUT))
    rating = model.rating("late")
    (d,) = model.inputs.values()
    # count in [0, 3]: both of its branches are reachable, the one past 3 is not.
    for value, possible in [(0.5, z3.sat), (0.25, z3.sat), (0, z3.unsat)]:
        assert _check(*model.facts, d == 2, rating == value) == possible, value


def test_a_module_output_keeps_its_declared_range_and_a_skill_output_is_free(
        tmp_path: Path) -> None:
    ir = _ir(tmp_path, CUT)
    model = NetworkModel(ir)
    rating = model.rating("steer")
    v = model.signal({local.name: local.ref for local in ir.node("steer").inputs}["v"])
    # heading in [−π, π] and range ≥ 0: the select is 1, so the rating is v clamped.
    assert _check(*model.facts, rating != z3.If(v < 0, 0, z3.If(v > 1, 1, v))) == z3.unsat
    # v of the skill has no declared range.
    for value in (-5, 5):
        assert _check(*model.facts, v == value) == z3.sat


def test_a_group_has_its_characteristic_members_rating_and_activity() -> None:
    ir = check_network(ROOT / "fixtures" / "grouped_drive.yaml").ir
    model = NetworkModel(ir)
    group, cruise = _terms(model, "safety"), _terms(model, "cruise")
    characteristic = _terms(model, ir.node("safety").characteristic)
    interpreter = Interpreter(ir)
    for front, bump in itertools.product([0.0, 0.3, 0.6, 2.0, 5.0], [0.0, 0.5, 1.0]):
        point = {"front": front, "bump": bump}
        interpreter.step(point)
        for name, ports in (("safety", group), ("cruise", cruise)):
            for port, term in ports.items():
                value = interpreter.signal(f"{name}.{port}")
                assert _check(*model.facts, *_pinned(model, point),
                              z3.Not(_near(term, value))) == z3.unsat, (name, port, point)
    assert group["activity"].eq(characteristic["activity"])
    assert group["target_rating"].eq(characteristic["target_rating"])


def test_a_cone_takes_the_facts_and_inputs_of_what_its_term_reads(tmp_path: Path) -> None:
    model = NetworkModel(_ir(tmp_path, COMPOSED))
    # Composed first, so the cones below must find its facts by what reads them.
    model.activity("follow")
    near = model.cone(lambda m: m.activity("near") > 0.5)
    assert set(near.inputs) == {"d", "go"}
    assert set(near.facts) <= set(model.facts)
    # The cone alone decides: a = go·ramp(d, 2, 0.5) > 0.5 needs d < 1.25.
    assert _check(near.term, *near.facts, near.inputs["d"] >= 1.25) == z3.unsat
    assert _check(near.term, *near.facts, near.inputs["d"] <= 1) == z3.sat
    turn = model.cone(lambda m: m.iota("turn") > 0.5)
    # Composing ι composes the behaviour's rating too, which reads b.
    assert set(turn.inputs) == {"b", "d", "go"} and turn.cut == ()
    # ι of turn is 1 − max(a_near, a_far): above 0.5 only when both are below 0.5.
    assert _check(turn.term, *turn.facts, turn.inputs["d"] <= 1, turn.inputs["go"] == 1) \
        == z3.unsat
    follow = model.cone(lambda m: m.activity("follow"))
    assert set(follow.inputs) == {"d", "b", "go"}
    # Facts of terms nothing here reads stay out: ramp(d, 1, 3) of far is not needed by near.
    assert len(near.facts) < len(follow.facts)


def test_a_cone_cut_after_a_limit_bounds_the_behaviours_past_it(tmp_path: Path) -> None:
    model = NetworkModel(_ir(tmp_path, COMPOSED))
    whole = model.cone(lambda m: m.activity("follow") > 0)
    marks = {}

    def enclosure(name: str) -> list[z3.BoolRef]:
        marks[name] = z3.Bool(f"enclosed {name}")
        return [marks[name]]

    for limit in (0, 1, 10**6):
        cut = model.cone(lambda m: m.activity("follow") > 0, limit, enclosure)
        kept = set(cut.facts) - set(marks.values())
        assert kept <= set(whole.facts)
        if limit == 10**6:
            assert cut.cut == () and kept == set(whole.facts)
        else:
            assert cut.cut and set(cut.cut) <= {"follow", "near", "far", "turn"}
            assert {marks[name] for name in cut.cut} <= set(cut.facts)
    # Cut at once: the queried behaviour itself is bounded by its enclosure alone.
    assert model.cone(lambda m: m.activity("follow") > 0, 0, enclosure).facts \
        == [marks["follow"]]


@pytest.mark.parametrize("fixture", ["turn_and_stop.yaml", "priority_arbitration.yaml"])
def test_the_fixtures_fused_terms_are_the_interpreters(fixture: str) -> None:
    ir = check_network(ROOT / "fixtures" / fixture).ir
    model = NetworkModel(ir)
    fused = [node.name for node in ir.nodes if hasattr(node, "channels")]
    terms = {name: _terms(model, name) for name in fused}
    interpreter = Interpreter(ir)
    inputs = [(i.name, i.bounds or (0.0, 1.0)) for i in ir.inputs]
    for k in range(12):
        point = {name: lo + (hi - lo) * ((k * (j + 5)) % 12) / 11
                 for j, (name, (lo, hi)) in enumerate(inputs)}
        interpreter.step(point)
        for name, ports in terms.items():
            for port, term in ports.items():
                value = interpreter.signal(f"{name}.{port}")
                assert _check(*model.facts, *_pinned(model, point),
                              z3.Not(_near(term, value))) == z3.unsat, (name, port, point)


def test_a_cone_of_a_derived_activity_or_an_output_brings_its_behaviours_facts(
        tmp_path: Path) -> None:
    ir = _ir(tmp_path, COMPOSED)
    model = NetworkModel(ir)
    model.activity("fuse_v")  # everything composed: the ports below are read from the cache
    half = ir.node("follow").stimulation
    width = {local.name: local.ref for local in ir.node("turn").inputs}["w"]
    # half = a/2 ≤ 0.5 and w = 0.5·d ≤ 2 need near's facts and d's range.
    for ref, most in ((half, 0.5), (width, 2.0)):
        cone = model.cone(lambda m, r=ref, x=most: m.signal(r) > x)
        assert set(cone.inputs) == {"d", "go"}, ref.key
        assert _check(cone.term, *cone.facts) == z3.unsat, ref.key
        assert _check(model.signal(ref) > most - 0.01, *cone.facts) == z3.sat, ref.key


PAIR = """ib2c: 1
network: pair
inputs:
  d: {unit: m, range: [0, 4]}
  e: {unit: m, range: [0, 4]}
behaviours:
  a:
    stimulation: 1
    inputs: {d: d}
    outputs: {v: 0}
    rating: min(sqrt(d) / 2, 1)
    activity: iota * rating
  b:
    stimulation: 1
    inputs: {e: e}
    outputs: {v: 0}
    rating: min(sqrt(e) / 2, 1)
    activity: iota * rating
  c:
    stimulation: 1
    inputs: {e: e}
    outputs: {v: 0}
    rating: min(sqrt(e) / 3, 1)
    activity: iota * rating
  top:
    stimulation: 1
    inhibition: [a, b, c]
    outputs: {v: 1}
    rating: 0
    activity: iota
outputs:
  v: {from: top.v}
"""


def test_a_cut_takes_the_nearest_behaviours_whole_until_the_limit(tmp_path: Path) -> None:
    # a, b and c are read side by side; each brings a few facts of its own (sqrt's).
    model = NetworkModel(_ir(tmp_path, PAIR))
    own = {name: set(model.cone(lambda m, n=name: m.activity(n) > 0).facts) for name in "abc"}
    counts = set()
    for limit in range(16):
        cut = model.cone(lambda m: m.activity("top") > 0, limit, lambda name: [])
        if "top" in cut.cut:
            continue  # a, b and c lie behind it
        for name in set("abc") - set(cut.cut):
            assert own[name] <= set(cut.facts), (limit, name)
        counts.add(len(cut.cut))
    # Past the limit every further behaviour is cut: each of none, one and two of the three.
    assert counts == {0, 1, 2}

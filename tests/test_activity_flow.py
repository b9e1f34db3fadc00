"""The activity graph, its cycles and the activity-flow warnings."""

from __future__ import annotations

from pathlib import Path

import pytest

from ib2c.designer.activity_flow import activity_graph, cycles, relations
from ib2c.designer.check import check_network
from tests.blocked_network import count_activation_questions, write_blocked_network

ROOT = Path(__file__).parent
PRINCIPLES = ROOT / "networks" / "principles"


def _ir(path: Path):
    return check_network(path).ir


def test_edges_are_typed_as_in_the_spec_example() -> None:
    graph = activity_graph(_ir(ROOT / "fixtures" / "turn_and_stop.yaml"))
    kinds = {(u, v, k) for u, v, k in graph.edges(data="kind")}
    assert ("input:go", "turn_to_target", "stimulation") in kinds
    assert ("stop", "cruise", "inhibition") in kinds
    assert ("stop", "fuse_v", "transfer") in kinds and ("cruise", "fuse_v", "transfer") in kinds
    assert graph.nodes["fuse_v"]["kind"] == "fusion"


def test_group_characteristic_hands_activity_to_the_group() -> None:
    graph = activity_graph(_ir(ROOT / "fixtures" / "grouped_drive.yaml"))
    assert graph.has_edge("safety.halt", "safety")
    assert graph.nodes["safety"]["kind"] == "group"
    assert graph.nodes["safety.halt_on_bump"]["group"] == "safety"


def test_mutual_inhibition_is_one_cycle_with_both_behaviours() -> None:
    result = check_network(PRINCIPLES / "mutual_inhibition_cycle.yaml")
    assert cycles(activity_graph(result.ir)) == [["left", "right"]]
    (warning,) = [d for d in result.diagnostics if d.code == "W401"]
    assert "left → right → left" in warning.message and len(warning.related) == 2


def test_acyclic_examples_have_no_cycle() -> None:
    for name in ("turn_and_stop.yaml", "priority_arbitration.yaml", "grouped_drive.yaml"):
        assert cycles(activity_graph(_ir(ROOT / "fixtures" / name))) == []


def test_fallback_channels_keep_outputs_active() -> None:
    # turn_and_stop: cruise = 1 - stop and hold_heading = 1 - turn: never all idle.
    for name in ("turn_and_stop.yaml", "priority_arbitration.yaml", "grouped_drive.yaml"):
        assert not [d for d in check_network(ROOT / "fixtures" / name).diagnostics
                    if d.code == "W405"]


def test_stale_command_witness_replays_in_the_interpreter() -> None:
    from ib2c.designer.execution.interpreter import Interpreter

    result = check_network(PRINCIPLES / "stale_command.yaml")
    (warning,) = [d for d in result.diagnostics if d.code == "W405"]
    d = dict(warning.counterexample.assignment)["d"]
    assert 1.0 <= d <= 2.0  # where both ramps are 0, derived from the formulas
    interpreter = Interpreter(result.ir)
    interpreter.step({"d": d})
    assert interpreter.signal("near.activity") == 0 == interpreter.signal("far.activity")


def test_never_stimulated_and_never_active(tmp_path: Path) -> None:
    path = tmp_path / "dead.yaml"
    path.write_text("""ib2c: 1
network: dead
inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  asleep:
    stimulation: 0
    outputs: {v: 0}
    rating: 0
    activity: iota
  idle:
    stimulation: 1
    inputs: {d: d}
    outputs: {v: 1}
    rating: ramp(d, 6, 7)
    activity: iota * rating
  fuse:
    fusion: maximum
    channels: [asleep, idle]
    fuse: [v]
    stimulation: 1
outputs:
  v: {from: fuse.v}
""")
    found = {(d.code, d.message.split("`")[1]) for d in check_network(path).diagnostics}
    assert ("W402", "asleep") in found and ("W402", "idle") in found
    assert ("W405", "v") in found


def test_an_exhausted_resource_limit_is_an_undecided_note(tmp_path: Path) -> None:
    path = tmp_path / "dead.yaml"
    test_never_stimulated_and_never_active(tmp_path)  # writes the network
    starved = check_network(path, flow_rlimit=1).diagnostics
    assert not [d for d in starved if d.code == "W405"]
    (note,) = [d for d in starved if d.code == "W409"]
    assert note.severity == "note" and "`v`" in note.message
    # The limit counts solver steps, not time: the same network, the same verdicts.
    again = check_network(path, flow_rlimit=1).diagnostics
    assert [d.message for d in again] == [d.message for d in starved]


def test_intervals_prove_a_shadowed_behaviour_without_the_solver(tmp_path: Path) -> None:
    from ib2c.designer.activity_ranges import MetaRanges

    path = tmp_path / "shadow.yaml"
    path.write_text("""ib2c: 1
network: shadow
inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  boss:
    stimulation: 1
    inputs: {d: d}
    outputs: {v: 1}
    rating: ramp(d, 8, 9)
    activity: select(rating < 0.5, iota, iota * rating)
  minion:
    stimulation: 1
    inhibition: [boss]
    inputs: {d: d}
    outputs: {v: 0}
    rating: ramp(d, 0, 5)
    activity: iota * rating
  fuse:
    fusion: maximum
    channels: [boss, minion]
    fuse: [v]
    stimulation: 1
outputs:
  v: {from: fuse.v}
""")
    result = check_network(path, flow_rlimit=1)  # no solver query could decide anything
    ranges = MetaRanges(result.ir)
    assert ranges.activity("boss").lo == 1 and ranges.iota("minion").hi == 0
    assert ranges.activity("minion").hi == 0 < ranges.activity("boss").hi
    (warning,) = [d for d in result.diagnostics if d.code == "W403"]
    assert "`minion` is always fully inhibited by `boss`" in warning.message


def test_unused_output_and_missing_fusion() -> None:
    result = check_network(ROOT / "fixtures" / "stimulation_bad_rating.yaml")
    codes = {(d.code, d.line) for d in result.diagnostics}
    assert ("W404", 14) in codes and ("W406", 25) in codes


def test_relations_sources_and_sinks() -> None:
    graph = activity_graph(_ir(ROOT / "fixtures" / "priority_arbitration.yaml"))
    seek = relations(graph, "seek")
    assert seek.inhibited_by == ("escape", "avoid")
    assert seek.transfers_to == ("arbiter",)
    assert ("escape", "constantly stimulated") in seek.sources
    assert any(b == "arbiter" and "fusion" in why for b, why in seek.sinks)


_TWINS = """ib2c: 1
network: twins
inputs:
  d: {unit: m, range: [0, 1]}
behaviours:
  copy:
    stimulation: 1
    inputs: {d: d}
    outputs: {y: sqrt(d), w: d, v: 0}
    rating: 0
    activity: iota
  gap:
    stimulation: 1
    inputs: {y: copy.y, w: copy.w}
    outputs: {v: 1}
    rating: sqrt(w)
    activity: iota * select(y * y - w > 0.5, 1, 0)
  fuse:
    fusion: maximum
    channels: [copy, gap]
    fuse: [v]
    stimulation: 1
outputs:
  v: {from: fuse.v}
"""


def test_a_cut_cone_leaves_out_the_facts_past_it_and_bounds_their_terms(tmp_path: Path) -> None:
    import z3

    from ib2c.designer.smt_network import NetworkModel

    path = tmp_path / "twins.yaml"
    path.write_text(_TWINS)
    result = check_network(path)
    model = NetworkModel(result.ir)
    whole = model.cone(lambda m: m.activity("gap") > 0)
    marker = z3.Bool("enclosed")
    cut = model.cone(lambda m: m.activity("gap") > 0, 1, lambda name: [marker])
    # gap brings its own facts (sqrt(w)); copy, read past the first fact, is cut off.
    assert whole.cut == () and cut.cut == ("copy",)
    # d's range [0, 1] is a fact of the input copy reads: left out, the enclosure in.
    assert {str(f) for f in whole.facts} - {str(f) for f in cut.facts} == {"0 <= d", "1 >= d"}
    assert marker in cut.facts and cut.inputs == {}
    # Unsatisfiable on the cut cone (y² = w composed in the terms, w ≥ 0 from the
    # enclosure): the verdict stands with any cut.
    verdicts = [{d.code for d in check_network(path, flow_cone=cone).diagnostics
                 if "`gap`" in d.message and d.code in {"W402", "W403", "W405", "W409"}}
                for cone in (0, 1, 100)]
    assert verdicts == [{"W402"}] * 3


def test_the_same_network_gets_the_same_verdicts_twice_in_one_process(tmp_path: Path) -> None:
    from tests.network_generator import generate_network

    def flow(seed: int) -> list[str]:
        path = tmp_path / f"random_{seed}.yaml"
        path.write_text(generate_network(300, seed), encoding="utf-8")
        return [f"{d.code} {d.line} {d.message}" for d in check_network(path).diagnostics
                if d.code in ("W402", "W403", "W405", "W409")]

    first = flow(2)
    flow(102)  # z3 terms made in between renumber what z3 makes next in its default context
    # With the rule's queries in the default context, 3 verdicts came out differently here.
    assert flow(2) == first
    assert any(line.startswith("W409") for line in first)  # queries at the edge of the limit


@pytest.mark.parametrize("stimulation", ["1", "s"])  # s: an activity input, from 0
def test_a_source_proved_always_fully_active_blocks_each_behaviour_it_inhibits(
        tmp_path: Path, monkeypatch, stimulation: str) -> None:
    path = write_blocked_network(tmp_path / "blocked.yaml", stimulation)
    asked = count_activation_questions(monkeypatch)
    found = [d.message for d in check_network(path).diagnostics if d.code == "W403"]
    assert found == [f"`{name}` is always fully inhibited by `full`, which is always fully "
                     "active; it can never act" for name in ("first", "second")]
    assert asked == ["first"]  # `second` is blocked by what was proved for `first`


def test_a_query_spends_the_same_solver_steps_whatever_was_asked_before(tmp_path: Path) -> None:
    from functools import partial

    from ib2c.designer.checks.activity_flow import CONE_FACTS, FLOW_RLIMIT, _active, _Prover
    from ib2c.designer.smt import own_default_context
    from tests.network_generator import generate_network

    path = tmp_path / "random.yaml"
    path.write_text(generate_network(300, 2), encoding="utf-8")
    ir = check_network(path).ir
    nodes = [n for n in ir.behaviours if hasattr(n, "activity")][-12:]

    def steps(prover: _Prover, node) -> tuple[str, int]:
        result, solver, _ = prover.solve(partial(_active, node), limit=CONE_FACTS)
        return str(result), solver.statistics().get_key_value("rlimit count")

    found = []
    for order in (nodes, nodes[::-1]):
        with own_default_context():
            prover = _Prover(ir, FLOW_RLIMIT, CONE_FACTS, fresh_contexts=True)
            for node in nodes:  # the same terms, made in the same order, in both rounds
                prover.model.cone(partial(_active, node))
            found.append({node.name: steps(prover, node) for node in order})
    # z3 counts steps per context: alone in its context, a query spends the same steps in
    # either order. In the check's one context (the default) the count runs on over the
    # queries, and the terms of earlier queries stay there and renumber the next ones.
    assert found[0] == found[1]


def test_the_verdicts_do_not_depend_on_when_the_garbage_collector_runs(tmp_path: Path) -> None:
    import gc

    from ib2c.designer.checks import CheckContext, activity_flow
    from ib2c.designer.resolve import build
    from tests.network_generator import generate_network

    path = tmp_path / "random.yaml"
    path.write_text(generate_network(400, 1), encoding="utf-8")
    ir = build(path).ir
    thresholds = gc.get_threshold()
    verdicts = []
    try:
        for first in (10, 100_000):
            # z3 hands the ids of freed terms to new ones: with collections inside the rule
            # the verdicts here came out differently at these two thresholds.
            gc.set_threshold(first, *thresholds[1:])
            verdicts.append(sorted(f"{d.code} {d.line} {d.message}"
                                   for d in activity_flow.check(CheckContext(ir, {}))
                                   if d.code in ("W402", "W403", "W405", "W409")))
    finally:
        gc.set_threshold(*thresholds)
    assert verdicts[0] == verdicts[1]
    assert any(line.startswith("W409") for line in verdicts[0])

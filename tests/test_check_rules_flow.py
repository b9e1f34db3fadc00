"""The activity-flow rule of `ib2c.designer.checks` on small networks: what the solver proves
impossible, what it leaves undecided within its limits, cycles and unused values.

As in `tests/test_check_rules.py`, whose helpers these tests share: the expectations come from
the spec and the network texts, each diagnostic's position from where its reference is written.
"""

from __future__ import annotations

from pathlib import Path

from ib2c.designer.diagnostics import Severity
from tests.helpers import HEADER, write
from tests.test_check_rules import GROUP, after, at, run_rule, where

# -- activity flow: what the solver proves impossible ------------------------------------------

FLOW = HEADER + """inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  rare:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: 0}
    rating: 0
    activity: iota * select(abs(x - 1.2345) < 0.000001, 1, 0)
  flat:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: 0}
    rating: 0
    activity: iota * max(0, x - x)
  follower:
    stimulation: rare
    outputs: {v: 0}
    rating: 0
    activity: iota
  blocker:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: 0}
    rating: 0
    activity: iota * min(1, max(1, x) - x + 1)
  victim:
    stimulation: 1
    inhibition: [flat, blocker]
    outputs: {v: 0}
    rating: 0
    activity: iota
  unstimulated:
    stimulation: flat
    outputs: {v: 0}
    rating: 0
    activity: iota
  asleep:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: 0}
    rating: 0
    activity: iota * ramp(x, 6, 7)
  dormant:
    stimulation: 0
    outputs: {v: 0}
    rating: 0
    activity: iota
  low:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: 0}
    rating: 0
    activity: iota * select(x < 2.5, 1, 0)
  high:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: 0}
    rating: 0
    activity: iota * select(x >= 2.5, 1, 0)
  between:
    stimulation: 1
    inhibition: [low, high]
    outputs: {v: 0}
    rating: 0
    activity: iota
  fuse:
    fusion: maximum
    channels: [rare, flat, follower, blocker, victim, unstimulated, asleep, dormant, low, high,
      between]
    fuse: [v]
    stimulation: 1
outputs:
  v: fuse.v
"""


def test_the_solver_proves_what_samples_and_intervals_leave_open(tmp_path):
    found = run_rule(tmp_path, FLOW, "activity_flow")
    # max(1, x) - x + 1 >= 1 for every x, so `blocker` is always 1 and `victim` always fully
    # inhibited; x - x = 0, so `flat` is always 0 and `unstimulated` never stimulated; the
    # intervals of both expressions are wider (those of ramp(x, 6, 7) on [0, 5] prove
    # `asleep` idle). `rare` is active at x = 1.2345 only, which no sample hits: neither it
    # nor `follower`, which it stimulates, is reported.
    assert where(found) == [("W402", *at(FLOW, "iota * max(0")), ("W403", *at(FLOW, "victim:")),
                            ("W402", *at(FLOW, "flat\n    outputs")),
                            ("W402", *at(FLOW, "iota * ramp(x, 6")),
                            ("W402", at(FLOW, "dormant:")[0] + 1, len("    stimulation: ") + 1),
                            ("W403", *at(FLOW, "between:"))]
    flat, victim, unstimulated, asleep, dormant, between = found
    assert asleep.message == flat.message.replace("flat", "asleep")
    assert dormant.message.startswith("`dormant` is never stimulated (`0")
    # low and high take turns at 1: between is always fully inhibited, by neither alone
    assert between.message == "`between` is always fully inhibited; it can never act"
    assert flat.message == ("`flat` can never be active: its activity is 0 over every input in "
                            "range")
    assert flat.hint == "check its activity and rating expressions"
    assert victim.message == ("`victim` is always fully inhibited by `blocker`, which is always "
                              "fully active; it can never act")
    assert unstimulated.message == ("`unstimulated` is never stimulated (`flat` is always 0), "
                                    "so it is never active")
    assert all(d.severity is Severity.WARNING for d in found)


def test_what_the_solver_cannot_decide_within_its_limit_is_one_note_per_behaviour(tmp_path):
    found = run_rule(tmp_path, FLOW, "activity_flow", flow_rlimit=1)
    notes = {d.message.split("`")[1]: d for d in found
             if d.code == "W409" and d.message.startswith("`")}
    # no solver query gets anywhere with one resource unit: every behaviour never seen
    # active is undecided, and the output's query too; the intervals still prove `asleep`,
    # the affine forms `flat` (x - x is 0), and so `unstimulated`, which `flat` stimulates
    assert sorted(notes) == ["between", "follower", "rare", "victim"]
    assert sorted(d.code for d in found) == ["W402"] * 4 + ["W409"] * 5
    # the intervals, not the solver, put `asleep` at 0: no query is asked about it
    (asleep,) = [d for d in found if d.message.startswith("`asleep`")]
    assert (asleep.line, asleep.column) == at(FLOW, "iota * ramp(x, 6")
    assert asleep.message.endswith("its activity is 0 over every input in range")
    (flat,) = [d for d in found if d.message.startswith("`flat`")]
    assert flat.message.endswith("its activity is 0 over every input in range")
    assert (notes["rare"].line, notes["rare"].column) == at(FLOW, "rare:")
    assert notes["rare"].message == (
        "`rare` was never seen active, and the solver could not decide whether its activity is "
        "0 over every input in range, nor whether its activity is 0 over every reachable input "
        "within its resource limit")
    # `follower`'s activity is ι: a point of its own ranges shows it positive without the
    # solver (activity_witness), so that question is not among the undecided ones
    assert notes["follower"].message == (
        "`follower` was never seen active, and the solver could not decide whether it is ever "
        "stimulated, nor whether it is always fully inhibited, nor whether its activity is 0 "
        "over every reachable input within its resource limit")
    assert notes["rare"].severity is Severity.NOTE
    # The limit holds per query: 400 steps do not prove `victim` always fully inhibited,
    # 1000 do.
    for limit, verdict in ((400, "W409"), (1000, "W403")):
        found = run_rule(tmp_path, FLOW, "activity_flow", flow_rlimit=limit)
        assert {d.code for d in found if d.message.startswith("`victim`")} == {verdict}
    assert notes["rare"].hint == ("tighten the ranges of what it reads, or raise `flow_rlimit` "
                                  "or `flow_cone`")


CHAIN = HEADER + """inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  bowl:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: 0}
    rating: 0
    activity: iota * clamp(x * x - 5 * x, 0, 1)
  mid:
    stimulation: bowl
    outputs: {v: 0}
    rating: 0
    activity: min(iota, sqrt(iota))
    derived: {d0: activity}
  downstream:
    stimulation: mid.derived.d0
    outputs: {v: 0}
    rating: 0
    activity: iota
  fuse:
    fusion: maximum
    channels: [bowl, mid, downstream]
    fuse: [v]
    stimulation: 1
outputs:
  v: fuse.v
"""


def test_a_cut_cone_leaves_undecided_what_needs_the_facts_past_it(tmp_path):
    # `downstream` is never stimulated because x·x − 5x ≤ 0 on d's range [0, 5]; `mid`'s
    # square root is the one fact a cone of 1 takes, so `bowl` and the range are cut off.
    # (It reads a derived activity: a behaviour's own activity, proved always 0, would
    # settle the question without a query.)
    whole = run_rule(tmp_path, CHAIN, "activity_flow")
    assert ("W402", *at(CHAIN, "mid.derived.d0\n")) in where(whole)
    cut = [d for d in run_rule(tmp_path, CHAIN, "activity_flow", flow_cone=1)
           if "`downstream`" in d.message]
    assert where(cut) == [("W409", *at(CHAIN, "downstream:"))]
    assert "whether it is ever stimulated, nor whether it is always fully inhibited" in \
        cut[0].message


GATE = HEADER + """inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  src:
    stimulation: 1
    inputs: {x: d}
    outputs: {a: x * x - 5 * x, v: 0}
    rating: 0
    activity: iota
  gate:
    stimulation: 1
    inputs: {a: src.a}
    outputs: {v: 0}
    rating: 0
    activity: min(iota, sqrt(iota)) * select(a * (a - 30) > 0 and a > 0, 1, 0)
  fuse:
    fusion: maximum
    channels: [src, gate]
    fuse: [v]
    stimulation: 1
outputs:
  v: fuse.v
"""


def test_a_cut_behaviour_is_bounded_by_the_enclosure_of_every_port(tmp_path):
    # src.a = x·x − 5x lies in [−25, 25]: a·(a − 30) > 0 with a > 0 needs a > 30. With `src`
    # cut off, only the enclosure of its port `a` (not its last port `v`) proves it.
    for cone in (0, 1):
        found = run_rule(tmp_path, GATE, "activity_flow", flow_cone=cone)
        assert where(found) == [("W402", *at(GATE, "gate:"))]
        assert found[0].message == ("`gate` can never be active: its activity is 0 over every "
                                    "reachable input")


OUTPUTS = HEADER + """inputs:
  d: {unit: m, range: [0, 5]}
  manual: {unit: m/s}
  bearing: {unit: rad, range: [-3, 3]}
behaviours:
  lead:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: x / 5, w: 0}
    rating: ramp(x, 1, 0.2)
    activity: iota * rating
  spare:
    stimulation: 1
    inhibition: [lead]
    outputs: {v: 0}
    rating: 0
    activity: iota
  fuse:
    fusion: maximum
    channels: [lead, spare]
    fuse: [v]
    stimulation: 1
  turn:
    skill: behaviour.turn_to_bearing
    stimulation: 1
    inputs: {bearing: bearing}
  pair:
    group: pair.yaml
    stimulation: 1
    inputs: {d: d}
  pick:
    fusion: maximum
    channels: [lead, pair]
    fuse: [v]
    stimulation: 1
actuation:
  direct:
    skill: kinematics.differential.inverse
    inputs: {v: lead.v, omega: 0}
  smooth:
    skill: kinematics.differential.inverse
    inputs: {v: fuse.v, omega: 0}
  both:
    skill: kinematics.differential.inverse
    inputs: {v: lead.v, omega: spare.v}
outputs:
  steady: fuse.v
  raw: lead.v
  lead_activity: lead.activity
  passed: manual
  grouped: pair.v
  wheel: direct.left
  fused: fuse.v
  smooth_wheel: smooth.left
  picked: pick.v
  both_wheel: both.right
"""


def test_outputs_past_no_fusion_or_left_with_no_active_behaviour_are_warned(tmp_path):
    write(tmp_path, "pair.yaml", GROUP)
    found = [d for d in run_rule(tmp_path, OUTPUTS, "activity_flow")
             if d.code in ("W405", "W406")]
    # Spec §4: an actuator output that can be left with no active behaviour (W405), and
    # (book §8.3.5) one that passes no fusion (W406). `lead` is idle for x ≥ 1 (rating 0);
    # `spare` takes over in `fuse` whenever `lead` is idle, so what passes `fuse` is never
    # left alone. A meta signal and a network input carry no behaviour's command.
    # `pick` fuses `lead` and the group, both idle for x ≥ 1; `both` is driven by `lead` and
    # `spare` unfused, and one of them is always active.
    assert sorted(where(found)) == sorted([
        ("W406", *after(OUTPUTS, "raw: ")), ("W405", *after(OUTPUTS, "raw: ")),
        ("W406", *after(OUTPUTS, "grouped: ")), ("W405", *after(OUTPUTS, "grouped: ")),
        ("W406", *after(OUTPUTS, "wheel: ")), ("W405", *after(OUTPUTS, "wheel: ")),
        ("W405", *after(OUTPUTS, "picked: ")), ("W406", *after(OUTPUTS, "both_wheel: "))])
    by_output = {(d.code, d.message.split("`")[1]): d for d in found}
    assert by_output["W406", "raw"].message == ("network output `raw` comes from `lead` "
                                                "without a fusion behaviour")
    assert by_output["W406", "grouped"].message == ("network output `grouped` comes from "
                                                    "`pair.first` without a fusion behaviour")
    assert by_output["W406", "wheel"].message.startswith("network output `wheel` comes from "
                                                         "`lead` without")
    assert by_output["W406", "both_wheel"].message.startswith(
        "network output `both_wheel` comes from `lead`, `spare` without")
    assert "(lead, pair all at activity 0)" in by_output["W405", "picked"].message
    stale = by_output["W405", "raw"]
    assert stale.message == ("network output `raw` can be left with no active behaviour (lead "
                             "all at activity 0): the robot keeps a stale command")
    assert dict(stale.counterexample.assignment)["d"] >= 1  # where ramp(d, 1, 0.2) is 0


# -- activity flow: cycles and unused values ---------------------------------------------------

CYCLE = HEADER + """behaviours:
  left:
    stimulation: 1
    inhibition: [{from: right, delay: 1}]
    outputs: {w: 0.5}
    rating: 0
    activity: iota
  right:
    stimulation: left
    inhibition: [left]
    outputs: {w: -0.5}
    rating: 0
    activity: iota
  fuse:
    fusion: maximum
    channels: [left, right]
    fuse: [w]
    stimulation: 1
outputs:
  w: {from: fuse.w}
"""


def test_a_cycle_is_warned_at_its_first_behaviour_with_every_edge(tmp_path):
    (cycle,) = [d for d in run_rule(tmp_path, CYCLE, "activity_flow") if d.code == "W401"]
    assert (cycle.line, cycle.column) == at(CYCLE, "left:")
    assert cycle.message == "activity flows in a cycle: left → right → left (oscillation risk)"
    # left stimulates and inhibits right: the edge named is the inhibition (the first kind
    # in alphabetical order); right inhibits left through last cycle's value
    assert [text for *_, text in cycle.related] == ["left → right (inhibition)",
                                                    "right → left (inhibition, delayed)"]
    assert [(line, column) for _, line, column, _ in cycle.related] == [
        at(CYCLE, "left]"), at(CYCLE, "{from: right")]


def test_every_behaviour_output_nobody_reads_is_warned_where_it_is_declared(tmp_path):
    write(tmp_path, "pair.yaml", GROUP)
    found = [d for d in run_rule(tmp_path, OUTPUTS, "activity_flow") if d.code == "W404"]
    # read: lead.v (by an output, a fusion channel and a module), spare.v (a channel),
    # pair.first.v (the group's output), fuse.v; not read: lead.w, the skill's omega, and
    # the output of the group member `second`
    assert sorted((Path(d.file).name, d.line, d.column, d.message) for d in found) == [
        ("net.yaml", *at(OUTPUTS, "0}"), "output `w` of `lead` is never used"),
        ("net.yaml", *at(OUTPUTS, "turn:"), "output `omega` of `turn` is never used"),
        ("pair.yaml", *at(GROUP, "0}", 2), "output `v` of `pair.second` is never used")]
    assert {d.hint for d in found} == {"connect it, or remove it"}


def test_each_output_the_solver_cannot_decide_within_its_limit_is_a_note(tmp_path):
    write(tmp_path, "pair.yaml", GROUP)
    found = [d for d in run_rule(tmp_path, OUTPUTS, "activity_flow", flow_rlimit=1)
             if d.code == "W409" and d.message.startswith("whether")]
    # every output that comes from behaviours, in their order; not the meta signal and the
    # network input
    names = ["steady", "raw", "grouped", "wheel", "fused", "smooth_wheel", "picked",
             "both_wheel"]
    assert where(found) == [("W409", *after(OUTPUTS, f"  {name}: ")) for name in names]
    assert found[0].message == (
        "whether network output `steady` can be left with no active behaviour (lead, spare all "
        "at activity 0) was not decided within the solver's resource limit")
    assert found[0].hint == "raise `flow_rlimit`" and found[0].severity is Severity.NOTE

"""Each design rule of `ib2c.designer.checks` on small networks: code, position, arguments, count.

The expectations are read from the spec (§4, the principles of §1) and from the network texts
themselves: a diagnostic's column is where its reference is written in the text, so a rule
that reports at the wrong node, twice, or not at all fails. Each rule runs on its own
(`module.check`), so these tests reach only the rule they name.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterable
from dataclasses import replace
from pathlib import Path

from ib2c.designer.checks import CheckContext
from ib2c.designer.diagnostics import Diagnostic, Severity
from ib2c.designer.proofs import prove_behaviour
from tests.helpers import HEADER, build_text, write


def run_rule(tmp_path: Path, text: str, rule: str, **options) -> list[Diagnostic]:
    """The diagnostics of one rule on the network `text` (which must resolve)."""
    built = build_text(tmp_path, text)
    assert built.ir is not None, [d.message for d in built.diagnostics]
    module = importlib.import_module(f"ib2c.designer.checks.{rule}")
    return list(module.check(CheckContext(built.ir, options)))


def at(text: str, needle: str, occurrence: int = 1) -> tuple[int, int]:
    """(line, column), both from 1, of the `occurrence`-th `needle` in `text`."""
    start = -1
    for _ in range(occurrence):
        start = text.index(needle, start + 1)
    line = text.count("\n", 0, start) + 1
    return line, start - (text.rfind("\n", 0, start) + 1) + 1


def after(text: str, prefix: str) -> tuple[int, int]:
    """(line, column) of what follows the first `prefix` in `text`."""
    line, column = at(text, prefix)
    return line, column + len(prefix)


def where(found: Iterable[Diagnostic]) -> list[tuple[str, int, int]]:
    """(code, line, column) of each diagnostic, in the order the rule yields them."""
    return [(d.code, d.line, d.column) for d in found]


# -- principle 5: stimulation and inhibition sources -------------------------------------------

SOURCES = HEADER + """inputs:
  d: {unit: m, range: [0, 5]}
  go: {kind: activity}
behaviours:
  watch:
    stimulation: go
    inhibition: [0.5]
    inputs: {x: d}
    outputs: {v: x}
    rating: ramp(x, 1, 0.2)
    activity: iota * rating
  react:
    stimulation: watch.target_rating
    inhibition: [watch, watch.iota, watch.v, d]
    outputs: {v: 0}
    rating: 0
    activity: iota
  calm:
    stimulation: watch.derived.half
    inhibition: [go, react.iota]
    outputs: {v: 0}
    rating: 0
    activity: iota
"""


def test_principle_5_refutes_every_source_that_is_no_activity(tmp_path):
    text = SOURCES.replace("    activity: iota * rating\n",
                           "    activity: iota * rating\n    derived: {half: activity / 2}\n", 1)
    found = run_rule(tmp_path, text, "stimulation_sources")
    line, comma = at(text, ", d]")
    # Spec §1: s and i only from activities and derived activities (an activity input, a
    # constant stimulation); the target rating, an activation, a control value and sensor
    # data are refuted where they are written, stimulation as P501 and inhibition as P502.
    assert where(found) == [
        ("P501", *at(text, "watch.target_rating")),
        ("P502", *at(text, "watch.iota")),
        ("P502", *at(text, "watch.v")),
        ("P502", line, comma + 2),
        ("P502", *at(text, "react.iota")),
    ]
    assert all(d.severity is Severity.ERROR for d in found)
    what = [("stimulation", "react", "a target rating", "watch.target_rating", "watch"),
            ("inhibition", "react", "an activation", "watch.iota", "watch"),
            ("inhibition", "react", "a control value", "watch.v", "watch"),
            ("inhibition", "react", "sensor data", "d", None),
            ("inhibition", "calm", "an activation", "react.iota", "react")]
    for diagnostic, (role, behaviour, kind, source, node) in zip(found, what, strict=True):
        assert diagnostic.message == (
            f"{role} of `{behaviour}` comes from {kind} (`{source}`); principle 5 allows "
            "only activities and derived activities")
        assert diagnostic.hint == (f"use the activity `{node}`" if node else
                                   "declare the input as `{kind: activity}` if it is an "
                                   "activity")


GROUP = HEADER + """inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  first:
    stimulation: group
    inputs: {x: d}
    outputs: {v: 0}
    rating: ramp(x, 1, 0.2)
    activity: iota * rating
  second:
    stimulation: group
    outputs: {v: 0}
    rating: 0
    activity: iota
interface:
  characteristic: first
outputs:
  v: {from: first.v}
"""


def test_an_inherited_group_source_is_refuted_once_at_its_use(tmp_path):
    write(tmp_path, "pair.yaml", GROUP)
    text = HEADER + """inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  watch:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: x}
    rating: ramp(x, 1, 0.2)
    activity: iota * rating
  pair:
    group: pair.yaml
    stimulation: watch.target_rating
    inhibition: [watch.v]
    inputs: {d: d}
"""
    found = run_rule(tmp_path, text, "stimulation_sources")
    # Both members inherit the group's inhibition (spec §2.2), at the use: one error. Their
    # `stimulation: group` is the group's target rating too, written in the group file.
    assert sorted((Path(d.file).name, d.code, d.line, d.column) for d in found) == [
        ("net.yaml", "P501", *at(text, "watch.target_rating")),
        ("net.yaml", "P502", *at(text, "watch.v")),
        ("pair.yaml", "P501", *at(GROUP, "group")),
        ("pair.yaml", "P501", *at(GROUP, "group", 2))]
    assert [d.message.split("`")[1] for d in found if d.code == "P502"] == ["pair"]


# -- principle 6: behaviour-signal availability ------------------------------------------------

AVAILABILITY = HEADER + """inputs:
  d: {unit: m, range: [0, 5]}
  spin: {unit: rad/s, range: [-3, 3]}
  ticks: {unit: "1"}
  manual: {unit: m/s}
sensing:
  encoder:
    skill: sensing.encoder_speed
    inputs: {ticks: ticks}
behaviours:
  lead:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: x, w: 0}
    rating: ramp(x, 1, 0.2)
    activity: iota * rating
    derived: {half: activity / 2}
  mix:
    fusion: maximum
    channels: [lead, inhibited]
    fuse: [v]
    stimulation: 1
  follow:
    stimulation: 1
    inputs: {c: encoder.speed, a: lead.v, b: lead.w}
    outputs: {v: a + b + c}
    rating: 0
    activity: iota
  stimulated:
    stimulation: lead.derived.half
    inputs: {a: lead.v}
    outputs: {v: a}
    rating: 0
    activity: iota
  inhibited:
    stimulation: 1
    inhibition: [lead]
    inputs: {a: lead.v}
    outputs: {v: a}
    rating: 0
    activity: iota
  told:
    stimulation: 1
    inputs: {a: lead.v, s: lead.activity}
    outputs: {v: a * s}
    rating: 0
    activity: iota
  mixed:
    stimulation: 1
    inhibition: [lead]
    inputs: {a: lead.v, b: stimulated.v}
    outputs: {v: a + b}
    rating: 0
    activity: iota
  rated:
    stimulation: 1
    inputs: {r: lead.target_rating}
    outputs: {v: r}
    rating: 0
    activity: iota
  turn:
    skill: behaviour.turn_to_bearing
    stimulation: 1
    inputs: {bearing: follow.v}
actuation:
  driven:
    skill: kinematics.differential.inverse
    inputs: {v: follow.v, omega: turn.omega}
  chained:
    skill: kinematics.differential.inverse
    inputs: {v: manual, omega: driven.left}
  manual_drive:
    skill: kinematics.differential.inverse
    inputs: {v: manual, omega: spin}
outputs:
  lead_v: lead.v
  lead_activity: lead.activity
  lead_rating: lead.target_rating
  passed: manual
  speed: encoder.speed
  driven: driven.left
  chained: chained.right
  bypass: manual_drive.left
"""


def test_principle_6_warns_of_values_read_without_their_activity(tmp_path):
    found = run_rule(tmp_path, AVAILABILITY, "signal_availability")
    # Spec §4: a behaviour output read without that behaviour's activity (as stimulation,
    # inhibition or input) is a P6 warning at the reference; sensor data (encoder.speed)
    # needs no meta signals (§1). `turn` is a skill reading follow's output the same way.
    # `mixed` receives lead's activity but not that of `stimulated`; a target rating
    # (`rated`) is a meta signal, not a control value.
    readers = [(d.line, d.column) for d in found if d.code == "P601"]
    assert readers == [at(AVAILABILITY, "lead.v"), at(AVAILABILITY, "lead.w"),
                       at(AVAILABILITY, "stimulated.v"), at(AVAILABILITY, "follow.v")]
    first, _, mixed, skill = [d for d in found if d.code == "P601"]
    assert mixed.message.startswith("`mixed` reads the control value `stimulated.v` without "
                                    "the activity of `stimulated`")
    assert first.severity is Severity.WARNING
    assert first.message == ("`follow` reads the control value `lead.v` without the activity "
                             "of `lead`; its own activity and rating stand for it")
    assert first.hint == ("also receive `lead` (as stimulation, inhibition or an input), or "
                          "fuse the value")
    assert skill.message.startswith("`turn` reads the control value `follow.v` without the "
                                    "activity of `follow`")


def test_principle_6_judges_each_network_output_by_where_it_comes_from(tmp_path):
    found = [d for d in run_rule(tmp_path, AVAILABILITY, "signal_availability")
             if d.code != "P601"]
    # Behaviour outputs and meta signals carry their activity (none reported); a network
    # input passed through is a P6 error; sensor data, and what an actuation module computes
    # from no behaviour output, leave as W414 warnings. An actuation module fed by a
    # behaviour (`driven`), or by such a module (`chained`), carries it on.
    assert where(found) == [
        ("P602", *after(AVAILABILITY, "passed: ")),
        ("W414", *after(AVAILABILITY, "speed: ")),
        ("W414", *after(AVAILABILITY, "bypass: ")),
    ]
    passed, speed, bypass = found
    assert passed.severity is Severity.ERROR and speed.severity is Severity.WARNING
    assert passed.message == ("network output `passed` is the network input `manual`, so no "
                              "activity and target rating accompany it (principle 6)")
    assert speed.message == ("network output `speed` is the output of sensing module "
                             "`encoder`: sensor data, which carries no activity or target "
                             "rating")
    assert bypass.message.startswith("network output `bypass` is computed by actuation module "
                                     "`manual_drive` from no behaviour output: sensor data")


# -- IEEE hazards ------------------------------------------------------------------------------

HAZARDS = HEADER + """inputs:
  d: {unit: m, range: [0, 5]}
  e: {unit: m, range: [-1, 1]}
behaviours:
  lead:
    stimulation: 1
    outputs: {v: 0}
    rating: 0
    activity: iota
  mix:
    fusion: maximum
    channels: [lead, risky]
    fuse: [v]
    stimulation: 1
  risky:
    stimulation: lead
    inputs: {x: d, y: e}
    outputs: {v: 0.5 / x, w: "sqrt(y)", fine: "x / (1 + x)", q: "2 * ((x - 1) / (y + 1))",
              p: "y ** 0.3", r: "(x - 1) / (y + 1)"}
    rating: "clamp(2 / (x - 1), 0, 1)"
    activity: "min(iota, rating / iota)"
    derived: {part: "activity * clamp(log(x), 0, 1)"}
    state: {s: {init: 0, next: "y ** 0.5"}}
  echo:
    stimulation: lead
    inhibition: [mix]
    inputs: {l: lead.activity}
    outputs: {w: 1 / iota}
    rating: 0
    activity: iota
"""


def test_ieee_hazards_name_the_field_the_subexpression_and_a_value_reaching_it(tmp_path):
    found = run_rule(tmp_path, HAZARDS, "ieee_hazards")
    # `echo` reads its stimulation's source as an input, so the sources are variables of its
    # problem; the inhibition's is not a name of the behaviour and is left out.
    echo = found.pop()
    assert (echo.code, echo.line, echo.column) == ("W410", *at(HAZARDS, "1 / iota"))
    assert echo.counterexample.assignment == (("l", 0.0), ("iota", 0.0))
    # Spec §3.1: over x ∈ [0, 5], y ∈ [-1, 1] (and ι ∈ [0, 1]) each of these reaches its
    # hazard at the value given; x / (1 + x) and `lead` (no expression) reach none.
    expected = [
        ("W410", "0.5 / x", "output `v`", "0.5 / x", "x", 0.0),
        ("W411", '"sqrt(y)"', "output `w`", "sqrt(y)", "y", -1.0),
        ("W410", '"2 * ((x', "output `q`", "(x - 1) / (y + 1)", "y", -1.0),
        ("W413", '"y ** 0.3"', "output `p`", "y ** 0.3", "y", None),
        ("W410", '"(x - 1)', "output `r`", "(x - 1) / (y + 1)", "y", -1.0),
        ("W410", '"clamp(2', "rating", "2 / (x - 1)", "x", 1.0),
        ("W410", '"min(iota', "activity", "rating / iota", "iota", 0.0),
        ("W412", '"activity * clamp', "derived activity `part`", "log(x)", "x", 0.0),
        ("W411", '"y ** 0.5', "next value of state `s`", "y ** 0.5", "y", None),
    ]
    assert where(found) == [(code, *at(HAZARDS, field)) for code, field, *_ in expected]
    for diagnostic, (_, _, what, quoted, name, value) in zip(found, expected, strict=True):
        assert diagnostic.severity is Severity.WARNING
        assert diagnostic.message == (f"{diagnostic.message.split(' possible')[0]} possible "
                                      f"in the {what} of `risky` at `{quoted}` over the "
                                      "declared ranges")
        assignment = dict(diagnostic.counterexample.assignment)
        # the behaviour's own names and ι; the stimulation's source is no name of it
        assert set(assignment) == {"x", "y", "s", "iota"}
        if value is None:
            assert assignment[name] < 0  # a fractional power of a negative number
        else:
            assert assignment[name] == value
    kinds = [d.message.split(" possible")[0] for d in found]
    assert kinds == ["division by zero", "square root of a negative", "division by zero",
                     "power without a real value", "division by zero", "division by zero",
                     "division by zero",
                     "logarithm of a non-positive number", "square root of a negative"]


# -- principles 1-3 ----------------------------------------------------------------------------

PRINCIPLES = HEADER + """inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  exceeds:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: 0}
    rating: 1
    activity: min(1, 2 * iota)
  derives:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: 0}
    rating: ramp(x, 2, 0.5)
    activity: iota * rating
    derived: {fine: activity / 2, double: "min(1, 2 * activity)"}
  leaves:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: 0}
    rating: x - 1
    activity: iota * clamp(rating, 0, 1)
  drifts:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: 0}
    rating: ramp(x, 1, 0.2)
    activity: iota * max(rating, x / 5)
  reads_iota:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: 0}
    rating: iota * ramp(x, 1, 0.2)
    activity: iota * rating
  sound:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: 0}
    rating: ramp(x, 1, 0.2)
    activity: iota * rating
"""

HINTS = {
    "P101": "bound the activity by the activation, e.g. `iota * rating` or `min(iota, ...)`",
    "P102": "derive from the activity, e.g. `activity * 0.5`",
    "P103": "clamp the value into [0, 1] or tighten the declared ranges",
    "P201": "make the activity a function of iota and rating alone when rating is 0",
    "P301": "compute the rating from inputs and from state that iota and activity do not feed",
}


def test_principles_1_to_3_refute_at_the_expression_with_a_counterexample(tmp_path):
    found = run_rule(tmp_path, PRINCIPLES, "principles")
    # Spec §1: a ≤ ι (2ι > ι once ι > 0); a_k ≤ a (2a > a once a > 0); r ∈ [0, 1]
    # (x − 1 < 0 at x = 0); at r = 0 with ι constant a must be constant (x / 5 moves it);
    # r must not depend on ι. `sound` breaks none, so it is not listed without `proofs`.
    assert where(found) == [
        ("P101", *at(PRINCIPLES, "min(1, 2 * iota)")),
        ("P102", *at(PRINCIPLES, '"min(1, 2')),
        ("P103", *at(PRINCIPLES, "x - 1")),
        ("P201", *at(PRINCIPLES, "iota * max")),
        ("P301", *at(PRINCIPLES, "iota * ramp")),
    ]
    behaviours = ["exceeds", "derives", "leaves", "drifts", "reads_iota"]
    for diagnostic, behaviour in zip(found, behaviours, strict=True):
        number = diagnostic.code[1]
        assert diagnostic.severity is Severity.ERROR
        assert diagnostic.message.startswith(f"principle {number} refuted for `{behaviour}`: ")
        assert diagnostic.message.endswith(" fails")
        assert diagnostic.hint == HINTS[diagnostic.code]
        assert diagnostic.counterexample is not None
    assert 0 < dict(found[0].counterexample.assignment)["iota"] < 1
    assert not 1 <= dict(found[2].counterexample.assignment)["x"] <= 2


def test_the_proofs_option_lists_every_proved_principle(tmp_path):
    found = run_rule(tmp_path, PRINCIPLES, "principles", proofs=True)
    notes = [d for d in found if d.severity is Severity.NOTE]
    sound = [(d.code, d.line, d.column) for d in notes if "`sound`" in d.message]
    rating, activity = at(PRINCIPLES, "ramp(x, 1, 0.2)", 3), at(PRINCIPLES, "iota * rating", 3)
    # r and a in [0, 1] and a ≤ ι (P1), goal-state activity (P2), r free of ι (P3)
    assert sound == [("P100", *rating), ("P100", *activity), ("P100", *activity),
                     ("P200", *activity), ("P300", *rating)]
    assert all(d.message.startswith(f"principle {d.code[1]} proved for `") for d in notes)
    refuted = {(d.code[:2], d.message.split(": ", 1)[1].removesuffix(" fails"),
                d.message.split("`")[1]) for d in found if d.is_error}
    proved = {(d.code[:2], d.message.split(": ", 1)[1], d.message.split("`")[1])
              for d in notes}
    assert len(refuted) == 5 and not refuted & proved


def test_an_undecided_proof_is_a_note_and_the_time_box_is_the_option(tmp_path, monkeypatch):
    from ib2c.designer.checks import principles
    from ib2c.designer.proofs import TIMEOUT_MS, Status

    asked = []

    def undecided(node, ir, timeout):
        asked.append(timeout)
        results = []
        for result in prove_behaviour(node, ir, timeout):
            if result.principle == "P2":
                results.append(replace(result, status=Status.UNDECIDED, reason="too hard"))
            elif result.status is Status.REFUTED:  # as when only the reals refute it
                results.append(replace(result, reason="over the reals"))
        return results

    monkeypatch.setattr(principles, "prove_behaviour", undecided)
    text = PRINCIPLES[:PRINCIPLES.index("  derives:")]
    refuted, note = run_rule(tmp_path, text, "principles", proof_timeout_ms="1500")
    assert refuted.message == ("principle 1 refuted for `exceeds`: activity ≤ activation fails "
                               "(over the reals)")
    assert (note.code, note.line, note.column) == ("P209", *at(text, "min(1, 2 * iota)"))
    assert note.severity is Severity.NOTE
    assert note.message == ("principle 2 not decided for `exceeds`: activity constant when "
                            "r = 0 and ι is fixed: too hard")
    assert note.hint == ("declare tighter input, param or state ranges, or simplify the "
                         "expression")
    run_rule(tmp_path, text, "principles")
    assert asked == [1500, TIMEOUT_MS]


SKILL = HEADER + """inputs:
  bearing: {unit: rad, range: [-3, 3]}
behaviours:
  turn:
    skill: behaviour.turn_to_bearing
    stimulation: 1
    inputs: {bearing: bearing}
"""


def test_a_skill_is_proved_by_the_properties_its_signature_declares(tmp_path, monkeypatch):
    from ib2c.designer.checks import principles
    from ib2c.library import registry

    position = at(SKILL, "turn:")
    assert run_rule(tmp_path, SKILL, "principles") == []
    listed = run_rule(tmp_path, SKILL, "principles", proofs=True)
    assert where(listed) == [(code, *position) for code in ("P100", "P200", "P300")]
    assert listed[1].message == ("principle 2 proved for `turn` by the property tests of skill "
                                 "`behaviour.turn_to_bearing`")
    # A skill whose signature declares only P2 leaves principles 1 and 3 undecided (spec §4).
    ir = build_text(tmp_path, SKILL).ir
    only_p2 = replace(registry.signature("behaviour.turn_to_bearing"),
                      properties=frozenset({"P2"}))
    monkeypatch.setattr(principles.registry, "signature", lambda name: only_p2)
    found = list(principles.check(CheckContext(ir, {"proofs": True})))
    assert where(found) == [("P109", *position), ("P200", *position), ("P309", *position)]
    assert all(d.severity is Severity.NOTE for d in found)
    assert found[2].message == ("principle 3 not decided for `turn`: skill "
                                "`behaviour.turn_to_bearing` does not declare it among its "
                                "proved properties")
    assert where(principles.check(CheckContext(ir))) == [("P109", *position),
                                                         ("P309", *position)]
    monkeypatch.setattr(principles.registry, "signature", lambda name: None)
    assert [d.code for d in principles.check(CheckContext(ir))] == ["P109", "P209", "P309"]


# -- principle 4: fusion neutrality ------------------------------------------------------------

FUSIONS = HEADER + """inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  near:
    stimulation: 1
    inputs: {x: d}
    outputs: {v: 0}
    rating: ramp(x, 1, 0.2)
    activity: iota * rating
  far:
    stimulation: 1
    outputs: {v: 0.3}
    rating: 0
    activity: iota
  pick:
    fusion: maximum
    channels: [near, far]
    fuse: [v]
    stimulation: 1
  blend:
    fusion: weighted_sum
    channels: [near, far, pick]
    fuse: [v]
    stimulation: 1
"""


def test_principle_4_is_decided_per_mode_and_channel_count(tmp_path, monkeypatch):
    from ib2c.designer.checks import fusion_neutrality
    from ib2c.designer.proofs import TIMEOUT_MS, Status
    from ib2c.designer.proofs_fusion import FusionOutcome

    # The modes of spec §2.1 are neutral: nothing to say, or a P400 note each when listed.
    assert run_rule(tmp_path, FUSIONS, "fusion_neutrality") == []
    listed = run_rule(tmp_path, FUSIONS, "fusion_neutrality", proofs=True)
    assert where(listed) == [("P400", *at(FUSIONS, "pick:")), ("P400", *at(FUSIONS, "blend:"))]
    assert [d.message for d in listed] == [
        "principle 4 proved for `maximum` fusion `pick` with 2 channels",
        "principle 4 proved for `weighted_sum` fusion `blend` with 3 channels"]
    asked = []
    values = (("a0", 0.5), ("a1", 0.25), ("r0", 0.0), ("r1", 1.0), ("activity / iota", 0.9),
              ("rating", 0.5))

    def outcome(mode, channels, timeout):
        asked.append((mode, channels, timeout))
        if mode == "maximum":
            return FusionOutcome(Status.REFUTED, values)
        return FusionOutcome(Status.UNDECIDED, reason="too hard")

    monkeypatch.setattr(fusion_neutrality, "neutrality", outcome)
    refuted, undecided = run_rule(tmp_path, FUSIONS, "fusion_neutrality", proofs=True,
                                  proof_timeout_ms=700)
    assert asked == [("maximum", 2, 700), ("weighted_sum", 3, 700)]
    assert (refuted.code, refuted.severity, refuted.line) == ("P401", Severity.ERROR,
                                                             at(FUSIONS, "pick:")[0])
    assert refuted.message == ("principle 4 refuted: `maximum` fusion `pick` with 2 channels "
                               "injects or removes activity or satisfaction")
    # the channels' values are the assignment; the fused activity and rating what they give
    assert refuted.counterexample.assignment == values[:4]
    assert refuted.counterexample.results == values[4:]
    assert (undecided.code, undecided.severity) == ("P409", Severity.NOTE)
    assert undecided.message == ("principle 4 not decided for `weighted_sum` fusion `blend` "
                                 "with 3 channels: too hard")
    run_rule(tmp_path, FUSIONS, "fusion_neutrality")
    assert asked[-1] == ("weighted_sum", 3, TIMEOUT_MS)

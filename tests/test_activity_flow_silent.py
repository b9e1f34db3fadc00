"""Verdicts the activity-flow rule reaches without a solver query.

Every network is checked with `flow_rlimit=1`, where no z3 query can decide anything: what is
still proved comes from affine forms, the sharpened intervals, or a behaviour already proved
silent. The same networks with a stimulation or a channel that can be active show that the
rules do not prove more than holds.
"""

from __future__ import annotations

from pathlib import Path

from ib2c.designer.check import check_network

# `still`'s rating is min(|d| / d, 1) = 1 over d in [0.5, 1.5], so iota * (1 - rating) is
# always 0: intervals give the quotient [1/3, 3] and leave the activity in [0, 2/3].
_NETWORK = """ib2c: 1
network: silent
inputs:
  d: {{unit: m, range: [0.5, 1.5]}}
  e: {{unit: m, range: [0, 5]}}
behaviours:
  still:
    stimulation: 1
    inputs: {{d: d}}
    outputs: {{v: 1}}
    rating: min(abs(d) / d, 1)
    activity: iota * (1 - rating)
  {other}:
    stimulation: 1
    inputs: {{d: d}}
    outputs: {{v: 2}}
    rating: {rating}
    activity: iota * (1 - rating)
  follower:
    stimulation: still
    inputs: {{e: e}}
    outputs: {{v: 3}}
    rating: ramp(e, 0, 5)
    activity: iota * rating
  fuse:
    fusion: maximum
    channels: [still, {other}]
    fuse: [v]
    stimulation: 1
outputs:
  v: {{from: fuse.v}}
"""


def _verdicts(tmp_path: Path, rating: str) -> set[tuple[str, str]]:
    path = tmp_path / "silent.yaml"
    path.write_text(_NETWORK.format(other="twin", rating=rating), encoding="utf-8")
    return {(d.code, d.message.split("`")[1]) for d in
            check_network(path, flow_rlimit=1).diagnostics if d.code.startswith("W40")}


def test_affine_forms_prove_a_behaviour_idle_over_its_own_ranges(tmp_path: Path) -> None:
    found = _verdicts(tmp_path, "min(abs(d) / d, 1)")
    assert ("W402", "still") in found and ("W402", "twin") in found


def test_what_reads_a_silent_activity_is_decided_without_a_query(tmp_path: Path) -> None:
    found = _verdicts(tmp_path, "min(abs(d) / d, 1)")
    # Stimulated only by `still`, and a fusion of two silent channels: both always 0.
    assert ("W402", "follower") in found and ("W402", "fuse") in found
    # Only the network output's W405 question is left to the (starved) solver.
    assert [name for code, name in found if code == "W409"] == ["v"]


def test_a_channel_that_can_act_keeps_the_fusion_undecided_or_alive(tmp_path: Path) -> None:
    found = _verdicts(tmp_path, "min(d / 2, 1)")  # twin is active wherever d < 2
    assert ("W402", "still") in found and ("W402", "follower") in found
    assert ("W402", "twin") not in found and ("W402", "fuse") not in found


_LITERAL = """ib2c: 1
network: literal
inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  lit:
    stimulation: 1
    outputs: {v: 1}
    rating: 0.07
    activity: iota * rating
  rare:
    stimulation: lit
    inputs: {x: d}
    outputs: {v: 2}
    rating: 0
    activity: iota * select(abs(x - 1.2345) < 0.000001, 1, 0)
  fuse:
    fusion: maximum
    channels: [lit, rare]
    fuse: [v]
    stimulation: 1
outputs:
  v: {from: fuse.v}
"""


def test_a_cut_behaviour_bounded_by_a_literal_keeps_its_own_value(tmp_path: Path) -> None:
    # `rare` is active at d = 1.2345, which no sample hits. With the cone cut at one fact,
    # `lit` enters through its enclosure, whose ends are the double 0.07 (a little above
    # 7/100) while its terms read the literal as 7/100: unwidened, the facts contradict and
    # every question through `lit` comes out "impossible".
    path = tmp_path / "literal.yaml"
    path.write_text(_LITERAL, encoding="utf-8")
    found = check_network(path, flow_cone=1).diagnostics
    assert not [d for d in found if d.code in ("W402", "W403") and "`rare`" in d.message]

"""A refutation's counterexample, as reported, replayed through the network it names.

The assignment names the behaviour's inputs, params, its stimulation and inhibition sources and
ι (suffixed [1], [2] for the two situations of principle 2); replaying those values through
the reference interpreter must give the reported results and break the claim.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from ib2c.designer.check import check_network
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.proofs import Status, prove_behaviour

_NETWORK = """\
ib2c: 1
network: cx
inputs:
  go: {{kind: activity}}
  h: {{kind: activity}}
  h2: {{kind: activity}}
  d: {{range: [0, 5]}}
params:
  k: {{value: 0.5, range: [0, 1]}}
behaviours:
  b:
    stimulation: {stimulation}
    inhibition: [{inhibition}]
    inputs: {{{inputs}}}
    outputs: {{u: x}}
    rating: "{rating}"
    activity: "{activity}"
outputs:
  u: {{from: b.u}}
"""

# (stimulation, inhibition, inputs, rating, activity, the refuted code)
CASES = [
    ("go", "", "x: d", "ramp(x, 0.2, 1)", "max(0.5 * rating, min(iota, 0.5))", "P101"),
    ("1", "h", "x: d", "ramp(x, 0.2, 1)", "max(0.5 * rating, min(iota, 0.5))", "P101"),
    ("go", "h", "x: d", "ramp(x, 0.2, 1)", "max(0.5 * rating, min(iota, 0.5))", "P101"),
    ("go", "", "x: d, g: go", "ramp(x, 0.2, 1)", "max(0.5 * rating, min(g, 0.5))", "P101"),
    ("go", "h", "x: d, i: h", "ramp(x, 0.2, 1)", "min(1, iota + 0.5 * i)", "P101"),
    ("1", "h", "x: d, i: h", "ramp(x, 0.2, 1)", "min(1, iota + 0.5 * i)", "P101"),
    ("go", "h, h2", "x: d", "ramp(x, 0.2, 1)", "max(0.5 * rating, min(iota, 0.5))", "P101"),
    ("1", "h, h2", "x: d", "ramp(x, 0.2, 1)", "max(0.5 * rating, min(iota, 0.5))", "P101"),
    # violated only for ι > 0: the sources given must form that ι
    ("go", "", "x: d", "ramp(x, 0.2, 1)", "min(1, 1.5 * iota)", "P101"),
    ("go", "h, h2", "x: d", "ramp(x, 0.2, 1)", "min(1, 1.5 * iota)", "P101"),
    ("1", "h", "x: d", "ramp(x, 0.2, 1)", "min(1, 1.5 * iota)", "P101"),
    ("1", "h, h2", "x: d", "ramp(x, 0.2, 1)", "min(1, 1.5 * iota)", "P101"),
    ("go", "", "x: d", "ramp(x, 0.5, 1)", "iota * max(rating, k * x / 5)", "P201"),
    ("go", "", "x: d", "x / 5 + k - 0.5", "iota * rating", "P103"),
]


def _ir(tmp_path: Path, case):
    stimulation, inhibition, inputs, rating, activity, _ = case
    path = tmp_path / "cx.yaml"
    path.write_text(_NETWORK.format(stimulation=stimulation, inhibition=inhibition,
                                    inputs=inputs, rating=rating, activity=activity))
    return check_network(path).ir


def _replay(ir, values: dict[str, float], suffix: str = "") -> dict[str, float]:
    run = Interpreter(ir)
    if "k" + suffix in values:
        run.set_param("k", values["k" + suffix])
    run.step({"go": values.get("go" + suffix, 1.0), "h": values.get("h" + suffix, 0.0),
              "h2": values.get("h2" + suffix, 0.0), "d": values["x" + suffix]})
    return {"iota": run.signal("b.iota"), "rating": run.signal("b.target_rating"),
            "activity": run.signal("b.activity")}


@pytest.mark.parametrize("case", CASES, ids=[f"{c[5]}:{c[0]}/{c[1]}:{c[4]}" for c in CASES])
def test_counterexample_replays_through_the_network(case, tmp_path: Path) -> None:
    ir = _ir(tmp_path, case)
    results = prove_behaviour(ir.node("b"), ir)
    assert all((r.counterexample is None) is (r.status is not Status.REFUTED) for r in results)
    (refuted,) = [r for r in results if r.code == case[5] and r.status is Status.REFUTED]
    example = refuted.counterexample
    values, reported = dict(example.assignment), dict(example.results)
    assert len(values) == len(example.assignment)  # each name once
    suffix = "[1]" if case[5] == "P201" else ""
    sources = [n.strip() for n in (case[0], *case[1].split(",")) if n.strip() not in ("", "1")]
    assert all(name + suffix in values for name in sources), (sources, values)
    if case[5] == "P201":
        first, second = _replay(ir, values, "[1]"), _replay(ir, values, "[2]")
        assert values["k[1]"] == values["k[2]"]  # a param is shared by both situations
        assert first["iota"] == pytest.approx(values["iota[1]"])
        assert first["iota"] == pytest.approx(second["iota"])
        assert reported["rating[1]"] == 0.0 == reported["rating[2]"]
        assert first["rating"] == 0.0 == second["rating"]
        assert first["activity"] != second["activity"]
        return
    replayed = _replay(ir, values)
    assert replayed["iota"] == pytest.approx(values["iota"], abs=1e-12)
    assert "1.5 * iota" not in case[4] or values["iota"] > 0.0
    assert replayed["activity"] == pytest.approx(reported["activity"], abs=1e-12)
    if case[5] == "P101":
        assert replayed["activity"] > replayed["iota"]
    else:
        assert not 0.0 <= reported["rating"] <= 1.0

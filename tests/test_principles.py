"""Principle proofs: fixtures, test networks with known violations and subtle valid cases."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from ib2c.designer.check import check_network
from ib2c.designer.diagnostics import Severity
from ib2c.designer.proofs import Status, prove_behaviour
from ib2c.library.mathfn import ramp

ROOT = Path(__file__).parent
FIXTURES = sorted((ROOT / "fixtures").glob("*.yaml"))
NETWORKS = sorted((ROOT / "networks" / "principles").glob("*.yaml"))


def _header(path: Path) -> dict[str, list[str]]:
    found: dict[str, list[str]] = {}
    for line in path.read_text().splitlines()[:4]:
        match = re.match(r"#\s*(expect|warns|forbids):\s*(.+)", line)
        if match:
            found.setdefault(match.group(1), []).append(match.group(2).strip())
    return found


@pytest.mark.parametrize("path", FIXTURES + NETWORKS, ids=lambda p: p.name)
def test_network_reports_what_its_header_says(path: Path) -> None:
    header = _header(path)
    result = check_network(path)
    (expect,) = header["expect"]
    if expect == "clean":
        assert not result.errors, [d.message for d in result.errors]
    else:
        family, lines = re.match(r"(\w+) at ([\d|]+)", expect).groups()
        wanted = {int(n) for n in lines.split("|")}
        assert any(d.code.startswith(family) and d.line in wanted and d.is_error
                   for d in result.diagnostics), [(d.code, d.line) for d in result.diagnostics]
    for warning in header.get("warns", []):
        code, line = re.match(r"(\w+) at (\d+)", warning).groups()
        assert any(d.code == code and d.line == int(line) for d in result.diagnostics), \
            [(d.code, d.line) for d in result.diagnostics]
    for code in header.get("forbids", []):
        assert all(d.code != code for d in result.diagnostics)


def test_activity_limit_counterexample_replays_with_the_book_formula() -> None:
    result = check_network(ROOT / "fixtures" / "activity_bad_limit.yaml")
    (p1,) = [d for d in result.diagnostics if d.code == "P101"]
    assert p1.line == 17 and p1.severity is Severity.ERROR
    values = dict(p1.counterexample.assignment)
    go, d, iota = values["go"], values["d"], values["iota"]
    assert iota == pytest.approx(go)  # no inhibition: ι = s
    activity = max(0.5 * ramp(d, 0.2, 1.0), min(iota, 0.5))  # the fixture's formula
    assert activity > iota
    assert dict(p1.counterexample.results)["activity"] == pytest.approx(activity)


def test_every_proof_of_the_clean_examples_is_proved() -> None:
    ir = check_network(ROOT / "fixtures" / "turn_and_stop.yaml").ir
    for node in ir.behaviours:
        if hasattr(node, "rating"):
            assert all(r.status is Status.PROVED for r in prove_behaviour(node, ir))


def test_proofs_listing_gives_a_note_per_principle() -> None:
    result = check_network(ROOT / "fixtures" / "priority_arbitration.yaml", proofs=True)
    notes = {(d.code, d.message.split("`")[1]) for d in result.diagnostics
             if d.severity is Severity.NOTE}
    for behaviour in ("escape", "avoid", "seek"):
        for code in ("P100", "P200", "P300"):
            assert (code, behaviour) in notes
    assert any(code == "P400" for code, _ in notes)


def _network(tmp_path: Path, behaviour: str, inputs: str = "d: {unit: m, range: [0, 5]}"
             ) -> Path:
    text = f"""ib2c: 1
network: t
inputs:
  {inputs}
behaviours:
  b:
    stimulation: 1
{behaviour}
outputs:
  v: {{from: b.v}}
"""
    path = tmp_path / "t.yaml"
    path.write_text(text)
    return path


def _codes(path: Path) -> set[str]:
    return {d.code for d in check_network(path).diagnostics}


def test_rating_range_decided_at_the_corner(tmp_path: Path) -> None:
    # d/5 reaches exactly 1 at the corner: in range; d/4.999 leaves it just inside the range.
    ok = _network(tmp_path, "    inputs: {d: d}\n    outputs: {v: 0}\n    rating: d / 5\n"
                  "    activity: iota * rating")
    assert "P103" not in _codes(ok)
    bad = _network(tmp_path, "    inputs: {d: d}\n    outputs: {v: 0}\n    rating: d / 4.999\n"
                   "    activity: iota * rating")
    assert "P103" in _codes(bad)


def test_unbounded_input_refutes_what_a_range_would_prove(tmp_path: Path) -> None:
    path = _network(tmp_path, "    inputs: {d: d}\n    outputs: {v: 0}\n    rating: 0\n"
                    "    activity: iota * d / 5", inputs="d: {unit: m}")
    assert "P101" in _codes(path)


def test_state_range_is_quantified(tmp_path: Path) -> None:
    behaviour = ("    inputs: {d: d}\n    outputs: {v: 0}\n    rating: ramp(d, 1, 0.2)\n"
                 "    activity: iota * max(rating, s)\n"
                 "    state: {s: {init: 0, next: 0.5 * s, range: [0, RANGE]}}")
    assert "P201" in _codes(_network(tmp_path, behaviour.replace("RANGE", "1")))
    fixed = behaviour.replace("max(rating, s)", "max(rating, 0 * s)").replace("RANGE", "1")
    assert "P201" not in _codes(_network(tmp_path, fixed))


def test_nonlinear_functions_use_sound_enclosures(tmp_path: Path) -> None:
    safe = _network(tmp_path, "    inputs: {d: d}\n    outputs: {v: 0}\n"
                    "    rating: exp(-d)\n    activity: iota * rating")
    assert not {c for c in _codes(safe) if c.startswith("P")}
    bad = _network(tmp_path, "    inputs: {d: d}\n    outputs: {v: 0}\n"
                   "    rating: exp(d) - 1\n    activity: iota * min(rating, 1)")
    codes = _codes(bad)
    assert "P103" in codes or "P109" in codes  # refuted when the replay confirms it


def test_the_ends_of_the_activation_range_are_part_of_the_proof(tmp_path: Path) -> None:
    # Each activity breaks principle 1 at one end of ι's range [0, 1] and nowhere else.
    at_zero = _network(tmp_path, "    inputs: {d: d}\n    outputs: {v: 0}\n    rating: 0\n"
                       "    activity: select(iota <= 0, 0.5, iota)")
    assert "P101" in _codes(at_zero)
    at_one = _network(tmp_path, "    inputs: {d: d}\n    outputs: {v: 0}\n    rating: 0\n"
                      "    activity: select(iota >= 1, 1.5, iota)")
    assert {"P101", "P103"} <= _codes(at_one)
    inside = _network(tmp_path, "    inputs: {d: d}\n    outputs: {v: 0}\n    rating: 0\n"
                      "    activity: select(iota >= 1, 1, iota)")
    assert not {c for c in _codes(inside) if c.startswith("P")}


def test_a_counterexample_names_inhibition_sources_not_constants(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    path.write_text("""ib2c: 1
network: t
inputs:
  h: {kind: activity}
  d: {unit: m, range: [0, 5]}
behaviours:
  b:
    stimulation: 1
    inhibition: [0.25, h]
    inputs: {d: d}
    outputs: {v: 0}
    rating: 0
    activity: select(iota <= 0, 0.5, iota)
outputs:
  v: {from: b.v}
""")
    (refuted,) = [d for d in check_network(path).diagnostics if d.code == "P101"]
    # ι = 0 with the constant stimulation is h fully active; the constant is no source value
    assert dict(refuted.counterexample.assignment) == {"d": 0.0, "h": 1.0, "iota": 0.0}


def test_principles_are_proved_where_no_hazard_occurs(tmp_path: Path) -> None:
    # 0.5 / d divides by zero at d = 0 (W410); the principles hold wherever it does not, and
    # at d = 0 the runtime's min(1, inf) is 1: proved, not left undecided. Written so that the
    # solver, not the intervals, has to show a >= 0, over the values where no hazard occurs.
    path = _network(tmp_path, "    inputs: {d: d}\n    outputs: {v: 0}\n"
                    "    rating: min(1, 0.5 / d)\n"
                    "    activity: iota - iota * (1 - min(1, 0.5 / d))")
    codes = _codes(path)
    assert "W410" in codes
    assert not {c for c in codes if c.startswith("P")}, codes


def test_a_rating_read_by_the_activity_ranges_over_zero_and_one(tmp_path: Path) -> None:
    # a <= iota needs exp(rating - 1) <= 1, so rating <= 1, which only the rating's own range
    # says; written so that intervals, which lose the two iotas' relation, cannot show it.
    path = _network(tmp_path, "    inputs: {d: d}\n    outputs: {v: 0}\n"
                    "    rating: ramp(d, 1, 0.2)\n"
                    "    activity: iota - iota * (1 - exp(rating - 1))")
    assert not {c for c in _codes(path) if c.startswith("P")}


def test_derived_limit_and_goal_state_codes(tmp_path: Path) -> None:
    path = _network(tmp_path, "    inputs: {d: d}\n    outputs: {v: 0}\n"
                    "    rating: ramp(d, 2, 0.5)\n    activity: iota * rating\n"
                    "    derived: {fine: activity * 0.5, bad: \"min(1, activity + 0.1)\"}")
    result = check_network(path)
    bad = [d for d in result.diagnostics if d.code == "P102"]
    assert len(bad) == 1 and "bad" in bad[0].message


def test_many_copies_are_proved_from_the_cache(tmp_path: Path) -> None:
    import time

    behaviours = "".join(
        f"  b{k}:\n    stimulation: 1\n    inputs: {{d: d}}\n    outputs: {{v: 0}}\n"
        f"    rating: ramp(d, 1.0, 0.3)\n    activity: iota * max(0.2, rating)\n"
        for k in range(200))
    path = tmp_path / "many.yaml"
    path.write_text("ib2c: 1\nnetwork: many\ninputs:\n  d: {unit: m, range: [0, 5]}\n"
                    f"behaviours:\n{behaviours}")
    from ib2c.designer.checks import CheckContext, principles
    from ib2c.designer.resolve import build

    ir = build(path).ir
    start = time.perf_counter()
    found = list(principles.check(CheckContext(ir, {})))
    assert not found
    assert time.perf_counter() - start < 5.0


def test_rating_fed_by_activation_through_state_is_refuted(tmp_path) -> None:
    """Principle 3 across cycles: a state that integrates ι carries it into the rating."""
    from ib2c.designer.check import check_network

    text = """\
ib2c: 1
network: p3state
inputs:
  d: {range: [0, 5]}
behaviours:
  b:
    stimulation: 1
    inputs: {x: d}
    outputs: {u: x}
    rating: "clamp(n, 0, 1)"
    activity: "iota * rating"
    state:
      m: {init: 0, next: "0.5 * m + 0.5 * activity", range: [0, 1]}
      n: {init: 0, next: "m", range: [0, 1]}
      k: {init: 0, next: "ramp(x, 0, 5)", range: [0, 1]}
"""
    path = tmp_path / "p3state.yaml"
    path.write_text(text)
    codes = [(d.code, d.line) for d in check_network(path).diagnostics]
    assert ("P301", 10) in codes
    # a state fed by the inputs only is fine
    path.write_text(text.replace('rating: "clamp(n, 0, 1)"', 'rating: "clamp(k, 0, 1)"'))
    assert "P301" not in [d.code for d in check_network(path).diagnostics]

"""Tight cases that must be proved and near misses that must be refuted, path by path.

A loosened interval or bound check turns a tight proof into "undecided" or a refutation; a
tightened one turns a near miss into "proved". Each case is decided by the whole engine, by
the solver alone (interval shortcut disabled) and, where the shortcut is meant to answer, by
the shortcut alone, so that a weakened path cannot hide behind the other.
"""

from __future__ import annotations

import math

import pytest
import z3

import ib2c.designer.proofs as proofs
from ib2c.designer import smt
from ib2c.designer.expressions import Symbol, parse, resolve
from ib2c.designer.intervals import Interval, enclose
from ib2c.designer.proofs import Status, decide
from ib2c.designer.proofs_hazards import hazards
from ib2c.designer.proofs_model import ACTIVITY, IOTA, RATING, Problem
from ib2c.library import mathfn

_SPECIAL = {"iota": IOTA, "rating": RATING, "activity": ACTIVITY}


def _tree(text: str):
    tree, errors = resolve(parse(text), lambda n: _SPECIAL.get(n, Symbol("input", n)))
    assert not errors
    return tree


def _problem(ranges, rating="0", activity="iota * rating", derived=(), sources=None
             ) -> Problem:
    """Inputs over `ranges`; with `sources` (stimulation, inhibitions) the variables they
    index are the activation's sources and ι is formed from them."""
    used = set() if sources is None else {i for i in (sources[0], *sources[1])
                                          if isinstance(i, int)}
    return Problem(tuple(("source" if k in used else "input", r) for k, r in enumerate(ranges)),
                   (0.0, 1.0), sources, _tree(rating), _tree(activity),
                   tuple(_tree(d) for d in derived))


# (ranges of v0, v1, …; rating; activity; derived; query; verdict; the shortcut proves it)
CASES = [
    # a bound met exactly at a corner
    ([(0, 5)], "v0 / 5", "iota * rating", (), "rating_range", Status.PROVED, True),
    ([(0, 5)], "v0 / 4.999", "iota * rating", (), "rating_range", Status.REFUTED, False),
    ([(0, 5)], "0", "iota * v0 / 5", (), "limitation", Status.PROVED, False),
    ([(0, 5.001)], "0", "iota * v0 / 5", (), "limitation", Status.REFUTED, False),
    ([(0, 5)], "1 - v0 / 5", "iota * rating", (), "rating_range", Status.PROVED, True),
    ([(-0.001, 5)], "1 - v0 / 5", "iota * rating", (), "rating_range", Status.REFUTED, False),
    # products of ramps
    ([(0, 5), (0, 5)], "ramp(v0, 0, 5) * ramp(v1, 5, 1)", "iota * rating", (), "rating_range",
     Status.PROVED, True),
    ([(0, 5), (0, 5)], "ramp(v0, 0, 5) * (ramp(v1, 5, 1) + 0.001)", "iota * rating", (),
     "rating_range", Status.REFUTED, False),
    ([(0, 5), (0, 5)], "0", "iota * ramp(v0, 0, 5) * ramp(v1, 1, 2)", (), "limitation",
     Status.PROVED, False),
    # clamps of sums
    ([(0, 3), (-1, 1)], "clamp(v0 + v1, 0, 1)", "iota * rating", (), "rating_range",
     Status.PROVED, True),
    ([(0, 3), (-1, 1)], "clamp(v0 + v1, 0, 1.001)", "iota * rating", (), "rating_range",
     Status.REFUTED, False),
    ([(0, 0.5), (0, 0.5)], "v0 + v1", "iota * rating", (), "rating_range", Status.PROVED, True),
    ([(0, 0.5), (0, 0.5001)], "v0 + v1", "iota * rating", (), "rating_range", Status.REFUTED,
     False),
    ([(1, 2)], "v0 ** 2 / 4", "iota * rating", (), "rating_range", Status.PROVED, True),
    ([(1, 2.001)], "v0 ** 2 / 4", "iota * rating", (), "rating_range", Status.REFUTED, False),
    ([(0.1, 1.5)], "sin(v0)", "iota * rating", (), "rating_range", Status.PROVED, True),
    ([(-0.1, 1.5)], "sin(v0)", "iota * rating", (), "rating_range", Status.REFUTED, False),
    ([(1.2, 1.9)], "sin(v0) - 0.9", "iota * rating", (), "activity_range", Status.PROVED, True),
    ([(2.0, 4.0)], "0.5 + 0.5 * cos(v0)", "iota * rating", (), "rating_range", Status.PROVED,
     True),
    ([(-2.0, -1.0)], "abs(v0) - 1", "iota * rating", (), "rating_range", Status.PROVED, True),
    ([(-2.0, 0.0)], "abs(v0) / 2", "iota * rating", (), "rating_range", Status.PROVED, True),
    ([(0.5, 1.0)], "1 / v0 - 1", "iota * rating", (), "rating_range", Status.PROVED, True),
    # the forms of activity limitation
    ([(0, 1)], "0", "iota * clamp(v0, 0, 1)", (), "limitation", Status.PROVED, True),
    ([(0, 1)], "0", "clamp(v0, 0, 1) * iota", (), "limitation", Status.PROVED, True),
    ([(0, 2)], "0", "iota * clamp(v0, 0, 1.001)", (), "limitation", Status.REFUTED, False),
    ([(-1, 3)], "0", "min(v0, iota)", (), "limitation", Status.PROVED, True),
    ([(-1, 3)], "0", "min(v0, iota)", (), "activity_range", Status.REFUTED, False),
    ([(0, 1)], "0", "select(v0 > 0.5, iota, min(iota, v0))", (), "limitation",
     Status.PROVED, True),
    ([(0, 1)], "0", "select(v0 > 0.5, iota, v0)", (), "limitation", Status.REFUTED, False),
    ([(0, 1)], "0", "select(v0 > 0.5, v0, iota)", (), "limitation", Status.REFUTED, False),
    ([(0, 1)], "0", "v0 - 1", (), "limitation", Status.PROVED, True),
    ([(0, 1.001)], "0", "v0 - 1", (), "limitation", Status.REFUTED, False),
    ([(0, 1)], "0", "iota + 1e-9", (), "limitation", Status.PROVED, False),  # the slack
    ([(0, 1)], "0", "iota * 1.000000001", (), "limitation", Status.PROVED, True),
    ([(0, 1)], "0", "1e-9", (), "limitation", Status.PROVED, True),
    ([(0, 1)], "-1e-9", "iota * rating", (), "rating_range", Status.PROVED, True),
    ([(0, 1)], "1.000000001", "iota * rating", (), "rating_range", Status.PROVED, True),
    ([(0, 1)], "0", "iota + 2e-9", (), "limitation", Status.REFUTED, False),
    # derived activities
    ([(0, 1)], "v0", "iota * rating", ("activity * 0.5",), "derived_limit", Status.PROVED,
     True),
    ([(0, 1)], "v0", "iota * rating", ("min(1, activity + 0.1)",), "derived_limit",
     Status.REFUTED, False),
    ([(0, 1)], "v0", "iota * rating", ("activity * 0.5",), "derived_range", Status.PROVED, True),
    ([(0, 1)], "v0", "iota * rating", ("activity + 0.001",), "derived_range", Status.REFUTED,
     False),
    # principles 2 and 3
    ([(0, 1)], "v0", "iota * max(rating, 0.2)", (), "goal_state", Status.PROVED, True),
    ([(0, 1)], "ramp(v0, 0, 1)", "iota * max(rating, 0 * v0)", (), "goal_state",
     Status.PROVED, False),
    ([(0, 1)], "ramp(v0, 0.5, 1)", "iota * max(rating, v0)", (), "goal_state",
     Status.REFUTED, False),
    ([(0, 1), (0, 1)], "ramp(v0, 0, 1)", "select(iota <= 0, v1, iota * rating)", (), "goal_state",
     Status.REFUTED, False),  # only at the lower end of ι
    ([(0, 1), (0, 1)], "ramp(v0, 0, 1)", "select(iota >= 1, v1, iota * rating)", (), "goal_state",
     Status.REFUTED, False),  # only at the upper end of ι
    ([(0, 1)], "clamp(v0, 0, 1)", "iota * rating", (), "independence", Status.PROVED, True),
    ([(0, 1)], "clamp(v0 + 0 * iota, 0, 1)", "iota * rating", (), "independence",
     Status.PROVED, False),
    ([(0, 1)], "clamp(v0 * iota, 0, 1)", "iota * rating", (), "independence",
     Status.REFUTED, False),
]
# ι formed from sources that the behaviour also reads: (ranges, rating, activity, sources, query,
# verdict); the relation between ι and the sources is kept, so these hold
SOURCED = [
    ([(0, 5), (0, 1)], "ramp(v0, 1, 0)", "iota * max(rating, 0.5 * v1)", (1, ()), "goal_state",
     Status.PROVED),
    ([(0, 5), (0, 1)], "ramp(v0, 1, 0)", "iota * max(rating, 0.5 * v1)", (1.0, (1,)),
     "goal_state", Status.PROVED),
    ([(0, 5), (0, 1), (0, 1)], "ramp(v0, 1, 0)", "iota * max(rating, 0.5 * v2)", (1, (2,)),
     "goal_state", Status.REFUTED),
    ([(0, 5), (0, 1)], "0", "iota", (1.0, (1,)), "activity_range", Status.PROVED),
    ([(0, 5), (0, 1)], "0", "1 - v1", (1.0, (1,)), "limitation", Status.PROVED),
    ([(0, 5), (0, 1), (0, 1)], "0", "1 - max(v1, v2)", (1.0, (1, 2)), "limitation",
     Status.PROVED),
    ([(0, 5), (0, 1), (0, 1)], "0", "1 - v1", (1.0, (1, 2)), "limitation", Status.REFUTED),
    ([(0, 5), (0.2, 1)], "0", "iota", (1, (0.5,)), "activity_range", Status.PROVED),
    ([(0, 5), (0.2, 1)], "0", "0.5 * v1", (1, (0.5,)), "limitation", Status.PROVED),
    ([(0, 5), (0.2, 1)], "0", "0.6 * v1", (1, (0.5,)), "limitation", Status.REFUTED),
]
# float rounding hides a real violation just above the slack: neither confirmed nor excluded
HIDDEN = [
    ([(1e8, 1e8)], "v0 - (v0 + 2e-9)", "iota * rating", (), "rating_range"),
    ([(1e8, 1e8)], "1 + ((v0 + 2e-9) - v0)", "iota * rating", (), "rating_range"),
    ([(1e8, 1e8)], "0", "iota + ((v0 + 2e-9) - v0)", (), "limitation"),
    ([(1e8, 1e8)], "0", "iota - ((v0 + 2e-9) - v0)", (), "activity_range"),
    ([(1e8, 1e8)], "0", "iota * 0.5", ("activity + ((v0 + 2e-9) - v0)",), "derived_limit"),
    ([(1e8, 1e8)], "0", "iota * 0.5", ("-((v0 + 2e-9) - v0)",), "derived_range"),
]
# a limit met exactly at the slack: a number's enclosure is the number itself
EDGES = [([(0, 1)], "-1e-9", "rating_range"), ([(0, 1)], "1.000000001", "rating_range")]


def _case_id(case) -> str:
    return f"{case[4]}:{case[1] if case[4] in ('rating_range', 'independence') else case[2]}" \
        f"{':' + case[3][0] if case[3] else ''}"


@pytest.fixture
def fresh_cache():
    proofs._decide_cached.cache_clear()
    yield
    proofs._decide_cached.cache_clear()


@pytest.mark.parametrize("case", CASES, ids=[_case_id(c) for c in CASES])
def test_engine_verdict(case, fresh_cache) -> None:
    ranges, rating, activity, derived, query, verdict, _ = case
    found = decide(_problem(ranges, rating, activity, derived), query)
    assert found.status is verdict
    assert not found.reason or verdict is Status.UNDECIDED  # a refutation replays as it is


@pytest.mark.parametrize("case", SOURCED, ids=[f"{c[4]}:{c[2]}:{c[3]}" for c in SOURCED])
def test_sourced_activation_verdict(case, fresh_cache, monkeypatch) -> None:
    ranges, rating, activity, sources, query, verdict = case
    problem = _problem(ranges, rating, activity, sources=sources)
    assert decide(problem, query).status is verdict
    monkeypatch.setattr(proofs, "_shortcut", lambda p, q: None)
    proofs._decide_cached.cache_clear()
    found = decide(problem, query)
    assert found.status is verdict and not found.reason


@pytest.mark.parametrize("case", HIDDEN, ids=[f"{c[4]}:{c[1]}:{c[2]}" for c in HIDDEN])
def test_a_violation_float_rounding_hides_is_undecided(case, fresh_cache) -> None:
    ranges, rating, activity, derived, query = case
    assert decide(_problem(ranges, rating, activity, derived), query).status \
        is Status.UNDECIDED


@pytest.mark.parametrize("case", CASES, ids=[_case_id(c) for c in CASES])
def test_solver_verdict(case, fresh_cache, monkeypatch) -> None:
    ranges, rating, activity, derived, query, verdict, _ = case
    monkeypatch.setattr(proofs, "_shortcut", lambda problem, q: None)
    assert decide(_problem(ranges, rating, activity, derived), query).status is verdict


@pytest.mark.parametrize("case", CASES, ids=[_case_id(c) for c in CASES])
def test_shortcut_verdict(case) -> None:
    ranges, rating, activity, derived, query, verdict, shortcut = case
    found = proofs._shortcut(_problem(ranges, rating, activity, derived), query)
    assert (found is not None and found.status is Status.PROVED) is shortcut
    assert found is None or verdict is Status.PROVED


@pytest.mark.parametrize("ranges, rating, query", EDGES)
def test_a_bound_met_at_the_slack_is_proved_without_the_solver(ranges, rating, query) -> None:
    found = proofs._shortcut(_problem(ranges, rating), query)
    assert found is not None and found.status is Status.PROVED


def test_the_shortcut_reads_the_declared_ranges() -> None:
    # iota, rating, activity and the variables each have their range in the shortcut.
    bounds = proofs._bounds_of(_problem([(0.5, 2.0), None]))
    assert bounds(IOTA) == Interval(0.0, 1.0)
    assert bounds(RATING) == Interval(0.0, 1.0) == bounds(ACTIVITY)
    assert bounds(Symbol("input", "v0")) == Interval(0.5, 2.0)
    assert bounds(Symbol("input", "v1")) is None


def test_only_a_single_derived_activity_is_shortcut() -> None:
    problem = _problem([(0, 1)], "v0", "iota * rating", ("activity * 0.5", "activity * 0.2"))
    assert proofs._shortcut(problem, "derived_range") is None
    assert proofs._shortcut(problem, "derived_limit") is None


def test_refutations_carry_their_worlds(fresh_cache) -> None:
    outcome = decide(_problem([(0, 5)], "v0 / 4.999"), "rating_range")
    ((values, iota),) = outcome.worlds
    assert values[0] / 4.999 > 1.0 and 0.0 <= iota <= 1.0 and not outcome.reason
    goal = decide(_problem([(0, 1)], "ramp(v0, 0.5, 1)", "iota * max(rating, v0)"),
                  "goal_state")
    (first, iota), (second, other) = goal.worlds
    assert iota == other and first != second
    assert max(first[0], second[0]) <= 0.5  # both at rest: r = 0


def test_tight_enclosures() -> None:
    def box(*ranges):
        return {Symbol("input", f"v{k}"): Interval(*r) for k, r in enumerate(ranges)}.get

    def near(found: Interval, lo: float, hi: float) -> bool:
        return lo - 1e-15 <= found.lo <= lo and hi <= found.hi <= hi + 1e-15

    assert near(enclose(_tree("ramp(v0, 0, 5) * ramp(v1, 5, 1)"), box((0, 5), (0, 5))), 0, 1)
    assert near(enclose(_tree("clamp(v0 + v1, 0, 1)"), box((0, 3), (-1, 1))), 0, 1)
    assert near(enclose(_tree("v0 ** 2"), box((1, 2))), 1, 4)
    assert near(enclose(_tree("v0 ** 2"), box((-3, 2))), 0, 9)
    assert near(enclose(_tree("v0 ** -2"), box((1, 2))), 0.25, 1)
    assert near(enclose(_tree("sin(v0)"), box((0.1, 0.2))), math.sin(0.1), math.sin(0.2))
    assert near(enclose(_tree("sin(v0)"), box((1.5, 1.6))), math.sin(1.5), 1)
    assert near(enclose(_tree("sin(v0)"), box((-1.6, -1.5))), -1, math.sin(-1.5))
    assert enclose(_tree("sin(v0)"), box((1.5, 1.6))).hi == 1.0  # a peak: no ulp beyond
    assert enclose(_tree("sin(v0)"), box((-1.6, -1.5))).lo == -1.0
    assert near(enclose(_tree("cos(v0)"), box((3, 3.3))), -1, max(math.cos(3), math.cos(3.3)))
    assert near(enclose(_tree("cos(v0)"), box((6.2, 6.4))), min(math.cos(6.2), math.cos(6.4)), 1)
    assert near(enclose(_tree("abs(v0)"), box((-3, -1))), 1, 3)
    assert near(enclose(_tree("1 / v0"), box((-2, -0.5))), -2, -0.5)
    assert near(enclose(_tree("1 / v0"), box((0, 2))), 0.5, math.inf)
    assert near(enclose(_tree("1 / v0"), box((-2, 0))), -math.inf, -0.5)
    assert enclose(_tree("1 / v0"), box((-2, 2))) == Interval.everything()


def test_a_real_violation_hidden_by_float_rounding(fresh_cache) -> None:
    # Over the reals 1 + ((v0 + δ) − v0) = 1 + δ leaves [0, 1]; in doubles v0 + δ rounds to v0.
    wide = decide(_problem([(1e20, 1e20)], "1 + ((v0 + 0.001) - v0)"), "rating_range")
    assert wide.status is Status.REFUTED and "rounding" in wide.reason
    # Above the slack but below the retry margin: neither confirmed nor excluded.
    narrow = decide(_problem([(1e8, 1e8)], "1 + ((v0 + 2e-9) - v0)"), "rating_range")
    assert narrow.status is Status.UNDECIDED


def test_an_approximated_model_that_does_not_replay_is_undecided(fresh_cache) -> None:
    # sin is a set of facts for z3: its models may lie where the real sine does not go.
    found = decide(_problem([(0, 3)], "sin(v0) * sin(v0) + cos(v0) * cos(v0) - 0.5"),
                   "rating_range")
    assert found.status is Status.UNDECIDED and "sin" in found.reason


@pytest.mark.parametrize("x", [0.25, 0.5, 0.75])
def test_the_step_of_a_ramp_with_equal_ends_is_the_runtime_step(x: float) -> None:
    step = smt.ramp(z3.RealVal(x), z3.RealVal("0.5"), z3.RealVal("0.5"))
    assert z3.simplify(step) == z3.RealVal(mathfn.ramp(x, 0.5, 0.5))


def test_the_root_of_zero_is_no_hazard() -> None:
    # v0·v0 encloses to [−1, 1], so the solver decides; its least value 0 is a valid argument.
    problem = _problem([(-1, 1)], "sqrt(v0 * v0)")
    assert hazards.__wrapped__(problem, problem.rating, 2000) == ()

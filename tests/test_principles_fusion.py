"""Principle 4: the z3 model of each fusion mode agrees with the library and is neutral."""

from __future__ import annotations

import math

import pytest
import z3
from hypothesis import given, settings
from hypothesis import strategies as st

import ib2c.designer.proofs_fusion as proofs_fusion
from ib2c.designer.proofs import Status
from ib2c.designer.proofs_fusion import MODES, fused, neutrality
from ib2c.library.fusion import FUSION_MODES, meta_value

unit = st.floats(0.0, 1.0, allow_nan=False)
channels = st.integers(1, 5).flatmap(
    lambda p: st.tuples(st.lists(unit, min_size=p, max_size=p),
                        st.lists(unit, min_size=p, max_size=p), unit))


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("p", [1, 2, 3, 5, 12])
def test_each_mode_is_proved_neutral(mode: str, p: int) -> None:
    assert neutrality(mode, p).status is Status.PROVED


@pytest.mark.parametrize("mode", MODES)
@settings(max_examples=200, deadline=None)
@given(channels)
def test_model_formulas_agree_with_the_library(mode: str, data) -> None:
    activities, ratings, iota = data
    out = [0.0] * 3
    FUSION_MODES[mode](activities, ratings, [0.0] * len(activities), 1, iota, out)
    a, r = fused(mode, z3.RealVal(repr(iota)), [z3.RealVal(repr(x)) for x in activities],
                 [z3.RealVal(repr(x)) for x in ratings])
    value = [z3.simplify(t) for t in (a, r)]
    as_float = [v.numerator_as_long() / v.denominator_as_long() for v in value]
    assert as_float == pytest.approx(out[:2], rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("mode", MODES)
@settings(max_examples=200, deadline=None)
@given(channels)
def test_library_fusion_is_neutral_numerically(mode: str, data) -> None:
    activities, ratings, iota = data
    out = [0.0] * 3
    FUSION_MODES[mode](activities, ratings, [1.0] * len(activities), 1, iota, out)
    eps = 1e-12
    assert min(activities) * iota - eps <= out[0] <= min(1.0, math.fsum(activities)) * iota + eps
    assert min(ratings) - eps <= out[1] <= max(ratings) + eps


def test_a_changed_formula_is_refuted(monkeypatch) -> None:
    def injecting(mode, iota, activities, ratings):
        total = z3.Sum(*activities)
        return iota * total, ratings[0]  # Σa can exceed 1: injects activity

    monkeypatch.setattr(proofs_fusion, "fused", injecting)
    outcome = neutrality.__wrapped__("weighted_sum", 3)
    assert outcome.status is Status.REFUTED
    values = dict(outcome.values)
    total = sum(values[f"a{c}"] for c in range(3))
    assert values["activity / iota"] > min(1.0, total) - 1e-9 or total > 1


def test_unknown_mode_is_undecided() -> None:
    assert neutrality("voting", 3).status is Status.UNDECIDED


@pytest.mark.parametrize("mode", MODES)
def test_many_channels_are_proved_by_the_mode_lemma_without_a_solver_query(
        mode: str, monkeypatch) -> None:
    # Called as neutrality calls it: lru_cache keys mode_lemma(m) and mode_lemma(m, t) apart.
    assert proofs_fusion.mode_lemma(mode, proofs_fusion.TIMEOUT_MS)
    calls = []
    monkeypatch.setattr(proofs_fusion, "_check", lambda *args: calls.append(args))
    outcome = neutrality.__wrapped__(mode, 600)
    assert outcome.status is Status.PROVED
    assert calls == []  # the lemma was cached; 600 channels cost no query of their own


@pytest.mark.parametrize("mode", MODES)
def test_direct_queries_agree_with_the_lemma_on_few_channels(mode: str, monkeypatch) -> None:
    # Two channels: for three, the direct weighted_sum query already ran out of time.
    monkeypatch.setattr(proofs_fusion, "_instance", lambda *args: False)
    assert neutrality.__wrapped__(mode, 2).status is Status.PROVED


def test_the_lemma_fails_for_a_formula_over_the_sums_that_injects(monkeypatch) -> None:
    weighted = proofs_fusion.weighted

    def summing(mode, iota, sums):
        return iota * sums.total, weighted(mode, iota, sums)[1]  # Σa can exceed 1

    monkeypatch.setattr(proofs_fusion, "weighted", summing)
    assert not proofs_fusion.mode_lemma.__wrapped__("weighted_average")
    monkeypatch.setattr(proofs_fusion, "weighted", weighted)
    assert proofs_fusion.mode_lemma.__wrapped__("weighted_average")


def test_the_lemma_needs_the_summed_channel_facts(monkeypatch) -> None:
    summable = proofs_fusion._summable
    monkeypatch.setattr(proofs_fusion, "_summable", lambda e: summable(e)[1:])  # no S2 ≥ m·S1
    assert not proofs_fusion.mode_lemma.__wrapped__("weighted_average")


def test_a_false_channel_fact_is_not_summed(monkeypatch) -> None:
    summable = proofs_fusion._summable
    monkeypatch.setattr(proofs_fusion, "_summable",
                        lambda e: [{"a": e.small, "aa": -1}, *summable(e)])  # a·(m − a) ≥ 0
    assert not proofs_fusion.mode_lemma.__wrapped__("maximum")


def test_a_selection_with_a_value_of_no_channel_is_no_instance() -> None:
    a, r = z3.Reals("a0 a1"), z3.Reals("r0 r1")
    activity, rating = fused("maximum", z3.RealVal(1), a, r)
    assert proofs_fusion._instance("maximum", a, r, activity, rating)
    mixed = z3.If(a[1] > a[0], a[1], (a[0] + a[1]) / 2)
    assert not proofs_fusion._instance("maximum", a, r, z3.RealVal(1) * mixed, rating)
    assert not proofs_fusion._instance("maximum", a, r, activity, z3.If(a[1] > a[0], r[1], a[0]))


@pytest.mark.parametrize("mode", ["weighted_average", "weighted_sum"])
def test_weighted_terms_of_other_sums_are_no_instance(mode: str) -> None:
    a, r = z3.Reals("a0 a1 a2"), z3.Reals("r0 r1 r2")
    activity, rating = fused(mode, z3.RealVal(1), a, r)
    assert proofs_fusion._instance(mode, a, r, activity, rating)
    assert not proofs_fusion._instance(mode, a, r, activity, rating * 2)
    assert not proofs_fusion._instance(mode, a, r, activity, z3.Sum(*r))


def _guarded(condition, injected):
    """`weighted` with its activity replaced by `injected` wherever `condition(sums)` holds."""
    weighted = proofs_fusion.weighted

    def formula(mode, iota, sums):
        activity, rating = weighted(mode, iota, sums)
        return z3.If(condition(sums), injected(sums), activity), rating
    return formula


# Each injects activity only in one corner that channels in [0, 1] reach: the lemma must not
# prove it, however narrow the corner (a channel fact stronger than the declared ranges would).
REACHABLE_CORNERS = {
    "every channel off": (lambda s: s.total == 0, lambda s: z3.RealVal(2)),
    "a channel fully active": (lambda s: s.largest == 1, lambda s: z3.RealVal(2)),
    "the activity between 1 and 2": (lambda s: s.total < 2, lambda s: s.total),
}


@pytest.mark.parametrize("corner", sorted(REACHABLE_CORNERS))
def test_the_lemma_refutes_an_injection_in_a_reachable_corner(corner: str, monkeypatch) -> None:
    monkeypatch.setattr(proofs_fusion, "weighted", _guarded(*REACHABLE_CORNERS[corner]))
    assert not proofs_fusion.mode_lemma.__wrapped__("weighted_average")


def _rating_guarded(condition, injected):
    """`weighted` with its rating replaced by `injected` wherever `condition(extremes)` holds."""
    weighted = proofs_fusion.weighted
    extremes = proofs_fusion._symbols()[1]

    def formula(mode, iota, sums):
        activity, rating = weighted(mode, iota, sums)
        return activity, z3.If(condition(extremes), injected, rating)
    return formula


@pytest.mark.parametrize("condition, injected", [
    (lambda e: e.r_lo == 0, -1),  # every rating may be 0
    (lambda e: e.r_hi == 1, 2),   # and every rating 1
], ids=["rating 0", "rating 1"])
def test_the_lemma_refutes_a_rating_off_range_at_a_reachable_end(
        condition, injected, monkeypatch) -> None:
    monkeypatch.setattr(proofs_fusion, "weighted", _rating_guarded(condition, injected))
    assert not proofs_fusion.mode_lemma.__wrapped__("weighted_average")


def test_the_lemma_proves_a_formula_that_errs_only_where_no_channel_can_be(monkeypatch) -> None:
    # Neutral all the same: no rating exceeds 1, and Σa ≤ p·max a.
    monkeypatch.setattr(proofs_fusion, "weighted", _rating_guarded(lambda e: e.r_hi > 1, 2))
    assert proofs_fusion.mode_lemma.__wrapped__("weighted_average")
    monkeypatch.setattr(proofs_fusion, "weighted", _guarded(
        lambda s: s.total > s.count * s.largest, lambda s: z3.RealVal(2)))
    assert proofs_fusion.mode_lemma.__wrapped__("weighted_average")


@pytest.mark.parametrize("off", [1, 2])
def test_a_value_off_by_the_slack_is_no_violation_and_beyond_it_is(off: int) -> None:
    slack = off * z3.RealVal(proofs_fusion.SLACK)  # exact: the claims' own rational
    beyond = off == 2
    quarter, half, three_quarters = (z3.RealVal(q) for q in ("0.25", "0.5", "0.75"))

    def broken(activity, rating, total):
        claims = proofs_fusion._violations(activity, rating, z3.RealVal(total), quarter,
                                           quarter, three_quarters)
        return [z3.is_true(z3.simplify(c)) for c in claims]

    assert broken(quarter - slack, half, 1.5) == [beyond, False, False, False]
    assert broken(half + slack, half, 0.5) == [False, beyond, False, False]
    assert broken(1 + slack, half, 1.5) == [False, beyond, False, False]  # capped at 1
    assert broken(half, quarter - slack, 1.5) == [False, False, beyond, False]
    assert broken(half, three_quarters + slack, 1.5) == [False, False, False, beyond]


def test_a_selection_is_checked_in_both_branches_of_every_choice() -> None:
    a = z3.Reals("a0 a1 a2")
    mean = (a[0] + a[1]) / 2
    assert proofs_fusion._picks(z3.If(a[0] > a[1], a[0], z3.If(a[1] > a[2], a[1], a[2])), a)
    assert not proofs_fusion._picks(z3.If(a[0] > a[1], mean, a[2]), a)
    assert not proofs_fusion._picks(z3.If(a[0] > a[1], mean, z3.If(a[1] > a[2], a[1], a[2])), a)


def test_an_unknown_mode_is_no_instance_and_channels_pair_up() -> None:
    a, r = z3.Reals("a0 a1"), z3.Reals("r0 r1")
    activity, rating = fused("weighted_sum", z3.RealVal(1), a, r)
    assert not proofs_fusion._instance("voting", a, r, activity, rating)
    with pytest.raises(ValueError):
        proofs_fusion.Sums.of(a, r[:1])


@pytest.mark.parametrize("value, meta", [
    (0.0, 0.0), (1.0, 1.0), (0.5, 0.5), (5e-324, 5e-324), (-5e-324, 0.0),
    (math.nextafter(1.0, 2.0), 0.0), (math.nan, 0.0), (math.inf, 0.0), (-math.inf, 0.0)])
def test_a_meta_signal_outside_zero_and_one_reads_as_zero(value: float, meta: float) -> None:
    assert meta_value(value) == meta

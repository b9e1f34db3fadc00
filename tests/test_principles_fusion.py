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
from ib2c.library.fusion import FUSION_MODES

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
    assert proofs_fusion.mode_lemma(mode)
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

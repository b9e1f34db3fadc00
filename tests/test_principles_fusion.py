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

"""Behaviour skills: shared vectors (Python and C++) and iB2C principle properties."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.library.behaviours.reactive import (
    EmergencyStop,
    KeepWallDistance,
    StopAtDistance,
    TurnToBearing,
)
from ib2c.library.signature import SkillKind
from tests.cpp_support import compile_cpp, have_compiler, run_numbers

VECTORS = json.loads((Path(__file__).parent / "vectors" / "behaviours.json").read_text())
CLASSES = {cls.signature.name: cls for cls in (TurnToBearing, StopAtDistance, KeepWallDistance,
                                               EmergencyStop)}
CPP_NAMES = {name: cls.signature.cpp_class.split("::")[-1] for name, cls in CLASSES.items()}


def _num(value):
    if isinstance(value, str):
        return float(value)
    if isinstance(value, list):
        return [_num(v) for v in value]
    return value


def _evaluate(skill, inputs, iota):
    out = [math.nan] * len(skill.signature.outputs)
    skill.transfer(inputs, iota, 0.02, out)
    rating = skill.target_rating(inputs)
    activity = skill.activity(inputs, iota, rating)
    derived = [math.nan] * len(skill.signature.derived)
    skill.derived(inputs, iota, rating, activity, derived)
    return out, rating, activity, derived


@pytest.mark.parametrize("case", VECTORS["cases"], ids=lambda c: c["skill"])
def test_python_matches_vectors(case):
    skill = CLASSES[case["skill"]](case["params"])
    out, rating, activity, _ = _evaluate(skill, _num(case["inputs"]), case["iota"])
    assert out == pytest.approx(case["outputs"], abs=1e-12)
    assert rating == pytest.approx(case["rating"], abs=1e-12)
    assert activity == pytest.approx(case["activity"], abs=1e-12)


def test_every_skill_has_vectors_and_signature():
    assert {c["skill"] for c in VECTORS["cases"]} == set(CLASSES)
    for cls in CLASSES.values():
        sig = cls.signature
        assert sig.kind is SkillKind.BEHAVIOUR
        assert sig.properties == frozenset({"P1", "P2", "P3"})
        assert sig.activity and sig.rating
        module, name = sig.python.split(":")
        assert module == cls.__module__ and name == cls.__name__
        assert sig.cpp_header == "ib2c/skills/behaviours.hpp"


def test_unknown_params_keep_defaults_and_overrides_apply():
    skill = TurnToBearing({"beta_max": 0.4})
    assert skill.params == {"beta_max": 0.4, "omega_max": 1.0}
    # live tuning: the next cycle sees the new value
    skill.params["beta_max"] = 0.2
    assert skill.target_rating([0.1]) == pytest.approx(0.5)


def test_turn_direction_follows_bearing_sign():
    skill = TurnToBearing({})
    out = [0.0]
    skill.transfer([0.3], 1.0, 0.02, out)
    assert out[0] > 0  # object to the left: turn CCW
    skill.transfer([-0.3], 1.0, 0.02, out)
    assert out[0] < 0


def test_wall_following_turns_toward_a_far_wall_on_either_side():
    out = [0.0]
    KeepWallDistance({"side": 1.0}).transfer([1.0, 0.0], 1.0, 0.02, out)
    assert out[0] > 0
    KeepWallDistance({"side": -1.0}).transfer([1.0, 0.0], 1.0, 0.02, out)
    assert out[0] < 0
    # a line direction is the same after π: a wall angle near π is a small negative error
    KeepWallDistance({}).transfer([0.5, math.pi - 0.1], 1.0, 0.02, out)
    assert out[0] == pytest.approx(-0.15)


# ------------------------------------------------------------------ principles P1-P3
finite = st.floats(-1e3, 1e3, allow_nan=False)
distances = st.floats(0.0, 50.0, allow_nan=False)
iotas = st.floats(0.0, 1.0)

INPUTS = {
    "behaviour.turn_to_bearing": st.tuples(finite),
    "behaviour.stop_at_distance": st.tuples(distances),
    "behaviour.keep_wall_distance": st.tuples(distances, finite),
    "behaviour.emergency_stop": st.tuples(distances, distances, distances),
}
# inputs in each skill's goal state (r = 0) under its default params
GOAL_INPUTS = {
    "behaviour.turn_to_bearing": st.tuples(st.sampled_from([0.0, 2 * math.pi, -2 * math.pi])),
    "behaviour.stop_at_distance": st.tuples(st.floats(1.0, 1e6)),
    "behaviour.keep_wall_distance": st.tuples(st.just(0.5), st.sampled_from([0.0, math.pi])),
    "behaviour.emergency_stop": st.tuples(st.floats(0.4, 1e6), st.floats(0.4, 1e6),
                                          st.floats(0.4, math.inf)),
}


@pytest.mark.parametrize("name", sorted(CLASSES))
@settings(max_examples=200, deadline=None)
@given(data=st.data(), iota=iotas, other_iota=iotas)
def test_principles_one_and_three_and_rating_range(name, data, iota, other_iota):
    skill = CLASSES[name]({})
    inputs = list(data.draw(INPUTS[name]))
    _, rating, activity, derived = _evaluate(skill, inputs, iota)
    assert 0.0 <= rating <= 1.0
    assert 0.0 <= activity <= iota  # P1
    assert all(0.0 <= d <= activity for d in derived)
    _, other_rating, _, _ = _evaluate(skill, inputs, other_iota)
    assert other_rating == rating  # P3


@pytest.mark.parametrize("name", sorted(CLASSES))
@settings(max_examples=200, deadline=None)
@given(data=st.data(), iota=iotas)
def test_principle_two_goal_state_activity_is_constant(name, data, iota):
    skill = CLASSES[name]({})
    first = list(data.draw(GOAL_INPUTS[name]))
    second = list(data.draw(GOAL_INPUTS[name]))
    _, r1, a1, _ = _evaluate(skill, first, iota)
    _, r2, a2, _ = _evaluate(skill, second, iota)
    assert r1 == 0.0 and r2 == 0.0
    assert a1 == a2


@settings(max_examples=200, deadline=None)
@given(bearing=finite, iota=iotas)
def test_turn_rating_is_zero_only_at_zero_bearing(bearing, iota):
    skill = TurnToBearing({})
    rating = skill.target_rating([bearing])
    wrapped = math.remainder(bearing, 2 * math.pi)
    if rating == 0.0:  # the shared wrap_angle rounds through x + π, so only to ~1e-15
        assert abs(wrapped) < 1e-12
    assert rating == pytest.approx(min(abs(wrapped) / 0.8, 1.0), abs=1e-12)


# ------------------------------------------------------------------ C++ counterparts
CPP_PROGRAM = """
#include <cstdio>
#include "ib2c/skills/behaviours.hpp"
using namespace ib2c::skills;

template <class S>
void run(S& s, double iota, const double* in) {
  typename S::Inputs inputs{};
  for (std::size_t i = 0; i < S::kInputs; ++i) inputs[i] = in[i];
  typename S::Outputs out{};
  s.transfer(inputs, iota, 0.02, out);
  const double r = s.target_rating(inputs);
  const double a = s.activity(inputs, iota, r);
  std::printf("%.17g %.17g %.17g\\n", out[0], r, a);
}

int main() {
  double v[16];
  double code;
  while (std::scanf("%lf", &code) == 1) {
    const int kind = static_cast<int>(code);
    const int n[] = {2 + 1, 2 + 1, 7 + 2, 2 + 3};
    if (kind < 0 || kind > 3) return 3;
    double iota;
    if (std::scanf("%lf", &iota) != 1) return 2;
    for (int i = 0; i < n[kind]; ++i)
      if (std::scanf("%lf", &v[i]) != 1) return 2;
    if (kind == 0) {
      TurnToBearing<double> s; s.params = {v[0], v[1]}; run(s, iota, v + 2);
    } else if (kind == 1) {
      StopAtDistance<double> s; s.params = {v[0], v[1]}; run(s, iota, v + 2);
    } else if (kind == 2) {
      KeepWallDistance<double> s;
      s.params = {v[0], v[1], v[2], v[3], v[4], v[5], v[6]}; run(s, iota, v + 7);
    } else {
      EmergencyStop<double> s; s.params = {v[0], v[1]}; run(s, iota, v + 2);
    }
  }
  return 0;
}
"""
KIND = {"behaviour.turn_to_bearing": 0, "behaviour.stop_at_distance": 1,
        "behaviour.keep_wall_distance": 2, "behaviour.emergency_stop": 3}


def _cpp_row(name, params, iota, inputs):
    cls = CLASSES[name]
    values = [params[p.name] for p in cls.signature.params]
    return [KIND[name], iota, *values, *inputs]


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_cpp_matches_python_bit_for_bit():
    import random

    rng = random.Random(7)
    rows, expected = [], []
    cases = [(c["skill"], c["params"], c["iota"], _num(c["inputs"])) for c in VECTORS["cases"]]
    for name, cls in CLASSES.items():
        defaults = cls.signature.param_defaults()
        for _ in range(60):
            n = len(cls.signature.inputs)
            inputs = [rng.uniform(-8.0, 8.0) if "angle" in p.name or p.name == "bearing"
                      else rng.uniform(0.0, 3.0) for p in cls.signature.inputs][:n]
            cases.append((name, defaults, rng.random(), inputs))
    for name, params, iota, inputs in cases:
        full = {**CLASSES[name].signature.param_defaults(), **params}
        rows.append(_cpp_row(name, full, iota, inputs))
        out, rating, activity, _ = _evaluate(CLASSES[name](full), inputs, iota)
        expected.append([out[0], rating, activity])
    exe = compile_cpp(CPP_PROGRAM)
    got = run_numbers(exe, [[float(v) for v in row] for row in rows])
    assert len(got) == len(expected)
    for g, e, case in zip(got, expected, cases, strict=True):
        assert g == e, case


def _formula(text: str, names: list[str]):
    from ib2c.designer.expressions import Symbol, parse, resolve
    from ib2c.designer.expressions.evaluate import compile_expression

    symbols = {name: Symbol("input", name) for name in names}
    tree, errors = resolve(parse(text), symbols.get, known_names=sorted(symbols))
    assert not errors, (text, errors)
    slots = {symbol: k for k, symbol in enumerate(symbols.values())}
    return compile_expression(tree, slots.__getitem__)


_ANY = st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from(
    [0.0, -0.0, 0.3, 1.0, -1.0, math.pi, -math.pi, 3.0 * math.pi])


@pytest.mark.parametrize("name", sorted(CLASSES))
@settings(max_examples=200, deadline=None)
@given(data=st.data())
def test_formulas_repeat_the_implementation_bit_for_bit(name, data):
    """Generated code evaluates the signature's formulas instead of calling the skill."""
    cls = CLASSES[name]
    sig = cls.signature
    assert len(sig.transfer) == len(sig.outputs)
    params = {p.name: data.draw(st.floats(*p.range) if p.range else _ANY) for p in sig.params}
    inputs = [data.draw(_ANY) for _ in sig.inputs]
    iota = data.draw(st.floats(0.0, 1.0))
    skill = cls(params)
    out, rating, activity, _ = _evaluate(skill, inputs, iota)
    names = [*sig.input_names, *(p.name for p in sig.params), "iota", "rating"]
    values = [*inputs, *(params[p.name] for p in sig.params), iota, rating]
    expected = [*out, rating, activity]
    formulas = [*sig.transfer, sig.rating, sig.activity]
    for text, want in zip(formulas, expected, strict=True):
        got = _formula(text, names)(values)
        assert repr(got) == repr(want) or (math.isnan(got) and math.isnan(want)), (text, got, want)

"""Supervision skills (book §8.3.5): shared vectors (Python and C++), principles, formulas."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.library import registry
from ib2c.library.behaviours.skills_supervision import (
    DeadlockDetection,
    EffortSupervision,
    OscillationDetection,
    RiskSupervision,
)
from ib2c.library.behaviours.switch_history import SwitchHistory
from ib2c.library.signature import SkillKind
from tests.cpp_support import compile_cpp, have_compiler, run_numbers
from tests.skill_vectors import VECTORS, agree, case_sizes, load
from tests.test_navigation_behaviours import _cpp_program, _cycle, _expected, _step_inputs

SKILLS = {cls.signature.name: cls for cls in (DeadlockDetection, OscillationDetection,
                                              RiskSupervision, EffortSupervision)}
FILES = {name: VECTORS / f"{name}.json" for name in SKILLS}


def _make(name: str, params: dict, sizes: dict[str, int] | None = None):
    return SKILLS[name]({**params, **(sizes or {})})


def _cases():
    return [(name, k) for name, path in FILES.items() for k in range(len(load(path)["cases"]))]


def test_vectors_are_up_to_date():
    script = VECTORS.parent / "make_supervision_skill_vectors.py"
    result = subprocess.run([sys.executable, str(script), "--check"], capture_output=True,
                            text=True, cwd=script.parent)
    assert result.returncode == 0, result.stdout + result.stderr


def test_every_supervision_skill_is_registered_and_declared():
    for name, cls in SKILLS.items():
        signature = registry.signature(name)
        assert signature is cls.signature and signature.kind is SkillKind.BEHAVIOUR
        assert signature.activity == "iota * rating" and signature.rating
        assert not signature.transfer  # stateful: generated code calls the class
        assert signature.properties == frozenset({"P1", "P2", "P3"})
        assert signature.cpp_header == "ib2c/skills/supervision.hpp"
        assert "8.3.5" in signature.doc


@pytest.mark.parametrize("item", _cases(), ids=lambda item: f"{item[0]}-{item[1]}")
def test_python_matches_vectors(item):
    name, k = item
    case = load(FILES[name])["cases"][k]
    skill = _make(name, case["params"], case_sizes(SKILLS[name].signature, case))
    for index, step in enumerate(case["steps"]):
        inputs, iota = _step_inputs(skill.signature, step)
        got = _cycle(skill, inputs, iota, case["dt"])
        for want, value in zip(_expected(skill.signature, step), got, strict=True):
            assert agree(want, value, case.get("tolerance", 1e-12)), (case["name"], index, got)


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
@pytest.mark.parametrize("name", sorted(SKILLS))
def test_cpp_matches_vectors(name):
    signature = registry.signature(name)
    for case in load(FILES[name])["cases"]:
        exe = compile_cpp(_cpp_program(name, case), ("-ffp-contract=off",))
        rows = []
        for step in case["steps"]:
            inputs, iota = _step_inputs(signature, step)
            rows.append([*inputs, iota])
        got = run_numbers(exe, rows)
        for index, (step, row) in enumerate(zip(case["steps"], got, strict=True)):
            for want, value in zip(_expected(signature, step), row, strict=True):
                assert agree(want, value, case.get("tolerance", 1e-12)), (case["name"], index, row)


# ------------------------------------------------------------------ principles P1-P3
iotas = st.floats(0.0, 1.0)
unit_values = st.floats(0.0, 1.0)
motion = st.floats(-0.2, 0.2)


def _inputs(data, name: str) -> list[float]:
    signature = SKILLS[name].signature
    values = []
    for port in signature.inputs:
        if port.range == (0.0, 1.0):
            values.append(data.draw(unit_values))
        elif port.name == "signal":
            values.append(data.draw(st.floats(-2.0, 2.0)))
        else:
            values.append(data.draw(motion))
    return values


def _params(data, name: str) -> dict:
    signature = SKILLS[name].signature
    params = {p.name: data.draw(st.floats(p.range[0], min(p.range[1], 5.0)))
              for p in signature.params}
    params.update({z.name: data.draw(st.integers(z.range[0], 8)) for z in signature.sizes})
    return params


@pytest.mark.parametrize("name", sorted(SKILLS))
@settings(max_examples=120, deadline=None)
@given(data=st.data())
def test_principles_over_runs(name, data):
    """P1 and the rating's range every cycle; P3: a run under other activations rates alike."""
    params = _params(data, name)
    first, second = _make(name, params), _make(name, params)
    dt = data.draw(st.floats(1e-3, 0.5))
    for _ in range(data.draw(st.integers(1, 30))):
        inputs = _inputs(data, name)
        iota, other = data.draw(iotas), data.draw(iotas)
        a = _cycle(first, inputs, iota, dt)
        b = _cycle(second, inputs, other, dt)
        assert 0.0 <= a[-1] <= 1.0
        assert 0.0 <= a[-2] <= iota  # P1
        assert a[-1] == b[-1] and a[:-2] == b[:-2]  # P3: neither rating nor state sees ι
        if a[-1] == 0.0:
            assert a[-2] == 0.0  # P2: content, the activity stays 0 whatever ι


# ------------------------------------------------------------------ formulas
def _run(skill, rows, dt):
    return [_cycle(skill, inputs, 1.0, dt) for inputs in rows]


def test_deadlock_fires_after_detection_time_and_holds_for_hold_time():
    dt, detection, hold = 0.0625, 0.5, 0.25  # binary fractions: the sums are exact
    skill = DeadlockDetection({"detection_time": detection, "hold_time": hold})
    standing = [0.8, 0.7, 0.0, 0.0, 0.0, 0.0]
    ratings = [row[-1] for row in _run(skill, [standing] * 40, dt)]
    fired = ratings.index(1.0)
    # the rating is the stuck time before the cycle over detection_time: k·dt/detection
    assert ratings[:fired] == pytest.approx([k * dt / detection for k in range(fired)])
    assert fired == round(detection / dt)
    held = ratings[fired:].index(0.0)  # the re-armed count starts from 0 again
    assert held == 1 + round(hold / dt)


def test_deadlock_needs_a_conflict_and_standstill():
    skill = DeadlockDetection({})
    assert skill.is_stuck([0.5, 0.5, 0.0, 0.0, 0.0, 0.0])
    assert not skill.is_stuck([0.9, 0.49, 0.3, 0.0, 0.0, 0.0])  # one behaviour dominates
    assert skill.is_stuck([0.0, 0.1, 0.6, 0.9, -0.02, 0.05])  # tolerances are inclusive
    assert not skill.is_stuck([0.9, 0.9, 0.0, 0.0, 0.03, 0.0])
    assert not skill.is_stuck([0.9, 0.9, 0.0, 0.0, 0.0, -0.06])


def test_oscillation_frequency_of_a_square_wave():
    """A sign flipping every half period T/2 shows 2·window/T switches: frequency 1/T."""
    dt, period, window = 0.01, 0.4, 2.0
    skill = OscillationDetection({"switches": 32, "window": window})
    half = round(0.5 * period / dt)
    rows = [[1.0 if (k // half) % 2 == 0 else -1.0] for k in range(600)]
    rows = _run(skill, rows, dt)
    assert rows[-1][0] == pytest.approx(1.0 / period, rel=0.05)
    # 2·window/T = 10 switches of 32: rating 10/32 (one in or out at the window's edge)
    assert rows[-1][-1] == pytest.approx(2 * window / period / 32, abs=1.01 / 32)


def test_oscillation_ignores_a_steady_sign_and_dither_inside_the_band():
    skill = OscillationDetection({"switches": 2, "band": 0.1})
    rows = _run(skill, [[0.5]] * 5 + [[0.09 * (-1) ** k] for k in range(40)], 0.05)
    assert all(row[-1] == 0.0 for row in rows)


def test_switch_history_keeps_only_the_last_switches():
    ring = SwitchHistory(4)
    for time in range(10):
        ring.record(float(time))
    assert len(ring) == 4 and sorted(ring.times) == [6.0, 7.0, 8.0, 9.0]
    assert ring.count_since(7.5) == 2


def test_risk_follows_the_first_order_lag_and_limits_the_speed():
    dt, tau = 0.1, 0.8
    skill = RiskSupervision({"time_constant": tau, "tolerated_risk": 0.2,
                             "critical_risk": 0.6, "max_speed": 0.4})
    hazard = [1.0, 0.75, 0.2, 0.5, 0.0, 0.0]  # max(0.75, 0.1, 0) = 0.75
    rows = _run(skill, [hazard] * 40, dt)
    for k, row in enumerate(rows):
        risk = 0.75 * (1.0 - math.exp(-k * dt / tau))  # the step response of the lag
        assert row[0] == pytest.approx(risk, abs=1e-12)
        rating = min(max((risk - 0.2) / 0.4, 0.0), 1.0)
        assert row[1] == pytest.approx(0.4 * (1.0 - rating), abs=1e-12)
    assert rows[-1][-1] == 1.0 and rows[-1][1] == 0.0


def test_effort_budget_drains_with_overload_and_refills():
    dt, endurance = 0.1, 4.0
    skill = EffortSupervision({"sustainable_load": 1.0, "endurance": endurance})
    overload = [1.0, 1.0, 1.0, 0.5, 0.0, 0.0, 0.0, 0.0]  # load 1.5: 0.5 above sustainable
    rows = _run(skill, [overload] * 100, dt)
    empty = round(endurance / 0.5 / dt)  # the whole budget in endurance / overload seconds
    assert rows[empty][-1] == pytest.approx(1.0) and rows[empty // 2][-1] == pytest.approx(0.5)
    assert rows[-1][-1] == 1.0 and rows[-1][1] == 1.5
    resting = [1.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]  # 0.5 below: refills as fast
    rows = _run(skill, [resting] * 100, dt)
    assert rows[empty // 2][-1] == pytest.approx(0.5)
    assert rows[empty][-1] == pytest.approx(0.0, abs=1e-9) and rows[-1][-1] == 0.0

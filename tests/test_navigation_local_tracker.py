"""The Ljapunov-stable path tracker (book §7.3) in closed loop on a unicycle."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.navigation.path_tracker import (
    PathTracker,
    flat_inputs,
    lyapunov,
    lyapunov_rate,
    tracker_gains,
)
from tests.navigation_world import move


def straight(t):
    return (0.5 * t, 0.0, 0.5, 0.0, 0.0, 0.0)


def circle(t, radius=2.0, rate=0.25):
    c, s = math.cos(rate * t), math.sin(rate * t)
    return (radius * c, radius * s, -radius * rate * s, radius * rate * c,
            -radius * rate ** 2 * c, -radius * rate ** 2 * s)


def run(reference, start, tracker, duration, dt=0.002):
    """Closed loop; returns times, errors, error rates and V."""
    pose = start
    out = [0.0, 0.0]
    times, values, errors = [], [], []
    for k in range(int(duration / dt)):
        t = k * dt
        tracker.step(pose, reference(t), dt, out)
        times.append(t)
        errors.append(math.hypot(*tracker.error))
        values.append(lyapunov(tracker.error, tracker.error_rate, tracker.q0))
        pose = move(pose, out[0], out[1], dt)
    return np.array(times), np.array(errors), np.array(values)


def test_gain_rule_is_a_second_order_system():
    q0, q1 = tracker_gains(0.5, 2.0, 0.7)
    natural = 0.1 * 2.0 / 0.5
    assert math.sqrt(q0) == pytest.approx(natural)
    assert q1 / (2 * math.sqrt(q0)) == pytest.approx(0.7)


def test_flat_inputs_realise_the_acceleration():
    heading, speed, ax, ay = 0.7, 1.3, -0.4, 0.9
    dv, omega = flat_inputs(heading, speed, ax, ay)
    # x'' = v' cos φ − vω sin φ, y'' = v' sin φ + vω cos φ
    assert dv * math.cos(heading) - speed * omega * math.sin(heading) == pytest.approx(ax)
    assert dv * math.sin(heading) + speed * omega * math.cos(heading) == pytest.approx(ay)


@pytest.mark.parametrize("reference, start", [
    (straight, (0.0, 0.6, 0.0)),
    (straight, (-0.4, -0.5, 0.4)),
    (circle, (2.5, 0.3, 1.4)),
    (circle, (1.6, -0.4, 1.9)),
])
def test_tracker_converges_and_ljapunov_function_decreases(reference, start):
    q0, q1 = (1.0, 1.0), (2.0, 2.0)  # critical damping, ω_n = 1/s
    tracker = PathTracker(q0, q1, 0.05, 3.0, 4.0)
    tracker.reset(0.5)
    times, errors, values = run(reference, start, tracker, 14.0)
    assert errors[-1] < 1e-3 * max(errors[0], 0.1)
    assert values[-1] < 1e-6 * values[0]
    # V never grows (up to the discretisation of one step)
    assert np.all(np.diff(values) <= 1e-9 * values[0] + 1e-12)


def test_linear_error_law_holds_while_no_limit_is_active():
    q0, q1 = (0.8, 0.5), (1.6, 1.2)
    tracker = PathTracker(q0, q1, 0.05, 5.0, 10.0)
    tracker.reset(0.5)
    dt = 0.001
    times, errors, values = run(straight, (0.0, 0.2, 0.0), tracker, 3.0, dt)
    # y-error obeys e'' + q1y e' + q0y e = 0 with e(0) = −0.2, e'(0) = 0
    roots = np.roots([1.0, q1[1], q0[1]])
    a, b = np.linalg.solve([[1, 1], roots], [-0.2, 0.0])
    expected = np.real(a * np.exp(roots[0] * 3.0) + b * np.exp(roots[1] * 3.0))
    assert abs(tracker.error[1] - expected) < 5e-3


def test_erratum_ljapunov_rate_uses_the_error_rate():
    q0, q1 = np.array([0.9, 1.4]), np.array([1.1, 0.6])
    # the closed-loop error law integrated exactly enough with a fine RK4
    def field(state):
        e, de = state[:2], state[2:]
        return np.concatenate([de, -q1 * de - q0 * e])

    state = np.array([0.3, -0.5, 0.2, 0.4])
    h = 1e-4
    k1 = field(state)
    k2 = field(state + h / 2 * k1)
    k3 = field(state + h / 2 * k2)
    k4 = field(state + h * k3)
    after = state + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    numeric = (lyapunov(after[:2], after[2:], q0) - lyapunov(state[:2], state[2:], q0)) / h
    middle = state + h / 2 * k1
    assert lyapunov_rate(middle[2:], q1) == pytest.approx(numeric, rel=1e-3)
    de = state[2:]
    dde = -q1 * de - q0 * state[:2]
    printed = -float(de @ (q1 * dde))  # −z_e'ᵀ Q1 z_e''
    assert abs(printed - numeric) > 0.1 * abs(numeric)


def test_speed_stays_within_limits_and_rating_falls():
    tracker = PathTracker((1.0, 1.0), (2.0, 2.0), 0.1, 0.8, 1.0)
    tracker.reset(0.1)
    pose, out, dt = (0.0, 3.0, math.pi), [0.0, 0.0], 0.01
    ratings, speeds, rates = [], [], []
    for k in range(3000):
        ratings.append(tracker.step(pose, straight(k * dt), dt, out))
        speeds.append(out[0])
        rates.append(out[1])
        pose = move(pose, out[0], out[1], dt)
    assert min(speeds) >= 0.1 and max(speeds) <= 0.8
    assert max(abs(r) for r in rates) <= 1.0
    assert ratings[-1] < 0.05 < ratings[0]

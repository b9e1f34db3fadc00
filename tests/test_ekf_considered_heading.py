"""The pose EKF's position fix with θ a considered state (Schmidt), in all three forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.localization.ekf import OdometryEkf
from ib2c.library.localization.pose_filter import PoseFilter
from ib2c.library.localization.skills_pose import PoseEkf


def random_covariance(rng: np.random.Generator) -> np.ndarray:
    """A positive definite 3 × 3 covariance with strong x–θ and y–θ correlation."""
    root = rng.normal(0.0, 1.0, (3, 3)) * [0.1, 0.1, 0.05]
    root[2, :2] += rng.normal(0.0, 0.2, 2)
    return root @ root.T + np.diag([1e-4, 1e-4, 1e-5])


@pytest.mark.parametrize("seed", range(20))
def test_a_fix_moves_x_and_y_by_the_schmidt_gain_and_leaves_the_heading(seed):
    rng = np.random.default_rng(seed)
    state = [float(v) for v in rng.normal(0.0, 2.0, 2)] + [float(rng.uniform(-3.0, 3.0))]
    p = random_covariance(rng)
    fix = rng.normal(0.0, 0.3, 2) + state[:2]
    variance = float(rng.uniform(0.01, 0.2)) ** 2
    ekf = OdometryEkf(0.1, 0.1, state=state, covariance=p)
    ekf.update_position(float(fix[0]), float(fix[1]), np.eye(2) * variance,
                        considered_heading=True)
    # the considered-state formulas, by numpy's solver (not the filter's loops)
    p_aa, p_at = p[:2, :2], p[:2, 2]
    gain = np.linalg.solve(p_aa + np.eye(2) * variance, p_aa).T   # P_aa S⁻¹, S symmetric
    assert ekf.state[:2] == pytest.approx(state[:2] + gain @ (fix - state[:2]), abs=1e-12)
    assert ekf.state[2] == state[2]
    assert ekf.covariance[2, 2] == p[2, 2]
    assert ekf.covariance[:2, :2] == pytest.approx(p_aa - gain @ p_aa, abs=1e-12)
    assert ekf.covariance[:2, 2] == pytest.approx((np.eye(2) - gain) @ p_at, abs=1e-12)
    assert ekf.covariance[2, :2] == pytest.approx((np.eye(2) - gain) @ p_at, abs=1e-12)
    assert np.linalg.eigvalsh(ekf.covariance).min() > 0.0


def test_the_full_update_turns_the_heading_through_the_covariance():
    p = np.array([[0.04, 0.0, 0.01], [0.0, 0.04, 0.0], [0.01, 0.0, 0.01]])
    full = OdometryEkf(0.1, 0.1, covariance=p)
    full.update_position(0.1, 0.0, np.eye(2) * 0.0004)
    # K_θx = P_θx / (P_xx + R) = 0.01 / 0.0404, times the innovation 0.1
    assert full.state[2] == pytest.approx(0.1 * 0.01 / 0.0404, rel=1e-12)
    schmidt = OdometryEkf(0.1, 0.1, covariance=p)
    schmidt.update_position(0.1, 0.0, np.eye(2) * 0.0004, considered_heading=True)
    assert schmidt.state[2] == 0.0
    assert schmidt.state[0] == full.state[0]   # x's gain row is the full update's


def test_lists_equal_numpy_bit_for_bit_with_the_heading_considered():
    rng = np.random.default_rng(3)
    reference = OdometryEkf(0.05, 0.03, process_noise=np.diag([1e-4, 1e-4, 4e-4]))
    reference.reset(0.5, -0.2, 3.0, 0.25, 0.04)
    lists = PoseFilter()
    lists.reset(0.5, -0.2, 3.0, 0.25, 0.04)
    for cycle in range(300):
        v, w = float(rng.normal(0.4, 0.2)), float(rng.normal(0.0, 0.8))
        reference.predict(v, w, 0.05)
        lists.predict(v, w, 0.05, 0.05 * 0.05, 0.03 * 0.03, 1e-4, 4e-4)
        if cycle % 3 == 0:
            heading = float(rng.uniform(-math.pi, math.pi))
            assert (lists.update_heading(heading, 0.1, math.inf)
                    == reference.update_heading(heading, 0.1))
        if cycle % 2 == 0:
            x, y = (float(value) for value in rng.normal(0.0, 2.0, 2))
            considered = cycle % 4 == 0
            want = reference.update_position(x, y, np.eye(2) * 0.09, 9.21, considered)
            assert repr(lists.update_position(x, y, 0.09, 9.21, considered)) == repr(want)
        assert lists.state == reference.state.tolist(), cycle
        assert lists.covariance == reference.covariance.tolist(), cycle


def run_module(considered: float, with_fixes: bool) -> list[list[float]]:
    """Outputs of localization.ekf driving a curve with compass and (maybe) position fixes."""
    module = PoseEkf({"considered_heading": considered, "position_sigma": 0.05,
                      "heading_sigma": 0.02, "turn_rate_sigma": 0.02})
    rng = np.random.default_rng(11)
    nan = math.nan
    rows, out = [], [0.0] * 6
    for cycle in range(200):
        heading = float(rng.normal(0.01 * cycle, 0.02)) if cycle % 4 == 1 else nan
        fix = rng.normal(0.0, 0.3, 2) + [0.4 * 0.1 * cycle, 0.0]
        fix_x, fix_y = (float(fix[0]), float(fix[1])) if with_fixes and cycle % 5 == 2 \
            else (nan, nan)
        module.step([0.4, 0.1, heading, fix_x, fix_y, nan, nan, nan, nan, 0.0, 0.0, 0.0, nan],
                    0.1, out)
        rows.append(list(out))
    return rows


def test_position_fixes_never_change_the_modules_heading_or_its_sigma():
    without = run_module(1.0, with_fixes=False)
    considered = run_module(1.0, with_fixes=True)
    full = run_module(0.0, with_fixes=True)
    assert [row[2] for row in considered] == [row[2] for row in without]
    assert [row[5] for row in considered] == [row[5] for row in without]
    assert [row[0] for row in considered] != [row[0] for row in without]
    assert [row[2] for row in full] != [row[2] for row in without]
